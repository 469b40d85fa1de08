"""hhv.sweep, hhv.modal, hhv.quarter_car: the CLI's numbers, the result files, errors."""
import math
import pathlib

import h5py
import numpy as np
import pytest

import hhv
from conftest import ROOT, cli_json, text, without_timings

SMOKE = ROOT / "data" / "studies" / "smoke.toml"


@pytest.fixture(scope="module")
def smoke():
    return hhv.sweep(str(SMOKE), threads=1, quiet=True)


def test_sweep_summary_and_points_are_the_cli_result(smoke, tmp_path):
    out = tmp_path / "smoke.h5"
    cli = cli_json("sweep", str(SMOKE), "-o", str(out), "--threads", "1", "--quiet")
    assert without_timings(smoke.summary) == without_timings(cli)
    with h5py.File(out, "r") as f:
        columns = text(f["points"].attrs["columns"]).split(",")
        assert list(smoke.points.keys()) == columns
        for c in columns:
            np.testing.assert_array_equal(f["points"][c][()], smoke.points[c])
    assert smoke.units["hpa.gas_volume_L"] == "L"
    assert list(smoke.points["hpa.pressure_min_MPa"]) == [12, 12, 17, 17, 22, 22]


def test_sweep_of_a_dict_is_the_sweep_of_its_file(smoke):
    import tomllib
    with open(SMOKE, "rb") as f:
        study = tomllib.load(f)
    again = hhv.sweep(study, threads=1, quiet=True)
    for c, values in smoke.points.items():
        np.testing.assert_array_equal(again.points[c], values)


def test_sweep_writes_the_cli_layout(smoke, tmp_path):
    smoke.to_hdf5(str(tmp_path / "s.h5"))
    with h5py.File(tmp_path / "s.h5", "r") as f:
        assert {"points", "timing", "study", "summary"} <= set(f.keys())
        assert text(f["study"].attrs["fingerprint"]) == text(f["points"].attrs["fingerprint"])


def test_sweep_errors_name_the_key():
    with pytest.raises(hhv.InputError, match="hpa.no_such_key"):
        hhv.sweep({"study": {"name": "x"}, "case": [{"cycle": "nedc"}],
                   "axis": [{"key": "hpa.no_such_key", "values": [1, 2]}]}, quiet=True)


def test_modal_is_the_cli_json():
    r = hhv.modal("phhv6", mode="hybrid", gear=1, mass=7000)
    cli = cli_json("modal", "--model", "phhv6", "--mode", "hybrid", "--gear", "1", "--mass", "7000")
    summary_keys = list(r.summary.keys())
    assert {k: cli[k] for k in summary_keys} == r.summary
    assert r.dof_names == cli["dof_names"]
    assert list(r.frequencies_Hz) == cli["frequencies_Hz"]
    assert list(r.damped_natural_frequencies_Hz) == cli["damped_natural_frequencies_Hz"]
    assert r.plot_shapes.T.tolist() == cli["plot_shapes"]  # the CLI lists one shape per mode


def test_modal_shapes_are_mass_normalized_eigenvectors(tmp_path):
    r = hhv.modal("phhv6", mode="hpm", gear=3)
    phi = r.shapes
    assert phi.shape == (len(r.dof_names), len(r.dof_names))
    assert r.frequencies_Hz[0] == 0.0 and r.summary["rigid_body_modes"] == 1
    r.to_hdf5(str(tmp_path / "m.h5"))
    with h5py.File(tmp_path / "m.h5", "r") as f:
        np.testing.assert_array_equal(f["modes/shapes_mass_normalized"][()], phi)


def test_quarter_car_is_the_cli_json_and_its_frf_starts_at_one():
    r = hhv.quarter_car("ihv", points=300)
    cli = cli_json("quarter-car", "--vehicle", "ihv", "--points", "300", "--frf")
    assert {k: cli[k] for k in r.summary} == r.summary
    assert list(r.frequencies_Hz) == cli["frequencies_Hz"]
    np.testing.assert_allclose(np.abs(r.frf["tyre_deflection"]), cli["frf_amplitude"]["tyre_deflection"],
                               rtol=1e-15)  # NumPy's |z| against C++'s: the last bit may differ
    assert len(r.frf_frequencies_Hz) == 300
    # far below the body mode (~1 Hz) the body follows the road: displacement ratio 1 + O((f/f_n)^2),
    # so the sprung acceleration per m of road is w^2 and the tyre deflection vanishes
    low = hhv.quarter_car("ihv", f_min=0.01, f_max=0.02, points=2)
    w = 2 * math.pi * low.frf_frequencies_Hz[0]
    assert abs(low.frf["sprung_acceleration"][0]) == pytest.approx(w * w, rel=1e-3)
    assert abs(low.frf["suspension_deflection"][0]) < 1e-3


def test_vibration_errors():
    with pytest.raises(hhv.InputError, match="gear"):
        hhv.modal("phhv6", gear=9)
    with pytest.raises(hhv.InputError, match="unknown option 'speed'"):
        hhv.modal("phhv6", speed=3)
    with pytest.raises(hhv.InputError, match="frequency grid"):
        hhv.quarter_car("cev", f_min=5, f_max=1)
