// Rectilinear lookup tables (DESIGN.md "Maps"; STYLE.md lesson 7): 1-D, 2-D and 3-D tables with
// (multi)linear interpolation, checked when built (strictly increasing finite axes of core/axis.hpp,
// matching sizes, finite values) and queried with an explicit out-of-range policy, so nothing is
// clamped silently.
//
// Values are stored row-major: for Table<3> with axes (x, y, z) the value at (i, j, k) is
// values[(i * ny + j) * nz + k]. eval() over spans is the array form for hot loops.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "core/axis.hpp"
#include "core/error.hpp"

namespace hhv {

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

template <std::size_t N>
Table<N>::Table(std::string name, std::array<Axis, N> axes, std::vector<double> values, Extrapolate policy)
    : name_(std::move(name)), axes_(std::move(axes)), values_(std::move(values)), policy_(policy) {
  std::size_t expected = 1;
  for (const auto& a : axes_) {
    HHV_THROW_UNLESS(a.size() >= 2, "table '" + name_ + "': axis '" + a.name() + "' needs at least 2 points");
    expected *= a.size();
  }
  HHV_THROW_UNLESS(values_.size() == expected, "table '" + name_ + "': " + std::to_string(values_.size()) +
                                                   " values for a grid of " + std::to_string(expected));
  for (std::size_t i = 0; i < values_.size(); ++i) {
    HHV_THROW_UNLESS(std::isfinite(values_[i]), "table '" + name_ + "': value " + std::to_string(i) + " is not finite");
  }
}

}  // namespace hhv
