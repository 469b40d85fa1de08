"""Energy management (chapter 3) from `hhv compare -o F.h5`: the four runs of Table 3.1 (original
truck and PHHV, each by DP and by the rule-based EMS) over the cycle, and a --mass-sweep's fuel
and reduction against the vehicle's mass (Fig. 3.19)."""
import numpy as np

from hhvplot import style

RUNS = (("original", "dp", "original, DP"), ("original", "rule", "original, rule-based"),
        ("phhv", "dp", "PHHV, DP"), ("phhv", "rule", "PHHV, rule-based"))


def _fuel_pressure_speed(f, runs):
    """Cumulative fuel of `runs` ((group, label, dashed)), the HPA pressure of those of the PHHV and
    the speed the runs followed, over time: one figure, three panels."""
    fig, ax = style.subplots(3, 1, figsize=(11, 8.5), sharex=True)
    for group, label, dashed in runs:
        s = f[f"{group}/series"]
        t, ls = s["time_s"][()], "--" if dashed else "-"
        ax[0].plot(t, np.cumsum(s["fuel_g"][()]), ls=ls, label=label)
        if group.startswith("/phhv/"):
            ax[1].plot(t, s["pressure_MPa"][()], ls=ls, lw=1.0, label=label)
    s = f["/phhv/dp/series"]
    ax[2].plot(s["time_s"][()], s["speed_kmh"][()], "k", lw=0.8, label="cycle (as followed)")
    ax[0].set_ylabel("cumulative fuel [g]")
    ax[1].set_ylabel("HPA pressure [MPa]")
    ax[2].set_ylabel("speed [km/h]")
    ax[2].set_xlabel("time [s]")
    for a in ax:
        style.legend(a)
    return fig


def compare(f):
    """Cumulative fuel of the four runs, the PHHV's HPA pressure and the speed (Fig. 3.1, 3.10)."""
    fig = _fuel_pressure_speed(f, [(f"/{v}/{s}", label, s != "dp") for v, s, label in RUNS])
    fig.tight_layout()
    return fig


def mass_sweep(f):
    """Fuel of the four runs and the PHHV's reduction against the mass (Fig. 3.19)."""
    p = {k: f["/points/" + k][()] for k in f["/points"].keys()}
    m = p["mass_kg"]
    fig, ax = style.subplots(1, 2, figsize=(11, 4.2))
    for key, label in (("original_dp_g", "original, DP"), ("original_rule_g", "original, rule-based"),
                       ("phhv_dp_g", "PHHV, DP"), ("phhv_rule_g", "PHHV, rule-based")):
        ax[0].plot(m, p[key], "o-" if "dp" in key else "s--", label=label)
    ax[0].set_xlabel("vehicle mass [kg]")
    ax[0].set_ylabel("fuel, PHHV eq (3.17)-corrected [g]")
    ax[1].plot(m, 100 * p["reduction_dp"], "o-", label="DP")
    ax[1].plot(m, 100 * p["reduction_rule"], "s--", label="rule-based")
    ax[1].set_xlabel("vehicle mass [kg]")
    ax[1].set_ylabel("PHHV fuel reduction [%]")
    style.legend(ax[0])
    style.legend(ax[1])
    fig.tight_layout()
    return fig


STRATEGIES = ("rule", "ecms", "aecms", "mpc")
PARTS = (("braking_constraint", "braking constraint"), ("end_pressure_valuation", "end-pressure valuation"),
         ("gear_choice", "gear choice"), ("traction_allocation", "traction allocation"), ("remainder", "remainder"))


def strategies(f):
    """The PHHV's cumulative fuel and HPA pressure under the DP and each practical strategy of an
    `hhv compare --strategies ...` file (docs/ems.md)."""
    runs = [("/phhv/dp", "DP", False)] + [(f"/phhv/{s}", s, True) for s in STRATEGIES if f"/phhv/{s}/series" in f]
    return style.title(_fuel_pressure_speed(f, runs), "The PHHV under the DP and the practical strategies")


def has_decomposition(f):
    return any(f"gap_decomposition.{s}" in f["/summary"] for s in STRATEGIES)


def decomposition(f):
    """Each strategy's fuel gap to the DP with ideal braking, in its parts (`hhv compare --decompose`,
    controllers/gap_decomposition.hpp): a stacked bar per strategy, a part below zero under the axis."""
    names = [s for s in STRATEGIES if f"gap_decomposition.{s}" in f["/summary"]]
    fig, ax = style.subplots(figsize=(7.5, 4.2))
    x = np.arange(len(names))
    up, down = np.zeros(len(names)), np.zeros(len(names))
    for key, label in PARTS:
        v = np.array([100 * f["/summary"][f"gap_decomposition.{s}"].attrs[key] for s in names])
        base = np.where(v >= 0, up, down)
        ax.bar(x, v, 0.6, bottom=base, label=label)
        up += np.where(v >= 0, v, 0)
        down += np.where(v < 0, v, 0)
    total = [100 * f["/summary"][f"gap_decomposition.{s}"].attrs["total"] for s in names]
    ax.plot(x, total, "k_", ms=28, mew=2, label="total gap")
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xticks(x, names)
    ax.set_ylabel("fuel above the DP with ideal braking [%]")
    style.legend(ax, loc="upper right")
    cycle = f["/summary"].attrs.get("cycle", "")
    cycle = cycle.decode() if isinstance(cycle, bytes) else cycle
    return style.title(fig, f"The practical strategies' gaps in parts, {cycle}")
