#include "core/braking.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/range.hpp"
#include "core/units.hpp"

namespace hhv {

void BrakingParams::validate(double wheelbase) const {
  const std::size_t n = load_points.size();
  HHV_THROW_UNLESS(n >= 1, "braking.load_points_kg must list at least one mass");
  HHV_THROW_UNLESS(cg_to_front_axle.size() == n && cg_height.size() == n && front_brake_share.size() == n,
                   "braking.cg_to_front_axle_m, braking.cg_height_m and braking.front_brake_share must have as many "
                   "entries as braking.load_points_kg (" +
                       std::to_string(n) + ")");
  require_each_in_range("braking.load_points_kg", load_points, Range::closed(500.0, 60000.0));
  for (std::size_t i = 1; i < n; ++i) {
    if (!(load_points[i] > load_points[i - 1]))
      throw ParameterError("braking.load_points_kg", "braking.load_points_kg must increase");
  }
  for (std::size_t i = 0; i < n; ++i) {
    require_parameter(cg_to_front_axle[i] > 0 && cg_to_front_axle[i] < wheelbase, "braking.cg_to_front_axle_m",
                      cg_to_front_axle[i], "in (0, vehicle.wheelbase_m = " + format_number(wheelbase) + ")");
  }
  require_each_in_range("braking.cg_height_m", cg_height, Range::closed(0.2, 3.0));
  require_each_in_range("braking.front_brake_share", front_brake_share, Range::closed(0.05, 0.95));
}

double BrakingGeometry::ideal_rear_force_for_front(double f) const {
  const double G = weight;
  return 0.5 * (G / hg * std::sqrt(lb * lb + 4.0 * hg * wheelbase * f / G) - (G * lb / hg + 2.0 * f));
}

BrakingGeometry braking_geometry(const BrakingParams& p, double wheelbase, double mass) {
  BrakingGeometry g;
  g.mass = mass;
  g.weight = mass * units::kGravity;
  g.wheelbase = wheelbase;
  const auto& m = p.load_points;
  const auto interp = [&](const std::vector<double>& v) {
    if (mass <= m.front()) return v.front();
    if (mass >= m.back()) return v.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(m.begin(), m.end(), mass) - m.begin()) - 1;
    const double f = (mass - m[i]) / (m[i + 1] - m[i]);
    return v[i] + f * (v[i + 1] - v[i]);
  };
  g.la = interp(p.cg_to_front_axle);
  g.lb = wheelbase - g.la;
  g.hg = interp(p.cg_height);
  g.beta = interp(p.front_brake_share);
  return g;
}

}  // namespace hhv
