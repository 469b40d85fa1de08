// Study files (design/study.hpp): sweep points enumerate the axes with the last one fastest, a
// from/to/points axis is evenly spaced, the fingerprint follows what changes results (not the
// thread count; the rule settings only when the rule runs), and bad values name file:line and key.
#include "design/study.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

using ::testing::HasSubstr;

const std::string kHead = "[study]\nvehicle = 'phhv'\ndata_dir = '" HHV_SOURCE_DIR
                          "/data'\n"
                          "[[case]]\ncycle = 'ece15'\nmass_kg = 7000\n";

Study sweep(const std::string& extra) { return parse_study(kHead + extra, "s.toml", "sweep"); }

std::string error_of(const std::string& text, const std::string& kind = "sweep") {
  try {
    (void)parse_study(text, "s.toml", kind);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Study, PointsEnumerateTheAxesWithTheLastFastest) {
  const Study s = sweep(
      "[[axis]]\nkey = 'hpa.pressure_min_MPa'\nvalues = [12, 17]\n"
      "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 70, 90]\n");
  ASSERT_EQ(s.num_points(), 6u);
  EXPECT_EQ(s.point(0), (std::vector<double>{12, 50}));
  EXPECT_EQ(s.point(2), (std::vector<double>{12, 90}));
  EXPECT_EQ(s.point(4), (std::vector<double>{17, 70}));
  EXPECT_EQ(s.design_keys(), (std::vector<std::string>{"hpa.pressure_min_MPa", "hpa.gas_volume_L"}));
  EXPECT_EQ(s.objective, ObjectiveKind::Dp);
  EXPECT_EQ(s.cases.at(0).label, "ece15_7000kg");
}

TEST(Study, FromToPointsAxisIsEvenlySpacedIncludingBothEnds) {
  const Study s = sweep("[[axis]]\nkey = 'hpa.pressure_min_MPa'\nfrom = 8\nto = 24\npoints = 9\n");
  EXPECT_EQ(s.axes.at(0).values, (std::vector<double>{8, 10, 12, 14, 16, 18, 20, 22, 24}));
}

TEST(Study, FingerprintFollowsWhatChangesResultsButNotThreads) {
  const std::string axis = "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 90]\n";
  const std::string base = sweep(axis).fingerprint();
  EXPECT_EQ(base.size(), 16u);
  EXPECT_EQ(parse_study("[study]\nthreads = 1\n" + kHead.substr(8) + axis, "s.toml", "sweep").fingerprint(), base);
  EXPECT_NE(sweep(axis + "[dp]\ngrid_pressure = 41\n").fingerprint(), base);
  EXPECT_NE(sweep("[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 80]\n").fingerprint(), base);
  // The rule's settings change nothing while only the DP runs, and change the study once the rule runs.
  EXPECT_EQ(sweep(axis + "[rule]\nschedule = 'economic'\n").fingerprint(), base);
  const std::string rule = "[study]\nobjective = 'rule'\n" + kHead.substr(8) + axis;
  const std::string rule_fp = parse_study(rule, "s.toml", "sweep").fingerprint();
  EXPECT_NE(rule_fp, base);
  EXPECT_NE(parse_study(rule + "[rule]\nschedule = 'economic'\n", "s.toml", "sweep").fingerprint(), rule_fp);
}

TEST(Study, RuleSectionIsReadInItsUnits) {
  const Study s = parse_study("[study]\nobjective = 'both'\n" + kHead.substr(8) +
                                  "[rule]\nschedule = 'dynamic'\nhysteresis_kmh = 5\npressure_reserve_MPa = 0.5\n"
                                  "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n",
                              "s.toml", "sweep");
  EXPECT_EQ(s.objective, ObjectiveKind::Both);
  EXPECT_EQ(s.rule.schedule, "dynamic");
  EXPECT_EQ(s.rule.hysteresis_kmh, 5.0);
  EXPECT_EQ(s.rule.pressure_reserve_MPa, 0.5);
}

TEST(Study, BadValuesNameTheLineAndTheKey) {
  const std::string axis = "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n";
  EXPECT_THAT(error_of(kHead + "[dp]\ngrid_displacement = 20\n" + axis),
              HasSubstr("s.toml:8: dp.grid_displacement = 20 must be odd"));
  EXPECT_THAT(error_of(kHead + "[rule]\nhysteresis_kmh = -1\n" + axis), HasSubstr("s.toml:8: rule.hysteresis_kmh"));
  EXPECT_THAT(error_of(kHead + "[rule]\nschedule = 'no_such.csv'\n" + axis),
              HasSubstr("s.toml:8: rule.schedule = 'no_such.csv': not dp, economic, dynamic or an existing CSV file"));
  EXPECT_THAT(error_of(kHead + "[[axis]]\nkey = 'vehicle.mass_kg'\nvalues = [5000]\n"),
              HasSubstr("sweep mass with [[case]] mass_kg"));
  EXPECT_THAT(error_of(kHead + axis + axis), HasSubstr("axis hpa.gas_volume_L is listed twice"));
  EXPECT_THAT(error_of(kHead + "[[variable]]\nkey = 'hpa.gas_volume_L'\nlower = 90\nupper = 50\n", "optimize"),
              HasSubstr("upper = 50 must be > lower = 90"));
  EXPECT_THAT(error_of(kHead + axis, "optimize"), HasSubstr("an optimization needs at least one [[variable]]"));
}

// A CSV shift schedule is read at load: a malformed one, or one for another gear count, stops the
// study before its first point and names rule.schedule; its contents are in the fingerprint.
TEST(Study, CsvScheduleIsCheckedAtLoadAndItsContentsFingerprinted) {
  test::TempDir dir;
  const std::string axis = "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n";
  const auto bad = dir.write("bad.csv", "pedal,up_1_2_kmh\n0,abc\n");
  EXPECT_THAT(error_of(kHead + "[rule]\nschedule = '" + bad.string() + "'\n" + axis),
              HasSubstr("s.toml:8: rule.schedule = '"));
  const auto two = dir.write("two.csv", "pedal,up_1_2_kmh,down_2_1_kmh\n0,20,15\n1,40,30\n");
  EXPECT_THAT(error_of(kHead + "[rule]\nschedule = '" + two.string() + "'\n" + axis),
              HasSubstr("schedules 2 gears, the vehicle has 6"));
  std::string six = "pedal";
  for (int g = 1; g < 6; ++g) six += ",up_" + std::to_string(g) + "_" + std::to_string(g + 1) + "_kmh";
  for (int g = 1; g < 6; ++g) six += ",down_" + std::to_string(g + 1) + "_" + std::to_string(g) + "_kmh";
  const std::string rows[2] = {"0,10,20,30,40,50,7,17,27,37,47\n", "1,20,30,40,50,60,15,25,35,45,55\n"};
  const auto csv = dir.write("six.csv", six + "\n" + rows[0] + rows[1]);
  const std::string text =
      "[study]\nobjective = 'rule'\n" + kHead.substr(8) + "[rule]\nschedule = '" + csv.string() + "'\n" + axis;
  const Study s = parse_study(text, "s.toml", "sweep");
  EXPECT_EQ(s.rule.schedule_gears, 6u);
  (void)dir.write("six.csv", six + "\n" + rows[0] + "1,20,30,40,50,61,15,25,35,45,55\n");  // one speed changed
  EXPECT_NE(parse_study(text, "s.toml", "sweep").fingerprint(), s.fingerprint());
}

// Every study shipped in data/studies/ loads (cycles from the reference data skip when it is absent).
TEST(Study, EveryShippedStudyLoads) {
  int loaded = 0, files = 0;
  for (const auto& e : std::filesystem::directory_iterator(HHV_SOURCE_DIR "/data/studies")) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    std::ifstream in(e.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string kind = text.find("[[variable]]") != std::string::npos ? "optimize" : "sweep";
    try {
      const Study s = load_study(e.path(), kind);
      EXPECT_FALSE(s.cases.empty()) << e.path();
      ++loaded;
    } catch (const InputError& err) {
      const std::string what = err.what();
      if (what.find("case.cycle") != std::string::npos && test::shared_data_dir().empty()) continue;
      ADD_FAILURE() << e.path() << ": " << what;
    }
  }
  EXPECT_GE(files, 7);
  if (!test::shared_data_dir().empty()) {
    EXPECT_EQ(loaded, files);
  }
}

}  // namespace
}  // namespace hhv::design
