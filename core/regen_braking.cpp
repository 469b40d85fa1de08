#include "core/regen_braking.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace hhv {

void RegenBrakingRule::validate() const {
  HHV_THROW_UNLESS(z_hpm_only > 0 && z_hpm_only < z_blend_end && z_blend_end < z_regen_max,
                   "regenerative braking thresholds must satisfy 0 < z_A < z_B < z_C");
  HHV_THROW_UNLESS(rear_lock_adhesion > 0, "rear-lock adhesion must be > 0");
}

BrakeAllocation allocate_braking(const RegenBrakingRule& r, const BrakingGeometry& g, double fb) {
  BrakeAllocation a;
  fb = std::max(fb, 0.0);
  a.total = fb;
  a.z = fb / g.weight;
  if (fb <= 0.0) return a;
  const double z = a.z, beta = g.beta;
  const double k = (1.0 - beta) / beta;  // F_brm / F_bf on the β valve
  if (z > r.z_regen_max) {               // (3.15)
    a.segment = BrakeSegment::AfterC;
    a.front = beta * fb;
    a.rear_mech = fb - a.front;
    return a;
  }
  double front;
  if (z <= r.z_hpm_only) {  // (3.12)
    a.segment = BrakeSegment::OA;
    front = 0.0;
  } else if (z <= r.z_blend_end) {  // (3.13)
    a.segment = BrakeSegment::AB;
    front = (z - r.z_hpm_only) / (r.z_blend_end - r.z_hpm_only) * g.ideal_front_force(r.z_blend_end);
  } else {  // (3.14)
    a.segment = BrakeSegment::BC;
    front = g.ideal_front_force(z);
  }
  // Line BD: for z ≤ φ_r the rear force stays below the rear-lock force at φ_r.
  if (z <= r.rear_lock_adhesion) {
    const double rear_max = g.rear_lock_force(r.rear_lock_adhesion, z);
    if (fb - front > rear_max) {
      front = fb - rear_max;
      a.rear_lock_limited = true;
    }
  }
  a.front = front;
  a.rear_mech = k * front;
  a.regen = fb - a.front - a.rear_mech;
  if (a.regen < 0.0) {  // β line above the target: all mechanical on the β line
    a.front = beta * fb;
    a.rear_mech = fb - a.front;
    a.regen = 0.0;
  }
  return a;
}

const char* to_string(BrakingConstraint c) {
  switch (c) {
    case BrakingConstraint::kIdeal: return "ideal";
    case BrakingConstraint::kIBeta: return "ibeta";
    case BrakingConstraint::kRearLock: return "bd";
  }
  return "?";
}

BrakingConstraint braking_constraint_from(const std::string& name) {
  for (BrakingConstraint c : {BrakingConstraint::kIdeal, BrakingConstraint::kIBeta, BrakingConstraint::kRearLock})
    if (name == to_string(c)) return c;
  throw InputError("braking = " + name + " must be one of ideal, ibeta, bd");
}

double regen_force_limit(BrakingConstraint c, const RegenBrakingRule& r, const BrakingGeometry& g, double fb) {
  fb = std::max(fb, 0.0);
  switch (c) {
    case BrakingConstraint::kIdeal: return fb;
    case BrakingConstraint::kIBeta: return allocate_braking(r, g, fb).regen;
    case BrakingConstraint::kRearLock: {
      const double z = fb / g.weight;
      return std::min(fb, g.rear_lock_force(std::max(r.rear_lock_adhesion, z), z));
    }
  }
  return fb;
}

BrakingCurves braking_curves(const RegenBrakingRule& r, const BrakingGeometry& g, std::size_t n) {
  BrakingCurves c;
  n = std::max<std::size_t>(n, 2);
  for (std::size_t i = 0; i < n; ++i) {
    const double z = static_cast<double>(i) / static_cast<double>(n - 1);  // 0 … 1
    const BrakeAllocation a = allocate_braking(r, g, z * g.weight);
    c.z.push_back(z);
    c.front.push_back(a.front);
    c.rear_mech.push_back(a.rear_mech);
    c.regen.push_back(a.regen);
    c.regen_ratio.push_back(a.total > 0 ? a.regen / a.total : 1.0);
    c.ideal_front.push_back(g.ideal_front_force(z));
    c.ideal_rear.push_back(g.ideal_rear_force(z));
    c.beta_front.push_back(g.beta * z * g.weight);
    c.beta_rear.push_back((1.0 - g.beta) * z * g.weight);
    // BD: F_br = φ (G L_a − F_bf H_g)/(L + φ H_g), F_bf from 0 to the front force at point B
    const double phi = r.rear_lock_adhesion;
    const double fbf = z * g.ideal_front_force(phi);
    c.lock_front.push_back(fbf);
    c.lock_rear.push_back(phi * (g.weight * g.la - fbf * g.hg) / (g.wheelbase + phi * g.hg));
  }
  return c;
}

}  // namespace hhv
