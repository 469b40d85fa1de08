#!/usr/bin/env python3
"""Runs the shell examples of README.md, so that they cannot rot (ctest ReadmeExamples.Run).

Every fenced block whose info string is `sh` is an example: its lines run as one bash script
(`set -euo pipefail`, so a failing command fails the example), with `hhv` on PATH the built binary,
in a fresh directory holding links to the project's `data/` and `tools/` and an empty `results/`.
A comment line just before the fence marks a block that is not run by ctest, with the reason:

    <!-- readme-examples: slow (a full-grid DP on a long cycle) -->      run only with --all
    <!-- readme-examples: not run (needs MPI hosts) -->                  never run

Plain fences (no `sh`) are synopses with [optional] parts, never run. Exit 0 when every example
ran, 1 naming the README line of the first that failed, 77 (ctest's skip) when the reference data
the examples use (../shared/data) is absent.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

MARK = re.compile(r"<!--\s*readme-examples:\s*(slow|not run)\s*\((.*)\)\s*-->")


def examples(readme):
    """(line number, mark, reason, text) of every ```sh block."""
    lines = open(readme, encoding="utf-8").read().split("\n")
    out = []
    i = 0
    while i < len(lines):
        if lines[i].strip() == "```sh":
            start = i + 1
            j = start
            while j < len(lines) and lines[j].strip() != "```":
                j += 1
            k = i - 1
            while k >= 0 and not lines[k].strip():
                k -= 1
            m = MARK.search(lines[k]) if k >= 0 else None
            out.append((start, m.group(1) if m else None, m.group(2) if m else "", "\n".join(lines[start:j])))
            i = j
        i += 1
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hhv", required=True, help="the built hhv binary")
    parser.add_argument("--source", required=True, help="the project's source directory")
    parser.add_argument("--all", action="store_true", help="run the examples marked slow too")
    parser.add_argument("--timeout", type=float, default=300, help="seconds per example")
    args = parser.parse_args()

    source = os.path.abspath(args.source)
    shared = os.environ.get("HHV_SHARED_DATA") or os.path.join(source, "..", "shared", "data")
    if not os.path.isdir(shared):
        print(f"readme-examples: skipped: the reference data {shared} is absent")
        return 77
    failures = 0
    for line, mark, reason, text in examples(os.path.join(source, "README.md")):
        if mark == "not run" or (mark == "slow" and not args.all):
            print(f"README.md:{line}: not run ({mark}: {reason})")
            continue
        with tempfile.TemporaryDirectory(prefix="hhv-readme-") as work:
            bin_dir = os.path.join(work, ".bin")
            os.mkdir(bin_dir)
            os.symlink(os.path.abspath(args.hhv), os.path.join(bin_dir, "hhv"))
            for name in ("data", "tools"):
                os.symlink(os.path.join(source, name), os.path.join(work, name))
            os.mkdir(os.path.join(work, "results"))
            env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"])
            env.setdefault("HHV_DATA_PATH", os.path.abspath(shared))
            began = time.monotonic()
            try:
                run = subprocess.run(["bash", "-c", "set -euo pipefail\n" + text], cwd=work, env=env,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                     timeout=args.timeout)
                status = run.returncode
                err = run.stderr
            except subprocess.TimeoutExpired:
                status, err = "timeout", f"more than {args.timeout:g} s"
            seconds = time.monotonic() - began
            if status == 0:
                print(f"README.md:{line}: ran in {seconds:.1f} s")
            else:
                failures += 1
                last = [l for l in err.strip().split("\n") if l][-3:]
                print(f"README.md:{line}: FAILED (exit {status}) after {seconds:.1f} s:\n  " + "\n  ".join(last))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
