#include "controllers/control/serial_vector_ops.hpp"

#include <cmath>

namespace hhv::control {
namespace {

struct View {
  sunindextype n;
  double* d;
};
inline View v(N_Vector x) { return {NV_LENGTH_S(x), NV_DATA_S(x)}; }

void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  const auto [n, xd] = v(x);
  const double* yd = NV_DATA_S(y);
  double* zd = NV_DATA_S(z);
  auto axpy = [n = n](double c, const double* p, double* q) {  // q ← c p + q
    if (c == 1.0) {
      for (sunindextype i = 0; i < n; ++i) q[i] += p[i];
    } else if (c == -1.0) {
      for (sunindextype i = 0; i < n; ++i) q[i] -= p[i];
    } else {
      for (sunindextype i = 0; i < n; ++i) q[i] += c * p[i];
    }
  };
  if (b == 1.0 && z == y) return axpy(a, xd, zd);
  if (a == 1.0 && z == x) return axpy(b, yd, zd);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  bool test = false;
  if ((test = (a == 1.0 && b == -1.0)) || (a == -1.0 && b == 1.0)) {  // v2 − v1
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = v2[i] - v1[i];
    return;
  }
  if ((test = (a == 1.0)) || b == 1.0) {  // c v1 + v2
    const double c = test ? b : a;
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
    return;
  }
  if ((test = (a == -1.0)) || b == -1.0) {  // c v1 − v2
    const double c = test ? b : a;
    const double* v1 = test ? yd : xd;
    const double* v2 = test ? xd : yd;
    for (sunindextype i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
    return;
  }
  if (a == b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void constant(double c, N_Vector z) {
  const auto [n, zd] = v(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c;
}

void prod(N_Vector x, N_Vector y, N_Vector z) {
  const auto [n, xd] = v(x);
  const double* yd = NV_DATA_S(y);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void div(N_Vector x, N_Vector y, N_Vector z) {
  const auto [n, xd] = v(x);
  const double* yd = NV_DATA_S(y);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(double c, N_Vector x, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  if (z == x) {
    for (sunindextype i = 0; i < n; ++i) xd[i] *= c;
  } else if (c == 1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (sunindextype i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void abs(N_Vector x, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inv(N_Vector x, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_const(N_Vector x, double b, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

double dot(N_Vector x, N_Vector y) {
  const auto [n, xd] = v(x);
  const double* yd = NV_DATA_S(y);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

double max_norm(N_Vector x) {
  const auto [n, xd] = v(x);
  double max = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (std::abs(xd[i]) > max) max = std::abs(xd[i]);
  return max;
}

double wsqr_sum(N_Vector x, N_Vector w) {
  const auto [n, xd] = v(x);
  const double* wd = NV_DATA_S(w);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const auto [n, xd] = v(x);
  const double* wd = NV_DATA_S(w);
  const double* idd = NV_DATA_S(id);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i)
    if (idd[i] > 0.0) {
      const double p = xd[i] * wd[i];
      sum += p * p;
    }
  return sum;
}

double wrms_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w) / NV_LENGTH_S(x)); }
double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(wsqr_sum_mask(x, w, id) / NV_LENGTH_S(x));
}

double min(N_Vector x) {
  const auto [n, xd] = v(x);
  double m = xd[0];
  for (sunindextype i = 1; i < n; ++i)
    if (xd[i] < m) m = xd[i];
  return m;
}

double wl2_norm(N_Vector x, N_Vector w) { return std::sqrt(wsqr_sum(x, w)); }

double l1_norm(N_Vector x) {
  const auto [n, xd] = v(x);
  double sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) sum += std::abs(xd[i]);
  return sum;
}

void compare(double c, N_Vector x, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = std::abs(xd[i]) >= c ? 1.0 : 0.0;
}

sunbooleantype inv_test(N_Vector x, N_Vector z) {
  const auto [n, xd] = v(x);
  double* zd = NV_DATA_S(z);
  sunbooleantype no_zero = SUNTRUE;
  for (sunindextype i = 0; i < n; ++i) {
    if (xd[i] == 0.0) {
      no_zero = SUNFALSE;
    } else {
      zd[i] = 1.0 / xd[i];
    }
  }
  return no_zero;
}

sunbooleantype constr_mask(N_Vector c, N_Vector x, N_Vector m) {
  const auto [n, xd] = v(x);
  const double* cd = NV_DATA_S(c);
  double* md = NV_DATA_S(m);
  double temp = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    md[i] = 0.0;
    if (cd[i] == 0.0) continue;
    const bool test = (std::abs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) || (std::abs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0);
    if (test) temp = md[i] = 1.0;
  }
  return temp == 1.0 ? SUNFALSE : SUNTRUE;
}

double min_quotient(N_Vector num, N_Vector denom) {
  const auto [n, nd] = v(num);
  const double* dd = NV_DATA_S(denom);
  bool first = true;
  double m = SUN_BIG_REAL;
  for (sunindextype i = 0; i < n; ++i) {
    if (dd[i] == 0.0) continue;
    if (!first) {
      m = std::min(m, nd[i] / dd[i]);
    } else {
      m = nd[i] / dd[i];
      first = false;
    }
  }
  return m;
}

// The fused operations as SUNDIALS' generic fallbacks compute them when a vector has none
// (sundials_nvector.c: N_VScale, then N_VLinearSum(c_i, X_i, 1, z, z) for each further vector, which
// is z += c_i X_i; N_VLinearSum(a_i, x, 1, Y_i, Z_i), which is Z_i = a_i x + Y_i in every one of its
// cases), in the same order, without a call per vector.
int linear_combination(int nvec, double* c, N_Vector* X, N_Vector z) {
  scale(c[0], X[0], z);
  const auto [n, zd] = v(z);
  for (int k = 1; k < nvec; ++k) {
    const double* xd = NV_DATA_S(X[k]);
    const double ck = c[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] += ck * xd[i];
  }
  return 0;
}

int scale_add_multi(int nvec, double* a, N_Vector x, N_Vector* Y, N_Vector* Z) {
  for (int k = 0; k < nvec; ++k) {
    const auto [n, xd] = v(x);
    const double* yd = NV_DATA_S(Y[k]);
    double* zd = NV_DATA_S(Z[k]);
    const double ak = a[k];
    for (sunindextype i = 0; i < n; ++i) zd[i] = ak * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void use_optimized_operations(N_Vector x) {
  N_Vector_Ops ops = x->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = prod;
  ops->nvdiv = div;
  ops->nvscale = scale;
  ops->nvabs = abs;
  ops->nvinv = inv;
  ops->nvaddconst = add_const;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = wrms_norm;
  ops->nvwrmsnormmask = wrms_norm_mask;
  ops->nvmin = min;
  ops->nvwl2norm = wl2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvcompare = compare;
  ops->nvinvtest = inv_test;
  ops->nvconstrmask = constr_mask;
  ops->nvminquotient = min_quotient;
  ops->nvlinearcombination = linear_combination;
  ops->nvscaleaddmulti = scale_add_multi;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = min;
  ops->nvl1normlocal = l1_norm;
  ops->nvinvtestlocal = inv_test;
  ops->nvconstrmasklocal = constr_mask;
  ops->nvminquotientlocal = min_quotient;
  ops->nvwsqrsumlocal = wsqr_sum;
  ops->nvwsqrsummasklocal = wsqr_sum_mask;
}

}  // namespace hhv::control
