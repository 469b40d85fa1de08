#include "core/result_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <hdf5.h>

#include <sys/stat.h>

#include <fstream>

#include "core/error.hpp"
#include "core/version.hpp"
#include "tests/support/test_support.hpp"

namespace hhv {
namespace {

std::string read_string_attribute(hid_t object, const char* name) {
  const hid_t attr = H5Aopen(object, name, H5P_DEFAULT);
  if (attr < 0) return "(missing)";
  const hid_t type = H5Aget_type(attr);
  std::string value(H5Tget_size(type), '\0');
  H5Aread(attr, type, value.data());
  H5Tclose(type);
  H5Aclose(attr);
  return value.substr(0, value.find('\0'));
}

TEST(ResultFile, CommittedFileHoldsMetadataSeriesAndSummaryWithUnits) {
  test::TempDir dir;
  const auto path = dir.path() / "run.h5";
  {
    ResultFile file(path, "hhv test --flag", "[vehicle]\nmass_kg = 7000\n");
    const std::vector<double> speed{0.0, 1.5, 3.0};
    file.write_series("speed_kmh", speed, "km/h");
    Summary summary("test");
    summary.add("fuel_g", 563.2, "g").add("steps", 3).add("mode_share", NamedValues{{"hpm_only", 0.25}}, "1");
    file.write_summary(summary);
    EXPECT_FALSE(std::filesystem::exists(path)) << "final name must appear only on commit";
    file.commit();
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(read_string_attribute(f, "command_line"), "hhv test --flag");
  EXPECT_EQ(read_string_attribute(f, "config_toml"), "[vehicle]\nmass_kg = 7000\n");
  EXPECT_EQ(read_string_attribute(f, "tool_version"), HHV_VERSION);
  EXPECT_EQ(read_string_attribute(f, "git_commit"), git_commit());
  EXPECT_THAT(git_commit(), ::testing::MatchesRegex("unknown|[0-9a-f]{12}(-dirty)?"));
  EXPECT_THAT(read_string_attribute(f, "utc_time"), ::testing::MatchesRegex("[0-9]{4}-[0-9]{2}-[0-9]{2}T.*Z"));

  const hid_t set = H5Dopen2(f, "/series/speed_kmh", H5P_DEFAULT);
  ASSERT_GE(set, 0);
  double values[3] = {};
  H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values);
  EXPECT_EQ(values[1], 1.5);
  EXPECT_EQ(read_string_attribute(set, "units"), "km/h");
  H5Dclose(set);

  const hid_t summary = H5Gopen2(f, "/summary", H5P_DEFAULT);
  double fuel = 0;
  const hid_t attr = H5Aopen(summary, "fuel_g", H5P_DEFAULT);
  H5Aread(attr, H5T_NATIVE_DOUBLE, &fuel);
  H5Aclose(attr);
  EXPECT_EQ(fuel, 563.2);
  EXPECT_EQ(read_string_attribute(summary, "fuel_g.units"), "g");
  H5Gclose(summary);
  EXPECT_GT(H5Lexists(f, "/summary/mode_share", H5P_DEFAULT), 0);
  H5Fclose(f);
}

TEST(ResultFile, UncommittedFileLeavesNothingAndKeepsAnEarlierResult) {
  test::TempDir dir;
  const auto path = dir.write("run.h5", "earlier result");
  {
    ResultFile file(path, "cmd", "");
    file.write_series("x", std::vector<double>{1.0}, "1");
    // destroyed without commit(), as when the computation throws
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1) << "temporary left behind";
  std::ifstream in(path);
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "earlier result");
}

TEST(ResultFile, OutputInMissingDirectoryIsAnInputError) {
  test::TempDir dir;
  try {
    check_output_path(dir.path() / "nope" / "out.h5");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("does not exist"));
  }
  EXPECT_THROW(check_output_path(dir.path()), InputError);
}

TEST(ResultFile, AnOutputThatIsADeviceOrAFifoIsRefusedAndLeftAlone) {
  // Renaming the result onto /dev/null would replace the device node (as root).
  EXPECT_THROW(check_output_path("/dev/null"), InputError);
  test::TempDir dir;
  const auto fifo = dir.path() / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_THROW(ResultFile(fifo, "test", ""), InputError);
  EXPECT_TRUE(std::filesystem::is_fifo(fifo));
}

}  // namespace
}  // namespace hhv
