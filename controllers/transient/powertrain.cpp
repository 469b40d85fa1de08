#include "controllers/transient/powertrain.hpp"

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

bool has_node(const vibration::Network& net, const std::string& name) { return net.find_inertia(name) != nullptr; }

// The nodes that get a ground friction element: the engine, the HPM rotor if there is one, the wheels.
std::vector<std::string> grounded(const vibration::Network& net) {
  std::vector<std::string> g{"engine"};
  if (has_node(net, "hpm")) g.push_back("hpm");
  g.push_back(net.vehicle_node);
  return g;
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
  positive("synchronizer_friction_coefficient", synchronizer_friction_coefficient);
  positive("synchronizer_cone_radius", synchronizer_cone_radius);
  positive("synchronizer_max_force", synchronizer_max_force);
  positive("synchronizer_actuator_lag", synchronizer_actuator_lag);
  if (!(synchronizer_cone_angle > 0.0 && synchronizer_cone_angle < 0.8))
    throw ParameterError("synchronizer_cone_angle",
                         format_printf("synchronizer_cone_angle = %g rad must be in (0, 0.8)", synchronizer_cone_angle));
  if (!(static_friction_ratio >= 1.0))
    throw ParameterError("static_friction_ratio", format_printf("static_friction_ratio = %g must be >= 1", static_friction_ratio));
  hpm_actuator.validate();
}

Powertrain::Powertrain(const VehicleConfig& vehicle, const PowertrainOptions& options)
    : vehicle_(vehicle),
      options_((options.validate(), options)),
      engine_(vehicle.engine),
      hpm_(vehicle.hpm),
      hpa_(vehicle.hpa),
      lpa_(vehicle.lpa),
      actuator_model_(options.hpm_actuator),
      driveline_(scenario_network(options, vehicle.vehicle.mass),
                 grounded(scenario_network(options, vehicle.vehicle.mass)), options.static_friction_ratio) {
  const auto& net = driveline_.network();
  const bool network_hpm = has_node(net, "hpm");
  HHV_THROW_UNLESS(network_hpm == vehicle.has_hydraulics(),
                   "driveline '" + options.driveline + "' " + (network_hpm ? "has" : "has no") + " HPM, vehicle '" +
                       vehicle.name + "' " + (vehicle.has_hydraulics() ? "has one" : "has none"));
  engine_node_ = driveline_.node("engine");
  clutch_node_ = driveline_.node("clutch");
  input_node_ = driveline_.node("input");
  output_node_ = driveline_.node("output");
  if (has_node(net, "gears")) gears_node_ = driveline_.node("gears");
  vehicle_node_ = driveline_.node(net.vehicle_node);
  engine_clutch_ = driveline_.friction("engine_clutch");
  engine_friction_ = driveline_.friction("engine_friction");
  rolling_ = driveline_.friction(net.vehicle_node + "_friction");
  for (int f = 0; f < driveline_.frictions(); ++f)
    if (driveline_.friction_element(f).name == "synchronizer") synchronizer_ = f;
  if (network_hpm) {
    hpm_node_ = driveline_.node("hpm");
    hpm_clutch_ = driveline_.friction("hpm_clutch");
    hpm_friction_ = driveline_.friction("hpm_friction");
  }
  HHV_THROW_UNLESS(driveline_.frictions() <= 8, "driveline '" + options.driveline + "': at most 8 friction elements");
  driveshaft_shaft_ = -1;
  for (int s = 0; s < driveline_.shafts(); ++s)
    if (driveline_.shaft_name(s) == "driveshaft") driveshaft_shaft_ = s;
  HHV_THROW_UNLESS(driveshaft_shaft_ >= 0, "driveline '" + options.driveline + "': no shaft named 'driveshaft'");
  const int m = driveline_.state_size();
  engine_torque_ = m;
  engine_clutch_force_ = m + 1;
  hpm_clutch_force_ = m + 2;
  synchronizer_force_ = m + 3;
  actuator_ = m + 4;
  hpa_oil_ = actuator_ + HpmActuator::kStates;
  torque_.assign(driveline_.nodes(), 0.0);
  external_.assign(driveline_.nodes(), 0.0);
  capacity_.assign(driveline_.frictions(), 0.0);
  mech_dot_.assign(m, 0.0);
  forces_ = driveline_.make_forces();
}

double Powertrain::gear_ratio() const { return vehicle_.driveline.gear_ratios.at(driveline_.gear() - 1); }

double Powertrain::engine_clutch_gain() const {
  const auto& c = vehicle_.clutch;
  return c.friction_coefficient * c.mean_radius * c.friction_surfaces;
}

double Powertrain::hpm_clutch_gain() const {
  return options_.hpm_clutch_friction_coefficient * options_.hpm_clutch_mean_radius * options_.hpm_clutch_surfaces;
}

double Powertrain::synchronizer_gain() const {
  return options_.synchronizer_friction_coefficient * options_.synchronizer_cone_radius /
         std::sin(options_.synchronizer_cone_angle);
}

std::vector<double> Powertrain::initial_state(const InitialCondition& start) {
  if (has_hpm())
    HHV_THROW_UNLESS(start.hpa_pressure >= vehicle_.hpa.pressure_min && start.hpa_pressure <= vehicle_.hpa.pressure_max,
                     format_printf("initial HPA pressure %g MPa lies outside [%g, %g] MPa", start.hpa_pressure / 1e6,
                                   vehicle_.hpa.pressure_min / 1e6, vehicle_.hpa.pressure_max / 1e6));
  std::vector<double> y(size(), 0.0);
  // Every node turning with the vehicle: the speed ratios of the network with every clutch engaged.
  vibration::Network locked = driveline_.network();
  for (auto& c : locked.clutches) c.engaged = true;
  const vibration::System sys = vibration::assemble(locked);
  const Eigen::VectorXd ratio = vibration::speed_ratios(sys, sys.dof_of(locked.vehicle_node));
  const double wheel = start.speed / vehicle_.vehicle.wheel_radius;
  for (int n = 0; n < driveline_.nodes(); ++n) {
    const int d = sys.dof_of(driveline_.node_name(n));
    const auto& members = sys.members[d];
    const auto at = std::find(members.begin(), members.end(), driveline_.node_name(n)) - members.begin();
    y[n] = wheel * ratio(d) * sys.member_scale[d][at];  // θ_member = scale θ_dof
  }
  if (!start.engine_coupled) y[engine_node_] = 0.0;
  actuator_model_.rest_state(std::span<double>(y).subspan(actuator_, HpmActuator::kStates));
  y[hpa_oil_] = has_hpm() ? hpa_.oil_volume(start.hpa_pressure) : 0.0;
  y[engine_clutch_force_] = start.engine_coupled ? vehicle_.clutch.max_normal_force : 0.0;
  y[hpm_clutch_force_] = has_hpm() ? options_.hpm_clutch_max_normal_force : 0.0;
  y[synchronizer_force_] = has_synchronizer() ? options_.synchronizer_max_force : 0.0;
  const bool moving = start.speed > 0.0;
  auto rolling = [&](int f) { driveline_.set_contact(f, moving ? Contact::kSlipping : Contact::kStuck, moving ? 1 : 0); };
  if (start.engine_coupled) {
    driveline_.set_contact(engine_clutch_, Contact::kStuck);
    rolling(engine_friction_);
  } else {
    driveline_.set_contact(engine_clutch_, Contact::kSlipping, 0);
    driveline_.set_contact(engine_friction_, Contact::kStuck);
  }
  if (has_synchronizer()) driveline_.set_contact(synchronizer_, Contact::kStuck);
  if (has_hpm()) {
    driveline_.set_contact(hpm_clutch_, Contact::kStuck);
    rolling(hpm_friction_);
  }
  rolling(rolling_);
  invalidate();
  return y;
}

double Powertrain::hpa_pressure(std::span<const double> y) const {
  return has_hpm() ? hpa_.pressure_from_oil_volume(y[hpa_oil_]) : 0.0;
}

double Powertrain::hpa_energy(std::span<const double> y) const { return has_hpm() ? hpa_.energy(hpa_pressure(y)) : 0.0; }

double Powertrain::stored_energy(std::span<const double> y) const {
  const auto mech = y.first(driveline_.state_size());
  return driveline_.kinetic_energy(mech) + driveline_.spring_energy(mech);
}

double Powertrain::energy_residual_relative(std::span<const double> y_start, std::span<const double> y_end,
                                            std::span<const double> q) const {
  const double input = q[kCombustion] + q[kHpmShaft] + (options_.external_torques ? q[external_work()] : 0.0);
  double losses = q[kAero] + q[kDamping];
  for (int f = 0; f < driveline_.frictions(); ++f) losses += q[kFriction0 + f];
  const double stored = stored_energy(y_end) - stored_energy(y_start);
  return input != 0.0 ? (input - losses - stored) / std::abs(input) : 0.0;
}

std::vector<SignalInfo> Powertrain::driveline_signals() const {
  std::vector<SignalInfo> s;
  for (int n = 0; n < driveline_.nodes(); ++n) s.push_back({"speed_" + driveline_.node_name(n) + "_rad_per_s", "rad/s"});
  for (int e = 0; e < driveline_.shafts(); ++e) s.push_back({"twist_" + driveline_.shaft_name(e) + "_rad", "rad"});
  // Friction elements: the torque the b side receives (the clutch disc from the engine, the ground
  // from the engine, the HPM rotor or the wheels).
  for (int f = 0; f < driveline_.frictions(); ++f)
    s.push_back({"torque_" + driveline_.friction_element(f).name + "_Nm", "N*m"});
  return s;
}

std::size_t Powertrain::sample_driveline(std::span<const double> y, const PowertrainMeasurement& m,
                                         std::span<double> values) const {
  std::size_t k = 0;
  for (int i = 0; i < driveline_.state_size(); ++i) values[k++] = y[i];
  for (int f = 0; f < driveline_.frictions(); ++f) values[k++] = m.friction_torque[f];
  return k;
}

void Powertrain::loads(std::span<const double> y, std::span<double> torque, std::span<double> capacity) {
  std::copy(external_.begin(), external_.end(), torque.begin());
  const double we = y[engine_node_];
  torque[engine_node_] += y[engine_torque_];
  if (has_hpm()) {
    x_ = actuator_model_.displacement(y.subspan(actuator_, HpmActuator::kStates));
    p_hpa_ = hpa_pressure(y);
    dp_ = pressure_difference(hpa_, lpa_, p_hpa_);
    // The HPM's ideal torque drives its rotor; its friction losses are the rotor's ground friction
    // (kinetic at the rotor's speed; Coulomb's part alone at rest), so a declutched rotor comes to rest.
    const double wh = y[hpm_node_];
    hp_ = hpm_.evaluate(x_, dp_, wh != 0.0 ? wh : 1e-300);
    torque[hpm_node_] += hp_.torque_ideal;
    capacity[hpm_friction_] = hp_.torque_loss;
    capacity[hpm_clutch_] = hpm_clutch_gain() * std::max(y[hpm_clutch_force_], 0.0);
  }
  // Synchronizing, the cone's friction torque; engaged, the dog teeth hold whatever the gear carries.
  if (has_synchronizer())
    capacity[synchronizer_] = driveline_.contact(synchronizer_) == Contact::kStuck
                                  ? kDogClutchCapacity
                                  : synchronizer_gain() * std::max(y[synchronizer_force_], 0.0);
  const auto& v = vehicle_.vehicle;
  const double speed = y[vehicle_node_] * v.wheel_radius;
  torque[vehicle_node_] +=
      -0.5 * v.air_density * v.frontal_area * v.drag_coefficient * speed * std::abs(speed) * v.wheel_radius;
  capacity[engine_clutch_] = engine_clutch_factor_ * engine_clutch_gain() * std::max(y[engine_clutch_force_], 0.0);
  drag_ = engine_.drag_torque(std::abs(we));
  capacity[engine_friction_] = -drag_;
  capacity[rolling_] = v.mass * units::kGravity * v.rolling_resistance * v.wheel_radius;
}

void Powertrain::evaluate(std::span<const double> y) {
  const std::size_t n = static_cast<std::size_t>(size());
  if (cached_ && std::equal(y.begin(), y.begin() + n, cache_key_.begin())) return;
  loads(y, torque_, capacity_);
  const int m = driveline_.state_size();
  driveline_.evaluate(y.first(m), torque_, capacity_, mech_dot_, forces_);
  cache_key_.assign(y.begin(), y.begin() + n);
  cached_ = true;
}

void Powertrain::derivatives(double, std::span<const double> y, const PowertrainCommand& cmd,
                                 std::span<double> ydot) {
  evaluate(y);
  const int m = driveline_.state_size();
  std::copy(mech_dot_.begin(), mech_dot_.end(), ydot.begin());
  const double we = y[engine_node_];
  // Combustion torque: the brake torque wanted less the friction it must overcome, after the lag.
  const double drag = drag_;
  const double combustion_cmd =
      cmd.engine_fuelled ? std::clamp(cmd.engine_torque, drag, engine_.max_torque(we)) - drag : 0.0;
  ydot[engine_torque_] = (combustion_cmd - y[engine_torque_]) / options_.engine_torque_lag;
  ydot[engine_clutch_force_] =
      (std::clamp(cmd.engine_clutch_force, 0.0, vehicle_.clutch.max_normal_force) - y[engine_clutch_force_]) /
      options_.clutch_actuator_lag;
  ydot[synchronizer_force_] =
      has_synchronizer()
          ? (std::clamp(cmd.synchronizer_force, 0.0, options_.synchronizer_max_force) - y[synchronizer_force_]) /
                options_.synchronizer_actuator_lag
          : 0.0;
  auto hpm_dot = ydot.subspan(actuator_, HpmActuator::kStates);
  if (!has_hpm()) {
    ydot[hpm_clutch_force_] = ydot[hpa_oil_] = 0.0;
    std::fill(hpm_dot.begin(), hpm_dot.end(), 0.0);
    return;
  }
  (void)m;
  ydot[hpm_clutch_force_] =
      (std::clamp(cmd.hpm_clutch_force, 0.0, options_.hpm_clutch_max_normal_force) - y[hpm_clutch_force_]) /
      options_.clutch_actuator_lag;
  const auto act = y.subspan(actuator_, HpmActuator::kStates);
  actuator_model_.derivatives(act, std::clamp(cmd.hpm_displacement, -1.0, 1.0), hpm_dot);
  // The flow at the rotor's own speed (0 at rest, not loads()' 1e-300).
  const double wh = y[hpm_node_];
  ydot[hpa_oil_] = -(wh != 0.0 ? hp_ : hpm_.evaluate(x_, dp_, wh)).flow_from_hpa;
}

void Powertrain::quadratures(std::span<const double> y, const PowertrainCommand& cmd, std::span<double> q) {
  evaluate(y);
  const double we = y[engine_node_];
  q[kCombustion] = y[engine_torque_] * we;
  q[kHpmShaft] = q[kHydraulic] = 0.0;
  if (has_hpm()) {
    const double wh = y[hpm_node_];
    q[kHpmShaft] = hp_.torque_ideal * wh;
    q[kHydraulic] = dp_ * hp_.flow_from_hpa;
  }
  q[kAero] = -(torque_[vehicle_node_] - external_[vehicle_node_]) * y[vehicle_node_];
  q[kDamping] = forces_.damping_power;
  const double brake = y[engine_torque_] + drag_;
  q[kFuel] = cmd.engine_fuelled && we > 0.0 ? engine_.fuel_rate(we, brake) : 0.0;
  for (int f = 0; f < driveline_.frictions(); ++f) q[kFriction0 + f] = forces_.friction_power[f];
  if (options_.external_torques) {
    double& work = q[external_work()];
    work = 0.0;
    for (std::size_t n = 0; n < external_.size(); ++n) work += external_[n] * y[n];
  }
}

PowertrainMeasurement Powertrain::measure(std::span<const double> y) {
  evaluate(y);
  const auto& dot = mech_dot_;
  PowertrainMeasurement m;
  const double r = vehicle_.vehicle.wheel_radius;
  m.engine_speed = y[engine_node_];
  m.clutch_speed = y[clutch_node_];
  m.input_speed = y[input_node_];
  m.gears_speed = y[gears_node_ >= 0 ? gears_node_ : output_node_];
  m.driveshaft_speed = y[output_node_];
  m.vehicle_speed = y[vehicle_node_] * r;
  m.vehicle_acceleration = dot[vehicle_node_] * r;
  m.engine_torque = y[engine_torque_] + drag_;
  m.engine_clutch_torque = forces_.transmitted[engine_clutch_];
  m.engine_clutch_capacity = capacity_[engine_clutch_];
  std::copy(forces_.transmitted.begin(), forces_.transmitted.end(), m.friction_torque.begin());
  if (has_synchronizer()) m.synchronizer_torque = -forces_.transmitted[synchronizer_];
  if (has_hpm()) {
    m.hpm_speed = y[hpm_node_];
    m.hpm_clutch_torque = forces_.transmitted[hpm_clutch_];
    m.hpm_torque = torque_[hpm_node_] - forces_.transmitted[hpm_friction_];
    m.hpm_displacement = x_;
    m.hpa_pressure = p_hpa_;
    m.pressure_difference = dp_;
    m.hpm_clutch_stuck = driveline_.contact(hpm_clutch_) == Contact::kStuck;
  }
  const auto& shaft_stiffness = driveline_.network().shafts;
  for (const auto& s : shaft_stiffness)
    if (s.name == "driveshaft") m.driveshaft_torque = s.stiffness * y[driveline_.nodes() + driveshaft_shaft_];
  m.engine_clutch_stuck = driveline_.contact(engine_clutch_) == Contact::kStuck;
  return m;
}

void Powertrain::event_functions(double, std::span<const double> y, const PowertrainCommand&, std::span<double> g) {
  evaluate(y);
  for (int f = 0; f < driveline_.frictions(); ++f) g[f] = driveline_.event_function(f, forces_, capacity_);
}

std::vector<std::string> Powertrain::settle(double, std::span<double> y, const PowertrainCommand&,
                                                std::span<const int> fired) {
  loads(y, torque_, capacity_);
  auto changes = driveline_.settle(y.first(driveline_.state_size()), torque_, capacity_, fired);
  invalidate();  // the contacts and the speeds (a lock) may have changed
  return changes;
}

}  // namespace hhv::transient
