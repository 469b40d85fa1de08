#!/usr/bin/env python3
"""Hydraulic system sizing from Python (thesis §2.3, Fig. 2.8; docs/python.md): a sweep of the HPA's
pre-charge pressure and gas volume with the DP's fuel at every design, as a contour plot.

The study is a dict of the sections of a study TOML (data/studies/*.toml; here a small, coarse one
on the NEDC so that it runs in seconds). hhv.sweep runs it as `hhv sweep` does; its points are
NumPy arrays, one per column. The plot goes to OUTDIR (default: a new temporary directory).

    PYTHONPATH=build/python /usr/bin/python3 examples/sizing_sweep.py [-o OUTDIR]
"""
import argparse
import pathlib
import tempfile

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt
import numpy as np

import hhv

STUDY = {
    "study": {"name": "sizing_example", "vehicle": "phhv", "objective": "dp"},
    "case": [{"cycle": "nedc", "mass_kg": 7000}],
    "dp": {"grid_pressure": 41, "grid_displacement": 11, "cap_demand": True},
    "axis": [{"key": "hpa.pressure_min_MPa", "values": [12, 17, 22]},
             {"key": "hpa.gas_volume_L", "values": [40, 70, 100]}],
    "constraints": {"braking_intensity": 0.1},
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--outdir", help="where the plot goes (default: a new temporary directory)")
    args = parser.parse_args()
    outdir = pathlib.Path(args.outdir or tempfile.mkdtemp(prefix="hhv_sizing_"))
    outdir.mkdir(parents=True, exist_ok=True)

    result = hhv.sweep(STUDY, quiet=True)
    points = result.points
    kx, ky = (axis["key"] for axis in STUDY["axis"])
    xs, ys = np.unique(points[kx]), np.unique(points[ky])
    fuel = np.full((len(ys), len(xs)), np.nan)  # L/100 km, rows: gas volume, columns: pre-charge
    meets = np.zeros_like(fuel, dtype=bool)
    for i in range(len(points["point"])):
        a, b = np.searchsorted(xs, points[kx][i]), np.searchsorted(ys, points[ky][i])
        fuel[b, a] = points["objective_L_per_100km"][i]
        meets[b, a] = points["meets_constraints"][i] > 0

    fig, ax = plt.subplots(figsize=(7, 5))
    contours = ax.contourf(xs, ys, fuel, levels=12, cmap="viridis_r")
    fig.colorbar(contours, ax=ax, label="DP fuel [L/100 km]")
    ax.contourf(xs, ys, np.where(meets, np.nan, 1.0), levels=[0.5, 1.5], colors="none", hatches=["//"])
    best = np.unravel_index(np.nanargmin(np.where(meets, fuel, np.nan)), fuel.shape)
    ax.plot(xs[best[1]], ys[best[0]], "r*", markersize=14, label="best design meeting the braking requirement")
    ax.set_xlabel("HPA pre-charge pressure P0 [MPa]")
    ax.set_ylabel("HPA gas volume V0 [L]")
    ax.set_title("PHHV on the NEDC at 7000 kg (hatched: misses the §2.3.2 braking requirement)", fontsize=9)
    ax.legend(loc="upper right", fontsize=8)
    png = outdir / "sizing_sweep.png"
    fig.savefig(png, dpi=110)
    summary = result.summary
    print(f"{summary['points']} designs, {summary['points_meeting_constraints']} meeting the constraints; best "
          f"{summary['best_constrained_design']} at {summary['best_constrained_objective_L_per_100km']:.3f} L/100 km; "
          f"plot {png}")


if __name__ == "__main__":
    main()
