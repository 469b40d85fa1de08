// Regenerative braking (thesis §3.3.2): the axle loads and I curve of core/braking.hpp, eq
// (3.8)–(3.11), and the piecewise rule of core/regen_braking.hpp, eq (3.12)–(3.15), against
// hand calculations with the preset's geometry at 7000 kg (L = 4.06, L_a = 2.50, L_b = 1.56,
// H_g = 1.14 m, β = 0.609, G = 7000 · 9.81 = 68 670 N); every segment boundary of eq (3.12)–(3.15)
// and Fig. 3.3 (points A, B, C, the rear-lock line BD, the β line crossing the I curve) probed on
// both sides against the thesis's closed forms.
#include "core/regen_braking.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/braking.hpp"
#include "core/error.hpp"
#include "core/vehicle_config.hpp"

namespace hhv {
namespace {

BrakingGeometry preset_at(double mass) {
  const VehicleConfig v = load_vehicle("phhv", {}, HHV_SOURCE_DIR "/data");
  return braking_geometry(v.braking, v.vehicle.wheelbase, mass);
}

TEST(BrakingGeometry, PresetInterpolatesTheLoadPointsAndPutsCAtZ08) {
  const BrakingGeometry g = preset_at(7000);
  EXPECT_DOUBLE_EQ(g.wheelbase, 4.06);
  EXPECT_DOUBLE_EQ(g.la, 2.50);
  EXPECT_NEAR(g.lb, 1.56, 1e-12);
  EXPECT_DOUBLE_EQ(g.hg, 1.14);
  EXPECT_DOUBLE_EQ(g.beta, 0.609);
  EXPECT_NEAR(g.weight, 68670.0, 1e-9);
  // β was chosen so that the β line meets the I curve at point C, z = 0.8
  EXPECT_NEAR(g.synchronous_adhesion(), 0.8, 0.002);
  for (double m : {3300.0, 10700.0}) EXPECT_NEAR(preset_at(m).synchronous_adhesion(), 0.8, 0.003) << m;
  const BrakingGeometry mid = preset_at(8850);  // halfway between 7000 and 10700
  EXPECT_NEAR(mid.la, 0.5 * (2.50 + 2.74), 1e-12);
  EXPECT_DOUBLE_EQ(preset_at(2000).la, 1.71);  // held below the first load point
}

TEST(BrakingGeometry, ICurveEq310And311Agree) {
  const BrakingGeometry g = preset_at(7000);
  for (double phi = 0.05; phi <= 1.0; phi += 0.05) {
    const double f = g.ideal_front_force(phi), r = g.ideal_rear_force(phi);
    // eq (3.10): both axles at the adhesion limit, and the axle loads add up to G
    EXPECT_NEAR(f / g.front_axle_load(phi), phi, 1e-12);
    EXPECT_NEAR(r / g.rear_axle_load(phi), phi, 1e-12);
    EXPECT_NEAR(g.front_axle_load(phi) + g.rear_axle_load(phi), g.weight, 1e-9);
    EXPECT_NEAR(f + r, phi * g.weight, 1e-9);
    // eq (3.11): φ eliminated
    EXPECT_NEAR(g.ideal_rear_force_for_front(f), r, 1e-6 * g.weight) << phi;
  }
  // hand value at φ = 0.5: F_bf = 0.5 · 68670 · (1.56 + 0.57) / 4.06
  EXPECT_NEAR(g.ideal_front_force(0.5), 18013.19, 0.01);
}

TEST(RegenBraking, ThesisForceAtZ01And7000kg) {
  const BrakeAllocation a = allocate_braking({}, preset_at(7000), 0.1 * 68670.0);
  EXPECT_EQ(a.segment, BrakeSegment::OA);
  EXPECT_NEAR(a.regen, 6867.0, 0.01);  // the thesis: about 6860 N (Fig. 3.4 a)
  EXPECT_EQ(a.front, 0.0);
  EXPECT_EQ(a.rear_mech, 0.0);
  EXPECT_FALSE(a.rear_lock_limited);
}

struct Hand {
  double z, front, rear_mech, regen;
  BrakeSegment seg;
};

TEST(RegenBraking, PiecewiseRuleAgainstHandCalculations) {
  const BrakingGeometry g = preset_at(7000);
  // OA: all HPM; AB: F_bf = 2(z − 0.1)(L_b + 0.2 H_g) G / L; BC: on the I curve; after C: β line
  const Hand cases[] = {{0.05, 0.0, 0.0, 3433.5, BrakeSegment::OA},
                        {0.15, 3024.19, 1941.64, 5334.68, BrakeSegment::AB},
                        {0.5, 18013.19, 11565.12, 4756.69, BrakeSegment::BC},
                        {0.9, 37638.03, 24164.97, 0.0, BrakeSegment::AfterC}};
  for (const Hand& h : cases) {
    const BrakeAllocation a = allocate_braking({}, g, h.z * g.weight);
    EXPECT_EQ(a.segment, h.seg) << h.z;
    EXPECT_NEAR(a.z, h.z, 1e-12);
    EXPECT_NEAR(a.front, h.front, 0.01) << h.z;
    EXPECT_NEAR(a.rear_mech, h.rear_mech, 0.01) << h.z;
    EXPECT_NEAR(a.regen, h.regen, 0.01) << h.z;
    EXPECT_NEAR(a.front + a.rear_mech + a.regen, h.z * g.weight, 1e-6);
  }
}

TEST(RegenBraking, ContinuousAtAAndBAndNeverAboveTheRearLockLineBelowPhi02) {
  const BrakingGeometry g = preset_at(7000);
  const RegenBrakingRule r;
  // At C the regenerative force drops from its BC value (12 N here) to zero: see the boundary tests.
  for (double zk : {0.1, 0.2}) {
    const BrakeAllocation lo = allocate_braking(r, g, (zk - 1e-9) * g.weight);
    const BrakeAllocation hi = allocate_braking(r, g, (zk + 1e-9) * g.weight);
    EXPECT_NEAR(lo.regen, hi.regen, 1e-3) << zk;  // slopes of at most ~G per unit z
    EXPECT_NEAR(lo.front, hi.front, 1e-3) << zk;
  }
  for (double z = 0.01; z <= 0.2; z += 0.01) {
    const BrakeAllocation a = allocate_braking(r, g, z * g.weight);
    EXPECT_LE(a.rear_mech + a.regen, g.rear_lock_force(0.2, z) + 1e-6) << z;
  }
}

TEST(RegenBraking, UnladenTruckMovesForceToTheFrontAtTheRearLockLine) {
  // 3300 kg: L_a = 1.71 m, H_g = 0.80, β = 0.736, G = 32373 N. OA would put 3237 N on the rear,
  // above φ = 0.2 rear lock 0.2 · G (1.71 − 0.08)/4.06 = 2599.41 N.
  const BrakingGeometry g = preset_at(3300);
  const BrakeAllocation a = allocate_braking({}, g, 0.1 * g.weight);
  EXPECT_TRUE(a.rear_lock_limited);
  EXPECT_NEAR(a.rear_mech + a.regen, 2599.41, 0.01);
  EXPECT_NEAR(a.front, 637.89, 0.01);
  EXPECT_NEAR(a.rear_mech, 228.81, 0.01);
  EXPECT_NEAR(a.regen, 2370.60, 0.01);
}

TEST(RegenBraking, CurvesOfFig34) {
  const BrakingCurves c = braking_curves({}, preset_at(7000), 101);
  ASSERT_EQ(c.z.size(), 101u);
  // the largest regenerative force is at z = 0.1 (point A), 6867 N
  std::size_t imax = 0;
  for (std::size_t i = 0; i < c.regen.size(); ++i)
    if (c.regen[i] > c.regen[imax]) imax = i;
  EXPECT_NEAR(c.z[imax], 0.1, 1e-12);
  EXPECT_NEAR(c.regen[imax], 6867.0, 0.01);
  EXPECT_DOUBLE_EQ(c.regen_ratio[5], 1.0);    // OA: all regenerative
  EXPECT_DOUBLE_EQ(c.regen_ratio[100], 0.0);  // after C
}

// ---- segment boundaries of eq (3.12)–(3.15) and Fig. 3.3, each approached from both sides -------
//
// Every boundary is probed at z_k·(1 − 0.003), z_k and z_k·(1 + 0.003), so moving a boundary by
// 1 % either way puts one probe in the wrong segment. The expected forces are the thesis's closed
// forms with its literal thresholds (0.1, 0.2, 0.8, φ_r = 0.2), written as printed, not through
// RegenBrakingRule, and are compared to 1e-9 G.

constexpr double kSide = 0.003;

struct Probe {
  const char* where;
  double z;
};

std::vector<Probe> both_sides(double zk) {
  return {{"below", zk * (1.0 - kSide)}, {"at", zk}, {"above", zk * (1.0 + kSide)}};
}

double front_on_i_curve(const BrakingGeometry& g, double z) { return z * g.weight / g.wheelbase * (g.lb + z * g.hg); }
double rear_on_i_curve(const BrakingGeometry& g, double z) { return z * g.weight / g.wheelbase * (g.la - z * g.hg); }
double beta_valve_rear(const BrakingGeometry& g, double front) { return (1.0 - g.beta) / g.beta * front; }

void expect_forces(const BrakeAllocation& a, const BrakingGeometry& g, double front, double rear_mech, double regen,
                   BrakeSegment segment, bool limited) {
  const double tol = 1e-9 * g.weight;
  EXPECT_EQ(a.segment, segment);
  EXPECT_EQ(a.rear_lock_limited, limited);
  EXPECT_NEAR(a.front, front, tol);
  EXPECT_NEAR(a.rear_mech, rear_mech, tol);
  EXPECT_NEAR(a.regen, regen, tol);
  EXPECT_NEAR(a.front + a.rear_mech + a.regen, a.z * g.weight, tol);
}

// (3.12) for z ≤ 0.1, (3.13) above it.
void expect_oa_or_ab(const BrakingGeometry& g, double z) {
  const BrakeAllocation a = allocate_braking({}, g, z * g.weight);
  const double G = g.weight, L = g.wheelbase;
  if (z <= 0.1) {
    expect_forces(a, g, 0.0, 0.0, z * G, BrakeSegment::OA, false);
  } else {
    const double front = 2.0 * (z - 0.1) * (g.lb + 0.2 * g.hg) * G / L;  // eq (3.13) as printed
    const double rear_mech = beta_valve_rear(g, front);
    expect_forces(a, g, front, rear_mech, z * G - front - rear_mech, BrakeSegment::AB, false);
  }
}

// (3.13) for z ≤ 0.2, (3.14) above it.
void expect_ab_or_bc(const BrakingGeometry& g, double z) {
  const BrakeAllocation a = allocate_braking({}, g, z * g.weight);
  if (z <= 0.2) {
    const double front = 2.0 * (z - 0.1) * (g.lb + 0.2 * g.hg) * g.weight / g.wheelbase;
    const double rear_mech = beta_valve_rear(g, front);
    expect_forces(a, g, front, rear_mech, z * g.weight - front - rear_mech, BrakeSegment::AB, false);
  } else {
    const double front = front_on_i_curve(g, z), rear_mech = beta_valve_rear(g, front);
    expect_forces(a, g, front, rear_mech, rear_on_i_curve(g, z) - rear_mech, BrakeSegment::BC, false);
  }
}

// (3.14) for z ≤ 0.8, (3.15) above it.
void expect_bc_or_after_c(const BrakingGeometry& g, double z) {
  const BrakeAllocation a = allocate_braking({}, g, z * g.weight);
  if (z <= 0.8) {
    const double front = front_on_i_curve(g, z), rear_mech = beta_valve_rear(g, front);
    expect_forces(a, g, front, rear_mech, rear_on_i_curve(g, z) - rear_mech, BrakeSegment::BC, false);
  } else {
    expect_forces(a, g, g.beta * z * g.weight, (1.0 - g.beta) * z * g.weight, 0.0, BrakeSegment::AfterC, false);
  }
}

TEST(RegenBrakingBoundaries, PointAEndsHpmOnlyBrakingAtZ01) {
  for (double mass : {7000.0, 10700.0}) {
    const BrakingGeometry g = preset_at(mass);
    for (const Probe& p : both_sides(0.1)) {
      SCOPED_TRACE(testing::Message() << mass << " kg, " << p.where << " A, z = " << p.z);
      expect_oa_or_ab(g, p.z);
    }
  }
}

TEST(RegenBrakingBoundaries, PointBJoinsLineABToTheICurveAtZ02) {
  for (double mass : {7000.0, 10700.0}) {
    const BrakingGeometry g = preset_at(mass);
    for (const Probe& p : both_sides(0.2)) {
      SCOPED_TRACE(testing::Message() << mass << " kg, " << p.where << " B, z = " << p.z);
      expect_ab_or_bc(g, p.z);
    }
  }
}

TEST(RegenBrakingBoundaries, PointCEndsRegenerationAtZ08) {
  // With the presets the β line meets the I curve just above C (z = 0.8005 at 7000 kg), so the
  // regenerative force there is only 12 N; a β valve with β = 0.65 meets it at z = 0.946 and leaves
  // kilonewtons of regeneration up to C, which must drop to zero right after it.
  BrakingParams valve;
  valve.load_points = {7000.0};
  valve.cg_to_front_axle = {2.50};
  valve.cg_height = {1.14};
  valve.front_brake_share = {0.65};
  const BrakingGeometry high_beta = braking_geometry(valve, 4.06, 7000.0);
  ASSERT_NEAR(high_beta.synchronous_adhesion(), (0.65 * 4.06 - 1.56) / 1.14, 1e-12);
  ASSERT_GT(allocate_braking({}, high_beta, 0.8 * high_beta.weight).regen, 1000.0);
  for (const BrakingGeometry& g : {preset_at(7000), high_beta}) {
    for (const Probe& p : both_sides(0.8)) {
      SCOPED_TRACE(testing::Message() << "β = " << g.beta << ", " << p.where << " C, z = " << p.z);
      expect_bc_or_after_c(g, p.z);
    }
  }
}

TEST(RegenBrakingBoundaries, CornerPointsOfFig33At7000kg) {
  // Hand values, G = 68 670 N, L = 4.06, L_a = 2.50, L_b = 1.56, H_g = 1.14 m, β = 0.609.
  const BrakingGeometry g = preset_at(7000);
  const double tol = 1e-6;
  // A: (F_bf, F_br) = (0, 0.1 G), all of it regenerative (Fig. 3.4 a: about 6860 N)
  BrakeAllocation a = allocate_braking({}, g, 0.1 * g.weight);
  EXPECT_EQ(a.front, 0.0);
  EXPECT_NEAR(a.rear_mech + a.regen, 6867.0, tol);
  // B: on the I curve at φ = 0.2, F_bf = 0.2 G (L_b + 0.2 H_g)/L, F_br = 0.2 G (L_a − 0.2 H_g)/L,
  // and on line BD (rear lock at φ_r = 0.2), so the three curves meet there
  a = allocate_braking({}, g, 0.2 * g.weight);
  EXPECT_NEAR(a.front, 6048.372413793, tol);
  EXPECT_NEAR(a.rear_mech + a.regen, 7685.627586207, tol);
  EXPECT_NEAR(a.rear_mech, 3883.273585867, tol);
  EXPECT_NEAR(a.regen, 3802.354000340, tol);
  EXPECT_NEAR(g.rear_lock_force(0.2, 0.2), 7685.627586207, tol);
  // C: on the I curve at φ = 0.8
  a = allocate_braking({}, g, 0.8 * g.weight);
  EXPECT_NEAR(a.front, 33448.717241379, tol);
  EXPECT_NEAR(a.rear_mech + a.regen, 21487.282758621, tol);
  EXPECT_NEAR(a.regen, 11.997961610, tol);
  // D: line BD at F_bf = 0, φ_r G L_a/(L + φ_r H_g)
  const BrakingCurves c = braking_curves({}, g, 11);
  EXPECT_EQ(c.lock_front.front(), 0.0);
  EXPECT_NEAR(c.lock_rear.front(), 8007.229477612, tol);
  EXPECT_NEAR(c.lock_front.back(), 6048.372413793, tol);  // BD ends at B
  EXPECT_NEAR(c.lock_rear.back(), 7685.627586207, tol);
}

TEST(RegenBrakingBoundaries, RearLockLineBDTakesOverFromOAOnTheUnladenTruck) {
  // 3300 kg: OA's rear force z G reaches the rear-lock force φ_r G (L_a − z H_g)/L at
  // z = φ_r L_a/(L + φ_r H_g) = 0.081043; beyond it the rear force stays on line BD.
  const BrakingGeometry g = preset_at(3300);
  const double G = g.weight, L = g.wheelbase;
  const double z_lock = 0.2 * g.la / (L + 0.2 * g.hg);
  EXPECT_NEAR(z_lock, 0.0810427, 1e-7);
  for (const Probe& p : both_sides(z_lock)) {
    SCOPED_TRACE(testing::Message() << p.where << " the rear-lock line, z = " << p.z);
    const BrakeAllocation a = allocate_braking({}, g, p.z * G);
    const double rear = 0.2 * G * (g.la - p.z * g.hg) / L;
    if (p.z * G <= rear) {
      expect_forces(a, g, 0.0, 0.0, p.z * G, BrakeSegment::OA, false);
    } else {
      const double front = p.z * G - rear, rear_mech = beta_valve_rear(g, front);
      expect_forces(a, g, front, rear_mech, rear - rear_mech, BrakeSegment::OA, true);
    }
  }
}

TEST(RegenBrakingBoundaries, RearLockLineAppliesUpToPhi02AndNotBeyond) {
  // 3300 kg: line AB lies above BD until they meet at B (z = 0.2), so just below B the rear force
  // is held on BD; just above B the rule follows the I curve, whose rear force exceeds BD's.
  const BrakingGeometry g = preset_at(3300);
  const double G = g.weight, L = g.wheelbase;
  for (const Probe& p : both_sides(0.2)) {
    SCOPED_TRACE(testing::Message() << p.where << " φ_r, z = " << p.z);
    const BrakeAllocation a = allocate_braking({}, g, p.z * G);
    if (p.z < 0.2) {
      const double rear = 0.2 * G * (g.la - p.z * g.hg) / L;
      const double ab_front = 2.0 * (p.z - 0.1) * (g.lb + 0.2 * g.hg) * G / L;
      ASSERT_GT(p.z * G - ab_front, rear);  // AB would lock the rear wheels at φ_r
      const double front = p.z * G - rear, rear_mech = beta_valve_rear(g, front);
      expect_forces(a, g, front, rear_mech, rear - rear_mech, BrakeSegment::AB, true);
    } else if (p.z == 0.2) {
      const double front = front_on_i_curve(g, 0.2), rear_mech = beta_valve_rear(g, front);
      EXPECT_NEAR(a.front, front, 1e-9 * G);
      EXPECT_NEAR(a.regen, rear_on_i_curve(g, 0.2) - rear_mech, 1e-9 * G);
    } else {
      const double front = front_on_i_curve(g, p.z), rear_mech = beta_valve_rear(g, front);
      EXPECT_GT(rear_on_i_curve(g, p.z), 0.2 * G * (g.la - p.z * g.hg) / L);
      expect_forces(a, g, front, rear_mech, rear_on_i_curve(g, p.z) - rear_mech, BrakeSegment::BC, false);
    }
  }
}

TEST(RegenBrakingBoundaries, BetaLineAboveTheICurveMakesBrakingAllMechanicalBeforeC) {
  // 3300 kg: β = 0.736 meets the I curve at z_s = (β L − L_b)/H_g = 0.7977 < 0.8. Below z_s the HPM
  // fills the rear up to the I curve; between z_s and C the β valve alone already exceeds it.
  const BrakingGeometry g = preset_at(3300);
  const double zs = (g.beta * g.wheelbase - g.lb) / g.hg;
  EXPECT_NEAR(zs, 0.7977, 1e-12);
  for (double z : {zs * (1.0 - kSide), 0.5 * (zs + 0.8)}) {  // z_s + 0.14 %, still before C
    SCOPED_TRACE(testing::Message() << "z = " << z);
    const BrakeAllocation a = allocate_braking({}, g, z * g.weight);
    const double front = front_on_i_curve(g, z), rear_mech = beta_valve_rear(g, front);
    if (z < zs) {
      ASSERT_GT(rear_on_i_curve(g, z) - rear_mech, 0.0);
      expect_forces(a, g, front, rear_mech, rear_on_i_curve(g, z) - rear_mech, BrakeSegment::BC, false);
    } else {
      expect_forces(a, g, g.beta * z * g.weight, (1.0 - g.beta) * z * g.weight, 0.0, BrakeSegment::BC, false);
    }
  }
}

TEST(RegenBrakingBoundaries, MidSegmentForcesFollowEq312To315) {
  for (double mass : {7000.0, 10700.0}) {
    const BrakingGeometry g = preset_at(mass);
    SCOPED_TRACE(testing::Message() << mass << " kg");
    for (double z : {0.03, 0.07}) expect_oa_or_ab(g, z);
    for (double z : {0.12, 0.15, 0.18}) expect_ab_or_bc(g, z);
    for (double z : {0.3, 0.5, 0.7, 0.85, 0.95}) expect_bc_or_after_c(g, z);
  }
}

TEST(RegenBrakingBoundaries, CurvesSampleTheICurveTheBetaLineAndLineBD) {
  const BrakingGeometry g = preset_at(7000);
  const BrakingCurves c = braking_curves({}, g, 21);
  const double tol = 1e-9 * g.weight;
  for (std::size_t i = 0; i < c.z.size(); ++i) {
    const double z = c.z[i];
    SCOPED_TRACE(testing::Message() << "z = " << z);
    EXPECT_NEAR(c.ideal_front[i], front_on_i_curve(g, z), tol);
    EXPECT_NEAR(c.ideal_rear[i], rear_on_i_curve(g, z), tol);
    EXPECT_NEAR(c.beta_front[i], g.beta * z * g.weight, tol);
    EXPECT_NEAR(c.beta_rear[i], (1.0 - g.beta) * z * g.weight, tol);
    // every point of BD is the rear-lock force at φ_r = 0.2 for its own intensity
    const double zl = (c.lock_front[i] + c.lock_rear[i]) / g.weight;
    EXPECT_NEAR(c.lock_rear[i], g.rear_lock_force(0.2, zl), tol);
    const BrakeAllocation a = allocate_braking({}, g, z * g.weight);
    EXPECT_NEAR(c.regen[i], a.regen, tol);
    EXPECT_NEAR(c.regen_ratio[i], z > 0 ? a.regen / (z * g.weight) : 1.0, 1e-12);
  }
}

// The plant's braking constraints (PlantOptions::braking) at 7000 kg, against hand values:
// G = 68 670 N, rear axle load G (2.50 − 1.14 z)/4.06; line BD at φ_r = 0.2.
TEST(BrakingConstraint, RegenLimitIsTheForceTheRuleShareOrTheRearLockLine) {
  const BrakingGeometry g = preset_at(7000);
  const RegenBrakingRule r;
  const auto limit = [&](BrakingConstraint c, double z) { return regen_force_limit(c, r, g, z * g.weight); };
  for (double z : {0.05, 0.15, 0.3}) {
    EXPECT_DOUBLE_EQ(limit(BrakingConstraint::kIdeal, z), z * g.weight);
    EXPECT_DOUBLE_EQ(limit(BrakingConstraint::kIBeta, z), allocate_braking(r, g, z * g.weight).regen);
  }
  EXPECT_NEAR(limit(BrakingConstraint::kIBeta, 0.15), 5334.68, 0.01);      // AB: F_b − F_bf − F_brm
  EXPECT_NEAR(limit(BrakingConstraint::kRearLock, 0.05), 3433.50, 0.01);   // below BD: all of F_b
  EXPECT_NEAR(limit(BrakingConstraint::kRearLock, 0.15), 7878.44, 0.01);   // on BD: 0.2 · F_zr(0.15)
  EXPECT_NEAR(limit(BrakingConstraint::kRearLock, 0.30), 10949.99, 0.01);  // above φ_r: the I curve's rear
  EXPECT_EQ(regen_force_limit(BrakingConstraint::kRearLock, r, g, -5.0), 0.0);
}

TEST(BrakingConstraint, NamesRoundTripAndAnUnknownOneIsNamed) {
  for (BrakingConstraint c : {BrakingConstraint::kIdeal, BrakingConstraint::kIBeta, BrakingConstraint::kRearLock})
    EXPECT_EQ(braking_constraint_from(to_string(c)), c);
  try {
    braking_constraint_from("abs");
    FAIL() << "accepted an unknown constraint";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "braking = abs must be one of ideal, ibeta, bd");
  }
}

}  // namespace
}  // namespace hhv
