// Design optimization as a library call (design/optimize.hpp): a box where no design meets the
// constraints is OptimizeStatus::kInfeasible before any DP; an InputError thrown while NLopt
// evaluates a design (a combination of variable values that makes no vehicle) comes out of
// optimize() as it was thrown, not as NLopt's "nlopt failure"; a cancelled optimization returns
// what it has; invalid options name their field.
#include "design/optimize.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "core/error.hpp"
#include "design/study.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

const std::string kHead = "[study]\nvehicle = 'phhv'\ndata_dir = '" HHV_SOURCE_DIR
                          "/data'\n"
                          "[[case]]\ncycle = 'ece15'\nmass_kg = 7000\n"
                          "[dp]\ngrid_pressure = 47\ngrid_displacement = 11\n"
                          "[constraints]\nbraking_intensity = 0.1\n"
                          "[optimize]\nmethod = 'nlopt'\nalgorithm = 'LN_COBYLA'\nmax_evaluations = 6\n";

TEST(Optimize, NoDesignMeetingTheConstraintsIsInfeasibleBeforeAnyDp) {
  const Study s =
      parse_study(kHead + "[[variable]]\nkey = 'hpa.pressure_min_MPa'\nlower = 8\nupper = 12\n", "o.toml", "optimize");
  const OptimizeResult r = optimize(s);
  EXPECT_EQ(r.status, OptimizeStatus::kInfeasible);
  EXPECT_THAT(r.message, HasSubstr("o.toml: no design within the variables' bounds meets the constraints"));
  EXPECT_THAT(r.message, HasSubstr("braking exceeded by"));
  EXPECT_EQ(r.dp_evaluations, 0u);
  EXPECT_FALSE(r.best.has_value());
}

// Each bound is a valid vehicle on its own (checked at load), but COBYLA's first step raises
// P_min to 21 MPa above the start pressure of 20.5 MPa.
TEST(Optimize, AnInputErrorInsideTheNloptObjectiveComesOutAsThrown) {
  const Study s =
      parse_study(kHead +
                      "[[variable]]\nkey = 'hpa.pressure_min_MPa'\nlower = 14\nupper = 24\nstart = 20\n"
                      "[[variable]]\nkey = 'hpa.pressure_initial_MPa'\nlower = 20\nupper = 35\nstart = 20.5\n",
                  "o.toml", "optimize");
  EXPECT_THAT([&] { (void)optimize(s); },
              ThrowsMessage<InputError>(HasSubstr("hpa.pressure_initial_MPa = 20.5 must lie in [21, 40]")));
}

TEST(Optimize, CancelledBeforeTheFirstDpReturnsWithoutAnyAndOptionsNameTheirField) {
  const Study s =
      parse_study(kHead + "[[variable]]\nkey = 'hpa.pressure_min_MPa'\nlower = 18\nupper = 24\n", "o.toml", "optimize");
  const std::atomic<bool> cancel{true};
  OptimizeOptions options;
  options.cancel = &cancel;
  const OptimizeResult r = optimize(s, options);
  EXPECT_EQ(r.status, OptimizeStatus::kCancelled);
  EXPECT_EQ(r.dp_evaluations, 0u);
  OptimizeOptions bad;
  bad.cores = -2;
  EXPECT_THAT([&] { (void)optimize(s, bad); },
              ThrowsMessage<InputError>(HasSubstr("OptimizeOptions::cores = -2 must be >= 0")));
}

}  // namespace
}  // namespace hhv::design
