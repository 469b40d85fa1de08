#!/usr/bin/python3
"""Plots of `hhv compare -o F.h5` (thesis Fig. 3.1 and 3.10 analogues, and docs/ems.md's figures).

    tools/plot_compare.py compare.h5 [--out PREFIX]

Writes PREFIX_runs.png (cumulative fuel of the four runs of Table 3.1, the PHHV's HPA pressure,
the speed); with `--strategies` PREFIX_strategies.png (the PHHV's pressure trace and cumulative
fuel under the DP and each practical strategy); with `--decompose` PREFIX_decomposition.png (each
strategy's gap to the DP in its parts, stacked). Needs Debian's python3-h5py and
python3-matplotlib (/usr/bin/python3).
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import ems, style  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out")
    args = ap.parse_args()
    prefix = args.out or args.file.rsplit(".", 1)[0]
    with h5py.File(args.file, "r") as f:
        plots = [("runs", ems.compare)]
        if any(f"/phhv/{s}/series" in f for s in ems.STRATEGIES[1:]):
            plots.append(("strategies", ems.strategies))
        if ems.has_decomposition(f):
            plots.append(("decomposition", ems.decomposition))
        for name, plot in plots:
            print(style.save_png(plot(f), f"{prefix}_{name}.png"))


if __name__ == "__main__":
    main()
