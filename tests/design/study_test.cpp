// Study files (design/study.hpp): sweep points enumerate the axes with the last one fastest, a
// from/to/points axis is evenly spaced, the resolved study (to_toml) reads back to itself, the
// fingerprint follows every key of it that can change results (not the name or the thread count;
// the rule settings only when the rule runs), and bad values name file:line and key.
#include "design/study.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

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

// A study with every key set to a value of its own (not the default), as a sweep and as an
// optimization (a study has axes or variables, not both).
const std::string kEveryKey =
    "[study]\nname = 'every key'\nvehicle = 'phhv'\nset = ['vehicle.rolling_resistance=0.008']\n"
    "data_dir = '" HHV_SOURCE_DIR
    "/data'\nobjective = 'both'\nthreads = 2\n"
    "[dp]\ngrid_pressure = 41\ngrid_displacement = 11\nfinal_tolerance_MPa = 0.5\np0_MPa = 30\ncap_demand = true\n"
    "[rule]\nschedule = 'economic'\nhysteresis_kmh = 5\npressure_reserve_MPa = 0.5\n"
    "[constraints]\nbraking_intensity = 0.4\nbraking_speed_kmh = 25\ngas_volume_max_L = 120\n"
    "accumulator_mass_max_kg = 300\n"
    "[optimize]\nmethod = 'ipopt'\nalgorithm = 'LN_BOBYQA'\nmax_evaluations = 30\nxtol_rel = 0.01\npenalty = 50\n"
    "surrogate_rounds = 4\ntrust_radius = 0.3\nfront_gas_volume_max_L = [60, 80]\n"
    "[[case]]\ncycle = 'ece15'\nmass_kg = 7000\nweight = 2\n";
const std::string kEveryKeySweep = kEveryKey + "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 90]\n";
const std::string kEveryKeyOptimize =
    kEveryKey + "[[variable]]\nkey = 'hpa.gas_volume_L'\nlower = 50\nupper = 90\nstart = 70\n";

// Another valid value for a leaf of a study document (key: its path without array indices);
// false when this test knows none.
bool change(toml::node& n, const std::string& key) {
  static const std::map<std::string, std::string> texts = {
      {"study.name", "renamed"},
      {"study.vehicle", HHV_SOURCE_DIR "/data/vehicles/phhv.toml"},
      {"study.data_dir", HHV_SOURCE_DIR "/data/."},
      {"study.objective", "rule"},
      {"rule.schedule", "dynamic"},
      {"optimize.method", "nlopt"},
      {"optimize.algorithm", "LN_SBPLX"},
      {"case.cycle", "nedc"},
      {"axis.key", "lpa.gas_volume_L"},
      {"variable.key", "lpa.gas_volume_L"},
  };
  if (auto* i = n.as_integer()) {
    i->get() += 2;  // keeps dp.grid_displacement odd
  } else if (auto* d = n.as_floating_point()) {
    d->get() *= 0.9;
  } else if (auto* b = n.as_boolean()) {
    b->get() = !b->get();
  } else if (auto* t = n.as_string()) {
    if (!texts.count(key)) return false;
    t->get() = texts.at(key);
  } else if (auto* a = n.as_array()) {
    if (key == "study.set") {
      *a = toml::array{"vehicle.rolling_resistance=0.009"};
      return true;
    }
    for (auto& e : *a)
      if (!change(e, key)) return false;
  } else {
    return false;
  }
  return true;
}

// Paths of every leaf of a document ("case[0].cycle") with their keys ("case.cycle").
void collect_leaves(const toml::table& t, const std::string& prefix, const std::string& key_prefix,
                    std::vector<std::pair<std::string, std::string>>& out) {
  for (const auto& [k, n] : t) {
    const std::string path = prefix + std::string(k.str()), key = key_prefix + std::string(k.str());
    if (const auto* sub = n.as_table()) {
      collect_leaves(*sub, path + ".", key + ".", out);
    } else if (const auto* arr = n.as_array(); arr && arr->is_array_of_tables()) {
      for (std::size_t i = 0; i < arr->size(); ++i)
        collect_leaves(*arr->get(i)->as_table(), path + "[" + std::to_string(i) + "].", key + ".", out);
    } else {
      out.emplace_back(path, key);
    }
  }
}

// to_toml writes every key: it reads back to the same study, fingerprint included.
TEST(Study, ResolvedTomlReadsBackToTheSameStudy) {
  for (const auto& [text, kind] : {std::pair{kEveryKeySweep, "sweep"}, std::pair{kEveryKeyOptimize, "optimize"}}) {
    const Study s = parse_study(text, "s.toml", kind);
    const Study back = parse_study(to_toml(s), "resolved.toml", kind);
    EXPECT_EQ(to_toml(back), to_toml(s));
    EXPECT_EQ(back.fingerprint(), s.fingerprint());
  }
  // Defaults are written out (but a limit of none), an axis given as from/to/points as its values.
  const Study s = sweep("[[axis]]\nkey = 'hpa.gas_volume_L'\nfrom = 50\nto = 90\npoints = 3\n");
  EXPECT_THAT(to_toml(s), HasSubstr("[dp]\ngrid_pressure = 231\n"));
  EXPECT_THAT(to_toml(s), Not(HasSubstr("gas_volume_max_L")));
  EXPECT_THAT(to_toml(s), HasSubstr("[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 70, 90]\n"));
  EXPECT_EQ(to_toml(parse_study(to_toml(s), "resolved.toml", "sweep")), to_toml(s));
  EXPECT_EQ(s.fingerprint(), sweep("[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50, 70, 90]\n").fingerprint());
}

// Each key of the resolved study changed in turn changes the fingerprint, but the name and the
// thread count (a sweep resumes under another name or core count). A key this test cannot change
// fails it: give it a value in change().
TEST(Study, EveryKeyButNameAndThreadsChangesTheFingerprint) {
  int changed = 0;
  for (const auto& [text, kind] : {std::pair{kEveryKeySweep, "sweep"}, std::pair{kEveryKeyOptimize, "optimize"}}) {
    const Study s = parse_study(text, "s.toml", kind);
    const std::string resolved = to_toml(s), base = s.fingerprint();
    std::vector<std::pair<std::string, std::string>> leaves;
    collect_leaves(toml::parse(resolved), "", "", leaves);
    for (const auto& [path, key] : leaves) {
      toml::table doc = toml::parse(resolved);
      ASSERT_TRUE(change(*doc.at_path(path).node(), key)) << "no other value for " << key;
      std::ostringstream changed_text;
      changed_text << doc;
      const std::string fp = parse_study(changed_text.str(), "changed.toml", kind).fingerprint();
      if (key == "study.name" || key == "study.threads")
        EXPECT_EQ(fp, base) << path;
      else
        EXPECT_NE(fp, base) << path;
      ++changed;
    }
  }
  EXPECT_GE(changed, 2 * 30);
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
  EXPECT_THAT(error_of("[study]\nset = ['hpa.gas_volume_L=60', 1]\n" + kHead.substr(8) + axis),
              HasSubstr("s.toml:2: study.set[1] must be a string, got an integer"));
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

// Issue 19, item 6: what the study reads counts by its content, not its name. A cycle file scaled
// under the same name is another study; the same content is the same.
TEST(Study, TheContentOfACycleFileIsFingerprintedNotItsName) {
  test::TempDir dir;
  const std::string axis = "[[axis]]\nkey = 'hpa.gas_volume_L'\nvalues = [50]\n";
  const auto cycle = dir.write("c.csv", "time_s,speed_kmh\n0,0\n10,30\n20,30\n30,0\n");
  const std::string text = "[study]\nvehicle = 'phhv'\n[[case]]\ncycle = '" + cycle.string() +
                           "'\nmass_kg = 7000\n" + axis;
  const std::string before = parse_study(text, "s.toml", "sweep").fingerprint();
  EXPECT_EQ(parse_study(text, "s.toml", "sweep").fingerprint(), before);
  (void)dir.write("c.csv", "time_s,speed_kmh\n0,0\n10,21\n20,21\n30,0\n");  // speeds scaled by 0.7
  EXPECT_NE(parse_study(text, "s.toml", "sweep").fingerprint(), before);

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
