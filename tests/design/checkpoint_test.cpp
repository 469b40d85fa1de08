// Sweep checkpoints (design/checkpoint.hpp): values come back bit for bit (NaN, −0, denormals,
// infinities), a line torn by a kill is ignored and cut off before the next append, the checkpoint
// of another study (fingerprint or widths) is refused, so is a point recorded twice with other
// results, and so is a second open of a checkpoint that is open (locked).
#include "design/checkpoint.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "core/error.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

using ::testing::HasSubstr;

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Checkpoint, ValuesRoundTripBitForBitAndATornLineIsDropped) {
  test::TempDir dir;
  const auto path = Checkpoint::path_for(dir.path() / "out.h5");
  EXPECT_EQ(path.filename(), "out.h5.checkpoint");
  const std::vector<double> odd{std::numeric_limits<double>::quiet_NaN(), -0.0, 4.9e-324,
                                std::numeric_limits<double>::infinity(),  0.1,  -1e300};
  {
    Checkpoint cp(path, "0123456789abcdef", 6, 2);
    cp.append({3, odd, {1.5, 2.5}});
    cp.append({0, {1, 2, 3, 4, 5, 6}, {0.25, 0.5}});
  }
  std::ofstream(path, std::ios::app) << "P 5 0x1p+0 0x1p";  // a write cut by SIGKILL
  auto got = Checkpoint::read(path, "0123456789abcdef", 6, 2);
  ASSERT_EQ(got.size(), 2u);
  ASSERT_EQ(got.count(3), 1u);
  for (std::size_t i = 0; i < odd.size(); ++i) EXPECT_TRUE(same_bits(got[3].row[i], odd[i])) << i;
  EXPECT_EQ(got[3].timing, (std::vector<double>{1.5, 2.5}));
  EXPECT_EQ(got[0].row, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  {
    Checkpoint cp(path, "0123456789abcdef", 6, 2);  // reopening cuts the torn line
    cp.append({5, {6, 5, 4, 3, 2, 1}, {0, 0}});
  }
  got = Checkpoint::read(path, "0123456789abcdef", 6, 2);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[5].row, (std::vector<double>{6, 5, 4, 3, 2, 1}));
  Checkpoint(path, "0123456789abcdef", 6, 2).remove();
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_TRUE(Checkpoint::read(path, "0123456789abcdef", 6, 2).empty());  // none: nothing finished
}

TEST(Checkpoint, ADirectoryWhereTheCheckpointGoesIsBadInputNotAnInternalError) {
  test::TempDir dir;
  const auto path = dir.path() / "s.h5.checkpoint";
  std::filesystem::create_directory(path);
  try {
    (void)Checkpoint::read(path, "0123456789abcdef", 4, 2);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("a directory, not a file where the sweep's checkpoint goes"));
  }
  EXPECT_TRUE(Checkpoint::read(dir.path() / "fresh.h5.checkpoint", "0123456789abcdef", 4, 2).empty());
}

TEST(Checkpoint, AnotherStudysCheckpointIsRefused) {
  test::TempDir dir;
  const auto path = dir.path() / "s.h5.checkpoint";
  { Checkpoint(path, "0123456789abcdef", 4, 2).append({0, {1, 2, 3, 4}, {0, 0}}); }
  const auto message = [&](const char* fp, std::size_t w, std::size_t tw) -> std::string {
    try {
      (void)Checkpoint::read(path, fp, w, tw);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_THAT(message("fedcba9876543210", 4, 2), HasSubstr("different study"));
  EXPECT_THAT(message("0123456789abcdef", 5, 2), HasSubstr(path.filename().string()));
  EXPECT_THAT(message("0123456789abcdef", 4, 3), HasSubstr(path.filename().string()));
  EXPECT_EQ(message("0123456789abcdef", 4, 2), "accepted");
}

// A row is a deterministic function of the study and the point, its timing is not: the same point
// twice with the same row counts once, with another row it is an error naming both lines.
TEST(Checkpoint, APointRecordedAgainWithOtherResultsIsAnErrorNamingBothLines) {
  const std::string head = "hhv-sweep-checkpoint 1 0123456789abcdef 2 1\n";
  const std::string p0 = "P 0 0x1p+0 0x1p+1 | 0x1p-1 ;\n", p1 = "P 1 0x1p+2 0x1p+3 | 0x1p-1 ;\n";
  const auto same = Checkpoint::parse(head + p0 + p1 + "P 0 0x1p+0 0x1p+1 | 0x1p+3 ;\n", "c", "0123456789abcdef", 2, 1);
  EXPECT_EQ(same.size(), 2u);
  try {
    (void)Checkpoint::parse(head + p0 + p1 + "P 0 0x1.8p+0 0x1p+1 | 0x1p-1 ;\n", "c", "0123456789abcdef", 2, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("c:4: point 0 is recorded again with other results than at line 2"));
  }
}

TEST(Checkpoint, ASecondCheckpointOnTheSameFileIsRefusedWhileTheFirstIsOpen) {
  test::TempDir dir;
  const auto path = dir.path() / "s.h5.checkpoint";
  auto first = std::make_unique<Checkpoint>(path, "0123456789abcdef", 2, 1);
  first->append({0, {1, 2}, {0}});
  try {
    Checkpoint second(path, "0123456789abcdef", 2, 1);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("another sweep of the same output is running"));
  }
  first.reset();  // closed: the lock is gone with it
  Checkpoint third(path, "0123456789abcdef", 2, 1);
  EXPECT_EQ(third.finished().size(), 1u);
}

}  // namespace
}  // namespace hhv::design
