#!/usr/bin/python3
"""`hhv reproduce --quick` in a real browser (ctest Reproduce.QuickPageInChromium).

Runs the quick reproduction into a scratch directory, then checks the page:
  - every experiment ran (exit 0) and has a section with at least one figure, none failed to draw;
  - the page is self-contained: no script, no stylesheet or image fetched from anywhere;
  - headless Chromium renders it without a console error (--enable-logging=stderr);
  - every figure, laid out alone in a cell of a grid page and rendered by Chromium to PNG, is not
    blank: enough non-white pixels and more than a few distinct colours.
The screenshots are kept in the scratch directory's shots/ with --keep DIR.
Exit 77 (ctest's skip) when Chromium or the reference data is absent.

    tests/experiments/reproduce_page_test.py --hhv build/hhv [--keep DIR]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.image  # noqa: E402
import numpy as np  # noqa: E402

CELL_W, CELL_H, COLUMNS = 640, 480, 4
FIGURE = re.compile(r'<figure class="hhv-figure" data-experiment="([^"]+)">(.*?)</figure>', re.S)


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def render(browser, page, png, width, height):
    """Chromium's screenshot of `page`; its stderr (console messages with --enable-logging)."""
    r = subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                        "--enable-logging=stderr", "--v=0", f"--window-size={width},{height}",
                        f"--screenshot={png}", "file://" + os.path.abspath(page)],
                       capture_output=True, text=True, timeout=120)
    if r.returncode != 0 or not os.path.exists(png):
        raise SystemExit(f"chromium failed on {page} (exit {r.returncode}): {r.stderr[-2000:]}")
    return r.stderr


def console_errors(log):
    """Lines of Chromium's log that are the page's console messages or script errors."""
    return [line for line in log.splitlines() if "CONSOLE" in line or "Uncaught" in line]


def grid_page(figures, path):
    """One absolutely positioned, clipped cell per figure's SVG, so each lands at a known place."""
    cells = []
    for i, (_, svg) in enumerate(figures):
        x, y = (i % COLUMNS) * CELL_W, (i // COLUMNS) * CELL_H
        cells.append(f'<div style="position:absolute;left:{x}px;top:{y}px;width:{CELL_W - 10}px;'
                     f'height:{CELL_H - 10}px;overflow:hidden">{svg}</div>')
    with open(path, "w", encoding="utf-8") as f:
        f.write('<!DOCTYPE html><html><head><meta charset="utf-8"><style>body{margin:0;background:#fff}'
                'svg{width:100%;height:auto;display:block}</style></head><body>' + "".join(cells) + "</body></html>")
    rows = (len(figures) + COLUMNS - 1) // COLUMNS
    return COLUMNS * CELL_W, rows * CELL_H


def blank_cells(png, figures):
    image = matplotlib.image.imread(png)[..., :3]
    out = []
    for i, (name, _) in enumerate(figures):
        x, y = (i % COLUMNS) * CELL_W, (i // COLUMNS) * CELL_H
        cell = image[y:y + CELL_H - 10, x:x + CELL_W - 10]
        inked = float(np.mean(np.any(cell < 0.9, axis=-1)))
        colours = len(np.unique((cell * 255).astype(np.uint8).reshape(-1, 3), axis=0))
        if inked < 0.02 or colours < 8:
            out.append(f"{name} (figure {i}): {100 * inked:.1f} % of its pixels inked, {colours} colours")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hhv", required=True)
    ap.add_argument("--keep", help="write the report and the screenshots here instead of a scratch directory")
    args = ap.parse_args()
    browser = chromium()
    if browser is None:
        print("reproduce page test: skipped: no chromium (scripts/install-deps.sh installs it)")
        return 77
    shared = os.environ.get("HHV_SHARED_DATA", "")
    if shared and not os.path.isdir(shared):
        print(f"reproduce page test: skipped: the reference data {shared} is absent")
        return 77

    work = args.keep or tempfile.mkdtemp(prefix="hhv-reproduce-")
    os.makedirs(work, exist_ok=True)
    try:
        out = os.path.join(work, "report")
        run = subprocess.run([args.hhv, "reproduce", "--quick", "--json", "--quiet", "-o", out],
                             capture_output=True, text=True, timeout=600)
        if run.returncode != 0:
            print(f"hhv reproduce --quick exit {run.returncode}: {run.stderr}")
            return 1
        summary = json.loads(run.stdout)
        results = json.load(open(os.path.join(out, "results.json"), encoding="utf-8"))
        page = open(os.path.join(out, "index.html"), encoding="utf-8").read()
        problems = []

        figures = FIGURE.findall(page)
        drawn = {name for name, _ in figures}
        for e in results["experiments"]:
            if e["exit_code"] != 0:
                problems.append(f"{e['name']}: exit {e['exit_code']}: {e['error']}")
            if e["name"] not in drawn:
                problems.append(f"{e['name']}: no figure in the page")
            if f'id="{e["name"]}"' not in page:
                problems.append(f"{e['name']}: no section in the page")
        if "could not be drawn" in page:
            problems.append("a figure could not be drawn")
        for pattern in (r"<script", r"<link", r"<img", r'(src|href)="(https?:|//)', r"url\((?!#)", r"@import"):
            if re.search(pattern, page):
                problems.append(f"the page is not self-contained: it has {pattern}")

        shots = os.path.join(work, "shots")
        os.makedirs(shots, exist_ok=True)
        log = render(browser, os.path.join(out, "index.html"), os.path.join(shots, "page.png"), 1400, 2400)
        problems += [f"console: {line}" for line in console_errors(log)]
        grid = os.path.join(shots, "figures.html")
        width, height = grid_page(figures, grid)
        log = render(browser, grid, os.path.join(shots, "figures.png"), width, height)
        problems += [f"console (figures): {line}" for line in console_errors(log)]
        problems += [f"blank figure: {b}" for b in blank_cells(os.path.join(shots, "figures.png"), figures)]

        counts = summary["agreement_counts"]
        print(f"hhv reproduce --quick: {summary['experiments']} experiments in {summary['seconds']:.1f} s, report "
              f"{summary['report_seconds']:.1f} s; {len(figures)} figures; thesis figures: {counts['agrees']} agree, "
              f"{counts['differs']} differ, {counts['not_reproducible']} not reproducible, {counts['missing']} missing")
        for p in problems:
            print("FAIL:", p)
        return 1 if problems else 0
    finally:
        if not args.keep:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
