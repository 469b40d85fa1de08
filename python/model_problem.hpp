// A DP problem whose model is a Python function, DPM-style (docs/python.md "hhv.dp_solve"):
//
//   model(x, u, k) -> (x_next, cost, infeasible)
//     x           float64 (n_points, dims): the states (every grid node, or the off-grid points of the
//                 forward pass and the boundary-line search), read-only;
//     u           float64 (n_controls, n_vars): every control combination (first variable fastest),
//                 read-only, the same array at every call;
//     k           the stage, 0 … steps − 1;
//     x_next      (n_controls, n_points) for one state, or a sequence of `dims` such arrays, or one
//                 (dims, n_controls, n_points) array;
//     cost        (n_controls, n_points): the stage cost; +inf or NaN is infeasible;
//     infeasible  (n_controls, n_points) bool, or None.
//   Each output may be anything that broadcasts to its shape (NumPy's rules): a per-control value as
//   (n_controls, 1), a per-state one as (n_points,), a constant as a scalar.
//
// It satisfies dp/problem.hpp's DpProblem, so dp/solver.hpp's backward and forward passes, the
// interpolation, the minimization and the boundary lines all stay C++. prepare_step() calls the
// model once per stage over the whole grid (holding the GIL for that call only) and keeps its
// output arrays as the stage's table, zero-copy; evaluate() reads the slabs out of it without the
// GIL, on any thread. Off-grid points are evaluated exactly by a call with just those points (one
// per step in the forward pass, a few per step for the boundary lines); the forward pass needs no
// table (prepare_forward_step). The arrays are held by the step caches: the solver must be
// destroyed with the GIL held.
//
// The engine calls these from OpenMP regions, where an exception must not escape: an exception of
// the model (or a KeyboardInterrupt, checked at every stage) is kept, every later evaluation is
// infeasible so the solve ends quickly, and rethrow_error() raises it once the solve is over.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <vector>

#include "dp/grid.hpp"
#include "dp/problem.hpp"

namespace hhv::python {

namespace py = pybind11;

/// An output of the model viewed as (controls × points): element (c, s) at data + c·c_stride +
/// s·s_stride bytes; a stride is 0 along a broadcast axis.
struct StridedTable {
  const char* data = nullptr;
  py::ssize_t c_stride = 0, s_stride = 0;
  template <class T>
  const T& at(std::size_t c, std::size_t s) const {
    return *reinterpret_cast<const T*>(data + static_cast<py::ssize_t>(c) * c_stride +
                                       static_cast<py::ssize_t>(s) * s_stride);
  }
};

/// One call's outputs, checked and converted (float64 next states and costs, bool infeasibility).
struct ModelOutputs {
  std::array<StridedTable, dp::kMaxStateDims> next{};
  StridedTable cost;
  StridedTable infeasible;         ///< data == nullptr when the model returned None
  std::vector<py::object> arrays;  ///< keeps the viewed arrays alive; released under the GIL
};

class ModelProblem {
 public:
  struct StepCache {
    bool tabulated = false;  ///< outputs hold the grid call of this stage
    ModelOutputs outputs;
  };

  /// `model` is called as model(x, u, k); the grids as the engine takes them. Needs the GIL.
  ModelProblem(py::object model, dp::StateGrid grid, dp::ControlGrid controls, std::size_t steps);

  std::size_t num_steps() const { return steps_; }
  const dp::StateGrid& state_grid() const { return grid_; }
  const dp::ControlGrid& control_grid() const { return controls_; }
  void prepare_step(std::size_t k, StepCache& cache) const;
  void prepare_forward_step(std::size_t k, StepCache& cache) const;
  void evaluate(std::size_t k, const StepCache& cache, const dp::SlabView& slab) const;

  /// A terminal cost from a Python callable φ(x: ndarray (dims,)) -> float, for FinalStateOptions::cost.
  std::function<double(std::span<const double>)> terminal_cost(py::object phi) const;

  /// After the solve, with the GIL: raises what the model raised, if it did.
  void rethrow_error() const;

 private:
  // The model at the points x (n × dims, read-only) of stage k. Needs the GIL.
  ModelOutputs call(std::size_t k, const py::array_t<double>& x, std::size_t n) const;
  // Keeps the first error and makes every later evaluation infeasible.
  void fail(std::exception_ptr e) const;

  py::object model_;
  dp::StateGrid grid_;
  dp::ControlGrid controls_;
  std::size_t steps_ = 0;
  py::array_t<double> nodes_;  // every grid node, (ns × dims), read-only
  py::array_t<double> u_;      // every control combination, (nc × vars), read-only
  mutable std::mutex error_mutex_;
  mutable std::exception_ptr error_;
  mutable std::atomic<bool> failed_{false};
};

}  // namespace hhv::python
