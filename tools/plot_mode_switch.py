#!/usr/bin/python3
"""Plots of the mode switch (thesis Fig. 5.7 and Fig. 5.10 analogues) from `hhv mode-switch -o` files.

    tools/plot_mode_switch.py run.h5 [--out fig5_7.png]            one run: Fig. 5.7
    tools/plot_mode_switch.py sweep.h5 --sweep [--out fig5_10.png]  an --r sweep: Fig. 5.10

Fig. 5.7: (a) engine, clutch-disc speeds; (b) engine clutch torque and its capacity; (c) engine and
HPM torque; (d) vehicle acceleration; (e) HPA pressure; (f) vehicle speed and its target, with the
phase boundaries. Fig. 5.10: the cranking's jerk and peak clutch torque (the phase the LQR controls), the switch's
RMS jerk, clutch work, switch time, hydraulic energy and speed error against r. Needs Debian's python3-h5py and python3-matplotlib (/usr/bin/python3).
"""
import argparse
import json

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def phase_edges(series):
    phase = series["phase"][:]
    t = series["time_s"][:]
    return t[1:][np.diff(phase) != 0]


def plot_run(f, out):
    s = f["series"]
    t = s["time_s"][:]
    rpm = 60 / (2 * np.pi)
    fig, ax = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
    ax = ax.ravel()
    ax[0].plot(t, s["speed_engine_rad_per_s"][:] * rpm, label="engine")
    ax[0].plot(t, s["speed_clutch_rad_per_s"][:] * rpm, label="engine clutch disc")
    ax[0].set_ylabel("speed [rpm]")
    ax[1].plot(t, -s["torque_engine_clutch_Nm"][:], label="clutch torque on the disc (−)")
    ax[1].plot(t, s["engine_clutch_capacity_Nm"][:], "--", label="capacity μF_nR_cN_c")
    ax[1].set_ylabel("torque [N·m]")
    ax[2].plot(t, s["engine_torque_Nm"][:], label="engine")
    ax[2].plot(t, s["hpm_torque_Nm"][:], label="HPM shaft")
    ax[2].set_ylabel("torque [N·m]")
    ax[3].plot(t, s["vehicle_acceleration_m_per_s2"][:])
    ax[3].set_ylabel("vehicle acceleration [m/s²]")
    ax[4].plot(t, s["hpa_pressure_Pa"][:] / 1e6)
    ax[4].set_ylabel("HPA pressure [MPa]")
    ax[5].plot(t, s["vehicle_speed_m_per_s"][:] * 3.6, label="vehicle")
    ax[5].plot(t, s["target_speed_m_per_s"][:] * 3.6, "--", label="target, eq (5.28)")
    ax[5].set_ylabel("speed [km/h]")
    edges = phase_edges(s)
    lo = max(0.0, edges[0] - 0.5) if len(edges) else t[0]
    hi = min(t[-1], edges[-1] + 0.7) if len(edges) else t[-1]
    for a in ax:
        for e in edges:
            a.axvline(e, color="grey", lw=0.6, ls=":")
        a.set_xlim(lo, hi)
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    for a in ax[4:]:
        a.set_xlabel("time [s]")
    fig.suptitle("PHHV mode switch (thesis Fig. 5.7 analogue); dotted: phase boundaries")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def plot_sweep(f, out):
    runs = sorted(f["runs"].keys(), key=int)
    rows = [json.loads(f["runs"][k]["summary"].attrs["json"]) for k in runs]
    r = [row["r"] for row in rows]
    keys = [("cranking_max_abs_jerk_m_per_s3", "cranking max |jerk| [m/s³]"),
            ("cranking_rms_jerk_m_per_s3", "cranking RMS jerk [m/s³]"),
            ("cranking_peak_clutch_torque_Nm", "cranking peak clutch torque [N·m]"),
            ("rms_jerk_m_per_s3", "switch RMS jerk [m/s³]"),
            ("clutch_work_J", "clutch work [J]"), ("duration_s", "switch time [s]"),
            ("hydraulic_energy_kJ", "hydraulic energy [kJ]"), ("max_speed_error_kmh", "max speed error [km/h]")]
    fig, ax = plt.subplots(2, 4, figsize=(15, 7))
    for a, (k, label) in zip(ax.ravel(), keys):
        a.plot(r, [row[k] for row in rows], "o-")
        a.set_xscale("log")
        a.set_xlabel("LQR weight r")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    fig.suptitle("Mode-switch quality against the LQR weight r (thesis Fig. 5.10 analogue)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--sweep", action="store_true", help="the file holds an --r sweep (/runs/<k>)")
    ap.add_argument("--out", help="PNG to write (default: the file name with .png)")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ".png"
    with h5py.File(args.file, "r") as f:
        (plot_sweep if args.sweep else plot_run)(f, out)
    print(out)


if __name__ == "__main__":
    main()
