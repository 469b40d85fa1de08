// One strictly increasing axis of a table or of the DP's state grid. See axis.hpp.
#include "core/axis.hpp"

#include <stdexcept>
#include <utility>

#include "core/error.hpp"

namespace hhv {

Axis::Axis(std::string axis_name, std::vector<double> axis_points)
    : points_(std::move(axis_points)), name_(std::move(axis_name)) {
  const std::size_t n = points_.size();
  HHV_THROW_UNLESS(n >= 2, describe() + " needs at least 2 points, has " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    HHV_THROW_UNLESS(std::isfinite(points_[i]), describe() + " point " + std::to_string(i) + " is not finite");
    HHV_THROW_UNLESS(i == 0 || points_[i] > points_[i - 1], describe() + " must be strictly increasing (point " +
                                                                std::to_string(i) + " = " + std::to_string(points_[i]) +
                                                                " after " + std::to_string(points_[i - 1]) + ")");
  }
  const double dx = (points_.back() - points_.front()) / static_cast<double>(n - 1);
  const double tolerance = 1e-12 * std::max(std::abs(points_.front()) + std::abs(points_.back()), dx);
  uniform_ = true;
  for (std::size_t i = 0; i < n && uniform_; ++i)
    uniform_ = std::abs(points_[i] - (points_.front() + dx * static_cast<double>(i))) <= tolerance;
  step_ = dx;
  inv_step_ = 1.0 / dx;
}

Axis Axis::uniform(double lo, double hi, std::size_t n) {
  HHV_THROW_UNLESS(n >= 2, "a uniform axis needs at least 2 points, got " + std::to_string(n));
  HHV_THROW_UNLESS(std::isfinite(lo) && std::isfinite(hi) && lo < hi,
                   "a uniform axis needs finite lo < hi, got [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  Axis a;
  a.points_.resize(n);
  const double dx = (hi - lo) / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = lo + dx * static_cast<double>(i);
    // A node meant to be 0 (a symmetric control range: the HPM's closed valve) is exactly 0 whatever
    // the rounding of lo + i·dx (it is 2e-17 when the compiler contracts it into an FMA).
    a.points_[i] = std::abs(x) <= kSnap * dx ? 0.0 : x;
  }
  a.points_.back() = hi;
  a.uniform_ = true;
  a.step_ = dx;
  a.inv_step_ = 1.0 / dx;
  return a;
}

bool Axis::locate_snapped_general(double x, std::size_t& i, double& f) const {
  const std::size_t n = points_.size();
  if (!(x >= points_.front() - kSnap * (points_[1] - points_[0]) &&
        x <= points_.back() + kSnap * (points_[n - 1] - points_[n - 2])))
    return false;
  auto it = std::upper_bound(points_.begin(), points_.end(), x);
  std::size_t c = it == points_.begin() ? 0 : static_cast<std::size_t>(it - points_.begin()) - 1;
  if (c > n - 2) c = n - 2;
  const double w = points_[c + 1] - points_[c];
  double t = (x - points_[c]) / w;
  if (std::abs(t) <= kSnap) t = 0.0;
  if (std::abs(t - 1.0) <= kSnap) t = 1.0;
  i = c;
  f = std::clamp(t, 0.0, 1.0);
  return true;
}

void Axis::out_of_range(double x, const std::string& table) const {
  throw std::out_of_range("table '" + table + "': " + name_ + " = " + std::to_string(x) + " outside [" +
                          std::to_string(points_.front()) + ", " + std::to_string(points_.back()) + "]");
}

std::string Axis::describe() const { return name_.empty() ? std::string("axis") : "axis '" + name_ + "'"; }

}  // namespace hhv
