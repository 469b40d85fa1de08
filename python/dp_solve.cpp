// hhv.dp_solve: the generic DP engine (dp/solver.hpp) on a vectorized Python model, the way DPM and
// DynaProg users write theirs (python/model_problem.hpp; docs/python.md walks DPM's HEV example
// through it). The solve runs without the GIL; the model's calls take it.
#include <malloc.h>

#include "core/axis.hpp"
#include "core/error.hpp"
#include "dp/solver.hpp"
#include "experiments/cli/progress_bar.hpp"
#include "python/bindings.hpp"
#include "python/model_problem.hpp"

namespace hhv::python {
namespace {

// An axis given as (lo, hi, n) (evenly spaced, hhv::linspace's points) or as its points.
std::vector<double> axis_points(const py::handle& a, const std::string& what) {
  if (py::isinstance<py::tuple>(a) && py::len(a) == 3 && py::isinstance<py::int_>(a.cast<py::tuple>()[2])) {
    const py::tuple t = a.cast<py::tuple>();
    const long long n = t[2].cast<long long>();
    HHV_THROW_UNLESS(n >= 2, what + ": (lo, hi, n) needs n >= 2, got " + std::to_string(n));
    return linspace(t[0].cast<double>(), t[1].cast<double>(), static_cast<std::size_t>(n));
  }
  try {
    return a.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InputError(what + " = " + py::repr(a).cast<std::string>().substr(0, 80) +
                     " must be (lo, hi, n) or a sequence of numbers");
  }
}

// One axis (an array or a (lo, hi, n) tuple) or a list of them.
std::vector<py::object> axes_of(const py::object& spec) {
  const bool one = py::isinstance<py::array>(spec) || (py::isinstance<py::tuple>(spec) && py::len(spec) == 3 &&
                                                       py::isinstance<py::int_>(spec.cast<py::tuple>()[2]));
  std::vector<py::object> out;
  if (one) {
    out.push_back(spec);
    return out;
  }
  HHV_THROW_UNLESS(py::isinstance<py::sequence>(spec) && !py::isinstance<py::str>(spec),
                   "dp_solve: grid and controls are lists of axes: (lo, hi, n) tuples or arrays of values");
  for (const py::handle h : spec.cast<py::sequence>()) out.push_back(py::reinterpret_borrow<py::object>(h));
  return out;
}

dp::StateGrid state_grid(const py::object& spec) {
  std::vector<Axis> axes;
  for (const py::object& a : axes_of(spec)) {
    const std::string what = "dp_solve: grid axis " + std::to_string(axes.size());
    if (py::isinstance<py::tuple>(a) && py::len(a) == 3 && py::isinstance<py::int_>(a.cast<py::tuple>()[2])) {
      const py::tuple t = a.cast<py::tuple>();
      axes.push_back(Axis::uniform(t[0].cast<double>(), t[1].cast<double>(), t[2].cast<std::size_t>()));
    } else {
      axes.emplace_back(std::string("x") += std::to_string(axes.size()), axis_points(a, what));
    }
  }
  return dp::StateGrid(std::move(axes));
}

dp::ControlGrid control_grid(const py::object& spec) {
  std::vector<std::vector<double>> values;
  std::vector<std::string> names;
  for (const py::object& a : axes_of(spec)) {
    names.push_back(std::string("u") += std::to_string(values.size()));
    values.push_back(axis_points(a, "dp_solve: controls axis " + std::to_string(values.size())));
  }
  return dp::ControlGrid(std::move(values), std::move(names));
}

// A number per dimension: a scalar (every dimension) or a sequence of `dims`.
std::vector<double> per_dimension(const py::handle& v, std::size_t dims, const std::string& what) {
  std::vector<double> out;
  try {
    if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
      return std::vector<double>(dims, v.cast<double>());
    out = v.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InputError("dp_solve: " + what + " must be a number or one per state dimension");
  }
  HHV_THROW_UNLESS(out.size() == dims, "dp_solve: " + what + " has " + std::to_string(out.size()) + " values for " +
                                           std::to_string(dims) + " state dimensions");
  return out;
}

// `final`: None, a window (lo, hi), or a dict of dp::FinalStateOptions' fields.
dp::FinalStateOptions final_state(const py::object& spec, std::size_t dims, const ModelProblem& problem) {
  dp::FinalStateOptions f;
  if (spec.is_none()) return f;
  if (py::isinstance<py::tuple>(spec) && py::len(spec) == 2) {
    const py::tuple t = spec.cast<py::tuple>();
    f.window_lo = per_dimension(t[0], dims, "final window lo");
    f.window_hi = per_dimension(t[1], dims, "final window hi");
    return f;
  }
  HHV_THROW_UNLESS(py::isinstance<py::dict>(spec),
                   "dp_solve: final must be None, a window (lo, hi) or a dict of window_lo, window_hi, "
                   "linear_penalty, quadratic_penalty, reference, cost");
  for (const auto& [key, value] : spec.cast<py::dict>()) {
    const std::string k = py::str(key).cast<std::string>();
    if (k == "window_lo")
      f.window_lo = per_dimension(value, dims, "final window_lo");
    else if (k == "window_hi")
      f.window_hi = per_dimension(value, dims, "final window_hi");
    else if (k == "linear_penalty")
      f.linear_penalty = per_dimension(value, dims, "final linear_penalty");
    else if (k == "quadratic_penalty")
      f.quadratic_penalty = per_dimension(value, dims, "final quadratic_penalty");
    else if (k == "reference")
      f.reference = per_dimension(value, dims, "final reference");
    else if (k == "cost")
      f.cost = problem.terminal_cost(py::reinterpret_borrow<py::object>(value));
    else
      throw InputError("dp_solve: final has no key '" + k +
                       "'; the keys are window_lo, window_hi, linear_penalty, quadratic_penalty, reference, cost");
  }
  return f;
}

// A model over a large grid makes NumPy temporaries of megabytes at every stage. glibc's malloc
// returns such blocks to the system when freed (mmap, or trimming the heap's top), so each new one
// costs a page fault per 4 KiB: 630 000 faults and 7.6 s of a 14 s solve of DPM's example at
// 961 x 321 here, against 5 000 faults and 3.2 s with the blocks kept for reuse. From the first
// solve on the process keeps them (blocks below 64 MiB from the heap, up to 512 MiB of free heap
// kept); the setting is process-wide and not undone.
void keep_freed_memory() {
  static const bool done = [] {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);
    mallopt(M_TRIM_THRESHOLD, 512 << 20);
    return true;
  }();
  (void)done;
}

// The engine's result, the trajectory as arrays: a types.SimpleNamespace (solution.cost, solution.x).
py::object solution(const dp::DpResult& r, const ModelProblem& p) {
  const dp::DpTrajectory& tr = r.trajectory;
  py::dict d;
  d["cost"] = r.cost;
  d["terminal_cost"] = r.terminal_cost;
  d["cost_to_go_initial"] = r.cost_to_go_initial;
  d["x"] = to_array(tr.state, tr.steps + 1, tr.dims);
  d["u"] = to_array(tr.control_value, tr.steps, tr.num_controls);
  py::array_t<std::int64_t> control(static_cast<py::ssize_t>(tr.steps));
  for (std::size_t k = 0; k < tr.steps; ++k) control.mutable_at(k) = tr.control[k];
  d["control_index"] = control;
  d["stage_cost"] = to_array(tr.stage_cost);
  py::array_t<std::int64_t> inf(static_cast<py::ssize_t>(r.infeasible_nodes_per_step.size()));
  for (std::size_t k = 0; k < r.infeasible_nodes_per_step.size(); ++k)
    inf.mutable_at(k) = r.infeasible_nodes_per_step[k];
  d["infeasible_nodes_per_step"] = inf;
  d["boundary_line"] = py::none();
  if (!r.line_lo.empty()) {
    py::dict line;
    line["lo"] = to_array(r.line_lo);
    line["hi"] = to_array(r.line_hi);
    line["cost_lo"] = to_array(r.line_cost_lo);
    line["cost_hi"] = to_array(r.line_cost_hi);
    d["boundary_line"] = line;
  }
  d["evaluations"] = r.evaluations;
  d["threads"] = r.threads;
  d["setup_seconds"] = r.setup_seconds;
  d["backward_seconds"] = r.backward_seconds;
  d["forward_seconds"] = r.forward_seconds;
  d["solve_seconds"] = r.backward_seconds + r.forward_seconds;
  d["memory_MB"] = static_cast<double>(r.memory_bytes) / 1e6;
  d["grid"] = py::make_tuple(p.state_grid().size(), p.control_grid().size());
  d["report"] = r.brief_report();
  return py::module_::import("types").attr("SimpleNamespace")(**d);
}

}  // namespace

void bind_dp_solve(py::module_& m) {
  m.def(
      "dp_solve",
      [](const py::object& model, const py::object& grid, const py::object& controls, std::size_t steps,
         const py::object& x0, const py::object& final, const std::string& boundary, int threads,
         const std::string& storage, bool progress) {
        HHV_THROW_UNLESS(steps >= 1, "dp_solve: steps = 0 must be >= 1");
        HHV_THROW_UNLESS(boundary == "none" || boundary == "line",
                         "dp_solve: boundary = '" + boundary + "' must be none or line");
        HHV_THROW_UNLESS(storage == "double" || storage == "float",
                         "dp_solve: storage = '" + storage + "' must be double or float");
        HHV_THROW_UNLESS(threads >= 0, "dp_solve: threads = " + std::to_string(threads) + " must be >= 0");
        keep_freed_memory();
        const ModelProblem problem(model, state_grid(grid), control_grid(controls), steps);
        const std::size_t dims = problem.state_grid().dims();
        const std::vector<double> x0s = per_dimension(x0, dims, "x0");
        dp::DpOptions o;
        o.threads = threads;
        o.boundary = boundary == "line" ? dp::BoundaryMethod::kLine : dp::BoundaryMethod::kNone;
        o.storage = storage == "float" ? dp::CostToGoStorage::kFloat : dp::CostToGoStorage::kDouble;
        o.final_state = final_state(final, dims, problem);
        if (progress) {
          auto bar = std::make_shared<cli::ProgressBar>("hhv.dp_solve");
          o.progress = [bar](std::size_t done, std::size_t total) { bar->update(done, total); };
        }
        // the solver holds the model's arrays in its step caches: built and destroyed with the GIL
        dp::DpSolver<ModelProblem> solver(problem, std::move(o));
        const dp::DpResult* r = nullptr;
        {
          py::gil_scoped_release release;
          r = &solver.solve(x0s);
        }
        problem.rethrow_error();
        if (!r->ok()) throw InfeasibleError("dp_solve: " + r->message);
        return solution(*r, problem);
      },
      py::arg("model"), py::kw_only(), py::arg("grid"), py::arg("controls"), py::arg("steps"), py::arg("x0"),
      py::arg("final") = py::none(), py::arg("boundary") = "none", py::arg("threads") = 0,
      py::arg("storage") = "double", py::arg("progress") = true,
      R"(The generic DP engine on a vectorized model, DPM-style (docs/python.md).

model(x, u, k) -> (x_next, cost, infeasible), called once per stage over the whole grid (and with
the off-grid points of the forward pass and the boundary lines):
  x: (n_points, dims) states, u: (n_controls, n_vars) every control combination (first variable
  fastest), k: the stage; x_next: (n_controls, n_points) per state dimension (a list of arrays, or
  one array for one state), cost: (n_controls, n_points), +inf/NaN infeasible, infeasible: bool or
  None; each may broadcast ((n_controls, 1) per control, (n_points,) per state).
grid: state axes, each (lo, hi, n) or an array of nodes; controls: control axes, likewise;
steps: N; x0: the initial state; final: None, a window (lo, hi), or a dict of window_lo,
window_hi, linear_penalty, quadratic_penalty, reference, cost (a callable of x_N);
boundary: 'none' or 'line' (the boundary-line method: 1-D state with a window); threads: OpenMP
threads (0: the default); storage: 'double' or 'float' (the cost-to-go).
Returns a namespace: cost, x (N+1, dims), u (N, n_vars), control_index, stage_cost, cost_to_go_initial,
boundary_line, evaluations, timings. Raises InfeasibleError when no control sequence is feasible.)");
}

}  // namespace hhv::python
