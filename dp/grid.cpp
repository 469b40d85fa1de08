// State and control grids of the DP engine (thesis §3.2). See grid.hpp.
#include "dp/grid.hpp"

#include "core/error.hpp"

namespace hhv::dp {

Axis Axis::uniform(double lo, double hi, std::size_t n) {
  HHV_THROW_UNLESS(n >= 2, "dp grid: a uniform axis needs at least 2 points, got " + std::to_string(n));
  HHV_THROW_UNLESS(
      std::isfinite(lo) && std::isfinite(hi) && lo < hi,
      "dp grid: a uniform axis needs finite lo < hi, got [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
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

Axis Axis::from_points(std::vector<double> points) {
  HHV_THROW_UNLESS(points.size() >= 2,
                   "dp grid: an axis needs at least 2 points, got " + std::to_string(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    HHV_THROW_UNLESS(std::isfinite(points[i]), "dp grid: axis point " + std::to_string(i) + " is not finite");
    if (i > 0)
      HHV_THROW_UNLESS(points[i] > points[i - 1],
                       "dp grid: axis points must be strictly increasing (point " + std::to_string(i) + ")");
  }
  Axis a;
  const std::size_t n = points.size();
  const double dx = (points.back() - points.front()) / static_cast<double>(n - 1);
  bool uniform = true;
  for (std::size_t i = 0; i < n && uniform; ++i)
    uniform = std::abs(points[i] - (points.front() + dx * static_cast<double>(i))) <=
              1e-12 * std::max(std::abs(points.front()) + std::abs(points.back()), dx);
  a.points_ = std::move(points);
  a.uniform_ = uniform;
  a.step_ = dx;
  a.inv_step_ = 1.0 / dx;
  return a;
}

bool Axis::locate_general(double x, std::size_t& i, double& f) const {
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

StateGrid::StateGrid(std::vector<Axis> axes) : axes_(std::move(axes)) {
  HHV_THROW_UNLESS(!axes_.empty() && axes_.size() <= kMaxStateDims, "dp grid: a state grid needs 1 to " +
                                                                        std::to_string(kMaxStateDims) + " axes, got " +
                                                                        std::to_string(axes_.size()));
  size_ = 1;
  for (const Axis& a : axes_) {
    HHV_THROW_UNLESS(a.size() >= 2, "dp grid: every state axis needs at least 2 points");
    strides_.push_back(size_);
    size_ *= a.size();
  }
  coords_.assign(axes_.size(), std::vector<double>(size_));
  for (std::size_t i = 0; i < size_; ++i)
    for (std::size_t d = 0; d < axes_.size(); ++d) coords_[d][i] = axes_[d][(i / strides_[d]) % axes_[d].size()];
}

bool StateGrid::all_uniform() const {
  return std::all_of(axes_.begin(), axes_.end(), [](const Axis& a) { return a.is_uniform(); });
}

bool StateGrid::contains(std::span<const double> x) const {
  if (x.size() != axes_.size()) return false;
  for (std::size_t d = 0; d < axes_.size(); ++d)
    if (!(x[d] >= axes_[d].lo() && x[d] <= axes_[d].hi())) return false;
  return true;
}

ControlGrid::ControlGrid(std::vector<std::vector<double>> values, std::vector<std::string> names)
    : values_(std::move(values)), names_(std::move(names)) {
  HHV_THROW_UNLESS(!values_.empty(), "dp controls: at least one control is needed");
  names_.resize(values_.size());
  size_ = 1;
  for (std::size_t j = 0; j < values_.size(); ++j) {
    if (names_[j].empty())
      names_[j] = std::string("u").append(std::to_string(j));  // (GCC 12 -Wrestrict false positive on "u" + s)
    HHV_THROW_UNLESS(!values_[j].empty(), "dp controls: control '" + names_[j] + "' has no value");
    for (double v : values_[j])
      HHV_THROW_UNLESS(std::isfinite(v), "dp controls: control '" + names_[j] + "' has a non-finite value");
    strides_.push_back(size_);
    size_ *= values_[j].size();
  }
  combo_.assign(values_.size(), std::vector<double>(size_));
  for (std::size_t c = 0; c < size_; ++c)
    for (std::size_t j = 0; j < values_.size(); ++j) combo_[j][c] = values_[j][index(j, c)];
}

}  // namespace hhv::dp
