#!/usr/bin/python3
"""Plots result files of the driveline-vibration commands, one PNG per file, by what it holds:
  hhv excitation engine|hpm -o e.h5   torque over one period and its order spectrum (Fig. 4.2, 4.4, 4.5)
  hhv response ... -o r.h5            response to 1 N*m mean excitation over speed (Fig. 4.16)
  hhv sensitivity ... -o s.h5         FRF of every DOF for each parameter value (Fig. 4.17, 4.18)
  hhv quarter-car ... -o q.h5         the four road FRFs (Fig. 7.12)
  hhv frf ... -o f.h5                 receptance of every DOF (Fig. 4.14, 4.15)

usage: tools/plot_vibration.py FILE.h5 [FILE.h5 ...] [-o OUTDIR]   (Debian's python3-h5py, python3-matplotlib)
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import style, vibration  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("-o", "--outdir", default=".")
    args = ap.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    for path in args.files:
        with h5py.File(path, "r") as f:
            fig = vibration.figure(f)
            if fig is None:
                print(f"{path}: nothing to plot")
                continue
            fig.suptitle(os.path.basename(path))
            fig.tight_layout()
            print(style.save_png(fig, style.out_path(path, args.outdir)))


if __name__ == "__main__":
    main()
