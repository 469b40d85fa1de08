#!/usr/bin/python3
"""Plots of the in-wheel case study (thesis Fig. 7.4, 7.6-7.10 analogues) from `hhv ihv-study -o F.h5`.

    tools/plot_ihv_study.py study.h5 [--out PREFIX]

Writes PREFIX_working_points.png (CEV front/rear CEM, IEV front/rear IEM, IHV front/rear IHM, and
the IHV's CEM and CHM: speed against torque, coloured by the machine's power), PREFIX_hpa.png (the
IHV's HPA pressure and gas volume, Fig. 7.8) and PREFIX_energy.png (cumulative battery energy and
SoC of the three vehicles, Fig. 7.10). Needs Debian's python3-h5py and python3-matplotlib
(/usr/bin/python3).
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import ihv, style  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out")
    args = ap.parse_args()
    prefix = args.out or args.file.rsplit(".", 1)[0]
    with h5py.File(args.file, "r") as f:
        for name, plot in (("working_points", ihv.working_points), ("hpa", ihv.accumulator), ("energy", ihv.energy)):
            print(style.save_png(plot(f), f"{prefix}_{name}.png"))


if __name__ == "__main__":
    main()
