// State and control grids of the DP engine (thesis §3.2). See grid.hpp.
#include "dp/grid.hpp"

#include "core/error.hpp"
#include "core/memory.hpp"

namespace hhv::dp {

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
  require_memory(static_cast<double>(size_) * static_cast<double>(axes_.size()) * sizeof(double),
                 "dp grid: the coordinates of " + std::to_string(size_) + " nodes x " + std::to_string(axes_.size()) +
                     " axes");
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
