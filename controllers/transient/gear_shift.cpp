#include "controllers/transient/gear_shift.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "controllers/control/riccati_ode.hpp"
#include "controllers/control/trajectory.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::transient {

const char* shift_phase_name(ShiftPhase p) {
  switch (p) {
    case ShiftPhase::kDriving: return "driving";
    case ShiftPhase::kTorqueToHpm: return "torque_to_hpm";
    case ShiftPhase::kClutchRelease: return "clutch_release";
    case ShiftPhase::kSynchronizing: return "synchronizing";
    case ShiftPhase::kEngineSpeed: return "engine_speed";
    case ShiftPhase::kClutchEngagement: return "clutch_engagement";
    case ShiftPhase::kTorqueToEngine: return "torque_to_engine";
    case ShiftPhase::kDrivingAfter: return "driving_after";
  }
  return "?";
}

control::PidParams default_shift_engine_pid() {
  control::PidParams p;
  p.kp = 4.0;  // N·m per rad/s: J_e/k_p = 0.2 s, four engine torque lags
  p.ki = 8.0;
  p.output_min = -150.0;
  p.output_max = 600.0;
  p.anti_windup = control::AntiWindup::BackCalculation;
  p.tracking_gain = 10.0;
  return p;
}

GearShiftOptions GearShiftOptions::resolved(const VehicleConfig& vehicle) const {
  GearShiftOptions o = *this;
  const auto& ratios = vehicle.driveline.gear_ratios;
  const int n = static_cast<int>(ratios.size());
  auto gear_ok = [&](const char* name, int g) {
    if (g < 1 || g > n) throw ParameterError(name, format_printf("%s = %d must be in 1..%d", name, g, n));
  };
  gear_ok("from_gear", o.from_gear);
  gear_ok("to_gear", o.to_gear);
  if (std::abs(o.to_gear - o.from_gear) != 1)
    throw ParameterError("to_gear", format_printf("a shift from gear %d to gear %d: only to a neighbouring gear",
                                                  o.from_gear, o.to_gear));
  const bool hydraulic = vehicle.has_hydraulics();
  o.powertrain.driveline = hydraulic ? "phhv7" : "original7";
  o.powertrain.gear = o.from_gear;
  const double k = vehicle.driveline.final_drive_ratio / vehicle.vehicle.wheel_radius;  // rad/s at the driveshaft per m/s
  // The engine's speed range (a physics map's is its parameters': no need to build the map here).
  double idle_speed = vehicle.engine.idle_speed, max_speed = vehicle.engine.max_speed;
  if (vehicle.engine.map_source != EngineMapSource::Physics) {
    const EngineModel engine(vehicle.engine);
    idle_speed = engine.idle_speed();
    max_speed = engine.max_speed();
  }
  if (o.speed == 0.0) {
    const double rpm = o.to_gear > o.from_gear ? 1900.0 : 1200.0;
    o.speed = units::rpm_to_rad_per_s(rpm) / (k * ratios[o.from_gear - 1]);
  }
  for (int g : {o.from_gear, o.to_gear}) {
    const double w = o.speed * k * ratios[g - 1];
    if (!(w >= idle_speed && w <= max_speed))
      throw ParameterError("speed", format_printf("speed = %.1f km/h turns the engine at %.0f rpm in gear %d, outside "
                                                  "its %.0f-%.0f rpm",
                                                  units::mps_to_kmh(o.speed), units::rad_per_s_to_rpm(w), g,
                                                  units::rad_per_s_to_rpm(idle_speed), units::rad_per_s_to_rpm(max_speed)));
  }
  if (!(o.pedal > 0.0 && o.pedal <= 1.0)) throw ParameterError("pedal", format_printf("pedal = %g must be in (0, 1]", o.pedal));
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ParameterError(name, format_printf("%s = %g must be > 0", name, v));
  };
  positive("settle_time", o.settle_time);
  positive("after_time", o.after_time);
  positive("torque_transfer_time", o.torque_transfer_time);
  positive("clutch_release_time", o.clutch_release_time);
  positive("neutral_time", o.neutral_time);
  positive("max_phase_time", o.max_phase_time);
  positive("r11", o.r11);
  positive("r22", o.r22);
  positive("lqr_window", o.lqr_window);
  positive("engage_slip", o.engage_slip);
  for (auto [name, v] : {std::pair{"q11", o.q11}, std::pair{"q44", o.q44}})
    if (!(v >= 0.0) || !std::isfinite(v)) throw ParameterError(name, format_printf("%s = %g must be >= 0", name, v));
  if (!std::isfinite(o.q13)) throw ParameterError("q13", "q13 must be finite");
  if (hydraulic && !(o.hpa_pressure >= vehicle.hpa.pressure_min && o.hpa_pressure <= vehicle.hpa.pressure_max))
    throw ParameterError("hpa_pressure", format_printf("hpa_pressure = %g MPa must lie in [%g, %g] MPa", o.hpa_pressure / 1e6,
                                                       vehicle.hpa.pressure_min / 1e6, vehicle.hpa.pressure_max / 1e6));
  o.engine_speed_pid.validate();
  if (o.estimated_feedback) {
    o.estimator.validate();
    positive("estimator_interval", o.estimator_interval);
  }
  o.disturbance.validate();
  o.powertrain.external_torques = o.disturbance.any();
  o.powertrain.validate();
  o.integrator.validate();
  return o;
}

namespace {

struct Control {
  PowertrainCommand cmd;
  double engine_torque_rate = 0.0;  // N·m/s: d/dt of the engine torque command state (phase 6)
  double clutch_torque_rate = 0.0;  // N·m/s: d/dt of the clutch torque command state (phase 6)
  double hpm_torque_ref = 0.0;
  PowertrainMeasurement m;
};

class GearShiftSystem final : public HybridSystem {
 public:
  GearShiftSystem(const VehicleConfig& vehicle, const GearShiftOptions& o)
      : o_(o), plant_(vehicle, o.powertrain), pid_(o.engine_speed_pid) {
    n_plant_ = plant_.size();
    te_ = n_plant_;
    tc_ = n_plant_ + 1;
    pid_state_ = n_plant_ + 2;
    i_f_ = vehicle.driveline.final_drive_ratio;
    i_h_ = vehicle.hpm.gear_ratio;
    r_w_ = vehicle.vehicle.wheel_radius;
    clutch_max_ = plant_.engine_clutch_gain() * vehicle.clutch.max_normal_force;
    phases_.push_back({ShiftPhase::kDriving, 0.0, 0.0});
    if (o.estimated_feedback) {
      HHV_THROW_UNLESS(plant_.has_hpm(), "gear shift: the engagement EKF measures the HPM; the vehicle has none");
      model_.emplace(engagement_model(vehicle, o.powertrain.driveline, o.to_gear, o.estimator));
    }
  }

  std::vector<double> initial_state() {
    std::vector<double> y = plant_.initial_state({o_.hpa_pressure, o_.speed, true});
    y.resize(size(), 0.0);
    // Start with the combustion torque of the steady drive, so the run does not begin with a torque step.
    const auto m = plant_.measure(y);
    y[plant_.engine_torque_state()] = pedal_torque(m.engine_speed) - plant_.engine().drag_torque(m.engine_speed);
    return y;
  }

  const Powertrain& plant() const { return plant_; }
  void set_disturbance_seed(std::uint64_t seed) { o_.disturbance_seed = seed; }
  const std::vector<ShiftPhaseRecord>& phases() const { return phases_; }
  const std::vector<EventRecord>& events() const { return events_; }
  const std::string& stop_message() const { return stop_message_; }

  int size() const override { return n_plant_ + 4; }
  int quadrature_count() const override { return plant_.quadrature_count(); }
  void quadratures(double t, std::span<const double> y, std::span<double> q) override {
    plant_.quadratures(y.first(n_plant_), control(t, y).cmd, q);
  }

  void derivatives(double t, std::span<const double> y, std::span<double> ydot) override {
    const Control c = control(t, y);
    plant_.derivatives(t, y.first(n_plant_), c.cmd, ydot.first(n_plant_));
    ydot[te_] = c.engine_torque_rate;
    ydot[tc_] = c.clutch_torque_rate;
    const auto d = phase_ == ShiftPhase::kEngineSpeed ? pid_.derivatives(pid(y), c.m.clutch_speed, c.m.engine_speed)
                                                      : control::PidState{};
    ydot[pid_state_] = d.integral;
    ydot[pid_state_ + 1] = d.filter;
  }

  // Events: the plant's friction elements, the phase's own end, the HPA's minimum, the phase's time
  // limit, the estimator's next sample, the disturbances' next sample.
  int event_count() const override { return plant_.event_count() + 5; }
  void event_functions(double t, std::span<const double> y, std::span<double> g) override {
    const Control c = control(t, y);
    const int nf = plant_.event_count();
    plant_.event_functions(t, y.first(n_plant_), c.cmd, g.first(nf));
    double next = 1.0;
    switch (phase_) {
      case ShiftPhase::kDriving: next = o_.settle_time - t; break;
      case ShiftPhase::kTorqueToHpm: next = phase_start_ + o_.torque_transfer_time - t; break;
      case ShiftPhase::kClutchRelease: next = phase_start_ + o_.clutch_release_time - t; break;
      case ShiftPhase::kSynchronizing: next = selected_ ? 1.0 : phase_start_ + o_.neutral_time - t; break;
      case ShiftPhase::kEngineSpeed: next = std::abs(c.m.clutch_speed - c.m.engine_speed) - o_.engage_slip; break;
      case ShiftPhase::kTorqueToEngine: next = phase_start_ + o_.torque_transfer_time - t; break;
      default: break;
    }
    g[nf] = next;
    g[nf + 1] = plant_.has_hpm() ? c.m.hpa_pressure - plant_.vehicle().hpa.pressure_min : 1.0;
    const bool limited = phase_ == ShiftPhase::kSynchronizing || phase_ == ShiftPhase::kEngineSpeed ||
                         phase_ == ShiftPhase::kClutchEngagement;
    g[nf + 2] = limited ? phase_start_ + o_.max_phase_time - t : 1.0;
    g[nf + 3] = ekf_ && phase_ == ShiftPhase::kClutchEngagement ? next_sample_ - t : 1.0;
    g[nf + 4] = disturbance_noise_ && phase_ == ShiftPhase::kClutchEngagement
                    ? disturbance_index_ * disturbance_interval_ - t
                    : 1.0;
  }
  int event_direction(int i) const override {
    const int nf = plant_.event_count();
    return i < nf ? plant_.event_direction(i) : -1;  // the sample event falls too: next − t
  }

  bool handle_events(double t, std::span<double> y, std::span<const int> found) override {
    const int nf = plant_.event_count();
    fired_.assign(found.begin(), found.begin() + nf);
    // The estimator's and the disturbances' samples alone change only the right-hand side's value (the
    // LQR's input, constant torques on nodes).
    const long samples = (found[nf + 3] != 0) + (found[nf + 4] != 0);
    sample_only_ =
        samples > 0 && std::count(found.begin(), found.end(), 0) + samples == static_cast<long>(found.size());
    if (found[nf + 1])
      return stop(t, format_printf("the HPA reaches its minimum pressure %g MPa at t = %.3f s (%s)",
                                   plant_.vehicle().hpa.pressure_min / 1e6, t, shift_phase_name(phase_)));
    if (found[nf + 2])
      return stop(t, format_printf("%s does not end within %g s (t = %.3f s)", shift_phase_name(phase_),
                                   o_.max_phase_time, t));
    if (found[nf + 3]) estimator_sample(t, y);
    if (found[nf + 4]) draw_disturbance();
    if (found[nf]) {
      if (phase_ == ShiftPhase::kSynchronizing) {
        select_target_gear(t);
      } else {
        next_phase(t, y);
      }
    }
    return true;
  }

  void settle(double t, std::span<double> y) override {
    const Control c = control(t, y);
    const std::size_t logged = events_.size();
    const ShiftPhase phase = phase_;
    for (auto& what : plant_.settle(t, y.first(n_plant_), c.cmd, fired_)) events_.push_back({t, std::move(what)});
    fired_.clear();
    // The phases that end when a friction element sticks.
    const auto& d = plant_.driveline();
    if (phase_ == ShiftPhase::kSynchronizing && selected_ && d.contact(plant_.synchronizer()) == Contact::kStuck)
      next_phase(t, y);
    if (phase_ == ShiftPhase::kClutchEngagement && d.contact(plant_.engine_clutch()) == Contact::kStuck)
      next_phase(t, y);
    if (events_.size() != logged || phase_ != phase) sample_only_ = false;
  }
  bool last_event_kept_jacobian() const override { return sample_only_; }

  std::vector<SignalInfo> signals() const override {
    std::vector<SignalInfo> s = plant_.driveline_signals();
    for (auto [name, unit] : std::initializer_list<std::pair<const char*, const char*>>{
             {"phase", "1"},
             {"gear", "1"},
             {"vehicle_speed_m_per_s", "m/s"},
             {"vehicle_acceleration_m_per_s2", "m/s^2"},
             {"engine_torque_Nm", "N*m"},
             {"engine_torque_command_Nm", "N*m"},
             {"engine_clutch_capacity_Nm", "N*m"},
             {"engine_clutch_torque_command_Nm", "N*m"},
             {"engine_clutch_friction_factor", "1"},
             {"synchronizer_torque_Nm", "N*m"},
             {"hpm_torque_Nm", "N*m"},
             {"hpm_torque_reference_Nm", "N*m"},
             {"hpm_displacement", "1"},
             {"hpa_pressure_Pa", "Pa"},
             {"driveshaft_torque_Nm", "N*m"},
             {"clutch_work_J", "J"},
             {"synchronizer_work_J", "J"}})
      s.push_back({name, unit});
    return s;
  }

  void sample(double t, std::span<const double> y, std::span<const double> q, std::span<double> v) override {
    const Control c = control(t, y);
    const auto& m = c.m;
    const auto& d = plant_.driveline();
    std::size_t k = plant_.sample_driveline(y, m, v);
    v[k++] = static_cast<double>(phase_);
    v[k++] = d.gear();
    v[k++] = m.vehicle_speed;
    v[k++] = m.vehicle_acceleration;
    v[k++] = m.engine_torque;
    v[k++] = c.cmd.engine_torque;
    v[k++] = m.engine_clutch_capacity;
    v[k++] = y[tc_];
    v[k++] = plant_.engine_clutch_friction_factor();
    v[k++] = m.synchronizer_torque;
    v[k++] = m.hpm_torque;
    v[k++] = c.hpm_torque_ref;
    v[k++] = m.hpm_displacement;
    v[k++] = m.hpa_pressure;
    v[k++] = m.driveshaft_torque;
    v[k++] = q[Powertrain::kFriction0 + plant_.engine_clutch()];
    v[k++] = plant_.has_synchronizer() ? q[Powertrain::kFriction0 + plant_.synchronizer()] : 0.0;
  }

 private:
  control::PidState pid(std::span<const double> y) const { return {y[pid_state_], y[pid_state_ + 1]}; }
  double pedal_torque(double we) const { return o_.pedal * plant_.engine().max_torque(we); }  // eq (2.17)
  double ratio() const { return plant_.gear_ratio(); }

  Control control(double t, std::span<const double> y) {
    Control c;
    c.m = plant_.measure(y.first(n_plant_));
    const auto& m = c.m;
    const double full_clutch = plant_.vehicle().clutch.max_normal_force;
    c.cmd.engine_fuelled = true;
    c.cmd.hpm_clutch_force = plant_.options().hpm_clutch_max_normal_force;
    c.cmd.engine_clutch_force = full_clutch;
    c.cmd.synchronizer_force = plant_.options().synchronizer_max_force;
    const bool hpm = plant_.has_hpm();
    const double hpm_hold = hpm ? te0_ * i_from_ / i_h_ : 0.0;  // eq (6.10): the driveshaft torque kept
    switch (phase_) {
      case ShiftPhase::kDriving:
        c.cmd.engine_torque = pedal_torque(m.engine_speed);
        break;
      case ShiftPhase::kTorqueToHpm: {
        const control::Cubic down(te0_, 0.0, phase_start_, o_.torque_transfer_time);  // eq (6.11)
        c.cmd.engine_torque = down.value(t);
        c.hpm_torque_ref = (te0_ - down.value(t)) * i_from_ / i_h_;  // eq (6.12)
        if (!hpm) c.hpm_torque_ref = 0.0;
        break;
      }
      case ShiftPhase::kClutchRelease:
        c.cmd.engine_torque = 0.0;
        c.cmd.engine_clutch_force = 0.0;
        c.hpm_torque_ref = hpm_hold;
        break;
      case ShiftPhase::kSynchronizing:
        c.cmd.engine_torque = 0.0;
        c.cmd.engine_clutch_force = 0.0;
        if (!selected_) c.cmd.synchronizer_force = 0.0;
        c.hpm_torque_ref = hpm_hold;
        break;
      case ShiftPhase::kEngineSpeed:
        c.cmd.engine_torque = pid_.output(pid(y), m.clutch_speed, m.engine_speed);  // Fig. 6.4
        c.cmd.engine_clutch_force = 0.0;
        c.hpm_torque_ref = hpm_hold;
        break;
      case ShiftPhase::kClutchEngagement: {
        const double te = y[te_], tc = y[tc_];
        const double slip = ekf_ ? ekf_->state()(model_->engine) - ekf_->state()(model_->clutch)
                                 : m.engine_speed - m.clutch_speed;
        const Eigen::Vector4d z(slip, te, tc, 1.0);
        const Eigen::Vector2d u = -(gains_->gain(t - phase_start_) * z);  // eq (6.21)
        c.engine_torque_rate = u(0);
        // Unclamped below zero (a command below 0 is an open clutch): a clamp there would make the
        // right-hand side switch where the LQR asks to open the clutch, and the integrator chatter.
        c.clutch_torque_rate = tc >= clutch_max_ && u(1) > 0.0 ? 0.0 : u(1);
        c.cmd.engine_torque = te;
        c.cmd.engine_clutch_force = std::max(tc, 0.0) / plant_.engine_clutch_gain();
        // Eq (6.13): the driver's torque less the clutch's, reflected to the HPM.
        c.hpm_torque_ref = hpm ? hpm_hold - m.engine_clutch_torque * ratio() / i_h_ : 0.0;
        break;
      }
      case ShiftPhase::kTorqueToEngine: {
        const control::Cubic up(te7_, pedal_torque(m.engine_speed), phase_start_, o_.torque_transfer_time);
        c.cmd.engine_torque = up.value(t);
        c.hpm_torque_ref = hpm ? control::Cubic(th7_, 0.0, phase_start_, o_.torque_transfer_time).value(t) : 0.0;
        break;
      }
      case ShiftPhase::kDrivingAfter:
        c.cmd.engine_torque = pedal_torque(m.engine_speed);
        break;
    }
    c.cmd.hpm_displacement =
        hpm && c.hpm_torque_ref != 0.0
            ? plant_.hpm().displacement_for_torque(c.hpm_torque_ref, m.pressure_difference, m.hpm_speed).x
            : 0.0;
    return c;
  }

  void enter(ShiftPhase p, double t) {
    phases_.back().end = t;
    phase_ = p;
    phase_start_ = t;
    phases_.push_back({p, t, 0.0});
    events_.push_back({t, std::string("phase ") + shift_phase_name(p)});
  }

  void next_phase(double t, std::span<double> y) {
    const Control c = control(t, y);
    const auto& m = c.m;
    switch (phase_) {
      case ShiftPhase::kDriving:
        te0_ = c.cmd.engine_torque;
        i_from_ = ratio();
        enter(ShiftPhase::kTorqueToHpm, t);
        break;
      case ShiftPhase::kTorqueToHpm: enter(ShiftPhase::kClutchRelease, t); break;
      case ShiftPhase::kClutchRelease:
        selected_ = false;
        // The shift actuator pulls the sleeve out of the gear: no cone contact until the target gear.
        plant_.release(plant_.synchronizer());
        y[plant_.synchronizer_force_state()] = 0.0;
        enter(ShiftPhase::kSynchronizing, t);
        break;
      case ShiftPhase::kSynchronizing:
        // A downshift turns the clutch disc faster than the engine: the engine catches up first.
        if (m.clutch_speed > m.engine_speed + o_.engage_slip) {
          const auto s = pid_.initial_state(m.clutch_speed, m.engine_speed);
          y[pid_state_] = s.integral;
          y[pid_state_ + 1] = s.filter;
          enter(ShiftPhase::kEngineSpeed, t);
        } else {
          start_engagement(t, y, c);
        }
        break;
      case ShiftPhase::kEngineSpeed: start_engagement(t, y, c); break;
      case ShiftPhase::kClutchEngagement:
        if (disturbance_noise_) {
          plant_.set_external_torque(plant_.engine_node(), 0.0);
          plant_.set_external_torque(plant_.clutch_node(), 0.0);
          plant_.set_external_torque(plant_.vehicle_node(), 0.0);
        }
        te7_ = y[te_];
        th7_ = c.hpm_torque_ref;
        y[tc_] = clutch_max_;  // locked: the clutch closes fully
        enter(ShiftPhase::kTorqueToEngine, t);
        break;
      case ShiftPhase::kTorqueToEngine: enter(ShiftPhase::kDrivingAfter, t); break;
      case ShiftPhase::kDrivingAfter: break;
    }
  }

  void select_target_gear(double t) {
    // After the neutral time the sleeve moves to the target gear and its cone starts synchronizing.
    plant_.release(plant_.synchronizer());  // a cone that re-stuck in neutral lets go
    plant_.select_gear(o_.to_gear);
    selected_ = true;
    events_.push_back({t, format_printf("gear %d selected", o_.to_gear)});
  }

  void start_engagement(double t, std::span<double> y, const Control& c) {
    const auto& m = c.m;
    y[te_] = c.cmd.engine_torque;
    y[tc_] = 0.0;
    // The LQR's model (header): z = [ω_e − ω_c, T_e, T_c, 1], u = [Ṫ_e, Ṫ_c].
    const double je = plant_.driveline().inertia(plant_.engine_node());
    const double clutch_accel = m.vehicle_acceleration / r_w_ * i_f_ * ratio();  // θ̈_c, rigid driveline
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2), Q = Eigen::MatrixXd::Zero(4, 4);
    A(0, 1) = 1.0 / je;
    A(0, 2) = -1.0 / je;
    A(0, 3) = -clutch_accel;
    B(1, 0) = 1.0;
    B(2, 1) = 1.0;
    Q(0, 0) = o_.q11;
    Q(0, 2) = Q(2, 0) = o_.q13;
    Q(1, 1) = o_.q44;
    Q(2, 2) = o_.q44;
    Q(1, 2) = Q(2, 1) = -o_.q44;
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(2, 2);
    R(0, 0) = o_.r11;
    R(1, 1) = o_.r22;
    gains_ = control::solve_riccati_ode(A, B, Q, R, Eigen::MatrixXd::Zero(4, 2), Eigen::MatrixXd::Zero(4, 4), 0.0,
                                        o_.lqr_window);
    if (!gains_->ok()) throw InfeasibleError("gear shift: the engagement LQR is ill posed over its window: " + gains_->message);
    enter(ShiftPhase::kClutchEngagement, t);
    if (model_) start_estimator(t, y);
    if (o_.disturbance.any()) {
      disturbance_noise_.emplace(o_.disturbance_seed);
      disturbance_interval_ = 1.0 / o_.integrator.output_rate;
      disturbance_index_ = std::floor(t / disturbance_interval_);  // the recorded sample before t
      draw_disturbance();
    }
  }

  // The disturbances held until the next sample (gear_shift.hpp).
  void draw_disturbance() {
    const double engine = o_.disturbance.engine_torque * (*disturbance_noise_)();
    const double road = o_.disturbance.road_torque * (*disturbance_noise_)();
    const double clutch = o_.disturbance.clutch_torque * (*disturbance_noise_)();
    plant_.set_external_torque(plant_.engine_node(), engine - clutch);
    plant_.set_external_torque(plant_.clutch_node(), clutch);
    plant_.set_external_torque(plant_.vehicle_node(), road);
    if (o_.disturbance.friction_factor_walk > 0.0)
      plant_.set_engine_clutch_friction_factor(plant_.engine_clutch_friction_factor() +
                                               o_.disturbance.friction_factor_walk * std::sqrt(disturbance_interval_) *
                                                   (*disturbance_noise_)());
    ++disturbance_index_;
  }

  // The true state in the estimator's coordinates (its DOFs are nodes of the plant's network).
  Eigen::VectorXd model_state(std::span<const double> y, const PowertrainMeasurement& m) const {
    const auto& d = plant_.driveline();
    Eigen::VectorXd x(model_->n);
    for (int i = 0; i < model_->dofs; ++i) x(i) = y[d.node(model_->dof_node[i])];
    for (int e = 0; e < model_->shafts; ++e)
      for (int s = 0; s < d.shafts(); ++s)
        if (d.shaft_name(s) == model_->shaft[e]) x(model_->dofs + e) = y[d.nodes() + s];
    x(model_->te) = m.engine_torque;
    x(model_->tc) = m.engine_clutch_torque;
    x(model_->th) = m.hpm_torque;
    x(model_->phi) = 1.0 / model_->clutch_gain;  // the plant's clutch gives its command; the model's κ times that
    x(model_->hpm_bias) = 0.0;  // measured by none and its estimate starts at 0: its value is not needed here
    return x;
  }

  void start_estimator(double t, std::span<double> y) {
    const Control c = control(t, y);
    noise_.emplace(o_.estimator.seed);
    const Eigen::MatrixXd P0 = model_->initial_covariance();
    const Eigen::VectorXd x_true = model_state(y, c.m);
    ekf_.emplace(model_->initial_estimate(x_true, *noise_), P0);
    u_ = Eigen::Vector3d(c.cmd.engine_torque, y[tc_], c.hpm_torque_ref);
    u_rate_.setZero();
    Qd_ = model_->discrete_noise(x_true, u_, o_.estimator_interval);
    R_chol_ = model_->R.llt().matrixL();
    next_sample_ = t + o_.estimator_interval;
  }

  // One EKF sample: predict over the interval with the commands ramping at their last rate, update
  // with the measurements.
  void estimator_sample(double t, std::span<const double> y) {
    const Control c = control(t, y);
    Eigen::VectorXd x_pred;
    Eigen::MatrixXd F;
    model_->step(ekf_->state(), u_, u_rate_, o_.estimator_interval, x_pred, F);
    ekf_->predict(x_pred, F, Qd_);
    const Eigen::VectorXd z = model_->H * model_state(y, c.m) + gaussian(*noise_, R_chol_);
    ekf_->update(z, model_->H * ekf_->state(), model_->H, model_->R);
    const Eigen::Vector3d u(c.cmd.engine_torque, y[tc_], c.hpm_torque_ref);
    u_rate_ = (u - u_) / o_.estimator_interval;
    u_ = u;
    next_sample_ += o_.estimator_interval;
  }

  bool stop(double t, std::string message) {
    phases_.back().end = t;
    stop_message_ = std::move(message);
    return false;
  }

  GearShiftOptions o_;
  Powertrain plant_;
  control::Pid pid_;
  int n_plant_ = 0, te_ = 0, tc_ = 0, pid_state_ = 0;
  double i_f_ = 1.0, i_h_ = 1.0, r_w_ = 0.5, clutch_max_ = 0.0, i_from_ = 1.0;
  ShiftPhase phase_ = ShiftPhase::kDriving;
  double phase_start_ = 0.0, te0_ = 0.0, te7_ = 0.0, th7_ = 0.0;
  bool selected_ = false;
  std::optional<control::FiniteHorizonGains> gains_;
  std::optional<EngagementModel> model_;  // with estimated_feedback
  std::optional<control::Ekf> ekf_;
  std::optional<control::NormalNoise> noise_;
  Eigen::MatrixXd Qd_, R_chol_;
  Eigen::Vector3d u_ = Eigen::Vector3d::Zero(), u_rate_ = Eigen::Vector3d::Zero();  // the held commands, their last rate
  double next_sample_ = 0.0;
  std::optional<control::NormalNoise> disturbance_noise_;         // with disturbances, from the engagement on
  double disturbance_interval_ = 1e-3, disturbance_index_ = 0.0;  // the next draw at index × interval
  bool sample_only_ = false;  // the last event was the estimator's sample alone
  std::vector<ShiftPhaseRecord> phases_;
  std::vector<EventRecord> events_;
  std::vector<int> fired_;
  std::string stop_message_;
};

GearShiftMetrics metrics_of(const Trajectory& tr, const GearShiftSystem& sys, const std::vector<double>& y0) {
  GearShiftMetrics m;
  const auto& plant = sys.plant();
  m.energy_residual_relative = plant.energy_residual_relative(y0, tr.final_state, tr.final_quadratures);
  double t0 = -1.0, t1 = tr.end_time;
  for (const auto& p : sys.phases()) {
    if (p.phase == ShiftPhase::kTorqueToHpm) t0 = p.start;
    if (p.phase == ShiftPhase::kTorqueToEngine && p.end > 0.0) t1 = p.end;
  }
  if (t0 < 0.0) return m;
  const auto& time = tr.time;
  const auto accel = tr.column("vehicle_acceleration_m_per_s2");
  const auto speed = tr.column("vehicle_speed_m_per_s");
  const auto clutch = tr.column("clutch_work_J");
  const auto sync = tr.column("synchronizer_work_J");
  const auto hpa = tr.column("hpa_pressure_Pa");
  double before = 0.0, lowest = 1e300;
  int n_before = 0;
  std::size_t first = time.size(), last = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] >= t0 - 0.2 && time[k] < t0) before += accel[k], ++n_before;
    if (time[k] < t0 || time[k] > t1) continue;
    first = std::min(first, k);
    last = k;
    lowest = std::min(lowest, accel[k]);
    if (k > 0 && k + 1 < time.size())
      m.max_abs_jerk = std::max(m.max_abs_jerk, std::abs((accel[k + 1] - accel[k - 1]) / (time[k + 1] - time[k - 1])));
  }
  m.accel_before = n_before ? before / n_before : 0.0;
  m.accel_drop = lowest - m.accel_before;
  m.speed_change = speed[last] - speed[first];
  m.duration = t1 - t0;
  m.clutch_work = clutch[last] - clutch[first];
  m.synchronizer_work = sync[last] - sync[first];
  if (plant.has_hpm()) m.hydraulic_energy = plant.hpa().energy(hpa[first]) - plant.hpa().energy(hpa[last]);
  return m;
}

}  // namespace

GearShiftRun simulate_gear_shift(const VehicleConfig& vehicle, const GearShiftOptions& options) {
  const GearShiftOptions o = options.resolved(vehicle);
  GearShiftSystem sys(vehicle, o);
  const std::vector<double> y0 = sys.initial_state();
  GearShiftRun run;
  run.options = o;
  const double end = o.settle_time + 2.0 * o.torque_transfer_time + o.clutch_release_time + o.neutral_time + 1.5 +
                     o.after_time;
  run.trajectory = integrate(sys, y0, 0.0, end, o.integrator);
  run.phases = sys.phases();
  if (run.phases.back().end == 0.0) run.phases.back().end = run.trajectory.end_time;
  run.events = sys.events();
  if (!sys.stop_message().empty()) {
    run.completed = false;
    run.message = sys.stop_message();
  } else if (run.phases.back().phase != ShiftPhase::kDrivingAfter) {
    run.completed = false;
    run.message = format_printf("the shift is still in phase %s at the end of the run (t = %.3f s)",
                                shift_phase_name(run.phases.back().phase), run.trajectory.end_time);
  }
  run.metrics = metrics_of(run.trajectory, sys, y0);
  return run;
}

struct DisturbedEngagements::Start {
  GearShiftSystem system;  // at `time`, before the engagement
  std::vector<double> state;
  double time = 0.0, end = 0.0;
  GearShiftOptions options;
};

DisturbedEngagements::DisturbedEngagements(const VehicleConfig& vehicle, const GearShiftOptions& options,
                                           const GearShiftRun& undisturbed, double window) {
  const GearShiftOptions o = options.resolved(vehicle);
  HHV_THROW_UNLESS(o.disturbance.any(), "disturbed engagements: the options have no disturbances");
  double engagement = -1.0;
  for (const auto& p : undisturbed.phases)
    if (p.phase == ShiftPhase::kClutchEngagement) engagement = p.start;
  HHV_THROW_UNLESS(engagement > 0.0, "disturbed engagements: the undisturbed shift has no clutch engagement");
  const double dt = 1.0 / o.integrator.output_rate;
  GearShiftSystem sys(vehicle, o);
  const std::vector<double> y0 = sys.initial_state();
  const double time = dt * (std::ceil(engagement / dt) - 1.0);  // the last recorded sample before it
  const Trajectory before = integrate(sys, y0, 0.0, time, o.integrator);
  HHV_THROW_UNLESS(
      sys.phases().back().phase != ShiftPhase::kClutchEngagement,
      "disturbed engagements: the disturbed shift's engagement starts before the undisturbed one's sample");
  HHV_THROW_UNLESS(sys.stop_message().empty(),
                   "disturbed engagements: the shift before the engagement: " + sys.stop_message());
  start_ = std::make_shared<const Start>(Start{sys, before.final_state, time, engagement + window, o});
}

DisturbedEngagements::~DisturbedEngagements() = default;

GearShiftRun DisturbedEngagements::run(std::uint64_t disturbance_seed) const {
  GearShiftSystem sys = start_->system;
  sys.set_disturbance_seed(disturbance_seed);
  GearShiftRun run;
  run.options = start_->options;
  run.options.disturbance_seed = disturbance_seed;
  run.trajectory = integrate(sys, start_->state, start_->time, start_->end, run.options.integrator);
  run.phases = sys.phases();
  run.events = sys.events();
  run.completed = sys.stop_message().empty() && run.phases.back().phase != ShiftPhase::kClutchEngagement;
  if (!run.completed)
    run.message = sys.stop_message().empty() ? format_printf("the clutch does not lock by t = %.3f s", start_->end)
                                             : sys.stop_message();
  return run;
}

}  // namespace hhv::transient
