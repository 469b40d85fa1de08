"""Driveline vibration (chapter 4) and the quarter car (§7.5): a figure per result file of
  hhv modal -o m.h5                   natural frequencies and mode shapes (Table 4.3, Fig. 4.7-4.13)
  hhv excitation engine|hpm -o e.h5   torque over one period and its order spectrum (Fig. 4.2, 4.4, 4.5)
  hhv response ... -o r.h5            response to 1 N·m mean excitation over speed (Fig. 4.16)
  hhv sensitivity ... -o s.h5         FRF of every DOF for each parameter value (Fig. 4.17, 4.18)
  hhv quarter-car ... -o q.h5         the four road FRFs (Fig. 7.12)
  hhv frf ... -o f.h5                 receptance of every DOF (Fig. 4.14, 4.15)"""
import numpy as np

from hhvplot import style

QUARTER_CAR = (("sprung_acceleration", "sprung mass acceleration [(m/s²)/m]"),
               ("unsprung_acceleration", "unsprung mass acceleration [(m/s²)/m]"),
               ("suspension_deflection", "suspension deflection [m/m]"),
               ("tyre_deflection", "tyre deflection [m/m]"))


def _text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def dof_names(f, group):
    return _text(f[group].attrs["dof_names"]).split(",")


def modes(f, summary, expected=None):
    """Natural frequencies (log scale; beside the thesis's where given) and the mode shapes of the
    lowest modes. `summary` is the command's JSON; `expected` {mode index: thesis Hz}."""
    hz = np.array(summary["damped_natural_frequencies_Hz"])
    names = summary["dof_names"]
    shapes = f["/modes/shapes_plot"][()]
    fig, ax = style.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [1, 1.4]})
    idx = np.arange(len(hz))
    ax[0].semilogy(idx[1:], hz[1:], "o-", label="hhv (damped |λ|/2π)")
    if expected:
        k = sorted(expected)
        ax[0].semilogy(k, [expected[i] for i in k], "s", mfc="none", ms=9, label="thesis")
    ax[0].set_xlabel("mode")
    ax[0].set_ylabel("natural frequency [Hz]")
    ax[0].set_xticks(idx[1:])
    style.legend(ax[0])
    shown = [i for i in range(1, len(hz))][:5]
    for i in shown:
        ax[1].plot(range(len(names)), shapes[:, i] if shapes.shape[0] == len(names) else shapes[i], "o-",
                   label=f"mode {i}: {hz[i]:.1f} Hz")
    ax[1].set_xticks(range(len(names)))
    ax[1].set_xticklabels(names, rotation=40, ha="right")
    ax[1].set_ylabel("mode shape, normalized [1]")
    style.legend(ax[1], ncol=2)
    fig.tight_layout()
    return fig


def excitation(f):
    fig, (a, b) = style.subplots(1, 2, figsize=(11, 4))
    a.plot(f["/excitation/angle_deg"][()], f["/excitation/torque_Nm"][()], label="torque")
    a.set_xlabel("crank (engine) or shaft (HPM) angle [deg]")
    a.set_ylabel("torque [N·m]")
    orders, amps = f["/spectrum/orders"][()], f["/spectrum/amplitudes_Nm"][()]
    keep = orders <= (12 if _text(f["/excitation"].attrs["source"]) == "engine" else 40)
    b.bar(orders[keep], amps[keep], width=0.4, label="harmonic amplitude")
    b.set_xlabel("order [1]")
    b.set_ylabel("amplitude [N·m]")
    style.legend(a)
    style.legend(b)
    fig.tight_layout()
    return fig


def _lines(ax, x, rows, labels, xlabel, ylabel, logy=True):
    for r, n in zip(rows, labels):
        ax.plot(x, r, label=n)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    style.legend(ax)


def response(f):
    fig, ax = style.subplots(figsize=(7, 5))
    _lines(ax, f["/series/source_speed_rpm"][()], f["/response/amplitude"][()], dof_names(f, "/response"),
           "source speed [rpm]", "amplitude [rad per N·m mean torque]")
    ax.set_xscale("log")
    fig.tight_layout()
    return fig


def sensitivity(f):
    dofs = dof_names(f, "/points")
    vals = [k for k in f["/points"].keys() if k.isdigit()]
    fig, axes = style.subplots(2, (len(dofs) + 1) // 2, figsize=(12, 6), squeeze=False)
    fr = f["/frf/frequencies_Hz"][()]
    pv = [k for k in f["/points"].keys() if k.endswith("_kg") or k.endswith("_rad")]
    values = f["/points/" + pv[0]][()] if pv else range(len(vals))
    for d, name in enumerate(dofs):
        a = axes.flat[d]
        for i in sorted(vals, key=int):
            a.semilogy(fr, f[f"/points/{i}/frf_amplitude"][()][d], label=f"{values[int(i)]:g}")
        a.set_title(name)
        a.set_xlabel("frequency [Hz]")
        a.set_ylabel("receptance [rad/(N·m)]")
    style.legend(axes.flat[0])
    fig.tight_layout()
    return fig


def quarter_car(f, label="hhv"):
    fig, axes = style.subplots(2, 2, figsize=(10, 7))
    fr = f["/frf/frequencies_Hz"][()]
    for a, (key, ylabel) in zip(axes.flat, QUARTER_CAR):
        a.plot(fr, f["/frf/" + key][()], label=label)
        a.set_xscale("log")
        a.set_xlabel("frequency [Hz]")
        a.set_ylabel(ylabel)
        style.legend(a)
    fig.tight_layout()
    return fig


def frf(f):
    fig, ax = style.subplots(figsize=(7, 5))
    _lines(ax, f["/frf/frequencies_Hz"][()], f["/frf/amplitude"][()], dof_names(f, "/frf"), "frequency [Hz]",
           "receptance [rad/(N·m)]")
    fig.tight_layout()
    return fig


def figure(f):
    """The figure of any of the files above but a modal one (which needs its summary: `modes`), or None."""
    if "excitation" in f:
        return excitation(f)
    if "response" in f:
        return response(f)
    if "points" in f and "frf" in f:
        return sensitivity(f)
    if "quarter_car" in f:
        return quarter_car(f)
    if "frf" in f:
        return frf(f)
    return None
