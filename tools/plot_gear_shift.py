#!/usr/bin/python3
"""Plots of a power-on gear shift from `hhv gearshift [--compare] [--estimator ekf] -o F.h5`.

    tools/plot_gear_shift.py shift.h5 [--out fig6_6.png]        the shift (Fig. 6.6 / 6.7 analogue)
    tools/plot_gear_shift.py shift.h5 --ekf [--out fig6_10.png]  the EKF's clutch estimates (Fig. 6.10)

(a) engine and HPM torque; (b) engine clutch and synchronizer torque; (c) engine, clutch disc and AMT
input shaft speeds with the gears' speed in the old and new gear; (d) HPA pressure; (e) vehicle
speed and (f) acceleration of the PHHV beside the original truck. Needs Debian's python3-h5py and
python3-matplotlib (/usr/bin/python3). With --ekf: the clutch disc's speed and the clutch torque during
the engagement, true (simulated), estimated by the EKF (±2σ band) and predicted by the model alone.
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
    ap.add_argument("--ekf", action="store_true", help="plot the EKF's clutch estimates (needs --estimator ekf)")
    ap.add_argument("--out")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ("_ekf" if args.ekf else "") + ".png"
    with h5py.File(args.file, "r") as f:
        print(style.save_png((transient.gear_shift_ekf if args.ekf else transient.gear_shift)(f), out))


if __name__ == "__main__":
    main()
