#include "controllers/transient/phhv_powertrain.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"
#include "vibration/network.hpp"

namespace hhv::transient {

namespace {

vibration::Network scenario_network(const PowertrainOptions& o, double mass) {
  vibration::Network net = vibration::load_driveline(o.driveline);
  vibration::set_gear(net, o.gear);
  vibration::set_vehicle_mass(net, mass);
  return net;
}

}  // namespace

void PowertrainOptions::validate() const {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0)) throw ParameterError(name, format_printf("%s = %g must be > 0", name, v));
  };
  positive("engine_torque_lag", engine_torque_lag);
  positive("clutch_actuator_lag", clutch_actuator_lag);
  positive("hpm_clutch_friction_coefficient", hpm_clutch_friction_coefficient);
  positive("hpm_clutch_mean_radius", hpm_clutch_mean_radius);
  positive("hpm_clutch_surfaces", hpm_clutch_surfaces);
  positive("hpm_clutch_max_normal_force", hpm_clutch_max_normal_force);
  if (!(static_friction_ratio >= 1.0))
    throw ParameterError("static_friction_ratio", format_printf("static_friction_ratio = %g must be >= 1", static_friction_ratio));
  hpm_actuator.validate();
}

PhhvPowertrain::PhhvPowertrain(const VehicleConfig& vehicle, const PowertrainOptions& options)
    : vehicle_(vehicle),
      options_((options.validate(), options)),
      engine_(vehicle.engine),
      hpm_(vehicle.hpm),
      hpa_(vehicle.hpa),
      lpa_(vehicle.lpa),
      actuator_model_(options.hpm_actuator),
      driveline_(scenario_network(options, vehicle.vehicle.mass), {"engine", "hpm", "vehicle"},
                 options.static_friction_ratio) {
  HHV_THROW_UNLESS(vehicle.has_hydraulics(), "vehicle '" + vehicle.name + "' has no HPM: the mode switch needs a PHHV");
  engine_node_ = driveline_.node("engine");
  clutch_node_ = driveline_.node("clutch");
  output_node_ = driveline_.node("output");
  hpm_node_ = driveline_.node("hpm");
  vehicle_node_ = driveline_.node(driveline_.network().vehicle_node);
  engine_clutch_ = driveline_.friction("engine_clutch");
  hpm_clutch_ = driveline_.friction("hpm_clutch");
  engine_friction_ = driveline_.friction("engine_friction");
  hpm_friction_ = driveline_.friction("hpm_friction");
  rolling_ = driveline_.friction("vehicle_friction");
  driveshaft_shaft_ = -1;
  for (int s = 0; s < driveline_.shafts(); ++s)
    if (driveline_.shaft_name(s) == "driveshaft") driveshaft_shaft_ = s;
  HHV_THROW_UNLESS(driveshaft_shaft_ >= 0, "driveline '" + options.driveline + "': no shaft named 'driveshaft'");
  HHV_THROW_UNLESS(driveline_.frictions() == kFrictions, "driveline '" + options.driveline +
                                                    "': the PHHV powertrain needs exactly the clutches engine_clutch and hpm_clutch");
  const int m = driveline_.state_size();
  engine_torque_ = m;
  engine_clutch_force_ = m + 1;
  hpm_clutch_force_ = m + 2;
  actuator_ = m + 3;
  hpa_oil_ = actuator_ + HpmActuator::kStates;
  torque_.assign(driveline_.nodes(), 0.0);
  capacity_.assign(driveline_.frictions(), 0.0);
  mech_dot_.assign(m, 0.0);
  forces_ = driveline_.make_forces();
}

double PhhvPowertrain::gear_ratio() const { return vehicle_.driveline.gear_ratios.at(options_.gear - 1); }

double PhhvPowertrain::engine_clutch_gain() const {
  const auto& c = vehicle_.clutch;
  return c.friction_coefficient * c.mean_radius * c.friction_surfaces;
}

double PhhvPowertrain::hpm_clutch_gain() const {
  return options_.hpm_clutch_friction_coefficient * options_.hpm_clutch_mean_radius * options_.hpm_clutch_surfaces;
}

std::vector<double> PhhvPowertrain::initial_state(double pressure, double speed) {
  HHV_THROW_UNLESS(pressure >= vehicle_.hpa.pressure_min && pressure <= vehicle_.hpa.pressure_max,
                   format_printf("initial HPA pressure %g MPa lies outside [%g, %g] MPa", pressure / 1e6,
                                 vehicle_.hpa.pressure_min / 1e6, vehicle_.hpa.pressure_max / 1e6));
  std::vector<double> y(size(), 0.0);
  // Every node turning with the vehicle (speed ratios of the locked network), the engine at rest.
  const double wheel = speed / vehicle_.vehicle.wheel_radius;
  const double i_f = vehicle_.driveline.final_drive_ratio, i_h = vehicle_.hpm.gear_ratio;
  for (int n = 0; n < driveline_.nodes(); ++n) {
    const std::string& name = driveline_.node_name(n);
    double w = wheel * i_f;  // output and final drive
    if (name == "engine") w = 0.0;
    else if (name == "clutch" || name == "input") w = wheel * i_f * gear_ratio();
    else if (name == "hpm" || name == "hpm_clutch") w = wheel * i_f * i_h;
    else if (n == vehicle_node_) w = wheel;
    y[n] = w;
  }
  actuator_model_.rest_state(std::span<double>(y).subspan(actuator_, HpmActuator::kStates));
  y[hpa_oil_] = hpa_.oil_volume(pressure);
  y[hpm_clutch_force_] = options_.hpm_clutch_max_normal_force;
  driveline_.set_contact(hpm_clutch_, Contact::kStuck);
  driveline_.set_contact(engine_clutch_, Contact::kSlipping, 0);
  driveline_.set_contact(engine_friction_, Contact::kStuck);
  driveline_.set_contact(hpm_friction_, speed > 0.0 ? Contact::kSlipping : Contact::kStuck, speed > 0.0 ? 1 : 0);
  driveline_.set_contact(rolling_, speed > 0.0 ? Contact::kSlipping : Contact::kStuck, speed > 0.0 ? 1 : 0);
  return y;
}

double PhhvPowertrain::hpa_pressure(std::span<const double> y) const { return hpa_.pressure_from_oil_volume(y[hpa_oil_]); }

double PhhvPowertrain::hpa_energy(std::span<const double> y) const { return hpa_.energy(hpa_pressure(y)); }

double PhhvPowertrain::stored_energy(std::span<const double> y) const {
  const auto mech = y.first(driveline_.state_size());
  return driveline_.kinetic_energy(mech) + driveline_.spring_energy(mech);
}

void PhhvPowertrain::loads(std::span<const double> y, std::span<double> torque, std::span<double> capacity) {
  std::fill(torque.begin(), torque.end(), 0.0);
  const double we = y[engine_node_];
  torque[engine_node_] = y[engine_torque_];
  const double x = actuator_model_.displacement(y.subspan(actuator_, HpmActuator::kStates));
  const double p = hpa_pressure(y);
  const double dp = pressure_difference(hpa_, lpa_, p);
  // The HPM's ideal torque drives its rotor; its friction losses are the rotor's ground friction
  // (kinetic at the rotor's speed; Coulomb's part alone at rest), so a declutched rotor comes to rest.
  const double wh = y[hpm_node_];
  const HpmPoint hp = hpm_.evaluate(x, dp, wh != 0.0 ? wh : 1e-300);
  torque[hpm_node_] = hp.torque_ideal;
  capacity[hpm_friction_] = hp.torque_loss;
  const auto& v = vehicle_.vehicle;
  const double speed = y[vehicle_node_] * v.wheel_radius;
  torque[vehicle_node_] = -0.5 * v.air_density * v.frontal_area * v.drag_coefficient * speed * std::abs(speed) *
                          v.wheel_radius;
  capacity[engine_clutch_] = engine_clutch_gain() * std::max(y[engine_clutch_force_], 0.0);
  capacity[hpm_clutch_] = hpm_clutch_gain() * std::max(y[hpm_clutch_force_], 0.0);
  capacity[engine_friction_] = -engine_.drag_torque(std::abs(we));
  capacity[rolling_] = v.mass * units::kGravity * v.rolling_resistance * v.wheel_radius;
}

void PhhvPowertrain::derivatives(double, std::span<const double> y, const PowertrainCommand& cmd,
                                 std::span<double> ydot) {
  loads(y, torque_, capacity_);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, ydot.first(m), forces_);
  const double we = y[engine_node_];
  // Combustion torque: the brake torque wanted less the friction it must overcome, after the lag.
  const double drag = engine_.drag_torque(std::abs(we));
  const double combustion_cmd =
      cmd.engine_fuelled ? std::clamp(cmd.engine_torque, drag, engine_.max_torque(we)) - drag : 0.0;
  ydot[engine_torque_] = (combustion_cmd - y[engine_torque_]) / options_.engine_torque_lag;
  ydot[engine_clutch_force_] =
      (std::clamp(cmd.engine_clutch_force, 0.0, vehicle_.clutch.max_normal_force) - y[engine_clutch_force_]) /
      options_.clutch_actuator_lag;
  ydot[hpm_clutch_force_] =
      (std::clamp(cmd.hpm_clutch_force, 0.0, options_.hpm_clutch_max_normal_force) - y[hpm_clutch_force_]) /
      options_.clutch_actuator_lag;
  const auto act = y.subspan(actuator_, HpmActuator::kStates);
  actuator_model_.derivatives(act, std::clamp(cmd.hpm_displacement, -1.0, 1.0),
                              ydot.subspan(actuator_, HpmActuator::kStates));
  const double x = actuator_model_.displacement(act);
  const double p = hpa_pressure(y);
  const double dp = pressure_difference(hpa_, lpa_, p);
  const HpmPoint hp = hpm_.evaluate(x, dp, y[hpm_node_]);
  ydot[hpa_oil_] = -hp.flow_from_hpa;
}

void PhhvPowertrain::quadratures(std::span<const double> y, const PowertrainCommand& cmd, std::span<double> q) {
  loads(y, torque_, capacity_);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, mech_dot_, forces_);
  const double we = y[engine_node_], wh = y[hpm_node_];
  const double x = actuator_model_.displacement(y.subspan(actuator_, HpmActuator::kStates));
  const double dp = pressure_difference(hpa_, lpa_, hpa_pressure(y));
  const HpmPoint hp = hpm_.evaluate(x, dp, wh != 0.0 ? wh : 1e-300);
  q[kCombustion] = y[engine_torque_] * we;
  q[kHpmShaft] = hp.torque_ideal * wh;
  q[kAero] = -torque_[vehicle_node_] * y[vehicle_node_];
  q[kDamping] = forces_.damping_power;
  q[kHydraulic] = dp * hp.flow_from_hpa;
  const double brake = y[engine_torque_] + engine_.drag_torque(std::abs(we));
  q[kFuel] = cmd.engine_fuelled && we > 0.0 ? engine_.fuel_rate(we, brake) : 0.0;
  for (int f = 0; f < driveline_.frictions(); ++f) q[kFriction0 + f] = forces_.friction_power[f];
}

PowertrainMeasurement PhhvPowertrain::measure(std::span<const double> y) {
  loads(y, torque_, capacity_);
  const int n = driveline_.state_size();
  driveline_.evaluate(y.first(n), torque_, capacity_, mech_dot_, forces_);
  const auto& dot = mech_dot_;
  PowertrainMeasurement m;
  const double r = vehicle_.vehicle.wheel_radius;
  m.engine_speed = y[engine_node_];
  m.clutch_speed = y[clutch_node_];
  m.driveshaft_speed = y[output_node_];
  m.hpm_speed = y[hpm_node_];
  m.vehicle_speed = y[vehicle_node_] * r;
  m.vehicle_acceleration = dot[vehicle_node_] * r;
  m.engine_torque = y[engine_torque_] + engine_.drag_torque(std::abs(m.engine_speed));
  m.engine_clutch_torque = forces_.transmitted[engine_clutch_];
  m.engine_clutch_capacity = capacity_[engine_clutch_];
  m.hpm_clutch_torque = forces_.transmitted[hpm_clutch_];
  std::copy(forces_.transmitted.begin(), forces_.transmitted.end(), m.friction_torque.begin());
  m.hpm_torque = torque_[hpm_node_] - forces_.transmitted[hpm_friction_];
  m.hpm_displacement = actuator_model_.displacement(y.subspan(actuator_, HpmActuator::kStates));
  m.hpa_pressure = hpa_pressure(y);
  m.pressure_difference = pressure_difference(hpa_, lpa_, m.hpa_pressure);
  const auto& shaft_stiffness = driveline_.network().shafts;
  for (const auto& s : shaft_stiffness)
    if (s.name == "driveshaft") m.driveshaft_torque = s.stiffness * y[driveline_.nodes() + driveshaft_shaft_];
  m.engine_clutch_stuck = driveline_.contact(engine_clutch_) == Contact::kStuck;
  m.hpm_clutch_stuck = driveline_.contact(hpm_clutch_) == Contact::kStuck;
  return m;
}

void PhhvPowertrain::event_functions(double, std::span<const double> y, const PowertrainCommand&, std::span<double> g) {
  loads(y, torque_, capacity_);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, mech_dot_, forces_);
  for (int f = 0; f < driveline_.frictions(); ++f) g[f] = driveline_.event_function(f, forces_, capacity_);
}

std::vector<std::string> PhhvPowertrain::settle(double, std::span<double> y, const PowertrainCommand&,
                                                std::span<const int> fired) {
  loads(y, torque_, capacity_);
  return driveline_.settle(y.first(driveline_.state_size()), torque_, capacity_, fired);
}

}  // namespace hhv::transient
