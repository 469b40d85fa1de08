#!/usr/bin/env python3
"""The module include graph of hhv: which module's sources include which module's headers.

Modules are core, plant (core/plant/), control (controllers/control/), dp, vibration, controllers,
transient (controllers/transient/), design, experiments and python (the Python package's bindings); an edge A -> B means a file of A
includes a header of B. The allowed direction (docs/architecture.md) is
core <- plant <- {dp, controllers, vibration} <- design <- experiments <- python, plus dp <- controllers,
vibration <- controllers, core <- control <- transient <- {vibration, plant} and transient <- design. Prints the edges with their counts and every edge against that direction
(the exit status is 1 if there is one). --dot writes the graph in Graphviz's format.

    tools/include_graph.py [--dot FILE]
"""
import argparse
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ORDER = ["core", "plant", "control", "dp", "vibration", "controllers", "transient", "design", "experiments", "python"]
FOLDERS = ["core", "dp", "vibration", "controllers", "design", "experiments", "python"]
# may use: each module and the modules it may include
ALLOWED = {
    "core": {"core"},
    "plant": {"plant", "core"},
    "dp": {"dp", "plant", "core"},
    "vibration": {"vibration", "plant", "core"},
    "control": {"control", "core"},
    "controllers": {"controllers", "control", "dp", "vibration", "plant", "core"},
    "transient": {"transient", "control", "vibration", "plant", "core"},
    "design": {"design", "transient", "controllers", "control", "dp", "vibration", "plant", "core"},
    "experiments": set(ORDER) - {"python"},
    "python": set(ORDER),
}
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')


def module_of(path: str) -> str | None:
    parts = pathlib.PurePosixPath(path).parts
    if not parts or parts[0] not in ORDER:
        return None
    if parts[0] == "core" and len(parts) > 2 and parts[1] == "plant":
        return "plant"
    if parts[0] == "controllers" and len(parts) > 2 and parts[1] in ("control", "transient"):
        return parts[1]
    return parts[0]


def edges():
    found = {}
    for top in FOLDERS:
        folder = ROOT / top
        if not folder.is_dir():
            continue
        for f in folder.rglob("*"):
            if f.suffix not in (".hpp", ".cpp"):
                continue
            src = module_of(f.relative_to(ROOT).as_posix())
            for line in f.read_text(encoding="utf-8").splitlines():
                m = INCLUDE.match(line)
                if not m:
                    continue
                dst = module_of(m.group(1))
                if dst is None or dst == src:
                    continue
                found.setdefault((src, dst), []).append(f"{f.relative_to(ROOT)} -> {m.group(1)}")
    return found


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dot", help="write the graph as Graphviz dot to this file")
    args = ap.parse_args()
    found = edges()
    bad = [(a, b) for (a, b) in found if b not in ALLOWED[a]]
    for (a, b), where in sorted(found.items(), key=lambda e: (ORDER.index(e[0][0]), ORDER.index(e[0][1]))):
        print(f"{a:12s} -> {b:12s} {len(where):4d} includes{'   NOT ALLOWED' if (a, b) in bad else ''}")
    for a, b in bad:
        for w in found[(a, b)]:
            print(f"  upward: {w}", file=sys.stderr)
    if args.dot:
        lines = ["digraph hhv {", "  rankdir=BT;"]
        lines += [f'  "{a}" -> "{b}" [label="{len(w)}"{", color=red" if (a, b) in bad else ""}];'
                  for (a, b), w in sorted(found.items())]
        pathlib.Path(args.dot).write_text("\n".join(lines + ["}"]) + "\n", encoding="utf-8")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
