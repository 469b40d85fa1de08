#include "core/vehicle.hpp"

#include <cmath>

namespace hhv {

double road_load_force(const VehicleParams& v, double mass, double speed, double slope) {
  const double aero = 0.5 * v.air_density * v.frontal_area * v.drag_coefficient * speed * speed;
  const double grade = mass * units::kGravity * std::sin(slope);
  // Rolling resistance acts only while the wheels roll; at standstill the brakes hold the truck.
  const double rolling = speed > 0.0 ? mass * units::kGravity * v.rolling_resistance * std::cos(slope) : 0.0;
  return grade + aero + rolling;
}

double wheel_side_inertia(const VehicleParams& v, const DrivelineParams& d) {
  const double i_f2 = d.final_drive_ratio * d.final_drive_ratio;
  return v.wheels_inertia + (d.driveshaft_inertia + d.final_drive_inertia) * i_f2;
}

double rotational_inertia_factor(const VehicleParams& v, const DrivelineParams& d, double mass, std::size_t gear,
                                 bool engine_engaged, double hpm_gear_ratio) {
  const double i_f2 = d.final_drive_ratio * d.final_drive_ratio;
  double j = wheel_side_inertia(v, d);
  j += d.hpm_inertia * hpm_gear_ratio * hpm_gear_ratio * i_f2;
  if (engine_engaged) {
    const double i_g = d.gear_ratios.at(gear);
    j += engine_group_inertia(d) * i_g * i_g * i_f2;
  }
  return 1.0 + j / (mass * v.wheel_radius * v.wheel_radius);
}

double wheel_torque_demand(const VehicleParams& v, const DrivelineParams& d, double mass, std::size_t gear,
                           bool engine_engaged, double hpm_gear_ratio, double accel, double road_load) {
  const double delta = rotational_inertia_factor(v, d, mass, gear, engine_engaged, hpm_gear_ratio);
  return (delta * mass * accel + road_load) * v.wheel_radius;
}

double clutch_friction_torque(const ClutchParams& c, double normal_force, double slip_speed) {
  if (slip_speed == 0.0) return 0.0;
  const double magnitude = normal_force * c.friction_surfaces * c.friction_coefficient * c.mean_radius;
  return slip_speed > 0.0 ? magnitude : -magnitude;
}

}  // namespace hhv
