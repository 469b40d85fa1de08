"""Design studies (thesis §2.3, Fig. 2.8): `hhv sweep` results as fuel over the two swept keys
(contours; the designs that miss the §2.3.2 braking requirement hatched, its limit in red; the
optimum and the best design meeting the constraints marked), one panel per strategy when the study
ran both the DP and the rule-based EMS; a one-axis sweep as curves; `hhv optimize` results as the
evaluated designs over the first two variables, coloured by objective, with the best one marked
and the Pareto front when there is one."""
import numpy as np
from matplotlib.patches import Patch

from hhvplot import style


def table(f, group):
    g = f[group]
    cols = g.attrs["columns"]
    cols = cols.decode() if isinstance(cols, bytes) else cols
    return {c: g[c][()] for c in cols.split(",")}


def study_keys(t):
    """The design keys of a /points table: the columns between `point` and `objective_L_per_100km`."""
    cols = list(t.keys())
    return cols[1:cols.index("objective_L_per_100km")]


def label(key):
    """hpa.gas_volume_L -> 'HPA gas volume [L]'."""
    section, _, name = key.rpartition(".")
    words, _, unit = name.rpartition("_")
    return f"{section.upper()} {words.replace('_', ' ')} [{unit}]" if words else key


def two_axes(t, keys, name):
    """Fuel over two swept keys (Fig. 2.8): contours per strategy, the braking limit, the optima."""
    kx, ky = keys
    xs, ys = np.unique(t[kx]), np.unique(t[ky])
    # "fuel_g" is the objective's strategy: the rule's when the study ran the rule alone
    rule_only = any(c.endswith(".rule_fuel_g") for c in t) and "rule_fuel_g" not in t
    panels = [("fuel_g", "rule-based EMS" if rule_only else "DP")]
    if "rule_fuel_g" in t:
        panels.append(("rule_fuel_g", "rule-based EMS"))
    fig, axes = style.subplots(1, len(panels), figsize=(7 * len(panels), 5.2), squeeze=False)
    for ax, (col, title) in zip(axes[0], panels):
        z, ok, margin = (np.full((len(ys), len(xs)), np.nan) for _ in range(3))
        for i in range(len(t[kx])):
            a, b = np.searchsorted(xs, t[kx][i]), np.searchsorted(ys, t[ky][i])
            z[b, a] = t[col][i]
            ok[b, a] = t["meets_constraints"][i]
            margin[b, a] = t["brake_margin"][i]
        cs = ax.contourf(xs, ys, z, levels=14, cmap="viridis_r")
        ax.contour(xs, ys, z, levels=cs.levels, colors="k", linewidths=0.3)
        fig.colorbar(cs, ax=ax, label=f"{title} fuel, eq (3.17)-corrected [g]")
        if np.isfinite(margin).all() and margin.min() < 0 < margin.max():
            # brake_margin is smooth in the design: its zero is the §2.3.2 limit between grid points
            ax.contourf(xs, ys, margin, levels=[margin.min() - 1, 0], colors="none", hatches=["//"])
            ax.contour(xs, ys, margin, levels=[0], colors="r", linewidths=1.2)
        other = (ok == 0) & (margin >= 0)  # missing another constraint (volume, mass)
        if other.any():
            gx, gy = np.meshgrid(xs, ys)
            ax.plot(gx[other], gy[other], "kx", ms=6, label="misses a volume/mass limit")
        best = int(np.nanargmin(z))
        ax.plot(xs[best % len(xs)], ys[best // len(xs)], "w*", ms=14, mec="k", label=f"optimum {np.nanmin(z):.1f} g")
        zc = np.where(ok == 1, z, np.nan)
        if np.isfinite(zc).any():
            bc = int(np.nanargmin(zc))
            ax.plot(xs[bc % len(xs)], ys[bc // len(xs)], "ro", ms=9, mec="k",
                    label=f"best meeting the constraints {np.nanmin(zc):.1f} g")
        ax.set_xlabel(label(kx))
        ax.set_ylabel(label(ky))
        ax.set_title(f"{name}: {title} fuel")
        handles, _ = ax.get_legend_handles_labels()
        if np.isfinite(margin).all() and margin.min() < 0:
            handles.append(Patch(fill=False, hatch="//", label="the HPM cannot brake at z at P_min (§2.3.2)"))
        ax.legend(handles=handles, loc="lower left", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    return fig


def one_axis(t, key, name):
    """Fuel over one swept key, per strategy."""
    fig, ax = style.subplots(figsize=(7, 4.5))
    order = np.argsort(t[key])
    ax.plot(t[key][order], t["fuel_g"][order], "o-", label="DP")
    if "rule_fuel_g" in t:
        ax.plot(t[key][order], t["rule_fuel_g"][order], "s-", label="rule-based EMS")
    ax.set_xlabel(label(key))
    ax.set_ylabel("fuel, eq (3.17)-corrected [g]")
    ax.set_title(name)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    return fig


def optimization(f, name):
    """An optimization's evaluated designs over its first two variables (and its Pareto front)."""
    h = table(f, "/history")
    cols = list(h.keys())
    keys = cols[cols.index("run") + 1:cols.index("objective_L_per_100km")]  # eval, run, design keys, ...
    if len(keys) < 2:
        raise ValueError(f"{name}: plotting an optimization needs two design variables")
    front = table(f, "/front") if "/front" in f else None
    fig, axes = style.subplots(1, 2 if front else 1, figsize=(14 if front else 7, 5), squeeze=False)
    ax = axes[0][0]
    feas = h["feasible"] == 1
    sc = ax.scatter(h[keys[0]][feas], h[keys[1]][feas], c=h["objective_L_per_100km"][feas], cmap="viridis_r", s=25)
    ax.plot(h[keys[0]], h[keys[1]], "k-", lw=0.3, alpha=0.5)
    fig.colorbar(sc, ax=ax, label="objective [L/100 km]")
    if front:
        ax.plot(front[keys[0]], front[keys[1]], "r^-", ms=9, label="Pareto front (one point per volume limit)")
        fx = axes[0][1]
        fx.plot(front["gas_volume_L"], front["objective_L_per_100km"], "r^-", ms=9)
        for v, o, e in zip(front["gas_volume_L"], front["objective_L_per_100km"], front["eps_gas_volume_max_L"]):
            fx.annotate(f"V ≤ {e:g} L", (v, o), textcoords="offset points", xytext=(6, 6), fontsize=8)
        fx.set_xlabel("HPA gas volume of the optimum [L]")
        fx.set_ylabel("objective [L/100 km]")
        fx.set_title(f"{name}: fuel against accumulator size (ε-constraint)")
        fx.grid(alpha=0.3)
    best = f["/summary"].attrs.get("best_objective_L_per_100km")
    design = [f["/summary/best_design"].attrs[k] for k in keys] if "/summary/best_design" in f else None
    if design is not None:
        ax.plot(*design, "w*", ms=15, mec="k", label=f"best {float(best):.4g} L/100 km")
    ax.set_xlabel(label(keys[0]))
    ax.set_ylabel(label(keys[1]))
    ax.set_title(f"{name}: evaluated designs")
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def figure(f, name):
    """The figure of a sweep (/points) or optimization (/history) result file."""
    if "/history" in f:
        return optimization(f, name)
    if "/points" in f:
        t = table(f, "/points")
        keys = study_keys(t)
        return two_axes(t, keys[:2], name) if len(keys) >= 2 else one_axis(t, keys[0], name)
    raise ValueError(f"{name}: neither a sweep (/points) nor an optimization (/history) result")
