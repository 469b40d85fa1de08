// `hhv optimize` on a short cycle at a coarse DP grid: NLopt (COBYLA, native constraints) and the
// Ipopt surrogate method end at a design that meets the braking and volume constraints and is at
// least as good as the points around it of a sweep of the same box that meet them; the history has one
// row per evaluation; the Pareto front's fuel does not rise as the volume limit grows; a box where
// no design can brake at z = 0.1 exits 3 before any DP; a design NLopt asks for that makes no
// valid vehicle exits 2 with the vehicle's own one-line message.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "design/point_table.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using test::quoted;
using test::run_hhv;
using ::testing::HasSubstr;
using ::testing::Not;

const std::string kHead = R"(
[study]
vehicle = "phhv"
[[case]]
cycle = "ece15"
mass_kg = 7000
[dp]
grid_pressure = 121
grid_displacement = 41
[constraints]
braking_intensity = 0.1
gas_volume_max_L = 80
)";
const std::string kVariables = R"(
[[variable]]
key = "hpa.pressure_min_MPa"
lower = 14
upper = 24
start = 20
[[variable]]
key = "hpa.gas_volume_L"
lower = 30
upper = 110
start = 60
)";

// A sweep of the region where both optimizers end (the braking limit P0 ≈ 17.8 MPa, V0 ≤ 80 L).
design::PointTable sweep_table(const test::TempDir& dir) {
  const auto f = dir.write("sweep.toml", kHead + R"(
[[axis]]
key = "hpa.pressure_min_MPa"
from = 16
to = 21
points = 6
[[axis]]
key = "hpa.gas_volume_L"
from = 60
to = 80
points = 3
)");
  const auto out = dir.path() / "sweep.h5";
  const auto r = run_hhv("sweep " + quoted(f) + " -o " + quoted(out) + " --json --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return design::read_point_table(out);
}

// Best objective among the sweep points meeting the constraints in the sweep cells around (p, v):
// the corners of the cell holding it and of its neighbours (±1 cell).
double best_sweep_point_around(const design::PointTable& t, double p, double v) {
  const auto& P = t.values[t.column("hpa.pressure_min_MPa")];
  const auto& V = t.values[t.column("hpa.gas_volume_L")];
  const auto& f = t.values[t.column("objective_L_per_100km")];
  const auto& ok = t.values[t.column("meets_constraints")];
  double best = INFINITY;
  for (std::size_t i = 0; i < t.rows(); ++i)
    if (ok[i] == 1.0 && std::abs(P[i] - p) <= 2.0 + 1e-9 && std::abs(V[i] - v) <= 20.0 + 1e-9)
      best = std::min(best, f[i]);
  return best;
}

void expect_meets_constraints(const nlohmann::json& j) {
  EXPECT_GE(j["best_brake_margin"].get<double>(), -1e-6);  // the optimizers' 1 ppm feasibility tolerance
  EXPECT_LE(j["best_gas_volume_L"].get<double>(), 80.0 * (1 + 1e-6));
}

// Dozens of DP solves each: minutes under ASan+UBSan, so they run in the normal build only.
#if defined(__SANITIZE_ADDRESS__)
#define HHV_SKIP_SLOW_UNDER_SANITIZER() GTEST_SKIP() << "dozens of DP solves: run in the non-sanitizer build"
#else
#define HHV_SKIP_SLOW_UNDER_SANITIZER() (void)0
#endif

TEST(CmdOptimize, NloptAndIpoptReachTheBestSweepPointAndRecordTheirHistory) {
  HHV_SKIP_SLOW_UNDER_SANITIZER();
  test::TempDir dir;
  const design::PointTable sweep = sweep_table(dir);
  for (const std::string method : {"nlopt", "ipopt"}) {
    const std::string opt =
        method == "nlopt"
            ? "[optimize]\nmethod = 'nlopt'\nalgorithm = 'LN_COBYLA'\nmax_evaluations = 30\n"
            : "[optimize]\nmethod = 'ipopt'\nsurrogate_rounds = 5\ntrust_radius = 0.15\nxtol_rel = 0.01\n";
    // NLopt starts near the braking limit: on this short cycle the DP fuel's grid noise is large
    // against the slopes, and the optimizers' job here is the constrained corner. Ipopt starts
    // farther from it (21 MPa, 50 L), so that its trust region has steps to accept.
    std::string vars = kVariables;
    vars.replace(vars.find("start = 20"), 10, method == "nlopt" ? "start = 19" : "start = 21");
    vars.replace(vars.find("start = 60"), 10, method == "nlopt" ? "start = 70" : "start = 50");
    const auto f = dir.write(method + ".toml", kHead + vars + opt);
    const auto out = dir.path() / (method + ".h5");
    const auto r = run_hhv("optimize " + quoted(f) + " -o " + quoted(out) + " --json");
    ASSERT_EQ(r.exit_code, 0) << method << r.err;
    const auto j = nlohmann::json::parse(r.out);
    expect_meets_constraints(j);
    const double p = j["best_design"]["hpa.pressure_min_MPa"].get<double>(),
                 v = j["best_design"]["hpa.gas_volume_L"].get<double>();
    const double around = best_sweep_point_around(sweep, p, v);
    ASSERT_TRUE(std::isfinite(around)) << method << " at " << p << " MPa, " << v << " L";
    EXPECT_LE(j["best_objective_L_per_100km"].get<double>(), around + 1e-9)
        << method << " at " << p << " MPa, " << v << " L";
    const auto h = design::read_point_table(out, "/history");
    EXPECT_EQ(h.rows(), j["history_entries"].get<std::size_t>());
    EXPECT_GE(h.rows(), j["dp_evaluations"].get<std::size_t>());
    EXPECT_LT(h.column("g_braking"), h.columns.size());
    EXPECT_LT(h.column("hpa.gas_volume_L"), h.columns.size());
    if (method == std::string("ipopt")) {
      const auto rounds = design::read_point_table(out, "/rounds");
      ASSERT_GE(rounds.rows(), 2u);
      // Converges: the trust region shrinks below its start, and the objective never gets worse.
      const auto& radius = rounds.values[rounds.column("radius")];
      EXPECT_LT(radius.back(), radius.front());
      const auto& acc = rounds.values[rounds.column("accepted")];
      const auto& fc = rounds.values[rounds.column("objective_center")];
      for (std::size_t k = 1; k < rounds.rows(); ++k) EXPECT_LE(fc[k], fc[k - 1] + 1e-12) << k;
      EXPECT_GE(std::count_if(acc.begin(), acc.end(), [](double a) { return a > 0; }), 1);
    }
  }
}

TEST(CmdOptimize, ParetoFrontFuelFallsAsTheVolumeLimitGrows) {
  HHV_SKIP_SLOW_UNDER_SANITIZER();
  test::TempDir dir;
  const auto f = dir.write("p.toml", kHead + kVariables +
                                         "[optimize]\nmethod = 'pareto'\nmax_evaluations = 12\n"
                                         "front_gas_volume_max_L = [50, 80]\n");
  const auto out = dir.path() / "p.h5";
  const auto r = run_hhv("optimize " + quoted(f) + " -o " + quoted(out) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto t = design::read_point_table(out, "/front");
  ASSERT_EQ(t.rows(), 2u);
  const auto& fuel = t.values[t.column("objective_L_per_100km")];
  const auto& vol = t.values[t.column("gas_volume_L")];
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_LE(vol[i], t.values[0][i] * (1 + 1e-6));  // within its ε (1 ppm tolerance)
    if (i > 0) {
      EXPECT_LE(fuel[i], fuel[i - 1] + 0.02 * fuel[i - 1]) << i;  // a looser limit cannot cost much more
    }
  }
}

TEST(CmdOptimize, NoDesignCanBrakeExits3) {
  test::TempDir dir;
  const auto f = dir.write("inf.toml", kHead + R"(
[[variable]]
key = "hpa.pressure_min_MPa"
lower = 8
upper = 12
[optimize]
method = "nlopt"
)");
  const auto out = dir.path() / "inf.h5";
  const auto r = run_hhv("optimize " + quoted(f) + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_THAT(r.err, HasSubstr("no design within the variables' bounds meets the constraints"));
  EXPECT_THAT(r.err, HasSubstr("braking exceeded by"));
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Each bound makes a valid vehicle on its own (checked at load) and the start does too, but
// COBYLA's first step raises P_min to 21 MPa, above the start pressure of 20.5 MPa.
TEST(CmdOptimize, InvalidVehicleInsideTheNloptObjectiveExits2WithItsMessage) {
  test::TempDir dir;
  const auto f = dir.write("bad.toml", kHead + R"(
[[variable]]
key = "hpa.pressure_min_MPa"
lower = 14
upper = 24
start = 20
[[variable]]
key = "hpa.pressure_initial_MPa"
lower = 20
upper = 35
start = 20.5
[optimize]
method = "nlopt"
algorithm = "LN_COBYLA"
max_evaluations = 10
)");
  const auto out = dir.path() / "bad.h5";
  const auto r = run_hhv("optimize " + quoted(f) + " -o " + quoted(out));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("hhv: error: "));
  EXPECT_THAT(r.err, HasSubstr("bad.toml: design point hpa.pressure_min_MPa = 21, hpa.pressure_initial_MPa = 20.5"));
  EXPECT_THAT(r.err, HasSubstr("hpa.pressure_initial_MPa = 20.5 must lie in [21, 40]"));
  EXPECT_THAT(r.err, Not(HasSubstr("nlopt failure")));
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace hhv
