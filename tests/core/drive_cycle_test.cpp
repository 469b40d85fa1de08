#include "core/drive_cycle.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

double km(const DriveCycle& c) { return c.statistics().distance_m / 1000.0; }

std::string error_of(const std::string& csv) {
  try {
    DriveCycle::from_table(CsvTable::parse(csv, "c.csv"), "c");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DriveCycle, BuiltInCyclesHaveTheRegulationDurationsAndDistances) {
  const auto ece = ece15_cycle();
  const auto eudc = eudc_cycle();
  const auto nedc = nedc_cycle();
  EXPECT_DOUBLE_EQ(ece.duration_s(), 195.0);
  EXPECT_DOUBLE_EQ(eudc.duration_s(), 400.0);
  EXPECT_DOUBLE_EQ(nedc.duration_s(), 1180.0);
  EXPECT_EQ(nedc.samples(), 1181u);
  EXPECT_NEAR(km(ece), 0.9941, 0.9941 * 0.003);
  EXPECT_NEAR(km(eudc), 6.9549, 6.9549 * 0.003);
  EXPECT_NEAR(km(nedc), 10.931, 10.931 * 0.003);
  // The tables give these exactly: 3578.5 and 25037.5 km/h·s.
  EXPECT_NEAR(km(ece), 3578.5 / 3600.0, 1e-12);
  EXPECT_NEAR(km(eudc), 25037.5 / 3600.0, 1e-12);
  EXPECT_NEAR(km(nedc), (4 * 3578.5 + 25037.5) / 3600.0, 1e-11);
  EXPECT_DOUBLE_EQ(units::mps_to_kmh(nedc.statistics().max_speed_mps), 120.0);
}

TEST(DriveCycle, SegmentTablesAddUpToThePhaseDurations) {
  const auto total = [](const std::vector<CycleSegment>& s) {
    return std::accumulate(s.begin(), s.end(), 0, [](int a, const CycleSegment& x) { return a + x.duration_s; });
  };
  EXPECT_EQ(total(ece15_segments()), 195);
  EXPECT_EQ(total(eudc_segments()), 400);
  // R83: ECE-15 idles 60 s of 195 (30.8 %), EUDC 40 s of 400.
  EXPECT_NEAR(ece15_cycle().statistics().idle_share, 60.0 / 195.0, 1e-12);
  EXPECT_NEAR(eudc_cycle().statistics().idle_share, 0.1, 1e-12);
  EXPECT_NEAR(nedc_cycle().statistics().idle_share, (4 * 60.0 + 40.0) / 1180.0, 1e-12);
  EXPECT_EQ(ece15_cycle().statistics().stops, 3);
  EXPECT_EQ(nedc_cycle().statistics().stops, 13);
}

// The reference trace (ADVISOR, from DieselNet) is stored at 0.1 km/h resolution, so the exact
// regulation ramp differs from it by up to 0.05 km/h; it also carries one off-ramp sample at 129 s
// of every ECE-15 (23.4 km/h where the 0→50 km/h ramp gives 23.08).
TEST(DriveCycle, GeneratedNedcMatchesTheReferenceTraceSampleBySample) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/nedc.csv");
  const auto ref = DriveCycle::from_csv(test::shared_data_dir() / "drive_cycles" / "nedc.csv");
  const auto nedc = nedc_cycle();
  ASSERT_EQ(ref.samples(), nedc.samples());
  int off_ramp = 0;
  for (std::size_t k = 0; k < nedc.samples(); ++k) {
    ASSERT_DOUBLE_EQ(ref.time_s()[k], nedc.time_s()[k]);
    const double diff_kmh = units::mps_to_kmh(std::abs(ref.speed_mps()[k] - nedc.speed_mps()[k]));
    if (k % 195 == 129 && k < 4 * 195) {
      EXPECT_NEAR(diff_kmh, 0.323, 0.001) << "t = " << k;
      ++off_ramp;
    } else {
      EXPECT_LE(diff_kmh, 0.05 + 1e-9) << "t = " << k;
    }
  }
  EXPECT_EQ(off_ramp, 4);
  EXPECT_NEAR(km(nedc), km(ref), 1e-4 * km(ref));
}

TEST(DriveCycle, UddsFromReferenceDataIs1369SecondsAnd11_99Km) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/udds.csv");
  const auto udds = load_drive_cycle("udds");
  EXPECT_EQ(udds.name(), "udds");
  EXPECT_DOUBLE_EQ(udds.duration_s(), 1369.0);
  EXPECT_NEAR(km(udds), 11.99, 11.99 * 0.005);
}

TEST(DriveCycle, ReferenceCyclesMatchTheirPublishedStatistics) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/cycle_statistics.csv");
  const auto dir = test::shared_data_dir() / "drive_cycles";
  const auto table = CsvTable::read(dir / "cycle_statistics.csv");
  const auto col = [&](const char* name) { return table.column_index(name); };
  ASSERT_GE(table.rows(), 10u);
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::string file = table.text(r, col("file"));
    SCOPED_TRACE(file);
    const auto value = [&](const char* name) { return std::stod(table.text(r, col(name))); };
    const auto s = DriveCycle::from_csv(dir / file).statistics();
    EXPECT_DOUBLE_EQ(s.duration_s, value("duration_s"));
    EXPECT_EQ(static_cast<double>(s.samples), value("n_samples"));
    EXPECT_NEAR(s.distance_m / 1000.0, value("distance_km"), 6e-5);
    EXPECT_NEAR(units::mps_to_kmh(s.max_speed_mps), value("max_kmh"), 6e-4);
    EXPECT_NEAR(units::mps_to_kmh(s.mean_speed_mps), value("mean_kmh"), 6e-3);
    EXPECT_NEAR(units::mps_to_kmh(s.mean_moving_speed_mps), value("mean_moving_kmh"), 6e-3);
    EXPECT_NEAR(s.idle_share, value("idle_frac_time"), 6e-4);
    EXPECT_NEAR(s.max_accel_mps2, value("max_acc_ms2"), 6e-4);
    EXPECT_NEAR(s.max_decel_mps2, value("max_dec_ms2"), 6e-4);
    if (!table.text(r, col("ref_distance_km")).empty()) {
      const double ref = value("ref_distance_km");
      EXPECT_NEAR(s.distance_m / 1000.0, ref, 0.005 * ref);
    }
  }
}

TEST(DriveCycle, ResamplingOnARefinedGridPreservesDistanceExactly) {
  const auto nedc = nedc_cycle();
  for (double step : {0.5, 0.25, 0.1}) {
    const auto fine = nedc.resampled(step);
    EXPECT_NEAR(km(fine), km(nedc), 1e-9) << step;
    EXPECT_DOUBLE_EQ(fine.duration_s(), 1180.0);
    EXPECT_EQ(fine.samples(), static_cast<std::size_t>(std::lround(1180.0 / step)) + 1);
    EXPECT_DOUBLE_EQ(fine.statistics().max_speed_mps, nedc.statistics().max_speed_mps);
  }
  // Coarser: the ramps' corners are cut, but the distance stays within 0.5 %.
  const auto coarse = nedc.resampled(2.0);
  EXPECT_EQ(coarse.samples(), 591u);
  EXPECT_NEAR(km(coarse), km(nedc), 0.005 * km(nedc));
  EXPECT_NE(km(coarse), km(nedc));
}

TEST(DriveCycle, ResamplingDropsATailShorterThanOneStep) {
  const DriveCycle c("c", {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}, {0.0, 1.0, 2.0, 3.0, 4.0, 5.0});
  const auto r = c.resampled(2.0);
  EXPECT_EQ(r.time_s(), (std::vector<double>{0.0, 2.0, 4.0}));
  EXPECT_EQ(r.speed_mps(), (std::vector<double>{0.0, 2.0, 4.0}));
  const auto half = c.resampled(0.5);
  EXPECT_DOUBLE_EQ(half.speed_mps()[3], 1.5);
  for (double bad : {0.0, -1.0, 6.0, std::nan("")}) {
    EXPECT_THROW(c.resampled(bad), InputError) << bad;
  }
}

TEST(DriveCycle, StepsGiveMeanSpeedAndSlopeWhoseSumIsTheDistance) {
  const DriveCycle c("c", {0.0, 2.0, 3.0, 7.0}, {0.0, 4.0, 4.0, 0.0});
  const auto steps = c.steps();
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_DOUBLE_EQ(steps[0].dt_s, 2.0);
  EXPECT_DOUBLE_EQ(steps[0].mean_speed_mps, 2.0);
  EXPECT_DOUBLE_EQ(steps[0].accel_mps2, 2.0);
  EXPECT_DOUBLE_EQ(steps[2].t_s, 3.0);
  EXPECT_DOUBLE_EQ(steps[2].accel_mps2, -1.0);
  EXPECT_EQ(c.acceleration_mps2(), (std::vector<double>{2.0, 0.0, -1.0}));
  double distance = 0.0;
  for (const auto& s : steps) distance += s.mean_speed_mps * s.dt_s;
  EXPECT_DOUBLE_EQ(distance, 4.0 + 4.0 + 8.0);
  EXPECT_DOUBLE_EQ(c.statistics().distance_m, 16.0);
  EXPECT_DOUBLE_EQ(c.speed_at(2.5), 4.0);
  EXPECT_DOUBLE_EQ(c.speed_at(5.0), 2.0);
  EXPECT_DOUBLE_EQ(c.speed_at(7.0), 0.0);
  EXPECT_THROW(c.speed_at(7.5), InputError);
}

TEST(DriveCycle, StatisticsCountStopsIdleTimeAndMovingSpeed) {
  // idle 0–2, move 2–6, stand 6–8, move 8–10: one stop (standing at the start is not a stop).
  const DriveCycle c("c", {0, 1, 2, 4, 6, 7, 8, 10}, {0, 0, 0, 10, 0, 0, 0, 5});
  const auto s = c.statistics();
  EXPECT_EQ(s.stops, 1);
  EXPECT_DOUBLE_EQ(s.idle_share, 4.0 / 10.0);
  EXPECT_DOUBLE_EQ(s.distance_m, 20.0 + 5.0);
  EXPECT_DOUBLE_EQ(s.mean_speed_mps, 2.5);
  EXPECT_DOUBLE_EQ(s.mean_moving_speed_mps, 25.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.max_accel_mps2, 5.0);
  EXPECT_DOUBLE_EQ(s.max_decel_mps2, -5.0);
  EXPECT_DOUBLE_EQ(s.max_speed_mps, 10.0);
}

TEST(DriveCycle, ReadsSpeedInKmhOrMps) {
  const auto kmh = DriveCycle::from_table(CsvTable::parse("time_s,speed_kmh\n0,0\n1,36\n", "a.csv"), "a");
  const auto mps = DriveCycle::from_table(CsvTable::parse("time_s,speed_mps,grade\n0,0,0\n1,10,0\n", "b.csv"), "b");
  EXPECT_DOUBLE_EQ(kmh.speed_mps()[1], 10.0);
  EXPECT_DOUBLE_EQ(mps.speed_mps()[1], 10.0);
}

TEST(DriveCycle, RejectsDuplicatedTimeNamingTheLine) {
  const auto msg = error_of("time_s,speed_kmh\n0,0\n1,5\n1,6\n");
  EXPECT_THAT(msg, HasSubstr("c.csv:4:"));
  EXPECT_THAT(msg, HasSubstr("duplicates the previous sample"));
}

TEST(DriveCycle, RejectsNonMonotonicTimeNamingTheLine) {
  const auto msg = error_of("time_s,speed_kmh\n0,0\n# comment\n2,5\n1,6\n");
  EXPECT_THAT(msg, HasSubstr("c.csv:5:"));
  EXPECT_THAT(msg, HasSubstr("strictly increasing"));
}

TEST(DriveCycle, RejectsNegativeAndAbsurdSpeedsInTheFileUnits) {
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n1,-3\n"), HasSubstr("c.csv:3: speed_kmh = -3 is negative"));
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n1,250\n"),
              HasSubstr("c.csv:3: speed_kmh = 250 is above the plausible limit of 200 km/h"));
  EXPECT_THAT(error_of("time_s,speed_mps\n0,0\n1,70\n"), HasSubstr("c.csv:3: speed_mps = 70 is above"));
  EXPECT_EQ(error_of("time_s,speed_kmh\n0,0\n1,200\n"), "(no error)");
}

TEST(DriveCycle, RejectsNonFiniteAndNonNumericFields) {
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n1,nan\n"), HasSubstr("c.csv:3: column 'speed_kmh'"));
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\ninf,1\n"), HasSubstr("c.csv:3: column 'time_s'"));
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n1,fast\n"), HasSubstr("c.csv:3: column 'speed_kmh': 'fast'"));
  EXPECT_THROW(DriveCycle("v", {0.0, std::nan("")}, {0.0, 1.0}), InputError);
  EXPECT_THROW(DriveCycle("v", {0.0, 1.0}, {0.0, INFINITY}), InputError);
}

TEST(DriveCycle, RejectsTooFewSamplesAndAbsurdSteps) {
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n"), HasSubstr("c.csv:2: 1 sample(s); a driving cycle needs at least 2"));
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n3600,0\n"), HasSubstr("c.csv:3: time step 3600 s is longer than 600 s"));
  EXPECT_THAT(error_of("time_s,speed_kmh\n0,0\n0.0001,0\n"), HasSubstr("c.csv:3: time step 0.0001 s is shorter"));
  std::string days = "time_s,speed_kmh\n";
  for (int k = 0; k <= 300; ++k) days += std::to_string(k * 600) + ",0\n";  // 50 h
  EXPECT_THAT(error_of(days), HasSubstr("c.csv:302: duration 180000 s is longer than the limit of 172800 s"));
}

TEST(DriveCycle, RejectsMissingOrAmbiguousColumns) {
  EXPECT_THAT(error_of("t,v\n0,0\n1,1\n"),
              HasSubstr("c.csv:1: a cycle needs columns time_s and speed_kmh or speed_mps (have t, v)"));
  EXPECT_THAT(error_of("time_s,speed_kmh,speed_mps\n0,0,0\n1,1,1\n"), HasSubstr("both speed_kmh and speed_mps"));
}

TEST(DriveCycle, LoadsBuiltInsByNameIgnoringCase) {
  EXPECT_EQ(load_drive_cycle("NEDC").name(), "nedc");
  EXPECT_EQ(load_drive_cycle("ece15").samples(), 196u);
  EXPECT_EQ(load_drive_cycle("eudc").samples(), 401u);
  EXPECT_EQ(builtin_cycle_names(), (std::vector<std::string>{"nedc", "ece15", "eudc"}));
}

}  // namespace
}  // namespace hhv
