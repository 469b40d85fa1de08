// Sweeps as a library call (design/sweep.hpp): points × DP threads fill the cores, never exceed
// them, and never leave a point thread idle for lack of points; evaluate_sweep reports its plan
// and every point it computes, skips the points given as finished and returns every point in point
// order; a cancellation stops it before the next point with the finished points kept; invalid
// options and finished points of another study are InputErrors naming them.
#include "design/sweep.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <vector>

#include "core/error.hpp"
#include "design/evaluate.hpp"
#include "design/mpi_context.hpp"
#include "design/study.hpp"
#include "tests/support/test_support.hpp"

namespace hhv::design {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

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

// A three-point study on a short cycle and a coarse grid: each point is a DP solve of a second.
Study small_study() {
  return parse_study("[study]\nvehicle = 'phhv'\ndata_dir = '" HHV_SOURCE_DIR
                     "/data'\n"
                     "[[case]]\ncycle = 'ece15'\nmass_kg = 7000\n"
                     "[dp]\ngrid_pressure = 47\ngrid_displacement = 11\n"
                     "[[axis]]\nkey = 'hpa.pressure_min_MPa'\nvalues = [12, 17, 22]\n",
                     "small.toml", "sweep");
}

TEST(EvaluateSweep, ReportsThePlanAndEveryPointAndReturnsThemInPointOrder) {
  const Evaluator ev(small_study());
  const MpiContext mpi;
  // Point 1 counts as finished with made-up values: it is returned as given, not computed.
  PointRecord given;
  given.index = 1;
  given.row.assign(ev.columns().size(), 0.5);
  given.timing.assign(ev.timing_columns().size(), 0.25);
  std::vector<SweepProgress> calls;
  std::vector<std::size_t> reported;
  SweepOptions options;
  options.cores = 2;
  options.progress = [&](const SweepProgress& p) {
    calls.push_back(p);
    if (p.point) reported.push_back(p.point->index);
  };
  const SweepResult r = evaluate_sweep(ev, {given}, options, mpi);
  EXPECT_EQ(r.status, SweepStatus::kCompleted);
  EXPECT_TRUE(r.root);
  EXPECT_EQ(r.total, 3u);
  EXPECT_EQ(r.resumed, 1u);
  EXPECT_EQ(r.computed, 2u);
  EXPECT_EQ(r.threads_outer * r.threads_inner, 2);
  ASSERT_EQ(calls.size(), 3u);  // the plan, then each computed point
  EXPECT_EQ(calls[0].point, nullptr);
  EXPECT_EQ(calls[0].to_do, 2u);
  EXPECT_EQ(calls[0].resumed, 1u);
  EXPECT_EQ(calls[2].computed, 2u);
  std::sort(reported.begin(), reported.end());
  EXPECT_EQ(reported, (std::vector<std::size_t>{0, 2}));
  ASSERT_EQ(r.points.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(r.points[i].index, i);
  EXPECT_EQ(r.points[1].row, given.row);
  // The computed points are the Evaluator's, bit for bit.
  const PointMetrics p2 = ev.evaluate(std::vector<double>{22}, 1);
  EXPECT_EQ(r.points[2].row, ev.row(p2));
}

TEST(EvaluateSweep, CancellationStartsNoFurtherPointAndKeepsTheFinishedOnes) {
  const Evaluator ev(small_study());
  const MpiContext mpi;
  PointRecord given;
  given.index = 2;
  given.row.assign(ev.columns().size(), 0.5);
  given.timing.assign(ev.timing_columns().size(), 0.25);
  // Cancelled before the first point: none starts, the finished one comes back.
  std::atomic<bool> cancel{false};
  SweepOptions options;
  options.cancel = &cancel;
  options.progress = [&](const SweepProgress& p) {
    if (!p.point) cancel = true;
  };
  const SweepResult r = evaluate_sweep(ev, {given}, options, mpi);
  EXPECT_EQ(r.status, SweepStatus::kCancelled);
  EXPECT_EQ(r.computed, 0u);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_EQ(r.points[0].row, given.row);
  // Cancelled at the first finished point: every point reported is returned, and the status says
  // whether any is missing (a point already running when the token is set still finishes).
  cancel = false;
  std::vector<std::size_t> reported;
  options.cores = 1;
  options.progress = [&](const SweepProgress& p) {
    if (!p.point) return;
    reported.push_back(p.point->index);
    cancel = true;
  };
  const SweepResult c = evaluate_sweep(ev, {}, options, mpi);
  ASSERT_GE(reported.size(), 1u);
  EXPECT_EQ(c.computed, reported.size());
  ASSERT_EQ(c.points.size(), reported.size());
  for (std::size_t i = 0; i < reported.size(); ++i) EXPECT_EQ(c.points[i].index, i);  // one thread: in order
  EXPECT_EQ(c.status, c.points.size() < 3 ? SweepStatus::kCancelled : SweepStatus::kCompleted);
}

TEST(EvaluateSweep, InvalidOptionsAndForeignFinishedPointsAreInputErrors) {
  const Evaluator ev(small_study());
  const MpiContext mpi;
  SweepOptions bad;
  bad.cores = -1;
  EXPECT_THAT([&] { (void)evaluate_sweep(ev, {}, bad, mpi); },
              ThrowsMessage<InputError>(HasSubstr("SweepOptions::cores = -1 must be >= 0")));
  PointRecord foreign;
  foreign.index = 7;
  foreign.row.assign(ev.columns().size(), 0.0);
  foreign.timing.assign(ev.timing_columns().size(), 0.0);
  EXPECT_THAT([&] { (void)evaluate_sweep(ev, {foreign}, {}, mpi); },
              ThrowsMessage<InputError>(HasSubstr("finished point 7 is not a point of the study (3 points)")));
}

}  // namespace
}  // namespace hhv::design
