#include "core/table.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace hhv {
namespace {

using ::testing::HasSubstr;

TEST(Table, BilinearInterpolationReproducesABilinearFunctionExactly) {
  // f(x, y) = 1 + 2x + 3y + 4xy is bilinear, so interpolation on any grid is exact.
  const Axis x("x", {0.0, 1.0, 3.0});
  const Axis y("y", {-1.0, 2.0});
  std::vector<double> v;
  for (double xi : x.points())
    for (double yj : y.points()) v.push_back(1 + 2 * xi + 3 * yj + 4 * xi * yj);
  const Table2 t("f", {x, y}, v);
  for (double xi : {0.0, 0.3, 1.0, 2.2, 3.0})
    for (double yj : {-1.0, 0.1, 2.0}) EXPECT_NEAR(t(xi, yj), 1 + 2 * xi + 3 * yj + 4 * xi * yj, 1e-12);
}

TEST(Table, TrilinearMatchesTrilinearFunction) {
  const Axis a("a", {0, 1}), b("b", {0, 2, 4}), c("c", {1, 2});
  std::vector<double> v;
  for (double i : a.points())
    for (double j : b.points())
      for (double k : c.points()) v.push_back(i * j * k + j);
  const Table3 t("g", {a, b, c}, v);
  EXPECT_NEAR(t(0.5, 3.0, 1.5), 0.5 * 3 * 1.5 + 3, 1e-12);
}

TEST(Table, OutOfRangePolicyIsExplicit) {
  const Table1 clamp("c", {Axis("x", {0, 1})}, {0, 10}, Extrapolate::Clamp);
  const Table1 linear("l", {Axis("x", {0, 1})}, {0, 10}, Extrapolate::Linear);
  const Table1 error("e", {Axis("speed_rad_per_s", {0, 1})}, {0, 10}, Extrapolate::Error);
  EXPECT_DOUBLE_EQ(clamp(2.0), 10.0);
  EXPECT_DOUBLE_EQ(clamp(-1.0), 0.0);
  EXPECT_DOUBLE_EQ(linear(2.0), 20.0);
  EXPECT_DOUBLE_EQ(linear(-0.5), -5.0);
  EXPECT_DOUBLE_EQ(error(1.0), 10.0);
  try {
    error(1.5);
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_THAT(e.what(), HasSubstr("table 'e': speed_rad_per_s = 1.5"));
  }
}

TEST(Table, ConstructionRejectsBadAxesAndValues) {
  EXPECT_THROW(Axis("x", {0.0}), InputError);
  EXPECT_THROW(Axis("x", {0.0, 0.0}), InputError);
  EXPECT_THROW(Axis("x", {1.0, 0.0}), InputError);
  EXPECT_THROW(Axis("x", {0.0, NAN}), InputError);
  EXPECT_THROW(Table1("t", {Axis("x", {0, 1})}, {1.0}), InputError);
  EXPECT_THROW(Table1("t", {Axis("x", {0, 1})}, {1.0, INFINITY}), InputError);
}

TEST(Table, ArrayFormEqualsPointwise) {
  const Table2 t("t", {Axis("x", {0, 1, 2}), Axis("y", {0, 1})}, {0, 1, 2, 3, 4, 5}, Extrapolate::Clamp);
  const std::vector<double> x{0.1, 1.5, 2.5}, y{0.2, 0.9, -1.0};
  std::vector<double> out(3);
  t.eval({std::span<const double>(x), std::span<const double>(y)}, out);
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out[i], t(x[i], y[i]));
}

}  // namespace
}  // namespace hhv
