#include "controllers/transient/mode_switch.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "controllers/control/riccati_ode.hpp"
#include "controllers/control/trajectory.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"

namespace hhv::transient {

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::kHpmDriving: return "hpm_driving";
    case Phase::kCranking: return "engine_cranking";
    case Phase::kSpeedRegulation: return "speed_regulation";
    case Phase::kEngagement: return "engagement";
    case Phase::kEngineDriving: return "engine_driving";
  }
  return "?";
}

// Default controller gains (our tuning on the default scenario; docs/transient-control.md).
control::PidParams default_engine_speed_pid() {
  control::PidParams p;
  p.kp = 4.0;  // N·m per rad/s of ω_c − ω_e (J_e/k_p = 0.2 s, four times the torque lag)
  p.ki = 8.0;  // N·m per rad
  p.kd = 0.0;
  p.derivative_on = control::DerivativeOn::Measurement;
  p.output_min = -150.0;
  p.output_max = 600.0;
  p.anti_windup = control::AntiWindup::BackCalculation;
  p.tracking_gain = 10.0;
  return p;
}

control::PidParams default_speed_pid() {
  control::PidParams p;
  p.kp = 1500.0;  // N·m of HPM shaft torque per m/s of V_tar − V
  p.ki = 500.0;   // N·m per m
  p.kd = 0.0;
  p.output_min = -300.0;
  p.output_max = 300.0;
  p.anti_windup = control::AntiWindup::BackCalculation;
  p.tracking_gain = 10.0;
  return p;
}

ModeSwitchOptions ModeSwitchOptions::resolved(const VehicleConfig& vehicle) const {
  ModeSwitchOptions o = *this;
  if (o.initial_pressure == 0.0) o.initial_pressure = vehicle.hpa.pressure_initial;
  // The HPA counts as used up 2 MPa above its minimum: the HPM must still compensate the clutch
  // torque while the engine starts.
  if (o.switch_pressure == 0.0) o.switch_pressure = vehicle.hpa.pressure_min + 2e6;
  if (!(o.switch_displacement > 0.0 && o.switch_displacement <= 1.0))
    throw ParameterError("switch_displacement",
                         format_printf("switch_displacement = %g must be in (0, 1]", o.switch_displacement));
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ParameterError(name, format_printf("%s = %g must be > 0", name, v));
  };
  positive("demand_wheel_torque", o.demand_wheel_torque);
  positive("throttle_rate", o.throttle_rate);
  positive("end_time", o.end_time);
  positive("r", o.r);
  positive("lqr_window", o.lqr_window);
  positive("ignition_speed", o.ignition_speed);
  positive("max_cranking_time", o.max_cranking_time);
  positive("clutch_blend_time", o.clutch_blend_time);
  positive("engage_slip", o.engage_slip);
  positive("torque_transfer_time", o.torque_transfer_time);
  positive("clutch_slow_rate", o.clutch_slow_rate);
  positive("clutch_fast_rate", o.clutch_fast_rate);
  positive("fast_slip", o.fast_slip);
  if (!(o.q22 >= 0.0) || !std::isfinite(o.q22)) throw ParameterError("q22", format_printf("q22 = %g must be >= 0", o.q22));
  if (!std::isfinite(o.q34)) throw ParameterError("q34", "q34 must be finite");
  if (o.switch_pressure <= vehicle.hpa.pressure_min || o.switch_pressure > vehicle.hpa.pressure_max)
    throw ParameterError("switch_pressure", format_printf("switch_pressure = %g MPa must lie in (%g, %g] MPa",
                                                          o.switch_pressure / 1e6, vehicle.hpa.pressure_min / 1e6,
                                                          vehicle.hpa.pressure_max / 1e6));
  if (o.mode_switch && o.initial_pressure <= o.switch_pressure)
    throw ParameterError("initial_pressure",
                         format_printf("initial_pressure = %g MPa must exceed switch_pressure = %g MPa: the HPA is "
                                       "already used up at the start",
                                       o.initial_pressure / 1e6, o.switch_pressure / 1e6));
  o.engine_speed_pid.validate();
  o.speed_pid.validate();
  o.powertrain.validate();
  o.integrator.validate();
  return o;
}

namespace {

// What the controller commands at one instant, and the signals it logs.
struct Control {
  PowertrainCommand cmd;
  double clutch_torque_rate = 0.0;  // N·m/s, d/dt of the clutch torque command
  double hpm_torque_ref = 0.0;      // N·m
  double speed_target = 0.0;        // m/s
  double lqr_input = 0.0;           // N·m/s
  double throttle = 0.0;
  double speed_feedback = 0.0;      // N·m, the PID's part of the HPM torque
  PowertrainMeasurement m;          // what the controller measured
};

class ModeSwitchSystem final : public HybridSystem {
 public:
  ModeSwitchSystem(const VehicleConfig& vehicle, const ModeSwitchOptions& o)
      : o_(o), plant_(vehicle, o.powertrain), engine_pid_(o.engine_speed_pid), speed_pid_(o.speed_pid) {
    HHV_THROW_UNLESS(plant_.has_hpm(), "vehicle '" + vehicle.name + "' has no HPM: the mode switch needs a PHHV");
    n_plant_ = plant_.size();
    tc_ = n_plant_;
    engine_pid_state_ = n_plant_ + 1;
    speed_pid_state_ = n_plant_ + 3;
    i_g_ = plant_.gear_ratio();
    i_f_ = vehicle.driveline.final_drive_ratio;
    i_h_ = vehicle.hpm.gear_ratio;
    r_w_ = vehicle.vehicle.wheel_radius;
    clutch_max_ = plant_.engine_clutch_gain() * vehicle.clutch.max_normal_force;
    phases_.push_back({Phase::kHpmDriving, 0.0, 0.0});
  }

  std::vector<double> initial_state() {
    std::vector<double> y = plant_.initial_state({o_.initial_pressure, 0.0, false});
    y.resize(size(), 0.0);
    return y;
  }

  const Powertrain& plant() const { return plant_; }
  Phase phase() const { return phase_; }
  const std::vector<PhaseRecord>& phases() const { return phases_; }
  const std::vector<EventRecord>& events() const { return events_; }
  const std::string& stop_message() const { return stop_message_; }
  double switch_start() const { return t2_; }

  int size() const override { return n_plant_ + 5; }
  int quadrature_count() const override { return plant_.quadrature_count(); }
  void quadratures(double t, std::span<const double> y, std::span<double> q) override {
    plant_.quadratures(y.first(n_plant_), control(t, y).cmd, q);
  }

  void derivatives(double t, std::span<const double> y, std::span<double> ydot) override {
    const Control c = control(t, y);
    plant_.derivatives(t, y.first(n_plant_), c.cmd, ydot.first(n_plant_));
    ydot[tc_] = c.clutch_torque_rate;
    const auto& m = c.m;
    const auto ed = phase_ == Phase::kSpeedRegulation
                        ? engine_pid_.derivatives(engine_pid(y), m.clutch_speed, m.engine_speed)
                        : control::PidState{};
    ydot[engine_pid_state_] = ed.integral;
    ydot[engine_pid_state_ + 1] = ed.filter;
    const bool fb = o_.speed_feedback && phase_ >= Phase::kCranking && phase_ <= Phase::kEngagement;
    const auto sd = fb ? speed_pid_.derivatives(speed_pid(y), c.speed_target, m.vehicle_speed) : control::PidState{};
    ydot[speed_pid_state_] = sd.integral;
    ydot[speed_pid_state_ + 1] = sd.filter;
  }

  // Events: the plant's friction elements, then the phase's own condition, the HPA's minimum, the
  // cranking time limit and phase 4's fast-engagement slip.
  int event_count() const override { return plant_.event_count() + 4; }
  void event_functions(double t, std::span<const double> y, std::span<double> g) override {
    const Control c = control(t, y);
    const int nf = plant_.event_count();
    plant_.event_functions(t, y.first(n_plant_), c.cmd, g.first(nf));
    const auto& m = c.m;
    const double slip = std::abs(m.clutch_speed - m.engine_speed);
    double next = 1.0;
    switch (phase_) {
      case Phase::kHpmDriving: {
        const double needed = plant_.hpm().displacement_for_torque(c.hpm_torque_ref, m.pressure_difference, m.hpm_speed).x;
        next = o_.mode_switch ? std::min(m.hpa_pressure - o_.switch_pressure, o_.switch_displacement - needed) : 1.0;
        break;
      }
      case Phase::kCranking: next = m.engine_speed - o_.ignition_speed; break;
      case Phase::kSpeedRegulation: next = std::max(slip - o_.engage_slip, t3_ + o_.clutch_blend_time - t); break;
      case Phase::kEngagement: next = t - (t4_ + o_.torque_transfer_time); break;
      case Phase::kEngineDriving: next = 1.0; break;
    }
    g[nf] = next;
    g[nf + 1] = phase_ == Phase::kEngineDriving ? 1.0 : m.hpa_pressure - plant_.vehicle().hpa.pressure_min;
    g[nf + 2] = phase_ == Phase::kCranking ? t2_ + o_.max_cranking_time - t : 1.0;
    g[nf + 3] = phase_ == Phase::kEngagement && !fast_ ? slip - o_.fast_slip : 1.0;
  }
  int event_direction(int i) const override {
    const int nf = plant_.event_count();
    if (i < nf) return plant_.event_direction(i);
    if (i == nf) return phase_ == Phase::kCranking || phase_ == Phase::kEngagement ? 1 : -1;
    return -1;
  }

  bool handle_events(double t, std::span<double> y, std::span<const int> found) override {
    const int nf = plant_.event_count();
    fired_.assign(found.begin(), found.begin() + nf);
    if (found[nf + 1]) return stop(t, format_printf("the HPA reaches its minimum pressure %g MPa at t = %.3f s (%s)",
                                                    plant_.vehicle().hpa.pressure_min / 1e6, t, phase_name(phase_)));
    if (found[nf + 2])
      return stop(t, format_printf("the engine does not reach its ignition speed %.0f rpm within %g s of cranking "
                                   "(t = %.3f s)",
                                   units::rad_per_s_to_rpm(o_.ignition_speed), o_.max_cranking_time, t));
    if (found[nf + 3]) {
      fast_ = true;
      events_.push_back({t, "engine clutch pressure rises fast"});
    }
    if (found[nf]) next_phase(t, y);
    return true;
  }

  void settle(double t, std::span<double> y) override {
    const Control c = control(t, y);
    for (auto& what : plant_.settle(t, y.first(n_plant_), c.cmd, fired_)) events_.push_back({t, std::move(what)});
    fired_.clear();
  }

  std::vector<SignalInfo> signals() const override {
    std::vector<SignalInfo> s = plant_.driveline_signals();
    const char* actuator[] = {"hpm_spool_position_m", "hpm_spool_velocity_m_per_s", "hpm_control_pressure_1_Pa",
                              "hpm_control_pressure_2_Pa", "hpm_swashplate_angle_rad", "hpm_swashplate_rate_rad_per_s"};
    const char* actuator_units[] = {"m", "m/s", "Pa", "Pa", "rad", "rad/s"};
    for (int i = 0; i < HpmActuator::kStates; ++i) s.push_back({actuator[i], actuator_units[i]});
    for (auto [name, unit] : std::initializer_list<std::pair<const char*, const char*>>{
             {"phase", "1"},
             {"vehicle_speed_m_per_s", "m/s"},
             {"vehicle_acceleration_m_per_s2", "m/s^2"},
             {"target_speed_m_per_s", "m/s"},
             {"throttle", "1"},
             {"engine_torque_Nm", "N*m"},
             {"engine_torque_command_Nm", "N*m"},
             {"engine_clutch_capacity_Nm", "N*m"},
             {"engine_clutch_torque_command_Nm", "N*m"},
             {"engine_clutch_force_N", "N"},
             {"hpm_clutch_force_N", "N"},
             {"lqr_clutch_torque_rate_Nm_per_s", "N*m/s"},
             {"hpm_torque_Nm", "N*m"},
             {"hpm_torque_reference_Nm", "N*m"},
             {"hpm_speed_feedback_Nm", "N*m"},
             {"hpm_displacement", "1"},
             {"hpm_displacement_command", "1"},
             {"hpa_pressure_Pa", "Pa"},
             {"pressure_difference_Pa", "Pa"},
             {"driveshaft_torque_Nm", "N*m"},
             {"clutch_work_J", "J"},
             {"hydraulic_work_J", "J"},
             {"fuel_kg", "kg"}})
      s.push_back({name, unit});
    return s;
  }

  void sample(double t, std::span<const double> y, std::span<const double> q, std::span<double> v) override {
    const Control c = control(t, y);
    const auto& m = c.m;
    std::size_t k = plant_.sample_driveline(y, m, v);
    for (int i = 0; i < HpmActuator::kStates; ++i) v[k++] = y[plant_.actuator_state() + i];
    v[k++] = static_cast<double>(phase_);
    v[k++] = m.vehicle_speed;
    v[k++] = m.vehicle_acceleration;
    v[k++] = c.speed_target;
    v[k++] = c.throttle;
    v[k++] = m.engine_torque;
    v[k++] = c.cmd.engine_fuelled ? c.cmd.engine_torque : 0.0;
    v[k++] = m.engine_clutch_capacity;
    v[k++] = y[tc_];
    v[k++] = y[plant_.engine_clutch_force_state()];
    v[k++] = y[plant_.hpm_clutch_force_state()];
    v[k++] = c.lqr_input;
    v[k++] = m.hpm_torque;
    v[k++] = c.hpm_torque_ref;
    v[k++] = c.speed_feedback;
    v[k++] = m.hpm_displacement;
    v[k++] = c.cmd.hpm_displacement;
    v[k++] = m.hpa_pressure;
    v[k++] = m.pressure_difference;
    v[k++] = m.driveshaft_torque;
    v[k++] = q[Powertrain::kFriction0 + plant_.engine_clutch()];
    v[k++] = q[Powertrain::kHydraulic];
    v[k++] = q[Powertrain::kFuel];
  }

 private:
  control::PidState engine_pid(std::span<const double> y) const { return {y[engine_pid_state_], y[engine_pid_state_ + 1]}; }
  control::PidState speed_pid(std::span<const double> y) const { return {y[speed_pid_state_], y[speed_pid_state_ + 1]}; }

  double throttle(double t) const { return std::min(1.0, o_.throttle_rate * t); }
  double engine_target_torque(double t) const { return throttle(t) * o_.demand_wheel_torque / (i_g_ * i_f_); }

  Control control(double t, std::span<const double> y) {
    Control c;
    c.throttle = throttle(t);
    const double demand = c.throttle * o_.demand_wheel_torque;
    const double hpm_ff = demand / (i_h_ * i_f_);  // eq (5.8)
    c.cmd.hpm_clutch_force = o_.powertrain.hpm_clutch_max_normal_force;
    const double tc = y[tc_];
    c.cmd.engine_clutch_force = std::max(tc, 0.0) / plant_.engine_clutch_gain();
    c.m = plant_.measure(y.first(n_plant_));
    const auto& m = c.m;
    c.speed_target = phase_ == Phase::kHpmDriving ? m.vehicle_speed : v_in_ + a_in_ * (t - t2_);  // eq (5.28)
    const bool fb = o_.speed_feedback && phase_ >= Phase::kCranking && phase_ <= Phase::kEngagement;
    c.speed_feedback = fb ? speed_pid_.output(speed_pid(y), c.speed_target, m.vehicle_speed) : 0.0;
    // The clutch torque the HPM must make up for: reflected to the driveshaft, i_g/i_h at the HPM.
    const double compensation = -m.engine_clutch_torque * i_g_ / i_h_;
    switch (phase_) {
      case Phase::kHpmDriving:
        c.hpm_torque_ref = hpm_ff;
        break;
      case Phase::kCranking: {
        const Eigen::Vector4d z(o_.ignition_speed - m.engine_speed, m.clutch_speed - m.engine_speed, tc, 1.0);
        c.lqr_input = -(gains_->gain(t - t2_) * z)(0);  // eq (5.21)
        // Unclamped below zero (a command below 0 is an open clutch), see gear_shift.cpp.
        c.clutch_torque_rate = tc >= clutch_max_ && c.lqr_input > 0.0 ? 0.0 : c.lqr_input;
        c.hpm_torque_ref = hpm_ff + compensation + c.speed_feedback;
        break;
      }
      case Phase::kSpeedRegulation: {
        c.cmd.engine_fuelled = true;
        c.cmd.engine_torque = engine_pid_.output(engine_pid(y), m.clutch_speed, m.engine_speed);  // Fig. 5.4
        c.clutch_torque_rate = clutch_blend_->derivative(t);  // eq (5.24)
        c.hpm_torque_ref = hpm_ff + compensation + c.speed_feedback;
        break;
      }
      case Phase::kEngagement: {
        c.cmd.engine_fuelled = true;
        c.cmd.engine_torque = control::Cubic(te4_, engine_target_torque(t), t4_, o_.torque_transfer_time).value(t);  // (5.25)
        c.clutch_torque_rate = tc >= clutch_max_ ? 0.0 : (fast_ ? o_.clutch_fast_rate : o_.clutch_slow_rate);
        // Eq (5.26); the speed feedback fades out with the HPM's share of the torque.
        c.speed_feedback *= control::Cubic(1.0, 0.0, t4_, o_.torque_transfer_time).value(t);
        c.hpm_torque_ref = control::Cubic(th4_, 0.0, t4_, o_.torque_transfer_time).value(t) + c.speed_feedback;
        break;
      }
      case Phase::kEngineDriving:
        c.cmd.engine_fuelled = true;
        c.cmd.engine_torque = engine_target_torque(t);  // eq (5.27)
        c.clutch_torque_rate = tc >= clutch_max_ ? 0.0 : o_.clutch_fast_rate;  // the clutch closes fully
        c.cmd.hpm_clutch_force = 0.0;
        c.hpm_torque_ref = 0.0;
        break;
    }
    const double x = phase_ == Phase::kEngineDriving
                         ? 0.0
                         : plant_.hpm().displacement_for_torque(c.hpm_torque_ref, m.pressure_difference, m.hpm_speed).x;
    c.cmd.hpm_displacement = x;
    return c;
  }

  void next_phase(double t, std::span<double> y) {
    const Control c = control(t, y);
    const auto& m = c.m;
    phases_.back().end = t;
    switch (phase_) {
      case Phase::kHpmDriving: start_cranking(t, m); break;
      case Phase::kCranking:
        phase_ = Phase::kSpeedRegulation;
        t3_ = t;
        clutch_blend_.emplace(y[tc_], plant_.driveline().inertia(plant_.engine_node()) * a_in_ / r_w_ * i_g_ * i_f_,
                              t, o_.clutch_blend_time);  // eq (5.23)
        {
          const auto s = engine_pid_.initial_state(m.clutch_speed, m.engine_speed);
          y[engine_pid_state_] = s.integral;
          y[engine_pid_state_ + 1] = s.filter;
        }
        events_.push_back({t, "engine ignites"});
        break;
      case Phase::kSpeedRegulation:
        phase_ = Phase::kEngagement;
        t4_ = t;
        te4_ = c.cmd.engine_torque;
        th4_ = c.hpm_torque_ref - c.speed_feedback;  // the feedback goes on, fading (phase 4)
        break;
      case Phase::kEngagement: phase_ = Phase::kEngineDriving; break;
      case Phase::kEngineDriving: break;
    }
    phases_.push_back({phase_, t, 0.0});
    events_.push_back({t, std::string("phase ") + phase_name(phase_)});
  }

  void start_cranking(double t, const PowertrainMeasurement& m) {
    phase_ = Phase::kCranking;
    t2_ = t;
    v_in_ = m.vehicle_speed;
    a_in_ = m.vehicle_acceleration;
    // The LQR's model (header): z = [ω_er − ω_e, ω_c − ω_e, T_c, 1], u = Ṫ_c.
    const double je = plant_.driveline().inertia(plant_.engine_node());
    const double drag = plant_.engine().drag_torque(0.0);  // cranking drag (the map's value at idle)
    const double clutch_accel = a_in_ * i_f_ * i_g_ / r_w_;  // eq (5.12)
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 1), Q = Eigen::MatrixXd::Zero(4, 4);
    A(0, 2) = -1.0 / je;
    A(0, 3) = -drag / je;
    A(1, 2) = -1.0 / je;
    A(1, 3) = clutch_accel - drag / je;
    B(2, 0) = 1.0;
    Q(0, 0) = o_.q22;
    Q(1, 2) = Q(2, 1) = o_.q34;
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, o_.r);
    gains_ = control::solve_riccati_ode(A, B, Q, R, Eigen::MatrixXd::Zero(4, 1), Eigen::MatrixXd::Zero(4, 4), 0.0,
                                        o_.lqr_window);
    if (!gains_->ok()) throw InfeasibleError("mode switch: the phase-2 LQR is ill posed over its window: " + gains_->message);
  }

  bool stop(double t, std::string message) {
    phases_.back().end = t;
    stop_message_ = std::move(message);
    return false;
  }

  ModeSwitchOptions o_;
  Powertrain plant_;
  control::Pid engine_pid_, speed_pid_;
  int n_plant_ = 0, tc_ = 0, engine_pid_state_ = 0, speed_pid_state_ = 0;
  double i_g_ = 1.0, i_f_ = 1.0, i_h_ = 1.0, r_w_ = 0.5, clutch_max_ = 0.0;
  Phase phase_ = Phase::kHpmDriving;
  double t2_ = 0.0, t3_ = 0.0, t4_ = 0.0, v_in_ = 0.0, a_in_ = 0.0, te4_ = 0.0, th4_ = 0.0;
  bool fast_ = false;
  std::optional<control::FiniteHorizonGains> gains_;
  std::optional<control::Cubic> clutch_blend_;
  std::vector<PhaseRecord> phases_;
  std::vector<EventRecord> events_;
  std::vector<int> fired_;
  std::string stop_message_;
};

ModeSwitchMetrics metrics_of(const Trajectory& tr, const ModeSwitchSystem& sys, const std::vector<double>& y0) {
  ModeSwitchMetrics m;
  const auto& plant = sys.plant();
  const auto& q = tr.final_quadratures;
  m.energy_residual_relative = plant.energy_residual_relative(y0, tr.final_state, q);
  m.fuel = q[Powertrain::kFuel];

  // The switch: from the start of phase 2 to the end of phase 4 (or the end of the run).
  double t_start = -1.0, t_end = tr.end_time, t_ignition = tr.end_time;
  for (const auto& p : sys.phases()) {
    if (p.phase == Phase::kCranking) t_start = p.start, t_ignition = p.end > 0.0 ? p.end : tr.end_time;
    if (p.phase == Phase::kEngagement && p.end > 0.0) t_end = p.end;
  }
  const auto time = tr.time;
  const auto accel = tr.column("vehicle_acceleration_m_per_s2");
  const auto speed = tr.column("vehicle_speed_m_per_s");
  const auto target = tr.column("target_speed_m_per_s");
  const auto clutch = tr.column("torque_engine_clutch_Nm");
  const auto work = tr.column("clutch_work_J");
  const auto hpa = tr.column("hpa_pressure_Pa");
  const auto w_ds = tr.column("speed_output_rad_per_s");
  const auto w_v = tr.column("speed_vehicle_rad_per_s");
  const double i_f = plant.vehicle().driveline.final_drive_ratio;
  const bool switched = t_start >= 0.0;
  const double from = switched ? t_start : 0.0, to = switched ? t_end : tr.end_time;
  double jerk_sq = 0.0, fluct_sq = 0.0, cranking_jerk_sq = 0.0;
  int n_jerk = 0, n_fluct = 0, n_cranking = 0;
  std::size_t first = time.size(), last = 0;
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (time[k] < from || time[k] > to) continue;
    first = std::min(first, k);
    last = k;
    if (k > 0 && k + 1 < time.size()) {
      const double j = (accel[k + 1] - accel[k - 1]) / (time[k + 1] - time[k - 1]);  // eq (5.9)
      m.max_abs_jerk = std::max(m.max_abs_jerk, std::abs(j));
      jerk_sq += j * j;
      ++n_jerk;
      if (switched && time[k] <= t_ignition) {
        m.cranking_max_abs_jerk = std::max(m.cranking_max_abs_jerk, std::abs(j));
        cranking_jerk_sq += j * j;
        ++n_cranking;
      }
    }
    const double f = w_ds[k] - i_f * w_v[k];
    fluct_sq += f * f;
    ++n_fluct;
    if (switched) {
      m.max_speed_error = std::max(m.max_speed_error, std::abs(target[k] - speed[k]));
      m.peak_clutch_torque = std::max(m.peak_clutch_torque, std::abs(clutch[k]));
      if (time[k] <= t_ignition) m.cranking_peak_clutch_torque = std::max(m.cranking_peak_clutch_torque, std::abs(clutch[k]));
    }
  }
  m.rms_jerk = n_jerk ? std::sqrt(jerk_sq / n_jerk) : 0.0;
  m.cranking_rms_jerk = n_cranking ? std::sqrt(cranking_jerk_sq / n_cranking) : 0.0;
  m.driveshaft_fluctuation = n_fluct ? std::sqrt(fluct_sq / n_fluct) : 0.0;
  const auto& hpa_model = plant.hpa();
  m.launch_hydraulic_energy = hpa_model.energy(hpa.front()) - hpa_model.energy(switched ? hpa[first] : hpa.back());
  if (switched && first < time.size()) {
    m.duration = t_end - t_start;
    m.clutch_work = work[last] - work[first];
    m.hydraulic_energy = hpa_model.energy(hpa[first]) - hpa_model.energy(hpa[last]);
  }
  return m;
}

}  // namespace

ModeSwitchRun simulate_mode_switch(const VehicleConfig& vehicle, const ModeSwitchOptions& options) {
  const ModeSwitchOptions o = options.resolved(vehicle);
  ModeSwitchSystem sys(vehicle, o);
  const std::vector<double> y0 = sys.initial_state();
  ModeSwitchRun run;
  run.options = o;
  run.trajectory = integrate(sys, y0, 0.0, o.end_time, o.integrator);
  run.phases = sys.phases();
  if (run.phases.back().end == 0.0) run.phases.back().end = run.trajectory.end_time;
  run.events = sys.events();
  if (!sys.stop_message().empty()) {
    run.status = ModeSwitchStatus::kInfeasible;
    run.message = sys.stop_message();
  }
  run.metrics = metrics_of(run.trajectory, sys, y0);
  return run;
}

}  // namespace hhv::transient
