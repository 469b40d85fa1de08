#!/usr/bin/python3
"""Renders the page of `hhv reproduce`: DIR/index.html from DIR/results.json and the result files
in DIR/data/ (written by hhv reproduce, experiments/reproduce.hpp).

    /usr/bin/python3 tools/report.py DIR

One self-contained page (figures as inline SVG, no script, nothing fetched): the run's agreement
counts, then a section per thesis chapter; per experiment hhv's figure beside what the thesis's
figure shows, the table of the thesis's published numbers (thesis value, hhv value, unit,
tolerance, agreement), the inputs that differ from the thesis's and the command that reproduces
it. Written to a temporary name and renamed. Exit 1 (after writing the page) when a figure of an
experiment that ran could not be drawn. Debian's python3 with python3-matplotlib and python3-h5py.
"""
import html
import json
import math
import os
import sys
import traceback

import h5py

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from hhvplot import capability, ems, ihv, style, sweep, transient, vibration  # noqa: E402

CHAPTERS = {
    2: "Powertrain modelling and parameter design",
    3: "Energy management strategy design",
    4: "Powertrain vibration analysis",
    5: "Mode switching control",
    6: "Power-on gear shifting control",
    7: "Case study: an in-wheel drive electric hydraulic hybrid vehicle",
    0: "Cross-checks with other tools",
}


def _thesis_modes(experiment):
    """{mode index: thesis Hz} of a modal experiment's expected figures."""
    out = {}
    for fig in experiment["figures"]:
        if fig["key"].startswith("damped_natural_frequencies_Hz.") and fig["thesis"] is not None:
            out[int(fig["key"].rsplit(".", 1)[1])] = fig["thesis"]
    return out


def _dpm(f, summary, experiment):
    s = f["/series"]
    fig, ax = style.subplots(2, 1, figsize=(10, 6), sharex=True)
    t = s["time_s"][()]
    ax[0].plot(t, s["soc"][()], label=f"hhv, fuel {summary['fuel_kg']:.6f} kg")
    ax[0].set_ylabel("state of charge [1]")
    ax[1].plot(t, s["speed_mps"][()] * 3.6, "k", lw=0.8, label="cycle")
    ax[1].set_ylabel("speed [km/h]")
    ax[1].set_xlabel("time [s]")
    style.legend(ax[0])
    style.legend(ax[1])
    fig.tight_layout()
    return fig


# experiment name -> [(figure function (h5 file, summary, experiment) -> Figure, caption)]
FIGURES = {
    "hpa_design_fig2_8": [(lambda f, s, e: sweep.figure(f, "hhv"),
                           "hhv's Fig. 2.8: DP fuel over the HPA's minimum pressure and gas volume")],
    "hpa_sizing_optimum": [(lambda f, s, e: sweep.optimization(f, "NLopt COBYLA"),
                            "§2.3.2: the designs the optimizer evaluated, the least-fuel one meeting the braking "
                            "requirement starred")],
    "fuel_economy_table3_1": [(lambda f, s, e: ems.compare(f),
                               "hhv's Fig. 3.1 and 3.10: cumulative fuel of the four runs of Table 3.1 and the "
                               "PHHV's HPA pressure")],
    "mass_sweep_fig3_19": [(lambda f, s, e: ems.mass_sweep(f),
                            "hhv's Fig. 3.19: fuel and the PHHV's reduction from no load to full load")],
    "driveline_modes_table4_3": [(lambda f, s, e: vibration.modes(f, s, _thesis_modes(e)),
                                  "hhv's Table 4.3 and Fig. 4.7: natural frequencies beside the thesis's, and the "
                                  "lowest mode shapes")],
    "driveline_modes_table4_5": [(lambda f, s, e: vibration.modes(f, s, _thesis_modes(e)),
                                  "hhv's Table 4.5 and Fig. 4.12: the 6-DOF model's frequencies and mode shapes, "
                                  "hybrid mode")],
    "driveline_modes_table4_6": [(lambda f, s, e: vibration.modes(f, s, _thesis_modes(e)),
                                  "hhv's Table 4.6 and Fig. 4.13: the 6-DOF model in HPM driving mode")],
    "engine_excitation_fig4_5": [(lambda f, s, e: vibration.excitation(f),
                                  "hhv's Fig. 4.5 (engine): torque over one cycle and its order spectrum at 900 rpm")],
    "hpm_excitation_fig4_5": [(lambda f, s, e: vibration.excitation(f),
                               "hhv's Fig. 4.5 (HPM): torque ripple over one revolution and its order spectrum")],
    "mode_switch_fig5_7": [(lambda f, s, e: transient.mode_switch(f),
                            "hhv's Fig. 5.7: the mode switch; dotted lines are the phase boundaries")],
    "mode_switch_weight_fig5_10": [(lambda f, s, e: transient.mode_switch_sweep(f),
                                    "hhv's Fig. 5.10: the switch's quality against the LQR weight r")],
    "gear_shift_fig6_6": [(lambda f, s, e: transient.gear_shift(f),
                           "hhv's Fig. 6.6: the 3-4 power-on upshift, the PHHV beside the original truck")],
    "shift_capability_fig6_13": [(lambda f, s, e: capability.shift_capability(f),
                                  "hhv's Fig. 6.13: traction needed at each gear change against the HPM's")],
    "ihv_energy_table7_4": [(lambda f, s, e: ihv.energy(f, figsize=(11, 6)),
                             "hhv's Fig. 7.10: battery energy and SoC of the CEV, IEV and IHV")],
    "quarter_car_fig7_12": [(lambda f, s, e: vibration.quarter_car(f, "IHV"),
                             "hhv's Fig. 7.12 (IHV only): the quarter vehicle's road FRFs")],
    "dpm_hev_crosscheck": [(_dpm, "the optimal SoC trajectory of DPM's HEV example on hhv's DP engine")],
}

CSS = """
body{font-family:sans-serif;margin:0 auto;max-width:1500px;padding:0 16px 40px;color:#222;font-size:14px}
h1{margin:18px 0 4px} h2{border-bottom:2px solid #446;padding-bottom:3px;margin-top:36px}
h3{margin:22px 0 6px} code{background:#f3f3f3;padding:1px 4px;border-radius:3px;font-size:13px}
.counts span{display:inline-block;padding:3px 10px;margin:2px 6px 2px 0;border-radius:4px}
.pair{display:flex;gap:18px;align-items:flex-start;flex-wrap:wrap}
figure{margin:0;flex:3 1 640px;min-width:0} figure svg{width:100%;height:auto;display:block}
figcaption{font-size:13px;color:#333;margin-top:4px}
.thesis{flex:1 1 260px;background:#f6f6fb;border-left:4px solid #557;padding:8px 12px;font-size:13px}
table{border-collapse:collapse;margin:8px 0;font-size:13px} td,th{border:1px solid #ccc;padding:3px 7px}
th{background:#eee;text-align:left} td.num{text-align:right;font-variant-numeric:tabular-nums}
.agrees{background:#d9f2d9} .differs{background:#f9e0b8} .notrep{background:#e4e4e4} .missing{background:#f6c6c6}
.failed{background:#f6c6c6;border-left:4px solid #b00;padding:6px 10px} .note{color:#555;font-size:13px}
"""

CLASS = {"agrees": "agrees", "differs": "differs", "not_reproducible": "notrep", "missing": "missing"}


def fmt(value, unit):
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if unit == "1":  # fractions are shown in percent, as the thesis gives them
        return f"{100 * value:.3g} %"
    return f"{value:.5g}"


def tolerance(fig):
    if fig["not_reproducible"]:
        return "—"
    if fig["tolerance_percent"] > 0:
        return f"±{fig['tolerance_percent']:g} %"
    if fig["unit"] == "1":
        points = 100 * fig["tolerance"]
        return "exactly" if points == 0 else f"±{points:g} point" + ("" if points == 1 else "s")
    return "exactly" if fig["tolerance"] == 0 else f"±{fig['tolerance']:g} {fig['unit']}"


def figures_table(experiment):
    if not experiment["figures"]:
        return '<p class="note">The thesis prints no number for this figure; compare the shapes.</p>'
    rows = ["<tr><th>figure</th><th>source</th><th>thesis</th><th>hhv</th><th>unit</th><th>tolerance</th>"
            "<th>agreement</th></tr>"]
    for fig in experiment["figures"]:
        agreement = fig["agreement"].replace("_", " ")
        if fig["not_reproducible"]:
            agreement += ": " + fig["not_reproducible"]
        unit = "%" if fig["unit"] == "1" else fig["unit"]
        rows.append(
            f'<tr><td>{html.escape(fig["label"])}<br><code>{html.escape(fig["key"])}</code></td>'
            f'<td>{html.escape(fig["source"])}</td><td class="num">{fmt(fig["thesis"], fig["unit"])}</td>'
            f'<td class="num">{fmt(fig["hhv"], fig["unit"])}</td><td>{html.escape(unit)}</td>'
            f'<td>{tolerance(fig)}</td><td class="{CLASS[fig["agreement"]]}">{html.escape(agreement)}</td></tr>')
    return "<table>" + "".join(rows) + "</table>"


def draw(directory, experiment, errors):
    """The experiment's figures as HTML (<figure> with inline SVG), or a note why there is none."""
    name = experiment["name"]
    if experiment["exit_code"] != 0:
        return ""
    out = []
    summary_path = os.path.join(directory, experiment["summary_file"])
    with open(summary_path, encoding="utf-8") as s:
        summary = json.load(s)
    for function, caption in FIGURES.get(name, []):
        try:
            with h5py.File(os.path.join(directory, experiment["result_file"]), "r") as f:
                svg = style.svg(function(f, summary, experiment))
            out.append(f'<figure class="hhv-figure" data-experiment="{name}">{svg}'
                       f'<figcaption>{html.escape(caption)}</figcaption></figure>')
        except Exception:  # a figure that cannot be drawn is a bug: reported, the page still written
            errors.append(f"{name}: {traceback.format_exc()}")
            out.append(f'<div class="failed">the figure could not be drawn: '
                       f'{html.escape(traceback.format_exc().splitlines()[-1])}</div>')
    if not out:
        out.append('<p class="note">no figure for this experiment</p>')
    return "".join(out)


def section(directory, experiment, errors):
    e = experiment
    command = "hhv " + " ".join(e["command"]) + f" --json -o {e['name']}.h5"
    parts = [f'<h3 id="{e["name"]}">{html.escape(e["reference"])} <span class="note">({e["name"]}, '
             f'{e["seconds"]:.1f} s)</span></h3>',
             f'<p>{html.escape(e["summary"])}</p>']
    if e["exit_code"] != 0:
        parts.append(f'<div class="failed">The command failed (exit {e["exit_code"]}): {html.escape(e["error"])} '
                     f'(log: <code>{html.escape(e["log_file"])}</code>)</div>')
    parts.append(f'<div class="pair">{draw(directory, e, errors)}'
                 f'<div class="thesis"><b>The thesis:</b> {html.escape(e["thesis_figure"])}</div></div>')
    parts.append(figures_table(e))
    if e["inputs_note"]:
        parts.append(f'<p class="note"><b>Inputs:</b> {html.escape(e["inputs_note"])}</p>')
    parts.append(f"<p>Reproduce: <code>{html.escape(command)}</code></p>")
    return "\n".join(parts)


def counts_html(counts, failed):
    return ('<p class="counts">'
            f'<span class="agrees">{counts["agrees"]} agree</span>'
            f'<span class="differs">{counts["differs"]} differ</span>'
            f'<span class="notrep">{counts["not_reproducible"]} not reproducible</span>'
            f'<span class="missing">{counts["missing"]} missing</span>'
            f'<span class="{"failed" if failed else "agrees"}">{failed} experiment{"" if failed == 1 else "s"} '
            'failed</span></p>')


def page(directory, results, errors):
    experiments = results["experiments"]
    mode = "quick (coarse grids, short studies)" if results["quick"] else "full"
    body = [f"<h1>hhv reproduce: the thesis beside hhv</h1>",
            f'<p class="note">hhv {html.escape(results["tool_version"])} ({html.escape(results["git_commit"])}), '
            f"{mode} run, {len(experiments)} experiments in {results['seconds']:.1f} s. Thesis figures against "
            "hhv's, each within the tolerance the study registry states (experiments/experiment.hpp):</p>",
            counts_html(results["agreement_counts"], results["experiments_failed"])]
    toc = []
    for chapter, title in CHAPTERS.items():
        chosen = [e for e in experiments if e["chapter"] == chapter]
        if not chosen:
            continue
        label = f"Chapter {chapter}: {title}" if chapter else title
        toc.append(f'<li><a href="#chapter{chapter}">{html.escape(label)}</a></li>')
        body.append(f'<h2 id="chapter{chapter}">{html.escape(label)}</h2>')
        body.extend(section(directory, e, errors) for e in chosen)
    body.insert(3, "<ul>" + "".join(toc) + "</ul>")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>hhv reproduce</title><style>" + CSS + "</style></head><body>\n" + "\n".join(body) +
            "\n</body></html>\n")


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[0] + "\nusage: report.py DIR", file=sys.stderr)
        return 2
    directory = sys.argv[1]
    with open(os.path.join(directory, "results.json"), encoding="utf-8") as f:
        results = json.load(f)
    errors = []
    text = page(directory, results, errors)
    out = os.path.join(directory, "index.html")
    tmp = f"{out}.tmp-{os.getpid()}"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, out)
    for e in errors:
        print(e, file=sys.stderr)
    if errors:
        print(f"report.py: {len(errors)} figure(s) could not be drawn", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
