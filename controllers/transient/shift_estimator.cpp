#include "controllers/transient/shift_estimator.hpp"

#include <omp.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/format.hpp"
#include "core/units.hpp"
#include "vibration/network.hpp"

namespace hhv::transient {

void EstimatorOptions::validate() const {
  auto positive = [](const char* name, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) throw ParameterError(name, format_printf("%s = %g must be > 0", name, v));
  };
  positive("noise.engine_speed", noise.engine_speed);
  positive("noise.input_speed", noise.input_speed);
  positive("noise.hpm_speed", noise.hpm_speed);
  positive("noise.wheel_speed", noise.wheel_speed);
  positive("noise.engine_torque", noise.engine_torque);
  positive("noise.hpm_torque", noise.hpm_torque);
  positive("engine_torque_noise", engine_torque_noise);
  positive("clutch_torque_noise", clutch_torque_noise);
  positive("hpm_torque_noise", hpm_torque_noise);
  positive("speed_noise", speed_noise);
  positive("engine_torque_lag", engine_torque_lag);
  positive("clutch_torque_lag", clutch_torque_lag);
  positive("hpm_torque_lag", hpm_torque_lag);
  if (!(std::abs(clutch_model_error) < 1.0))
    throw ParameterError("clutch_model_error", format_printf("clutch_model_error = %g must be in (-1, 1)", clutch_model_error));
  if (runs < 1) throw ParameterError("runs", format_printf("runs = %d must be >= 1", runs));
}

namespace {

constexpr int kTorques = 3;  // T_e, T_c, T_h
constexpr int kMeasurements = 6;

// The model of the header over one shift's network and vehicle.
struct Model {
  int dofs = 0, shafts = 0, n = 0;
  int engine = 0, clutch = 0, input = 0, hpm = 0, wheel = 0;
  int te = 0, tc = 0, th = 0;  // state indices of the torques
  Eigen::MatrixXd A;           // linear part, n×n
  Eigen::MatrixXd Bu;          // command inputs, n×3
  double rolling = 0.0;        // N·m at the wheels, moving forward
  double aero = 0.0;           // N·m per (rad/s)² at the wheels
  Eigen::MatrixXd H, R, Qc;
  std::vector<std::string> dof_node;  // the truth's node for each DOF speed
  std::vector<std::string> shaft;     // element names

  Eigen::VectorXd f(const Eigen::VectorXd& x, const Eigen::Vector3d& u) const {
    Eigen::VectorXd d = A * x + Bu * u;
    const double w = x(wheel);
    d(wheel) -= (rolling + aero * w * std::abs(w)) / inertia_wheel;
    return d;
  }
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& x) const {
    Eigen::MatrixXd J = A;
    J(wheel, wheel) -= 2.0 * aero * std::abs(x(wheel)) / inertia_wheel;  // eq (6.35)
    return J;
  }
  double inertia_wheel = 1.0;
};

Model build_model(const VehicleConfig& vehicle, const GearShiftRun& run, const EstimatorOptions& o) {
  vibration::Network net = vibration::load_driveline(run.options.powertrain.driveline);
  vibration::set_gear(net, run.options.to_gear);
  vibration::set_vehicle_mass(net, vehicle.vehicle.mass);
  for (auto& c : net.clutches) c.engaged = c.name != "engine_clutch";  // the engagement: only the engine clutch slips
  const vibration::System sys = vibration::assemble(net);
  Model m;
  m.dofs = sys.size();
  m.shafts = static_cast<int>(sys.elements.size());
  m.n = m.dofs + m.shafts + kTorques;
  m.te = m.dofs + m.shafts;
  m.tc = m.te + 1;
  m.th = m.te + 2;
  m.engine = sys.dof_of("engine");
  m.clutch = sys.dof_of("clutch");
  m.input = sys.dof_of("input");
  m.hpm = sys.dof_of("hpm");
  m.wheel = sys.dof_of(net.vehicle_node);
  for (int d = 0; d < m.dofs; ++d) {
    HHV_THROW_UNLESS(sys.member_scale[d][0] == 1.0, "estimator: DOF '" + sys.dof_names[d] + "' is scaled");
    m.dof_node.push_back(sys.members[d][0]);
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(m.shafts, m.dofs);
  Eigen::VectorXd k(m.shafts), c(m.shafts);
  for (int e = 0; e < m.shafts; ++e) {
    const auto& el = sys.elements[e];
    if (el.a >= 0) G(e, el.a) = el.ga;
    if (el.b >= 0) G(e, el.b) = el.gb;
    k(e) = el.stiffness;
    c(e) = el.damping;
    m.shaft.push_back(el.name);
  }
  const Eigen::VectorXd Jinv = sys.J.diagonal().cwiseInverse();
  m.inertia_wheel = sys.J(m.wheel, m.wheel);
  m.A = Eigen::MatrixXd::Zero(m.n, m.n);
  // J ω̇ = −Gᵀ(K δ + C G ω) + torques
  m.A.block(0, 0, m.dofs, m.dofs) = -(Jinv.asDiagonal() * (G.transpose() * c.asDiagonal() * G));
  m.A.block(0, m.dofs, m.dofs, m.shafts) = -(Jinv.asDiagonal() * (G.transpose() * k.asDiagonal()));
  m.A.block(m.dofs, 0, m.shafts, m.dofs) = G;
  m.A(m.engine, m.te) += Jinv(m.engine);
  m.A(m.engine, m.tc) -= Jinv(m.engine);
  m.A(m.clutch, m.tc) += Jinv(m.clutch);
  m.A(m.hpm, m.th) += Jinv(m.hpm);
  m.A(m.te, m.te) = -1.0 / o.engine_torque_lag;
  m.A(m.tc, m.tc) = -1.0 / o.clutch_torque_lag;
  m.A(m.th, m.th) = -1.0 / o.hpm_torque_lag;
  m.Bu = Eigen::MatrixXd::Zero(m.n, kTorques);
  m.Bu(m.te, 0) = 1.0 / o.engine_torque_lag;
  m.Bu(m.tc, 1) = (1.0 + o.clutch_model_error) / o.clutch_torque_lag;
  m.Bu(m.th, 2) = 1.0 / o.hpm_torque_lag;
  const auto& v = vehicle.vehicle;
  m.rolling = v.mass * units::kGravity * v.rolling_resistance * v.wheel_radius;
  m.aero = 0.5 * v.air_density * v.frontal_area * v.drag_coefficient * std::pow(v.wheel_radius, 3);
  // Measurements, eq (6.30).
  m.H = Eigen::MatrixXd::Zero(kMeasurements, m.n);
  m.H(0, m.engine) = m.H(1, m.input) = m.H(2, m.hpm) = m.H(3, m.wheel) = m.H(4, m.te) = m.H(5, m.th) = 1.0;
  const auto& s = o.noise;
  Eigen::VectorXd r(kMeasurements);
  r << s.engine_speed, s.input_speed, s.hpm_speed, s.wheel_speed, s.engine_torque, s.hpm_torque;
  m.R = r.cwiseAbs2().asDiagonal();
  m.Qc = Eigen::MatrixXd::Zero(m.n, m.n);
  for (int d = 0; d < m.dofs; ++d) m.Qc(d, d) = o.speed_noise * o.speed_noise;
  m.Qc(m.te, m.te) = o.engine_torque_noise * o.engine_torque_noise;
  m.Qc(m.tc, m.tc) = o.clutch_torque_noise * o.clutch_torque_noise;
  m.Qc(m.th, m.th) = o.hpm_torque_noise * o.hpm_torque_noise;
  return m;
}

// The truth of the shift's engagement, sampled: states, commands and the sample times.
struct Truth {
  std::vector<double> time;
  std::vector<Eigen::VectorXd> x;
  std::vector<Eigen::Vector3d> u;
};

Truth truth_of(const GearShiftRun& run, const Model& m) {
  const auto& tr = run.trajectory;
  const auto phase = tr.column("phase");
  std::vector<std::vector<double>> speed, twist;
  for (const auto& node : m.dof_node) speed.push_back(tr.column("speed_" + node + "_rad_per_s"));
  for (const auto& name : m.shaft) twist.push_back(tr.column("twist_" + name + "_rad"));
  const auto te = tr.column("engine_torque_Nm"), tc = tr.column("torque_engine_clutch_Nm"), th = tr.column("hpm_torque_Nm");
  const auto ue = tr.column("engine_torque_command_Nm"), uc = tr.column("engine_clutch_torque_command_Nm"),
             uh = tr.column("hpm_torque_reference_Nm");
  Truth t;
  for (std::size_t k = 0; k < tr.time.size(); ++k) {
    if (phase[k] != static_cast<double>(ShiftPhase::kClutchEngagement)) continue;
    Eigen::VectorXd x(m.n);
    for (int d = 0; d < m.dofs; ++d) x(d) = speed[d][k];
    for (int e = 0; e < m.shafts; ++e) x(m.dofs + e) = twist[e][k];
    x(m.te) = te[k];
    x(m.tc) = tc[k];
    x(m.th) = th[k];
    t.time.push_back(tr.time[k]);
    t.x.push_back(x);
    t.u.emplace_back(ue[k], uc[k], uh[k]);
  }
  HHV_THROW_UNLESS(t.time.size() >= 10, "estimator: the run has no clutch engagement to estimate (" +
                                            std::to_string(t.time.size()) + " samples)");
  return t;
}

// One step of the discretized model: x⁺ and F (header).
void step(const Model& m, const Eigen::VectorXd& x, const Eigen::Vector3d& u, double dt, Eigen::VectorXd& x_next,
          Eigen::MatrixXd& F) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(m.n + 1, m.n + 1);
  M.topLeftCorner(m.n, m.n) = m.jacobian(x) * dt;
  M.topRightCorner(m.n, 1) = m.f(x, u) * dt;
  const Eigen::MatrixXd E = M.exp();
  F = E.topLeftCorner(m.n, m.n);
  x_next = x + E.topRightCorner(m.n, 1);
}

// Van Loan: Q_d = F₂₂ᵀ F₁₂ of expm([[−A, Q_c], [0, Aᵀ]] Δt).
Eigen::MatrixXd discrete_noise(const Model& m, const Eigen::MatrixXd& A, double dt) {
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * m.n, 2 * m.n);
  M.topLeftCorner(m.n, m.n) = -A * dt;
  M.topRightCorner(m.n, m.n) = m.Qc * dt;
  M.bottomRightCorner(m.n, m.n) = A.transpose() * dt;
  const Eigen::MatrixXd E = M.exp();
  Eigen::MatrixXd Q = E.bottomRightCorner(m.n, m.n).transpose() * E.topRightCorner(m.n, m.n);
  return 0.5 * (Q + Q.transpose());
}

Eigen::MatrixXd initial_covariance(const Model& m) {
  Eigen::VectorXd s(m.n);
  for (int d = 0; d < m.dofs; ++d) s(d) = 2.0;                 // rad/s
  for (int e = 0; e < m.shafts; ++e) s(m.dofs + e) = 2e-4;     // rad
  s(m.te) = s(m.tc) = s(m.th) = 30.0;                          // N·m
  return s.cwiseAbs2().asDiagonal();
}

struct RunFigures {
  double se_speed = 0.0, se_torque = 0.0, ol_speed = 0.0, ol_torque = 0.0;
  std::vector<double> nees, nis;  // per step
  std::vector<double> speed_est, speed_sigma, torque_est, torque_sigma, ol_speed_series, ol_torque_series;
};

Eigen::VectorXd gaussian(control::NormalNoise& noise, const Eigen::MatrixXd& L, int n) {
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = noise();
  return L * v;
}

// One filter run over `truth` (or, when `synthetic`, over a truth it draws from the model itself).
RunFigures filter_run(const Model& m, Truth truth, std::uint64_t seed, bool synthetic, const Eigen::MatrixXd& Qd,
                      bool keep_series) {
  control::NormalNoise noise(seed);
  const double dt = truth.time[1] - truth.time[0];
  const Eigen::MatrixXd P0 = initial_covariance(m);
  const Eigen::MatrixXd L0 = P0.llt().matrixL(), LQ = Qd.llt().matrixL(), LR = m.R.llt().matrixL();
  if (synthetic) {
    Eigen::MatrixXd F;
    for (std::size_t k = 0; k + 1 < truth.x.size(); ++k) {
      Eigen::VectorXd next;
      step(m, truth.x[k], truth.u[k], dt, next, F);
      truth.x[k + 1] = next + gaussian(noise, LQ, m.n);
    }
  }
  const Eigen::VectorXd x0 = truth.x[0] + gaussian(noise, L0, m.n);
  control::Ekf ekf(x0, P0);
  Eigen::VectorXd open_loop = x0;
  RunFigures r;
  const std::size_t steps = truth.x.size() - 1;
  for (std::size_t k = 0; k < steps; ++k) {
    Eigen::VectorXd x_pred, ol_next;
    Eigen::MatrixXd F, F_ol;
    step(m, ekf.state(), truth.u[k], dt, x_pred, F);
    ekf.predict(x_pred, F, Qd);
    step(m, open_loop, truth.u[k], dt, ol_next, F_ol);
    open_loop = ol_next;
    const Eigen::VectorXd z = m.H * truth.x[k + 1] + gaussian(noise, LR, kMeasurements);
    r.nis.push_back(ekf.update(z, m.H * ekf.state(), m.H, m.R));
    r.nees.push_back(ekf.nees(truth.x[k + 1]));
    const auto& x = ekf.state();
    const auto& t = truth.x[k + 1];
    const double es = x(m.clutch) - t(m.clutch), et = x(m.tc) - t(m.tc);
    const double os = open_loop(m.clutch) - t(m.clutch), ot = open_loop(m.tc) - t(m.tc);
    r.se_speed += es * es;
    r.se_torque += et * et;
    r.ol_speed += os * os;
    r.ol_torque += ot * ot;
    if (keep_series) {
      r.speed_est.push_back(x(m.clutch));
      r.speed_sigma.push_back(std::sqrt(ekf.covariance()(m.clutch, m.clutch)));
      r.torque_est.push_back(x(m.tc));
      r.torque_sigma.push_back(std::sqrt(ekf.covariance()(m.tc, m.tc)));
      r.ol_speed_series.push_back(open_loop(m.clutch));
      r.ol_torque_series.push_back(open_loop(m.tc));
    }
  }
  const double n = static_cast<double>(steps);
  r.se_speed /= n;
  r.se_torque /= n;
  r.ol_speed /= n;
  r.ol_torque /= n;
  return r;
}

EstimationResult run_filters(const VehicleConfig& vehicle, const GearShiftRun& run, const EstimatorOptions& options,
                             bool synthetic) {
  options.validate();
  HHV_THROW_UNLESS(vehicle.has_hydraulics(), "estimator: the engagement EKF is the PHHV's (it measures the HPM)");
  HHV_THROW_UNLESS(run.completed, "estimator: the shift did not complete: " + run.message);
  const Model m = build_model(vehicle, run, options);
  const Truth truth = truth_of(run, m);
  const double dt = truth.time[1] - truth.time[0];
  const Eigen::MatrixXd Qd = discrete_noise(m, m.jacobian(truth.x[0]), dt);
  std::vector<RunFigures> figures(options.runs);
#pragma omp parallel for schedule(dynamic)
  for (int r = 0; r < options.runs; ++r)
    figures[r] = filter_run(m, truth, options.seed + static_cast<std::uint64_t>(r), synthetic, Qd, r == 0);
  EstimationResult out;
  out.runs = options.runs;
  out.samples = static_cast<int>(truth.x.size()) - 1;
  double ss = 0.0, st = 0.0, os = 0.0, ot = 0.0;
  for (const auto& f : figures) {  // in run order: the same sums on any thread count
    ss += f.se_speed;
    st += f.se_torque;
    os += f.ol_speed;
    ot += f.ol_torque;
  }
  const double runs = options.runs;
  out.rms_clutch_speed = std::sqrt(ss / runs);
  out.rms_clutch_torque = std::sqrt(st / runs);
  out.open_loop_rms_clutch_speed = std::sqrt(os / runs);
  out.open_loop_rms_clutch_torque = std::sqrt(ot / runs);
  // Bar-Shalom's test: at every step the mean over the runs of the NEES (NIS) is χ²(n N)/N; the
  // share of steps within the 95 % bounds, and the mean over the steps.
  out.nees_bounds = control::mean_chi_square_bounds_95(m.n, options.runs);
  out.nis_bounds = control::mean_chi_square_bounds_95(kMeasurements, options.runs);
  int nees_in = 0, nis_in = 0;
  for (int k = 0; k < out.samples; ++k) {
    double e = 0.0, i = 0.0;
    for (const auto& f : figures) e += f.nees[k], i += f.nis[k];
    e /= runs;
    i /= runs;
    out.nees_mean += e / out.samples;
    out.nis_mean += i / out.samples;
    nees_in += e >= out.nees_bounds.low && e <= out.nees_bounds.high;
    nis_in += i >= out.nis_bounds.low && i <= out.nis_bounds.high;
  }
  out.nees_in_bounds = static_cast<double>(nees_in) / out.samples;
  out.nis_in_bounds = static_cast<double>(nis_in) / out.samples;
  out.time.assign(truth.time.begin() + 1, truth.time.end());
  const auto& f0 = figures.front();
  out.clutch_speed_estimate = f0.speed_est;
  out.clutch_speed_sigma = f0.speed_sigma;
  out.clutch_torque_estimate = f0.torque_est;
  out.clutch_torque_sigma = f0.torque_sigma;
  out.open_loop_clutch_speed = f0.ol_speed_series;
  out.open_loop_clutch_torque = f0.ol_torque_series;
  return out;
}

}  // namespace

EstimationResult estimate_engagement(const VehicleConfig& vehicle, const GearShiftRun& truth,
                                     const EstimatorOptions& options) {
  return run_filters(vehicle, truth, options, false);
}

EstimationResult model_consistency(const VehicleConfig& vehicle, const GearShiftRun& truth,
                                   const EstimatorOptions& options) {
  return run_filters(vehicle, truth, options, true);
}

}  // namespace hhv::transient
