#!/usr/bin/python3
"""tools/plot_compare.py on a small `hhv compare --strategies ecms --decompose` file: the three
figures are written and none is blank (ctest PlotCompare.WritesEveryFigure)."""
import argparse
import os
import subprocess
import sys
import tempfile

import matplotlib.image

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--hhv", required=True)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as d:
        h5 = os.path.join(d, "c.h5")
        subprocess.run([args.hhv, "compare", "--cycle", "ece15", "--grid-pressure", "21", "--grid-displacement", "11",
                        "--threads", "1", "--strategies", "rule,ecms", "--decompose", "--quiet", "-o", h5],
                       check=True, stdout=subprocess.DEVNULL)
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "plot_compare.py"), h5], check=True,
                       stdout=subprocess.DEVNULL)
        for name in ("runs", "strategies", "decomposition"):
            png = os.path.join(d, f"c_{name}.png")
            if not os.path.exists(png):
                sys.exit(f"plot_compare: {png} not written")
            image = matplotlib.image.imread(png)
            if image[..., :3].std() < 0.05:
                sys.exit(f"plot_compare: {png} is blank (pixel std {image[..., :3].std():.3f})")
    print("plot_compare: runs, strategies and decomposition written, none blank")
    return 0


if __name__ == "__main__":
    sys.exit(main())
