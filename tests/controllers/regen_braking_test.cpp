// Regenerative braking (thesis §3.3.2): the axle loads and I curve of core/braking.hpp, eq
// (3.8)–(3.11), and the piecewise rule of controllers/regen_braking.hpp, eq (3.12)–(3.15), against
// hand calculations with the preset's geometry at 7000 kg (L = 4.06, L_a = 2.50, L_b = 1.56,
// H_g = 1.14 m, β = 0.609, G = 7000 · 9.81 = 68 670 N).
#include <gtest/gtest.h>

#include <cmath>

#include "controllers/regen_braking.hpp"
#include "core/braking.hpp"
#include "core/vehicle_config.hpp"

namespace hhv::ctl {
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

TEST(RegenBraking, ContinuousAtABAndCAndNeverAboveTheRearLockLineBelowPhi02) {
  const BrakingGeometry g = preset_at(7000);
  const RegenBrakingRule r;
  for (double zk : {r.z_hpm_only, r.z_blend_end, r.z_regen_max}) {
    const BrakeAllocation lo = allocate_braking(r, g, (zk - 1e-9) * g.weight);
    const BrakeAllocation hi = allocate_braking(r, g, (zk + 1e-9) * g.weight);
    EXPECT_NEAR(lo.regen, hi.regen, 15.0) << zk;  // C: β line meets the I curve at 0.8005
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

}  // namespace
}  // namespace hhv::ctl
