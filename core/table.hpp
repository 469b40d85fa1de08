// Rectilinear lookup tables (DESIGN.md "Maps"; STYLE.md lesson 7): 1-D, 2-D and 3-D tables with
// (multi)linear interpolation, checked when built (strictly increasing finite axes, matching sizes,
// finite values) and queried with an explicit out-of-range policy, so nothing is clamped silently.
//
// Values are stored row-major: for Table<3> with axes (x, y, z) the value at (i, j, k) is
// values[(i * ny + j) * nz + k]. eval() over spans is the array form for hot loops.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/error.hpp"

namespace hhv {

/// What a table does with a query outside its axis range.
enum class Extrapolate {
  Clamp,   ///< use the value at the nearest edge
  Error,   ///< throw std::out_of_range naming the table and axis: the caller promised to stay inside
  Linear,  ///< extend the edge cell's linear slope
};

/// n equally spaced points from a to b inclusive (n ≥ 2), the usual way to make an axis.
inline std::vector<double> linspace(double a, double b, std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i)
    v[i] = i + 1 == n ? b : a + (b - a) * static_cast<double>(i) / static_cast<double>(n - 1);
  return v;
}

/// One strictly increasing axis with a name (for messages) and its units.
struct Axis {
  std::string name;
  std::vector<double> points;

  Axis() = default;
  /// @throws InputError if fewer than 2 points, a non-finite point or not strictly increasing.
  Axis(std::string axis_name, std::vector<double> axis_points);

  std::size_t size() const { return points.size(); }
  double front() const { return points.front(); }
  double back() const { return points.back(); }

  /// Cell index i (0 ≤ i ≤ size-2) and fraction t of x in [points[i], points[i+1]] after the
  /// out-of-range policy (t may leave [0,1] only for Extrapolate::Linear).
  void locate(double x, Extrapolate policy, const std::string& table, std::size_t& i, double& t) const {
    const std::size_t n = points.size();
    if (x <= points[0] || x >= points[n - 1]) {
      if (!(x >= points[0] && x <= points[n - 1])) {
        if (policy == Extrapolate::Error || std::isnan(x)) out_of_range(x, table);
        if (policy == Extrapolate::Clamp) x = std::clamp(x, points[0], points[n - 1]);
      }
      i = x <= points[0] ? 0 : n - 2;
    } else {
      i = static_cast<std::size_t>(std::upper_bound(points.begin(), points.end(), x) - points.begin()) - 1;
    }
    t = (x - points[i]) / (points[i + 1] - points[i]);
  }

 private:
  [[noreturn]] void out_of_range(double x, const std::string& table) const;
};

/// An N-dimensional rectilinear table with multilinear interpolation.
template <std::size_t N>
class Table {
 public:
  Table() = default;
  /// @throws InputError naming `name` if values.size() is not the product of the axis sizes or a
  /// value is not finite.
  Table(std::string name, std::array<Axis, N> axes, std::vector<double> values,
        Extrapolate policy = Extrapolate::Error);

  const std::string& name() const { return name_; }
  const Axis& axis(std::size_t d) const { return axes_[d]; }
  const std::vector<double>& values() const { return values_; }
  Extrapolate policy() const { return policy_; }

  /// Interpolated value at a point (N coordinates).
  template <class... Coords>
  requires(sizeof...(Coords) == N) double operator()(Coords... coords) const {
    const std::array<double, N> x{static_cast<double>(coords)...};
    return at(x);
  }
  double at(const std::array<double, N>& x) const {
    std::array<std::size_t, N> cell{};
    std::array<double, N> t{};
    for (std::size_t d = 0; d < N; ++d) axes_[d].locate(x[d], policy_, name_, cell[d], t[d]);
    double sum = 0.0;
    for (std::size_t corner = 0; corner < (std::size_t{1} << N); ++corner) {
      double weight = 1.0;
      std::size_t flat = 0;
      for (std::size_t d = 0; d < N; ++d) {
        const bool upper = (corner >> (N - 1 - d)) & 1u;
        weight *= upper ? t[d] : 1.0 - t[d];
        flat = flat * axes_[d].size() + cell[d] + (upper ? 1 : 0);
      }
      sum += weight * values_[flat];
    }
    return sum;
  }

  /// Array form: out[i] = table(x0[i], x1[i], ...) for spans of equal length.
  void eval(const std::array<std::span<const double>, N>& x, std::span<double> out) const {
    for (std::size_t i = 0; i < out.size(); ++i) {
      std::array<double, N> p{};
      for (std::size_t d = 0; d < N; ++d) p[d] = x[d][i];
      out[i] = at(p);
    }
  }

 private:
  std::string name_;
  std::array<Axis, N> axes_{};
  std::vector<double> values_;
  Extrapolate policy_ = Extrapolate::Error;
};

using Table1 = Table<1>;
using Table2 = Table<2>;
using Table3 = Table<3>;

// ---- implementation -----------------------------------------------------------------------

inline Axis::Axis(std::string axis_name, std::vector<double> axis_points)
    : name(std::move(axis_name)), points(std::move(axis_points)) {
  HHV_THROW_UNLESS(points.size() >= 2,
                   "axis '" + name + "' needs at least 2 points, has " + std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    HHV_THROW_UNLESS(std::isfinite(points[i]), "axis '" + name + "' point " + std::to_string(i) + " is not finite");
    HHV_THROW_UNLESS(i == 0 || points[i] > points[i - 1], "axis '" + name + "' must be strictly increasing (point " +
                                                              std::to_string(i) + " = " + std::to_string(points[i]) +
                                                              " after " + std::to_string(points[i - 1]) + ")");
  }
}

inline void Axis::out_of_range(double x, const std::string& table) const {
  throw std::out_of_range("table '" + table + "': " + name + " = " + std::to_string(x) + " outside [" +
                          std::to_string(points.front()) + ", " + std::to_string(points.back()) + "]");
}

template <std::size_t N>
Table<N>::Table(std::string name, std::array<Axis, N> axes, std::vector<double> values, Extrapolate policy)
    : name_(std::move(name)), axes_(std::move(axes)), values_(std::move(values)), policy_(policy) {
  std::size_t expected = 1;
  for (const auto& a : axes_) {
    HHV_THROW_UNLESS(a.size() >= 2, "table '" + name_ + "': axis '" + a.name + "' needs at least 2 points");
    expected *= a.size();
  }
  HHV_THROW_UNLESS(values_.size() == expected, "table '" + name_ + "': " + std::to_string(values_.size()) +
                                                   " values for a grid of " + std::to_string(expected));
  for (std::size_t i = 0; i < values_.size(); ++i) {
    HHV_THROW_UNLESS(std::isfinite(values_[i]), "table '" + name_ + "': value " + std::to_string(i) + " is not finite");
  }
}

}  // namespace hhv
