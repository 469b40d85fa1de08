// The one axis of the tables and the DP's state grid (core/axis.hpp): evenly spaced points make a
// uniform axis (the DP's fast path) whoever builds it, and the tables' lookup and the DP's snapped
// one find the same point inside the axis.
#include "core/axis.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.hpp"

namespace hhv {
namespace {

using ::testing::HasSubstr;

TEST(Axis, EvenlySpacedPointsMakeAUniformAxis) {
  const Axis a("pressure_MPa", linspace(17.0, 40.0, 231));
  EXPECT_TRUE(a.is_uniform());
  EXPECT_DOUBLE_EQ(a.step(), 0.1);
  EXPECT_EQ(a.name(), "pressure_MPa");
  EXPECT_FALSE(Axis("x", {0.0, 1.0, 3.0}).is_uniform());
  const Axis u = Axis::uniform(17.0, 40.0, 231);
  EXPECT_TRUE(u.is_uniform());
  EXPECT_EQ(u.lo(), a.lo());
  EXPECT_EQ(u.hi(), a.hi());
}

TEST(Axis, TableAndSnappedLookupsFindTheSamePoint) {
  for (const Axis& a : {Axis("x", linspace(-1.0, 2.0, 31)), Axis("x", {-1.0, 0.0, 0.5, 2.0})}) {
    for (double x : {-1.0, -0.37, 0.0, 0.25, 1.99, 2.0}) {
      std::size_t i = 0, j = 0;
      double t = 0, f = 0;
      a.locate(x, Extrapolate::Error, "t", i, t);
      ASSERT_TRUE(a.locate_snapped(x, j, f)) << x;
      EXPECT_NEAR(a[i] + t * (a[i + 1] - a[i]), a[j] + f * (a[j + 1] - a[j]), 1e-12) << x;
    }
  }
}

TEST(Axis, BadPointsNameTheAxis) {
  try {
    (void)Axis("speed_rad_per_s", {0.0, 2.0, 1.0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("axis 'speed_rad_per_s' must be strictly increasing (point 2"));
  }
  EXPECT_THROW(Axis::uniform(1.0, 1.0, 5), InputError);
}

}  // namespace
}  // namespace hhv
