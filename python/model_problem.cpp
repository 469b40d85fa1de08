#include "python/model_problem.hpp"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/error.hpp"

namespace hhv::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// An array the model still holds elsewhere (an output buffer it reuses at the next call, or a view
// of one) would change under the table: copy it. A fresh array, the usual case, is kept as it is.
py::array owned(py::array a) {
  bool shared = a.ref_count() > 1;
  for (py::handle base = a.base(); !shared && base && !base.is_none(); base = base.attr("base")) {
    if (!py::isinstance<py::array>(base)) break;
    shared = base.ref_count() > 1;
  }
  return shared ? py::array(a.attr("copy")()) : a;
}

// `value` converted to T and viewed as (nc × n) by NumPy's broadcasting rules; the array goes to
// `hold`. Takes the caller's reference, so that owned() sees who else holds the array.
template <class T>
StridedTable table(py::object value, std::size_t nc, std::size_t n, const std::string& what,
                   std::vector<py::object>& hold) {
  auto converted = py::array_t<T, py::array::forcecast>::ensure(value);
  if (!converted) {
    PyErr_Clear();
    throw InputError(what + " = " + py::repr(value).cast<std::string>().substr(0, 80) + " is not a " +
                     (std::is_same_v<T, bool> ? "bool" : "float") + " array");
  }
  value = py::object();
  py::array a = owned(std::move(converted));
  const py::ssize_t want[2] = {static_cast<py::ssize_t>(nc), static_cast<py::ssize_t>(n)};
  bool fits = a.ndim() <= 2;
  StridedTable t;
  for (py::ssize_t i = 0; fits && i < a.ndim(); ++i) {
    const py::ssize_t axis = 2 - a.ndim() + i;  // right-aligned
    const py::ssize_t size = a.shape(i);
    fits = size == want[axis] || size == 1;
    const py::ssize_t stride = size == 1 ? 0 : a.strides(i);
    (axis == 0 ? t.c_stride : t.s_stride) = stride;
  }
  if (!fits)
    throw InputError(what + " has shape " + shape_text(a) + ", which does not broadcast to (n_controls, n_points) = (" +
                     std::to_string(nc) + ", " + std::to_string(n) + ")");
  t.data = static_cast<const char*>(a.data());
  hold.push_back(std::move(a));
  return t;
}

// cost[s], s < S, of row c from the table: +inf where infeasible.
void cost_row(const ModelOutputs& o, std::size_t c, std::size_t s0, std::size_t S, double* cost) {
  const StridedTable& t = o.cost;
  if (t.s_stride == 0)
    std::fill(cost, cost + S, t.at<double>(c, s0));
  else if (t.s_stride == sizeof(double))
    std::memcpy(cost, &t.at<double>(c, s0), S * sizeof(double));
  else
    for (std::size_t s = 0; s < S; ++s) cost[s] = t.at<double>(c, s0 + s);
  const StridedTable& f = o.infeasible;
  if (f.data == nullptr) return;
  if (f.s_stride == 0) {
    if (f.at<bool>(c, s0)) std::fill(cost, cost + S, dp::kInf);
  } else if (f.s_stride == sizeof(bool)) {
    const bool* bad = &f.at<bool>(c, s0);
    for (std::size_t s = 0; s < S; ++s) cost[s] = bad[s] ? dp::kInf : cost[s];
  } else {
    for (std::size_t s = 0; s < S; ++s)
      if (f.at<bool>(c, s0 + s)) cost[s] = dp::kInf;
  }
}

void next_row(const StridedTable& t, std::size_t c, std::size_t s0, std::size_t S, double* next) {
  if (t.s_stride == 0)
    std::fill(next, next + S, t.at<double>(c, s0));
  else if (t.s_stride == sizeof(double))
    std::memcpy(next, &t.at<double>(c, s0), S * sizeof(double));
  else
    for (std::size_t s = 0; s < S; ++s) next[s] = t.at<double>(c, s0 + s);
}

void fill_infeasible(const dp::SlabView& slab) {
  for (std::size_t c = 0; c < slab.num_controls; ++c) std::fill_n(slab.cost_row(c), slab.num_states, dp::kInf);
}

// The slab's S points from the outputs' points [s0, s0 + S).
void copy_slab(const ModelOutputs& o, std::size_t dims, std::size_t s0, const dp::SlabView& slab) {
  const std::size_t S = slab.num_states;
  for (std::size_t c = 0; c < slab.num_controls; ++c) {
    cost_row(o, c, s0, S, slab.cost_row(c));
    for (std::size_t d = 0; d < dims; ++d) next_row(o.next[d], c, s0, S, slab.next_row(d, c));
  }
}

py::array_t<double> read_only(py::array_t<double> a) {
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace

ModelProblem::ModelProblem(py::object model, dp::StateGrid grid, dp::ControlGrid controls, std::size_t steps)
    : model_(std::move(model)), grid_(std::move(grid)), controls_(std::move(controls)), steps_(steps) {
  HHV_THROW_UNLESS(PyCallable_Check(model_.ptr()), "dp_solve: model must be callable as model(x, u, k)");
  const std::size_t ns = grid_.size(), dims = grid_.dims(), nc = controls_.size(), nv = controls_.num_controls();
  py::array_t<double> x({static_cast<py::ssize_t>(ns), static_cast<py::ssize_t>(dims)});
  auto xv = x.mutable_unchecked<2>();
  for (std::size_t d = 0; d < dims; ++d)
    for (std::size_t i = 0; i < ns; ++i) xv(i, d) = grid_.node_coordinates(d)[i];
  nodes_ = read_only(std::move(x));
  py::array_t<double> u({static_cast<py::ssize_t>(nc), static_cast<py::ssize_t>(nv)});
  auto uv = u.mutable_unchecked<2>();
  for (std::size_t j = 0; j < nv; ++j)
    for (std::size_t c = 0; c < nc; ++c) uv(c, j) = controls_.combo_values(j)[c];
  u_ = read_only(std::move(u));
}

ModelOutputs ModelProblem::call(std::size_t k, const py::array_t<double>& x, std::size_t n) const {
  const std::size_t nc = controls_.size(), dims = grid_.dims();
  const std::string at = "dp_solve: the model at stage " + std::to_string(k);
  py::object x_next, cost, infeasible;
  {
    const py::object ret = model_(x, u_, k);
    if (!py::isinstance<py::sequence>(ret) || py::len(ret) != 3)
      throw InputError(at + " returned " + py::repr(ret).cast<std::string>().substr(0, 80) +
                       ": it must return (x_next, cost, infeasible)");
    const py::sequence parts = ret;
    x_next = parts[0];
    cost = parts[1];
    infeasible = parts[2];
  }  // only the parts are held now (see owned())
  ModelOutputs o;
  std::vector<py::object> next_parts;
  if (py::isinstance<py::list>(x_next) || py::isinstance<py::tuple>(x_next)) {
    for (const py::handle h : x_next.cast<py::sequence>()) next_parts.push_back(py::reinterpret_borrow<py::object>(h));
  } else if (dims == 1) {
    next_parts.push_back(x_next);
  } else {
    const py::array a = py::array::ensure(x_next);
    if (a && a.ndim() == 3 && a.shape(0) == static_cast<py::ssize_t>(dims))
      for (std::size_t d = 0; d < dims; ++d) next_parts.push_back(x_next.attr("__getitem__")(d));
  }
  x_next = py::object();
  if (next_parts.size() != dims)
    throw InputError(at + ": x_next must be " + std::to_string(dims) +
                     " arrays of (n_controls, n_points), one per state dimension");
  for (std::size_t d = 0; d < dims; ++d)
    o.next[d] = table<double>(std::move(next_parts[d]), nc, n, at + ": x_next[" + std::to_string(d) + "]", o.arrays);
  o.cost = table<double>(std::move(cost), nc, n, at + ": cost", o.arrays);
  if (!infeasible.is_none()) o.infeasible = table<bool>(std::move(infeasible), nc, n, at + ": infeasible", o.arrays);
  return o;
}

void ModelProblem::fail(std::exception_ptr e) const {
  const std::lock_guard<std::mutex> lock(error_mutex_);
  if (!error_) error_ = e;
  failed_ = true;
}

void ModelProblem::prepare_step(std::size_t k, StepCache& cache) const {
  const py::gil_scoped_acquire gil;
  cache.outputs = ModelOutputs{};
  cache.tabulated = false;
  if (failed_) return;
  try {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    cache.outputs = call(k, nodes_, grid_.size());
    cache.tabulated = true;
  } catch (...) {
    fail(std::current_exception());
  }
}

void ModelProblem::prepare_forward_step(std::size_t, StepCache& cache) const {
  const py::gil_scoped_acquire gil;
  cache.outputs = ModelOutputs{};
  cache.tabulated = false;
  if (failed_) return;
  if (PyErr_CheckSignals() != 0) fail(std::make_exception_ptr(py::error_already_set()));
}

void ModelProblem::evaluate(std::size_t k, const StepCache& cache, const dp::SlabView& slab) const {
  if (slab.on_grid) {  // the stage's table, without the GIL
    if (cache.tabulated)
      copy_slab(cache.outputs, grid_.dims(), slab.first_node, slab);
    else
      fill_infeasible(slab);
    return;
  }
  const py::gil_scoped_acquire gil;  // off-grid points: the model at just these
  if (failed_) {
    fill_infeasible(slab);
    return;
  }
  try {
    const std::size_t S = slab.num_states, dims = grid_.dims();
    py::array_t<double> x({static_cast<py::ssize_t>(S), static_cast<py::ssize_t>(dims)});
    auto xv = x.mutable_unchecked<2>();
    for (std::size_t s = 0; s < S; ++s)
      for (std::size_t d = 0; d < dims; ++d) xv(s, d) = slab.x[d][s];
    copy_slab(call(k, read_only(std::move(x)), S), dims, 0, slab);
  } catch (...) {
    fail(std::current_exception());
    fill_infeasible(slab);
  }
}

std::function<double(std::span<const double>)> ModelProblem::terminal_cost(py::object phi) const {
  auto held = std::make_shared<py::object>(std::move(phi));
  return [this, held](std::span<const double> x) {
    const py::gil_scoped_acquire gil;
    if (failed_) return dp::kInf;
    try {
      py::array_t<double> a(static_cast<py::ssize_t>(x.size()));
      std::copy(x.begin(), x.end(), a.mutable_data());
      return (*held)(a).cast<double>();
    } catch (...) {
      fail(std::current_exception());
      return dp::kInf;
    }
  };
}

void ModelProblem::rethrow_error() const {
  if (error_) std::rethrow_exception(error_);
}

}  // namespace hhv::python
