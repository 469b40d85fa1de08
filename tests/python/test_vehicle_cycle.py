"""hhv.Vehicle and hhv.Cycle: round trips, the CLI's numbers, errors."""
import numpy as np
import pytest

import hhv
from conftest import cli_json


def test_vehicle_toml_round_trip_is_exact():
    v = hhv.Vehicle.load("phhv", overrides={"hpa.gas_volume_L": 80, "engine.start_fuel_g": 0.75}, mass=3300)
    again = hhv.Vehicle.from_toml(v.to_toml())
    assert again == v
    assert again.to_toml() == v.to_toml()
    assert (v.name, v.kind, v.mass_kg) == ("phhv", "phhv", 3300.0)


def test_vehicle_load_is_the_cli_vehicle_show(tmp_path):
    import subprocess
    from conftest import HHV
    cli = subprocess.run([HHV, "vehicle", "show", "phhv", "--set", "hpa.gas_volume_L=80", "--mass", "3300"],
                         check=True, capture_output=True, text=True).stdout
    assert hhv.Vehicle.load("phhv", overrides=["hpa.gas_volume_L=80"], mass=3300).to_toml() == cli


def test_vehicle_errors_carry_the_one_line_message():
    with pytest.raises(hhv.InputError, match=r"vehicle\.mass_kg = -5 must be in \[500, 60000\]"):
        hhv.Vehicle.load("phhv", mass=-5)
    with pytest.raises(hhv.InputError, match="unknown"):
        hhv.Vehicle.load("no_such_vehicle")
    with pytest.raises(hhv.InputError, match=r"hpa\.nonsense"):
        hhv.Vehicle.load("phhv", overrides={"hpa.nonsense": 1})
    assert issubclass(hhv.InputError, ValueError)


def test_cycle_stats_are_the_cli_cycle_info():
    assert hhv.Cycle.load("nedc").stats() == cli_json("cycle", "info", "nedc")


def test_cycle_from_arrays_round_trips_a_loaded_cycle():
    c = hhv.Cycle.load("ece15")
    again = hhv.Cycle(c.time_s, c.speed_kmh, name="ece15")
    np.testing.assert_allclose(again.speed_mps, c.speed_mps, rtol=1e-15, atol=1e-15)
    assert again.stats()["distance_km"] == pytest.approx(c.stats()["distance_km"], rel=1e-14)
    assert len(again) == 196 and c.time_s[-1] == 195.0


def test_cycle_from_arrays_has_the_trapezoidal_distance():
    c = hhv.Cycle([0, 10, 20], [0, 36, 36])  # 0 -> 10 m/s in 10 s, then 10 s at 10 m/s
    s = c.stats()
    assert s["distance_km"] == pytest.approx(0.150, rel=1e-14)
    assert s["max_accel_mps2"] == pytest.approx(1.0, rel=1e-14)


def test_cycle_errors_name_the_sample():
    with pytest.raises(hhv.InputError, match="sample 1"):
        hhv.Cycle([0, 0], [0, 10])
    with pytest.raises(hhv.InputError, match="unknown cycle 'no_such_cycle'"):
        hhv.Cycle.load("no_such_cycle")
