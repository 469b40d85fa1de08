// Sweep thread split (design/sweep.hpp): points × DP threads fill the cores, never exceed them,
// and never leave a point thread idle for lack of points.
#include <gtest/gtest.h>

#include "design/sweep.hpp"

namespace hhv::design {
namespace {

TEST(SplitThreads, PointsTimesDpThreadsFillTheCores) {
  const struct {
    int cores;
    std::size_t points;
    int outer, inner;
  } cases[] = {{2, 6, 2, 1}, {2, 1, 1, 2}, {8, 3, 3, 2}, {1, 10, 1, 1}, {4, 1, 1, 4}, {16, 108, 16, 1}, {7, 2, 2, 3}};
  for (const auto& c : cases) {
    int outer = 0, inner = 0;
    split_threads(c.cores, c.points, outer, inner);
    EXPECT_EQ(outer, c.outer) << c.cores << " cores, " << c.points << " points";
    EXPECT_EQ(inner, c.inner) << c.cores << " cores, " << c.points << " points";
    EXPECT_LE(outer * inner, c.cores);
  }
}

}  // namespace
}  // namespace hhv::design
