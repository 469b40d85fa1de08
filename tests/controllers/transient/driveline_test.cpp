// The time-domain driveline against closed forms, modal analysis and its own energy balance.
#include "controllers/transient/driveline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "controllers/transient/network_simulation.hpp"
#include "vibration/modal.hpp"

namespace hhv::transient {
namespace {

// Two inertias joined by a clutch, no shaft: the textbook engagement.
vibration::Network two_inertias(double ja, double jb) {
  return vibration::parse_network("name = 'pair'\n"
                                  "[[inertia]]\nname = 'a'\ninertia_kg_m2 = " + std::to_string(ja) +
                                      "\n[[inertia]]\nname = 'b'\ninertia_kg_m2 = " + std::to_string(jb) +
                                      "\n[[clutch]]\nname = 'clutch'\nfrom = 'a'\nto = 'b'\n",
                                  "pair.toml");
}

double event_time(const NetworkSimulation& sim, const std::string& what) {
  for (const auto& e : sim.events())
    if (e.what == what) return e.time;
  return -1.0;
}

TEST(FrictionClutch, ConstantTorqueEngagementSlipsForTheClosedFormTimeAndWork) {
  const double ja = 0.8, jb = 2.5, w0 = 150.0, torque = 120.0;
  NetworkSimulation sim(Driveline(two_inertias(ja, jb), {}), [&](double, auto, auto, std::span<double> cap) {
    cap[0] = torque;
  });
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-10;
  const std::vector<double> x0{w0, 0.0};
  const Trajectory run = integrate(sim, sim.initial_state(x0), 0.0, 2.0, opt);
  // Slip Δω falls at T (1/J_a + 1/J_b); the work is ½ J_eq Δω₀², J_eq = J_a J_b / (J_a + J_b).
  const double t_lock = w0 / (torque * (1.0 / ja + 1.0 / jb));
  EXPECT_NEAR(event_time(sim, "clutch locks"), t_lock, 1e-9);
  const double work = 0.5 * ja * jb / (ja + jb) * w0 * w0;
  EXPECT_NEAR(run.final_quadratures[NetworkSimulation::kFrictionWork0], work, 1e-7 * work);
  const double w_end = ja * w0 / (ja + jb);
  EXPECT_NEAR(run.final_state[0], w_end, 1e-9 * w_end);
  EXPECT_NEAR(run.final_state[1], w_end, 1e-9 * w_end);
  EXPECT_EQ(sim.driveline().contact(0), Contact::kStuck);
}

TEST(FrictionClutch, StuckClutchBreaksAwayWhenItsTorqueExceedsTheStaticCapacity) {
  // A ramp torque c·t on a; the stuck clutch carries J_b/(J_a+J_b) of it until that exceeds T_s.
  const double ja = 0.5, jb = 1.5, c = 400.0, kinetic = 100.0, static_ratio = 1.2;
  Driveline line(two_inertias(ja, jb), {}, static_ratio);
  line.set_contact(0, Contact::kStuck);
  NetworkSimulation sim(std::move(line), [&](double t, auto, std::span<double> torque, std::span<double> cap) {
    torque[0] = c * t;
    cap[0] = kinetic;
  });
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-10;
  integrate(sim, sim.initial_state(std::vector<double>{0.0, 0.0}), 0.0, 1.0, opt);
  const double t_break = static_ratio * kinetic * (ja + jb) / (jb * c);
  EXPECT_NEAR(event_time(sim, "clutch breaks away"), t_break, 1e-8);
  EXPECT_EQ(sim.driveline().contact(0), Contact::kSlipping);
  EXPECT_EQ(sim.driveline().slip_direction(0), 1);  // a runs ahead of b
}

TEST(FrictionClutch, LockUpTimeConvergesAsTheTolerancesTighten) {
  // A spring-coupled pair under a sinusoidal torque: no closed form, so the reference is the run at
  // 1e-11; the error must fall as the tolerance falls.
  auto net = vibration::parse_network(
      "name = 'rig'\n[[inertia]]\nname = 'engine'\ninertia_kg_m2 = 0.8\n[[inertia]]\nname = 'disc'\n"
      "inertia_kg_m2 = 0.05\n[[inertia]]\nname = 'load'\ninertia_kg_m2 = 3.0\n"
      "[[shaft]]\nname = 'spring'\nfrom = 'disc'\nto = 'load'\nstiffness_Nm_per_rad = 2000\ndamping_Nms_per_rad = 2\n"
      "[[clutch]]\nname = 'clutch'\nfrom = 'engine'\nto = 'disc'\n",
      "rig.toml");
  auto lock_time = [&](double tol) {
    NetworkSimulation sim(Driveline(net, {}), [](double t, auto, std::span<double> torque, std::span<double> cap) {
      torque[2] = -30.0 * std::sin(20.0 * t);
      cap[0] = 60.0 + 100.0 * t;
    });
    IntegratorOptions opt;
    opt.relative_tolerance = tol;
    opt.absolute_tolerance = tol;
    integrate(sim, sim.initial_state(std::vector<double>{100.0, 20.0, 20.0, 0.0}), 0.0, 3.0, opt);
    return event_time(sim, "clutch locks");
  };
  const double reference = lock_time(1e-11);
  ASSERT_GT(reference, 0.0);
  const double e1 = std::abs(lock_time(1e-4) - reference), e2 = std::abs(lock_time(1e-6) - reference),
               e3 = std::abs(lock_time(1e-8) - reference);
  EXPECT_LT(e2, e1);
  EXPECT_LT(e3, e2);
  EXPECT_LT(e3, 1e-6);
}

// Frequency of the largest DFT magnitude within ±3 % of f (Hann window, 2·10⁻⁴ f grid).
double peak_near(const std::vector<double>& x, double rate, double f) {
  const std::size_t n = x.size();
  std::vector<double> windowed(n);
  for (std::size_t k = 0; k < n; ++k)
    windowed[k] = x[k] * (0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * k / (n - 1)));
  double best = 0.0, best_f = 0.0;
  for (double g = 0.97 * f; g <= 1.03 * f; g += 2e-4 * f) {
    const std::complex<double> step = std::polar(1.0, -2.0 * std::numbers::pi * g / rate);
    std::complex<double> phasor = 1.0, sum = 0.0;
    for (std::size_t k = 0; k < n; ++k, phasor *= step) sum += windowed[k] * phasor;
    if (std::abs(sum) > best) best = std::abs(sum), best_f = g;
  }
  return best_f;
}

TEST(LockedDriveline, FreeResponseFrequenciesAreTheModalAnalysisFrequencies) {
  // phhv6 in hybrid mode, 1st gear, without damping (an undamped mode's spectral peak is its
  // natural frequency exactly): both clutches stuck, every shaft pre-twisted, no load.
  auto net = vibration::load_driveline("phhv6");
  for (auto& s : net.shafts) s.damping = 0.0;
  vibration::apply_mode(net, "hybrid");
  const auto modal = vibration::modal_analysis(vibration::assemble(net));

  Driveline line(net, {});
  for (int f = 0; f < line.frictions(); ++f) line.set_contact(f, Contact::kStuck);
  NetworkSimulation sim(std::move(line), [](double, auto, auto, auto cap) {
    cap[0] = cap[1] = 1e9;  // far above any torque the free response carries
  });
  std::vector<double> x0(sim.driveline().state_size(), 0.0);
  for (int e = 0; e < sim.driveline().shafts(); ++e) x0[sim.driveline().nodes() + e] = 1e-3 * (e + 1);
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-9;
  opt.absolute_tolerance = 1e-12;
  opt.output_rate = 2000.0;
  opt.max_order = 5;  // smooth and undamped: the high orders take the long steps
  const Trajectory run = integrate(sim, sim.initial_state(x0), 0.0, 6.0, opt);
  const std::vector<double> w = run.column("speed_input");
  int checked = 0;
  for (int m = 0; m < modal.frequencies_Hz.size(); ++m) {
    const double f = modal.frequencies_Hz(m);
    if (modal.rigid[m]) continue;
    EXPECT_NEAR(peak_near(w, opt.output_rate, f), f, 0.01 * f) << "mode " << m;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
}

TEST(DrivelineEnergy, InputWorkIsKineticSpringDampingAndFrictionWorkToOnePartPerMillion) {
  // phhv6 with every element in play: the engine clutch closes and locks, the HPM clutch slips
  // and sticks under a pulsing HPM torque, the tyres' rolling resistance holds the vehicle at first.
  auto net = vibration::load_driveline("phhv6");
  Driveline line(net, {"vehicle"});
  const int engine = line.node("engine"), hpm = line.node("hpm"), vehicle = line.node("vehicle");
  line.set_contact(line.friction("hpm_clutch"), Contact::kStuck);
  line.set_contact(line.friction("vehicle_friction"), Contact::kStuck);
  NetworkSimulation sim(std::move(line), [&](double t, std::span<const double> x, std::span<double> torque,
                                             std::span<double> cap) {
    torque[hpm] = 300.0 * std::min(t / 0.5, 1.0) + 150.0 * std::sin(30.0 * t);
    torque[engine] = t > 1.5 ? 200.0 : 0.0;
    torque[vehicle] = -2.0 * x[vehicle] * std::abs(x[vehicle]);  // a quadratic drag
    cap[0] = t > 1.0 ? 150.0 * (t - 1.0) : 0.0;                  // engine clutch closes at 1 s
    cap[1] = 800.0;                                              // HPM clutch
    cap[2] = 1200.0;                                             // rolling resistance at the wheel
  });
  IntegratorOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-10;
  const std::vector<double> x0(sim.driveline().state_size(), 0.0);
  const Trajectory run = integrate(sim, sim.initial_state(x0), 0.0, 4.0, opt);
  const auto& y = run.final_state;
  const auto& q = run.final_quadratures;
  const double stored = sim.driveline().kinetic_energy(y) + sim.driveline().spring_energy(y);
  double losses = q[NetworkSimulation::kDampingWork];
  for (int f = 0; f < sim.driveline().frictions(); ++f) losses += q[NetworkSimulation::kFrictionWork0 + f];
  const double input = q[NetworkSimulation::kInputWork];
  EXPECT_GT(stored, 1000.0);
  EXPECT_NEAR(input, stored + losses, 1e-6 * input);
  EXPECT_GT(q[NetworkSimulation::kFrictionWork0], 0.0);  // the engine clutch slipped
  EXPECT_NE(event_time(sim, "engine_clutch locks"), -1.0);
  EXPECT_NE(event_time(sim, "vehicle_friction breaks away"), -1.0);
}

}  // namespace
}  // namespace hhv::transient
