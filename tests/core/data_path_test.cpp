#include "core/data_path.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>

#include "core/csv.hpp"
#include "core/drive_cycle.hpp"
#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Sets HHV_DATA_PATH for one test and restores it afterwards.
class ScopedDataPath {
 public:
  explicit ScopedDataPath(const std::string& value) {
    if (const char* old = std::getenv("HHV_DATA_PATH")) old_ = old, had_ = true;
    ::setenv("HHV_DATA_PATH", value.c_str(), 1);
  }
  ~ScopedDataPath() { had_ ? ::setenv("HHV_DATA_PATH", old_.c_str(), 1) : ::unsetenv("HHV_DATA_PATH"); }

 private:
  std::string old_;
  bool had_ = false;
};

DataLookup cycles(const fs::path& data_dir = {}) {
  DataLookup l;
  l.kind = "cycle";
  l.subfolders = {"cycles", "drive_cycles"};
  l.data_dir = data_dir;
  l.builtin_names = {"nedc"};
  return l;
}

const char* kTwoSamples = "time_s,speed_kmh\n0,0\n1,1\n";

TEST(DataPath, NamesWithSlashOrExtensionAreFilePaths) {
  EXPECT_TRUE(looks_like_path("a/b"));
  EXPECT_TRUE(looks_like_path("udds.csv"));
  EXPECT_FALSE(looks_like_path("udds"));
  EXPECT_EQ(find_data_file("./nowhere/x", cycles()), fs::path("./nowhere/x"));
}

TEST(DataPath, ExplicitDirectoryComesBeforeTheEnvironmentAndSubfoldersAreSearched) {
  test::TempDir a, b;
  a.write("mine.csv", kTwoSamples);
  fs::create_directories(b.path() / "cycles");
  b.write("cycles/mine.csv", kTwoSamples);
  b.write("cycles/only_env.csv", kTwoSamples);
  ScopedDataPath env("::" + b.path().string() + ":");  // empty entries are skipped
  EXPECT_EQ(find_data_file("mine", cycles(a.path())), a.path() / "mine.csv");
  EXPECT_EQ(find_data_file("mine", cycles()), b.path() / "cycles" / "mine.csv");
  EXPECT_EQ(find_data_file("only_env", cycles(a.path())), b.path() / "cycles" / "only_env.csv");
  const auto dirs = data_search_dirs(cycles(a.path()));
  ASSERT_GE(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], a.path());
  EXPECT_EQ(dirs[1], b.path());
  EXPECT_EQ(dirs[2], b.path() / "cycles");
  EXPECT_EQ(load_drive_cycle("only_env").name(), "only_env");
}

TEST(DataPath, AnExplicitDirectoryThatDoesNotExistIsAnErrorNotAFallBack) {
  try {
    (void)find_data_file("udds", cycles("/nonexistent/hhv-data"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "data_dir = /nonexistent/hhv-data: no such directory");
  }
}

TEST(DataPath, AnInputThatIsNotARegularFileIsNamedForWhatItIs) {
  test::TempDir dir;
  const fs::path fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const fs::path loop = dir.path() / "loop";
  fs::create_symlink(loop, loop);
  EXPECT_EQ(not_a_regular_file(dir.path()), "a directory, not a file");
  EXPECT_EQ(not_a_regular_file(fifo), "a FIFO, not a file");
  EXPECT_EQ(not_a_regular_file("/dev/null"), "a device, not a file");
  EXPECT_EQ(not_a_regular_file(loop), "a symbolic-link loop");
  EXPECT_EQ(not_a_regular_file(dir.path() / "missing.csv"), "no such file");
  EXPECT_EQ(not_a_regular_file(dir.write("c.csv", "time_s,speed_kmh\n0,0\n")), "");
  try {
    (void)CsvTable::read(dir.path());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.path().string() + ": a directory, not a file");
  }
}

TEST(DataPath, FindsReferenceCyclesBesideTheProject) {
  HHV_REQUIRE_SHARED_DATA("drive_cycles/wltc_class3b.csv");
  ScopedDataPath env("");
  EXPECT_EQ(fs::weakly_canonical(find_data_file("wltc_class3b", cycles())),
            test::shared_data_dir() / "drive_cycles" / "wltc_class3b.csv");
}

TEST(DataPath, UnknownNameListsSearchedPlacesAndAvailableNames) {
  test::TempDir a;
  a.write("alpha.csv", kTwoSamples);
  a.write("notes.txt", "x");
  try {
    find_data_file("nosuch", cycles(a.path()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, HasSubstr("unknown cycle 'nosuch': no nosuch.csv in " + a.path().string()));
    EXPECT_THAT(msg, HasSubstr("available: "));
    EXPECT_THAT(msg, HasSubstr("alpha"));
    EXPECT_THAT(msg, HasSubstr("nedc"));
    EXPECT_THAT(msg, ::testing::Not(HasSubstr("notes")));
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
}

TEST(DataPath, ListableFilterHidesNonCycleTablesFromTheList) {
  test::TempDir a;
  a.write("alpha.csv", kTwoSamples);
  a.write("stats.csv", "cycle,distance_km\nx,1\n");
  auto lookup = cycles(a.path());
  lookup.listable = [](const fs::path& p) { return p.stem() != "stats"; };
  const auto names = available_data_names(lookup);
  EXPECT_NE(std::find(names.begin(), names.end(), "alpha"), names.end());
  EXPECT_EQ(std::find(names.begin(), names.end(), "stats"), names.end());
  EXPECT_EQ(find_data_file("stats", lookup), a.path() / "stats.csv");  // still found by name
}

TEST(DataPath, NamesThatAreNotPlainFileNamesAreNeverLookedUp) {
  test::TempDir a;
  a.write("x.csv", kTwoSamples);
  EXPECT_THROW(find_data_file("..", cycles(a.path())), InputError);
  try {
    find_data_file("x\nforged line", cycles(a.path()));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace hhv
