#!/usr/bin/python3
"""Plot of the HPM's torque-compensation capability (thesis Fig. 6.11-6.13 analogue) from
`hhv shift-capability -o F.h5`.

    tools/plot_shift_capability.py cap.h5 [--out fig6_13.png]

One panel per cycle: the traction force each gear change needs (the engine's wheel force before it)
against the vehicle speed, with the HPM's available force at each evaluated pressure and at the
pressure the rule-based run had (markers: compensable or not). Needs Debian's python3-h5py and
python3-matplotlib (/usr/bin/python3).
"""
import argparse
import os
import sys

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import capability, style  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ".png"
    with h5py.File(args.file, "r") as f:
        print(style.save_png(capability.shift_capability(f), out))


if __name__ == "__main__":
    main()
