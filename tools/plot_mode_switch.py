#!/usr/bin/python3
"""Plots of the mode switch (thesis Fig. 5.7 and Fig. 5.10 analogues) from `hhv mode-switch -o` files.

    tools/plot_mode_switch.py run.h5 [--out fig5_7.png]            one run: Fig. 5.7
    tools/plot_mode_switch.py sweep.h5 --sweep [--out fig5_10.png]  an --r sweep: Fig. 5.10

Fig. 5.7: (a) engine, clutch-disc speeds; (b) engine clutch torque and its capacity; (c) engine and
HPM torque; (d) vehicle acceleration; (e) HPA pressure; (f) vehicle speed and its target, with the
phase boundaries. Fig. 5.10: the cranking's jerk and peak clutch torque (the phase the LQR controls), the switch's
RMS jerk, clutch work, switch time, hydraulic energy and speed error against r. Needs Debian's python3-h5py and python3-matplotlib (/usr/bin/python3).
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import style, transient  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--sweep", action="store_true", help="the file holds an --r sweep (/runs/<k>)")
    ap.add_argument("--out", help="PNG to write (default: the file name with .png)")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ".png"
    with h5py.File(args.file, "r") as f:
        print(style.save_png((transient.mode_switch_sweep if args.sweep else transient.mode_switch)(f), out))


if __name__ == "__main__":
    main()
