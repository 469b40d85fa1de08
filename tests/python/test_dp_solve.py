"""hhv.dp_solve: the generic DP engine on vectorized Python models (python/model_problem.hpp)."""
import json
import subprocess
import sys

import numpy as np
import pytest

import hhv
from conftest import HHV, ROOT


def move(x, u, k):
    """x_next = x + u, cost u^2 (per control), never infeasible."""
    return x[:, 0] + u[:, [0]], u[:, [0]] ** 2, None


def test_minimum_energy_move_is_exact_on_the_grid():
    # from 0 to 10 in 20 steps at cost sum u^2: u = 0.5 every step (Cauchy-Schwarz), cost 20 * 0.25
    s = hhv.dp_solve(move, grid=(0.0, 10.0, 21), controls=[[-1, -0.5, 0, 0.5, 1]], steps=20, x0=0.0,
                     final=(10.0, 10.0), threads=1, progress=False)
    assert s.cost == 5.0
    np.testing.assert_array_equal(s.u[:, 0], np.full(20, 0.5))
    np.testing.assert_array_equal(s.x[:, 0], np.arange(21) * 0.5)
    assert s.x.shape == (21, 1) and s.stage_cost.shape == (20,)


def test_two_states_separate_into_two_one_state_problems():
    def two(x, u, k):  # each state moves by its own control, cost the sum of squares
        return [x[:, 0] + u[:, [0]], x[:, 1] + u[:, [1]]], u[:, [0]] ** 2 + 2 * u[:, [1]] ** 2, None

    s = hhv.dp_solve(two, grid=[(0.0, 4.0, 9), (0.0, 2.0, 5)], controls=[[0, 0.5, 1], [0, 0.5]], steps=8,
                     x0=[0.0, 0.0], final={"window_lo": [4.0, 2.0], "window_hi": [4.0, 2.0]}, threads=1,
                     progress=False)
    a = hhv.dp_solve(move, grid=(0.0, 4.0, 9), controls=[[0, 0.5, 1]], steps=8, x0=0.0, final=(4.0, 4.0),
                     threads=1, progress=False)
    b = hhv.dp_solve(lambda x, u, k: (x[:, 0] + u[:, [0]], 2 * u[:, [0]] ** 2, None), grid=(0.0, 2.0, 5),
                     controls=[[0, 0.5]], steps=8, x0=0.0, final=(2.0, 2.0), threads=1, progress=False)
    assert s.cost == a.cost + b.cost == 8 * 0.25 + 4 * 2 * 0.25
    assert s.u.shape == (8, 2)


def test_two_engine_threads_give_the_same_bits():
    # the second thread evaluates off-grid points of the boundary lines too, taking the GIL from
    # an OpenMP thread
    def stage_dependent(x, u, k):
        return x[:, 0] + u[:, [0]], (u[:, [0]] - np.sin(k)) ** 2 + 0.01 * x[:, 0] ** 2, None

    kw = dict(grid=(-5.0, 5.0, 201), controls=(-1.0, 1.0, 9), steps=30, x0=0.3, final=(1.0, 1.2),
              boundary="line", progress=False)
    one, two = hhv.dp_solve(stage_dependent, threads=1, **kw), hhv.dp_solve(stage_dependent, threads=2, **kw)
    assert two.threads == 2
    assert one.cost == two.cost
    np.testing.assert_array_equal(one.x, two.x)
    np.testing.assert_array_equal(one.boundary_line["lo"], two.boundary_line["lo"])


def test_ctrl_c_in_a_solve_raises_keyboard_interrupt():
    import _thread

    def interrupted(x, u, k):
        if k == 10:
            _thread.interrupt_main()  # as SIGINT
        return move(x, u, k)

    with pytest.raises(KeyboardInterrupt):
        hhv.dp_solve(interrupted, grid=(0.0, 10.0, 21), controls=(-1.0, 1.0, 5), steps=20, x0=0.0, threads=1,
                     progress=False)


def test_the_model_is_called_once_per_stage_over_the_grid():
    calls = []

    def counted(x, u, k):
        calls.append((k, x.shape[0], x.flags.writeable))
        return move(x, u, k)

    hhv.dp_solve(counted, grid=(0.0, 10.0, 21), controls=(-1.0, 1.0, 5), steps=20, x0=0.0, final=(10.0, 10.0),
                 threads=1, progress=False)
    grid_calls = [k for k, n, _ in calls if n == 21]
    assert grid_calls == list(range(19, -1, -1))  # backward, each stage once
    assert sum(1 for _, n, _ in calls if n == 1) == 20  # the forward pass: one point per stage
    assert not any(w for _, _, w in calls)  # x is read-only


def test_an_output_buffer_the_model_reuses_is_copied():
    targets = np.linspace(-1, 1, 12)  # a different best control at every stage

    def fresh(x, u, k):
        return x[:, 0] + u[:, [0]], (u[:, [0]] - targets[k]) ** 2 + 0 * x[:, 0], None

    buffer = np.empty((21, 41))

    def reusing(x, u, k):
        nxt, cost, _ = fresh(x, u, k)
        if x.shape[0] != 41:
            return nxt, cost, None
        buffer[...] = cost  # the same array object at every grid call
        return nxt, buffer, None

    kw = dict(grid=(-10.0, 10.0, 41), controls=(-1.0, 1.0, 21), steps=12, x0=0.0, threads=1, progress=False)
    assert hhv.dp_solve(reusing, **kw).cost == hhv.dp_solve(fresh, **kw).cost


def test_a_terminal_cost_callable_and_penalties():
    s = hhv.dp_solve(move, grid=(0.0, 10.0, 21), controls=[[0, 0.5, 1]], steps=10, x0=0.0,
                     final={"cost": lambda x: 10.0 - x[0]}, threads=1, progress=False)
    # each step of 0.5 saves 0.5 of terminal cost for 0.25 of stage cost; 1.0 saves 1 for 1
    assert s.cost == pytest.approx(10 * 0.25 + 5.0) and s.terminal_cost == 5.0


def test_errors_of_the_model_propagate():
    def raising(x, u, k):
        if k == 3:
            raise ValueError("model broke at stage 3")
        return move(x, u, k)

    kw = dict(grid=(0.0, 10.0, 21), controls=(-1.0, 1.0, 5), steps=6, x0=0.0, threads=1, progress=False)
    with pytest.raises(ValueError, match="model broke at stage 3"):
        hhv.dp_solve(raising, **kw)
    with pytest.raises(hhv.InputError, match=r"cost has shape \(3,\), which does not broadcast to "
                                              r"\(n_controls, n_points\) = \(5, 21\)"):
        hhv.dp_solve(lambda x, u, k: (x[:, 0] + u[:, [0]], np.zeros(3), None), **kw)
    with pytest.raises(hhv.InputError, match=r"must return \(x_next, cost, infeasible\)"):
        hhv.dp_solve(lambda x, u, k: x, **kw)
    with pytest.raises(hhv.InputError, match="model must be callable"):
        hhv.dp_solve(3, **kw)
    with pytest.raises(hhv.InfeasibleError, match="no feasible control sequence"):
        hhv.dp_solve(lambda x, u, k: (x[:, 0] + u[:, [0]], 0.0, True), **kw)
    with pytest.raises(hhv.InputError, match="boundary = 'box' must be none or line"):
        hhv.dp_solve(move, boundary="box", **kw)


def dpm_example():
    sys.path.insert(0, str(ROOT / "examples"))
    try:
        import dpm_hev_dp
    finally:
        sys.path.pop(0)
    return dpm_hev_dp


def test_dpm_hev_in_python_is_the_cpp_port(shared_data):
    example = dpm_example()
    s = example.solve(example.load(shared_data / "dpm_hev_example"), 61, 21, threads=1)
    cli = json.loads(subprocess.run([HHV, "dp-example", "dpm-hev", "--grid-soc", "61", "--grid-u", "21",
                                     "--threads", "1", "--json"], check=True, capture_output=True, text=True).stdout)
    assert s.cost == pytest.approx(cli["fuel_kg"], rel=1e-9)  # measured: bitwise equal
    assert s.x[-1, 0] == pytest.approx(cli["soc_final"], rel=1e-9)
    assert s.cost_to_go_initial == pytest.approx(cli["cost_to_go_initial_kg"], rel=1e-9)
