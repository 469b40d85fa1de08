#!/usr/bin/python3
"""Plots design studies (thesis §2.3, Fig. 2.8): `hhv sweep` results as fuel over the two swept keys
(contours; the designs that miss the §2.3.2 braking requirement hatched, its limit in red; the optimum and the best
design meeting the constraints marked), one panel per strategy when the study ran both the DP and
the rule-based EMS; a one-axis sweep as curves. `hhv optimize` results as the evaluated designs
over the first two variables, coloured by objective, with the best one marked, and the Pareto front
when there is one.

usage: tools/plot_sweep.py RESULT.h5 [RESULT.h5 ...] [-o OUTDIR]
       (Debian's python3 with python3-h5py, python3-matplotlib)
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import style, sweep  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", nargs="+", help="result files of hhv sweep / hhv optimize")
    parser.add_argument("-o", "--outdir", default="plots")
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    for path in args.results:
        name = os.path.splitext(os.path.basename(path))[0]
        with h5py.File(path, "r") as f:
            try:
                fig = sweep.figure(f, name)
            except ValueError as e:
                raise SystemExit(f"{path}: {e}")
            kind = "history" if "/history" in f else "fuel"
            print(style.save_png(fig, os.path.join(args.outdir, f"{name}_{kind}.png")))


if __name__ == "__main__":
    main()
