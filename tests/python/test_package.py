"""The package as a whole: no leaks over many calls, the GIL released in long calls, the examples."""
import gc
import subprocess
import sys
import threading

import numpy as np
import pytest

import hhv
from conftest import ROOT


def rss_MB():
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    raise RuntimeError("no VmRSS")


def rss_growth(call, n=1000, warm_up=100):
    for _ in range(warm_up):
        call()
    gc.collect()
    before = rss_MB()
    for _ in range(n):
        call()
    gc.collect()
    return rss_MB() - before


def tiny_dp():
    # 10 stages over 201 x 41 points: a leak of the step tables would be 1000 x 10 x 130 kB
    hhv.dp_solve(lambda x, u, k: (x[:, 0] + u[:, [0]], u[:, [0]] ** 2 + 0 * x[:, 0], x[:, 0] > 9.5),
                 grid=(0.0, 10.0, 201), controls=(-1.0, 1.0, 41), steps=10, x0=0.0, threads=1, progress=False)


def failing_load():
    with pytest.raises(hhv.InputError):
        hhv.Vehicle.load("phhv", overrides={"hpa.gas_volume_L": -1})


@pytest.mark.parametrize("call", [
    lambda: hhv.Cycle.load("nedc").stats(),
    lambda: hhv.Vehicle.load("phhv", mass=7000).to_toml(),
    failing_load,
    tiny_dp,
], ids=["cycle", "vehicle", "input_error", "dp_solve"])
def test_a_thousand_calls_keep_the_memory(call):
    assert rss_growth(call) < 4.0  # MB


def test_a_long_call_releases_the_gil():
    truck = hhv.Vehicle.load("phhv", mass=7000)
    worker = threading.Thread(target=lambda: hhv.dp(truck, "nedc", cap_demand=True, grid_pressure=61,
                                                    grid_displacement=21, threads=1, progress=False))
    spins = 0
    worker.start()
    while worker.is_alive():
        spins += 1
    worker.join()
    assert spins > 10000  # the main thread ran while the DP did


def run_example(script, *args):
    return subprocess.run([sys.executable, str(ROOT / "examples" / script), *args], check=True, capture_output=True,
                          text=True).stdout


def test_the_sizing_sweep_example_draws_its_contours(tmp_path):
    run_example("sizing_sweep.py", "-o", str(tmp_path))
    png = tmp_path / "sizing_sweep.png"
    assert png.stat().st_size > 10000 and png.read_bytes()[:4] == b"\x89PNG"


def test_the_dpm_example_runs(shared_data):
    assert "fuel 0.1203779 kg" in run_example("dpm_hev_dp.py", str(shared_data / "dpm_hev_example"))
