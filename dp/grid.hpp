// State and control grids of the DP engine, and the multilinear interpolation of a cost-to-go
// array at off-grid points (thesis §3.2: the recursion eq (3.3)–(3.4) evaluates j(n+1) at the next
// state X(n+1) = f(X(n), U(n)), eq (3.2), which generally falls between grid nodes).
//
// Conventions used throughout dp/:
//  - a state grid is the tensor product of 1..kMaxStateDims axes; a node's flat index is
//    i = i_0 + n_0 (i_1 + n_1 (i_2 + ...)) (first axis fastest);
//  - infeasible is +inf; an interpolation that gives a non-zero weight to a +inf node returns +inf,
//    never NaN. A node with weight exactly 0 is not touched (so a next state landing exactly on a
//    feasible node next to an infeasible one is feasible).
//  - the axes are core/axis.hpp's, located with Axis::locate_snapped: points within kSnap cells of a
//    node are snapped onto it, so that a next state computed as x0 + i dx with rounding error still
//    lands on node i exactly (exact-on-grid problems stay exact).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "core/axis.hpp"

namespace hhv::dp {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
/// Largest number of state dimensions the engine handles.
inline constexpr std::size_t kMaxStateDims = 4;

/// Linear interpolation with the +inf rule: a zero-weight end is not touched.
[[gnu::always_inline]] inline double lerp_inf(double a, double b, double f) {
  if (f == 0.0) return a;
  if (f == 1.0) return b;
  if (!(a < kInf && b < kInf)) return kInf;
  return a + f * (b - a);
}

/// Tensor-product state grid of 1..kMaxStateDims axes.
class StateGrid {
 public:
  StateGrid() = default;
  /// @throws InputError when there are no axes or more than kMaxStateDims.
  explicit StateGrid(std::vector<Axis> axes);
  std::size_t dims() const { return axes_.size(); }
  std::size_t size() const { return size_; }
  const Axis& axis(std::size_t d) const { return axes_[d]; }
  std::size_t stride(std::size_t d) const { return strides_[d]; }
  bool all_uniform() const;
  /// Coordinate d of every node, by flat index (length size()): slabs point into it.
  const double* node_coordinates(std::size_t d) const { return coords_[d].data(); }
  /// True when every coordinate of x lies in [lo, hi] of its axis.
  bool contains(std::span<const double> x) const;

  /// Multilinear interpolation of values (one per node) at x; +inf outside the grid or when a
  /// node of non-zero weight is +inf. Any axes, any dimension (general path).
  template <class T>
  double interpolate(const T* values, const double* x) const {
    std::array<double, (1u << kMaxStateDims)> v{};
    std::array<double, kMaxStateDims> f{};
    std::size_t base = 0;
    const std::size_t D = axes_.size();
    for (std::size_t d = 0; d < D; ++d) {
      std::size_t i = 0;
      if (!axes_[d].locate_snapped(x[d], i, f[d])) return kInf;
      base += i * strides_[d];
    }
    const std::size_t corners = std::size_t{1} << D;
    for (std::size_t m = 0; m < corners; ++m) {
      std::size_t off = 0;
      for (std::size_t d = 0; d < D; ++d) off += ((m >> d) & 1u) * strides_[d];
      v[m] = static_cast<double>(values[base + off]);
    }
    for (std::size_t d = 0, n = corners; d < D; ++d, n >>= 1)
      for (std::size_t m = 0; m < n / 2; ++m) v[m] = lerp_inf(v[2 * m], v[2 * m + 1], f[d]);
    return v[0];
  }

 private:
  std::vector<Axis> axes_;
  std::vector<std::size_t> strides_;
  std::vector<std::vector<double>> coords_;
  std::size_t size_ = 0;
};

/// Controls: one or more control variables, each a list of values (a sampled continuous range or
/// a discrete set such as gears, any order). The engine enumerates every combination; combination
/// c has control j at index (c / stride(j)) % count(j) (first control fastest), so the rows of one
/// value of the last control (e.g. one gear) are contiguous.
class ControlGrid {
 public:
  ControlGrid() = default;
  /// @throws InputError when there is no control, a control has no value or a value is not finite.
  explicit ControlGrid(std::vector<std::vector<double>> values, std::vector<std::string> names = {});
  std::size_t num_controls() const { return values_.size(); }
  /// Number of combinations.
  std::size_t size() const { return size_; }
  std::size_t count(std::size_t j) const { return values_[j].size(); }
  std::size_t stride(std::size_t j) const { return strides_[j]; }
  const std::vector<double>& values(std::size_t j) const { return values_[j]; }
  const std::string& name(std::size_t j) const { return names_[j]; }
  std::size_t index(std::size_t j, std::size_t c) const { return (c / strides_[j]) % values_[j].size(); }
  /// Value of control j for every combination (length size()), for vectorized problem loops.
  const double* combo_values(std::size_t j) const { return combo_[j].data(); }

 private:
  std::vector<std::vector<double>> values_;
  std::vector<std::string> names_;
  std::vector<std::size_t> strides_;
  std::vector<std::vector<double>> combo_;
  std::size_t size_ = 0;
};

}  // namespace hhv::dp
