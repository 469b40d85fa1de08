#!/usr/bin/env python3
"""The JSON output of every `hhv` command, documented in one place: docs/cli.md.

Each command below runs once with small inputs and `--json`; its output's keys (nested objects as
`a.b`, arrays of objects as `a[].b`, objects keyed by a number as `a.<key>`) make the command's
table, with each key's JSON type. The energy audit, the object many commands share, is documented
once with the meaning of each term (AUDIT_TERMS).

    tools/cli_reference.py --hhv build/hhv --write docs/cli.md   regenerate the page
    tools/cli_reference.py --hhv build/hhv --check docs/cli.md   exit 1 naming each difference
                                                                 (ctest CliReference.Check)

Exit 77 (ctest's skip) when the reference data the runs read (../shared/data) is absent.
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

# (command, arguments of its small run); "{out}" is a scratch directory. The runs take about 2 s.
COMMANDS = [
    ("cycle info", "cycle info nedc"),
    ("power", "power --cycle nedc"),
    ("dp", "dp --cycle ece15 --grid-pressure 21 --grid-displacement 11 --threads 1"),
    ("simulate", "simulate --strategy ecms --cycle ece15 --grid-pressure 21 --grid-displacement 11 --threads 1"),
    ("compare", "compare --cycle ece15 --grid-pressure 21 --grid-displacement 11 --threads 1"),
    ("calibrate-rule", "calibrate-rule --cycles ece15 --global-evaluations 4 --local-evaluations 2 --threads 1"),
    ("sweep", "sweep data/studies/smoke.toml -o {out}/sweep.h5 --threads 1 --quiet"),
    ("maps", "maps -o {out}/maps.h5"),
    ("dp-example dpm-hev", "dp-example dpm-hev --grid-soc 21 --grid-u 11"),
    ("modal", "modal"),
    ("frf", "frf --points 20"),
    ("response", "response --points 10"),
    ("sensitivity", "sensitivity --parameter mass --values 3300,7000 --points 20"),
    ("excitation engine", "excitation engine --speed-rpm 1500"),
    ("excitation hpm", "excitation hpm --speed-rpm 1500"),
    ("quarter-car", "quarter-car --points 20"),
    ("launch", "launch --end-time 2"),
    ("mode-switch", "mode-switch --end-time 4"),
    ("gearshift", "gearshift"),
    ("gearshift --estimator ekf", "gearshift --estimator ekf --runs 2"),
    ("shift-capability", "shift-capability --cycle ece15 --grid-pressure 21 --grid-displacement 11 --threads 1"),
    ("ihv-study", "ihv-study --cycle ece15 --grid-soc 11 --grid-pressure 9 --oil-volume-points 9 --threads 1"),
    ("experiments", "experiments"),
    ("reproduce", "reproduce --quick --only quarter_car_fig7_12 -o {out}/reproduce"),
]

# The terms of the two energy audits (controllers/energy_audit.hpp, controllers/ev_run.hpp), kWh
# unless named otherwise.
AUDIT_TERMS = {
    "engine_shaft_work_kWh": "source: Σ T_e ω_e Δt, net (motoring counts negative)",
    "transition_work_kWh": "source: work of clutch and gear transitions",
    "accumulator_release_kWh": "source: the exact stored energy the HPA and LPA gave, eq (2.16), from the first and last pressures",
    "kinetic_energy_change_kWh": "sink: ½ M_eq (v_end² − v_start²) from the cycle, less the capped shortfall",
    "capped_kinetic_shortfall_kWh": "the kinetic energy `--cap-demand` withheld (not a residual)",
    "capped_rotating_shortfall_kWh": "the switched inertias' share of the capped trace's jumps",
    "rotating_energy_change_kWh": "sink: rotating energy change of the switched inertias (engine group, HPM)",
    "road_load_work_kWh": "sink: Σ F_L(v) v Δt, eq (2.2)",
    "mechanical_brake_work_kWh": "sink: friction brakes",
    "mesh_losses_kWh": "sink: gear mesh losses",
    "slip_losses_kWh": "sink: clutch slip",
    "hpm_losses_kWh": "sink: the HPM's losses",
    "transition_loss_kWh": "sink: losses of clutch and gear transitions",
    "sources_kWh": "Σ of the sources",
    "sinks_kWh": "Σ of the sinks",
    "residual_kWh": "sources − sinks (< 0: the run created energy)",
    "energy_cycled_kWh": "½ Σ of the terms' magnitudes: the residual's scale",
    "residual_relative": "residual / energy cycled (1); within 0.1 % on every shipped cycle",
    "engine_motoring_deficit_kWh": "friction a fuel-cut coupled engine did not pay: must be 0",
    "battery_kWh": "EV source: chemical energy drawn, from the end SoCs",
    "kinetic_kWh": "EV sink: kinetic energy change from the cycle",
    "road_load_kWh": "EV sink: eq (2.2) along the cycle",
    "brakes_kWh": "EV sink: friction brakes",
    "machine_losses_kWh": "EV sink: electric machines and inverters",
    "transmission_losses_kWh": "EV sink: reducers and the IHM gears",
    "hydraulic_losses_kWh": "EV sink: IHMs and CHM",
    "battery_losses_kWh": "EV sink: I²R and coulombic losses",
    "hydraulic_storage_kWh": "EV sink: the HPA and LPA's stored-energy change, exact from the end pressures",
    "auxiliaries_kWh": "EV sink: auxiliary load",
}

HEADER = """# The JSON output of `hhv`

Every command that computes prints a one-line summary, or with `--json` one JSON object (an array
for `hhv experiments`). This page lists every key of each, as the command writes it: it is
generated from runs of the commands (`tools/cli_reference.py --hhv build/hhv --write docs/cli.md`),
and ctest `CliReference.Check` fails when a command's keys and this page differ.

Conventions: a key's unit is in its name (`fuel_g`, `p_final_MPa`, `energy_kWh`, `speed_kmh`,
`_per_s`; `1` where a number has no unit); a `share` or `rate` is a fraction in [0, 1]; a `gap` or
`reduction` is a fraction too (0.05 = 5 %); `_corrected` fuel is corrected for the HPA's end state
by eq (3.17). Nested objects are written `a.b`, arrays of objects `a[].b`, objects keyed by a gear
or a number `a.<key>`. What the quantities mean is in the command's own document: [EMS](ems.md),
[design studies](design-studies.md), [vibration](vibration.md), [transient
control](transient-control.md), [IHV case study](ihv-case-study.md), [reproduce](reproduce.md).
"""

TYPES = {dict: "object", list: "array", str: "string", bool: "boolean", int: "number", float: "number",
         type(None): "null"}
AUDIT = "[energy audit](#the-energy-audit-object)"
AUDIT_SECTION = "the energy audit object"


def is_audit(value):
    return isinstance(value, dict) and "residual_relative" in value and "energy_cycled_kWh" in value


def flatten(value, prefix, out, audit):
    """(key path, type) of every leaf and object of a JSON value into `out`, in document order; an
    energy audit is one entry, its keys go to `audit`."""
    if prefix and is_audit(value):
        out.setdefault(prefix, AUDIT)
        for k, v in value.items():
            audit.setdefault(k, TYPES[type(v)])
    elif isinstance(value, dict):
        if prefix:
            out.setdefault(prefix, "object")
        numbered = value and all(re.fullmatch(r"[0-9.eE+-]+", k) for k in value)
        for k, v in value.items():
            flatten(v, prefix + ".<key>" if numbered else (f"{prefix}.{k}" if prefix else k), out, audit)
    elif isinstance(value, list) and any(isinstance(v, dict) for v in value):
        out.setdefault(prefix, "array of objects")
        for v in value:
            flatten(v, prefix + "[]", out, audit)
    elif isinstance(value, list):
        kinds = sorted({TYPES[type(v)] for v in value}) or ["number"]
        out.setdefault(prefix, "array of " + "/".join(kinds))
    else:
        out.setdefault(prefix, TYPES[type(value)])


def run(hhv, args, source, scratch):
    argv = [hhv] + args.format(out=scratch).split() + ["--json"]
    r = subprocess.run(argv, cwd=source, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        sys.exit(f"cli-reference: `hhv {args} --json` exited {r.returncode}: {r.stderr.strip()}")
    return json.loads(r.stdout)


def generated(hhv, source):
    """{section: {key: type}}: one per command, and the energy audit's."""
    sections, audit = {}, {}
    with tempfile.TemporaryDirectory() as scratch:
        for name, args in COMMANDS:
            keys = {}
            flatten(run(hhv, args, source, scratch), "", keys, audit)
            keys.pop("", None)  # the top level: an object, or the array of `hhv experiments`
            sections[name] = keys
    sections[AUDIT_SECTION] = audit
    return sections


def page_text(sections):
    lines = [HEADER]
    for name, args in COMMANDS:
        lines += [f"## `hhv {name}`", "", f"From `hhv {args.replace('{out}', 'OUT')} --json`.", "",
                  "| key | type |", "|---|---|"]
        lines += [f"| `{k}` | {t} |" for k, t in sections[name].items()]
        lines.append("")
    lines += ["## The energy audit object", "",
              "Every `energy_audit` above: the run's energy balance from independent quantities (the",
              "cycle's kinetic energy, the road load, the accumulators' exact stored-energy change, the",
              "losses), in kWh; a truck run's terms, or an EV's (`hhv ihv-study`).", "",
              "| key | type | meaning |", "|---|---|---|"]
    for k, t in sections[AUDIT_SECTION].items():
        lines.append(f"| `{k}` | {t} | {AUDIT_TERMS.get(k, '')} |")
    return "\n".join(lines) + "\n"


def documented(path):
    """{section: {key: type}} of a page."""
    sections, current = {}, None
    for line in open(path, encoding="utf-8"):
        heading = line.strip()
        if heading == "## The energy audit object":
            current = sections.setdefault(AUDIT_SECTION, {})
            continue
        m = re.match(r"^## `hhv (.+)`$", heading)
        if m:
            current = sections.setdefault(m.group(1), {})
            continue
        m = re.match(r"^\| `([^`]+)` \| ([^|]+) \|", line)
        if m and current is not None:
            current[m.group(1)] = m.group(2).strip()
    return sections


def differences(path, sections):
    page = documented(path) if os.path.exists(path) else {}
    out = []
    for name, keys in sections.items():
        doc = page.get(name)
        if doc is None:
            out.append(f"{path}: no section for {name}")
            continue
        out += [f"{path}: {name}: `{k}` ({t}) is written but not documented" for k, t in keys.items() if k not in doc]
        out += [f"{path}: {name}: `{k}` is {t}, documented as {doc[k]}" for k, t in keys.items()
                if k in doc and doc[k] != t]
        out += [f"{path}: {name}: `{k}` is documented but no longer written" for k in doc if k not in keys]
    missing = [k for k in sections[AUDIT_SECTION] if k not in AUDIT_TERMS]
    out += [f"tools/cli_reference.py: AUDIT_TERMS has no meaning for `{k}`" for k in missing]
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--hhv", required=True, help="the built hhv binary")
    parser.add_argument("--source", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
                        help="the source tree (the runs start there)")
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--write", metavar="PAGE", help="regenerate PAGE")
    group.add_argument("--check", metavar="PAGE", help="compare PAGE with the commands' keys")
    args = parser.parse_args()
    source = os.path.abspath(args.source)
    shared = os.environ.get("HHV_SHARED_DATA") or os.path.join(source, "..", "shared", "data")
    if not os.path.isdir(shared):
        print(f"cli-reference: skipped: the reference data {shared} is absent")
        return 77
    sections = generated(os.path.abspath(args.hhv), source)
    if args.write:
        tmp = args.write + ".tmp"
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(page_text(sections))
        os.replace(tmp, args.write)
        return 0
    problems = differences(args.check, sections)
    for p in problems:
        print(p)
    if problems:
        print(f"cli-reference: {len(problems)} difference(s); regenerate: tools/cli_reference.py --hhv HHV --write {args.check}")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
