"""hhv.dp, hhv.simulate, hhv.compare: the CLI's numbers, the result file, errors."""
import h5py
import numpy as np
import pytest

import hhv
from conftest import cli_json, text, without_timings

GRID = ["--grid-pressure", "41", "--grid-displacement", "11", "--threads", "1"]
OPTIONS = dict(grid_pressure=41, grid_displacement=11, threads=1, progress=False)


@pytest.fixture(scope="module")
def truck():
    return hhv.Vehicle.load("phhv", mass=7000)


@pytest.fixture(scope="module")
def dp_run(truck):
    return hhv.dp(truck, "nedc", cap_demand=True, **OPTIONS)


def test_dp_summary_is_the_cli_json(dp_run):
    cli = cli_json("dp", "--vehicle", "phhv", "--mass", "7000", "--cycle", "nedc", "--cap-demand", *GRID)
    assert without_timings(dp_run.summary) == without_timings(cli)
    assert dp_run.summary_units["fuel_g"] == "g"


def test_dp_series_are_the_result_file_and_close_the_energy_audit(dp_run, tmp_path):
    path = tmp_path / "dp.h5"
    dp_run.to_hdf5(str(path))
    series, units = dp_run.series, dp_run.units
    n = len(series["time_s"])
    assert n == 1180 and units["time_s"] == "s"
    with h5py.File(path, "r") as f:
        assert sorted(f["series"].keys()) == sorted(series.keys())
        for name, values in series.items():
            np.testing.assert_array_equal(f["series"][name][()], values)
            assert text(f["series"][name].attrs["units"]) == units[name]
        np.testing.assert_array_equal(f["trajectory/pressure_MPa"][()], dp_run.pressure_MPa)
        assert text(f.attrs["command_line"]).startswith("hhv.dp(")
        assert f["summary"].attrs["fuel_g"] == dp_run.summary["fuel_g"]
    audit = dp_run.summary["energy_audit"]
    assert abs(audit["residual_relative"]) < 1e-3
    assert len(dp_run.pressure_MPa) == n + 1
    assert dp_run.pressure_MPa[0] == pytest.approx(30.0)


def test_simulate_summary_is_the_cli_json(truck):
    r = hhv.simulate(truck, "nedc", strategy="ecms", cap_demand=True, **OPTIONS)
    cli = cli_json("simulate", "--strategy", "ecms", "--vehicle", "phhv", "--mass", "7000", "--cycle", "nedc",
                   "--cap-demand", *GRID)
    assert without_timings(r.summary) == without_timings(cli)
    assert r.summary["strategy"] == "ecms"


def test_mpc_and_braking_options_are_the_cli_flags(truck):
    mpc = dict(mpc_horizon_s=10, mpc_grid_pressure=31, mpc_grid_displacement=21, mpc_terminal_gain=0.5)
    r = hhv.simulate(truck, "ece15", strategy="mpc", braking="bd", **mpc, **OPTIONS)
    cli = cli_json("simulate", "--strategy", "mpc", "--braking", "bd", "--vehicle", "phhv", "--mass", "7000", "--cycle",
                   "ece15", "--mpc-horizon-s", "10", "--mpc-grid-pressure", "31", "--mpc-grid-displacement", "21",
                   "--mpc-terminal-gain", "0.5", *GRID)
    assert without_timings(r.summary) == without_timings(cli)
    bd = hhv.dp(truck, "ece15", braking="bd", **OPTIONS)
    ideal = hhv.dp(truck, "ece15", **OPTIONS)
    assert bd.summary["fuel_g"] > ideal.summary["fuel_g"]  # the rear-lock line limits the regeneration
    with pytest.raises(hhv.InputError, match="braking = abs must be one of ideal, ibeta, bd"):
        hhv.dp(truck, "ece15", braking="abs", **OPTIONS)


def test_compare_decomposes_as_the_cli_does():
    r = hhv.compare("ece15", vehicle=hhv.Vehicle.load("phhv", mass=7000), strategies=["rule", "ecms"],
                    decompose=True, **OPTIONS)
    cli = cli_json("compare", "--cycle", "ece15", "--mass", "7000", "--strategies", "rule,ecms", "--decompose", *GRID)

    def null_for_nan(v):  # a part the coarse grid cannot give is NaN in Python, null in the JSON
        if isinstance(v, dict):
            return {k: null_for_nan(x) for k, x in v.items()}
        return None if isinstance(v, float) and np.isnan(v) else v

    assert null_for_nan(without_timings(r.summary)) == without_timings(cli)
    assert set(r.summary["gap_decomposition.ecms"]) >= {"braking_constraint", "gear_choice", "total"}


def test_compare_summary_is_the_cli_json(tmp_path):
    r = hhv.compare("ece15", vehicle=hhv.Vehicle.load("phhv", mass=7000), **OPTIONS)
    cli = cli_json("compare", "--cycle", "ece15", "--mass", "7000", *GRID)
    assert without_timings(r.summary) == without_timings(cli)
    s = r.summary
    assert s["reduction_dp"] == 1.0 - s["phhv_dp_g"] / s["original_dp_g"]
    r.to_hdf5(str(tmp_path / "compare.h5"))
    with h5py.File(tmp_path / "compare.h5", "r") as f:
        assert {"original", "phhv"} <= set(f.keys())
        assert "series" in f["phhv/dp"] and "schedule" in f["original"]


def test_an_infeasible_cycle_raises_with_the_cli_message(truck):
    with pytest.raises(hhv.InfeasibleError, match="step") as e:
        hhv.dp(hhv.Vehicle.load("original", mass=7000), "nedc", **OPTIONS)
    assert issubclass(hhv.InfeasibleError, RuntimeError)
    assert "\n" not in str(e.value)


def test_bad_options_raise_input_errors_in_python_terms(truck):
    with pytest.raises(hhv.InputError, match=r"grid_pressure = 1 must be >= 2"):
        hhv.dp(truck, "nedc", grid_pressure=1)
    with pytest.raises(hhv.InputError, match=r"unknown option 'grid_presure'; the options are .*grid_pressure"):
        hhv.dp(truck, "nedc", grid_presure=41)
    with pytest.raises(hhv.InputError, match=r"grid_pressure = 'x' must be a whole number >= 0"):
        hhv.dp(truck, "nedc", grid_pressure="x")
    with pytest.raises(hhv.InputError, match="engine_stop = 'off' must be start-stop or idle"):
        hhv.dp(truck, "nedc", engine_stop="off")
    with pytest.raises(hhv.InputError, match="strategy = fuzzy must be one of rule, rule-opt, ecms, aecms"):
        hhv.simulate(truck, "nedc", strategy="fuzzy")
