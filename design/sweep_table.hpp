// A sweep's points as the tables of its result file and its summary (design/sweep.hpp):
//   points_table  `point` index, the axis values, every metric of design/evaluate.hpp, rows in
//                 point order (last axis fastest), the study's fingerprint
//   timing_table  per point and case: plant set-up (<case>.setup_s), DP solve (.dp_s) and
//                 rule-based simulation (.rule_s) seconds; apart because they are not reproducible
//   sweep_summary points (resumed, computed, feasible, meeting the constraints), the best point
//                 among the feasible ones and among those meeting the constraints (lowest
//                 objective), wall time, the seconds per part, ranks and threads
// All three take the points there are: a cancelled sweep's tables hold the finished ones.
#pragma once

#include "core/summary.hpp"
#include "design/evaluate.hpp"
#include "design/point_table.hpp"
#include "design/sweep.hpp"

namespace hhv::design {

PointTable points_table(const Evaluator& evaluator, const SweepResult& result);
PointTable timing_table(const Evaluator& evaluator, const SweepResult& result);
Summary sweep_summary(const Evaluator& evaluator, const SweepResult& result);

}  // namespace hhv::design
