#!/usr/bin/python3
"""Plots the maps exported by `hhv maps -o maps.h5`: the engine BSFC map with its full-load curve
(thesis Fig. 2.4) and the HPM efficiency at 20 %, 60 % and 100 % displacement (Fig. 2.7).

usage: tools/plot_maps.py maps.h5 [-o OUTDIR]     (Debian's python3 with python3-h5py, python3-matplotlib)
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import maps, style  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("maps")
    parser.add_argument("-o", "--outdir", default=".")
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    with h5py.File(args.maps, "r") as f:
        print(style.save_png(maps.engine(f), os.path.join(args.outdir, "engine_bsfc.png")))
        if "/hpm" in f:
            print(style.save_png(maps.hpm(f), os.path.join(args.outdir, "hpm_efficiency.png")))


if __name__ == "__main__":
    main()
