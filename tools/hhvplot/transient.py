"""The time-domain runs of chapters 5 and 6: the mode switch (`hhv mode-switch`, Fig. 5.7, and its
--r sweep, Fig. 5.10) and the power-on gear shift (`hhv gearshift`, Fig. 6.6/6.7, and its EKF,
Fig. 6.8-6.10). Dotted vertical lines: the phase boundaries."""
import json

import numpy as np

from hhvplot import style

RPM = 60 / (2 * np.pi)


def phase_edges(series):
    phase = series["phase"][:]
    t = series["time_s"][:]
    return t[1:][np.diff(phase) != 0]


def _phase_panels(ax, edges, lo, hi):
    """Every panel of a 3 x 2 transient figure: the phase boundaries dotted, the time window, the
    legend; time labels on the bottom row."""
    for a in ax:
        for e in edges:
            a.axvline(e, color="grey", lw=0.6, ls=":")
        a.set_xlim(lo, hi)
        style.legend(a)
    for a in ax[4:]:
        a.set_xlabel("time [s]")


def mode_switch(f):
    """One `hhv mode-switch` run (Fig. 5.7): speeds, torques, acceleration, HPA pressure, speed."""
    s = f["series"]
    t = s["time_s"][:]
    rpm = 60 / (2 * np.pi)
    fig, ax = style.subplots(3, 2, figsize=(12, 10), sharex=True)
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
    _phase_panels(ax, edges, lo, hi)
    fig.suptitle("PHHV mode switch (thesis Fig. 5.7 analogue); dotted: phase boundaries")
    fig.tight_layout()
    return fig


def mode_switch_sweep(f):
    """An `hhv mode-switch --r ...` sweep (Fig. 5.10): the switch's quality against r."""
    runs = sorted(f["runs"].keys(), key=int)
    rows = [json.loads(f["runs"][k]["summary"].attrs["json"]) for k in runs]
    r = [row["r"] for row in rows]
    keys = [("cranking_max_abs_jerk_m_per_s3", "cranking max |jerk| [m/s³]"),
            ("cranking_rms_jerk_m_per_s3", "cranking RMS jerk [m/s³]"),
            ("cranking_peak_clutch_torque_Nm", "cranking peak clutch torque [N·m]"),
            ("rms_jerk_m_per_s3", "switch RMS jerk [m/s³]"),
            ("clutch_work_J", "clutch work [J]"), ("duration_s", "switch time [s]"),
            ("hydraulic_energy_kJ", "hydraulic energy [kJ]"), ("max_speed_error_kmh", "max speed error [km/h]")]
    fig, ax = style.subplots(2, 4, figsize=(15, 7))
    for a, (k, label) in zip(ax.ravel(), keys):
        a.plot(r, [row[k] for row in rows], "o-")
        a.set_xscale("log")
        a.set_xlabel("LQR weight r")
        a.set_ylabel(label)
    fig.suptitle("Mode-switch quality against the LQR weight r (thesis Fig. 5.10 analogue)")
    fig.tight_layout()
    return fig


def runs(f):
    if "runs" in f:
        return {name: f["runs"][name]["series"] for name in f["runs"]}
    return {"phhv": f["series"]}


def gear_shift_ekf(f):
    """The EKF's clutch estimates during the engagement (Fig. 6.8-6.10)."""
    e = f["ekf"]
    s = runs(f).get("phhv", next(iter(runs(f).values())))
    t, te = s["time_s"][:], e["time_s"][:]
    fig, ax = style.subplots(2, 1, figsize=(9, 7), sharex=True)
    for a, true, est, sig, ol, label in (
            (ax[0], s["speed_clutch_rad_per_s"][:] * RPM, e["clutch_speed_estimate_rad_per_s"][:] * RPM,
             e["clutch_speed_sigma_rad_per_s"][:] * RPM, e["open_loop_clutch_speed_rad_per_s"][:] * RPM,
             "clutch disc speed [rpm]"),
            (ax[1], s["torque_engine_clutch_Nm"][:], e["clutch_torque_estimate_Nm"][:],
             e["clutch_torque_sigma_Nm"][:], e["open_loop_clutch_torque_Nm"][:], "clutch torque [N·m]")):
        a.plot(t, true, "k", lw=1.2, label="true (simulated)")
        a.plot(te, est, label="EKF")
        a.fill_between(te, est - 2 * sig, est + 2 * sig, alpha=0.25, label="EKF ±2σ")
        a.plot(te, ol, "--", label="model alone")
        a.set_ylabel(label)
        a.set_xlim(te[0] - 0.02, te[-1] + 0.02)
        style.legend(a)
    ax[1].set_xlabel("time [s]")
    fig.suptitle("EKF estimates during the clutch engagement (thesis Fig. 6.8-6.10 analogue)")
    fig.tight_layout()
    return fig


def gear_shift(f):
    """A power-on shift (Fig. 6.6/6.7): torques, speeds, HPA pressure, and the vehicle's speed and
    acceleration beside the original truck's."""
    r = runs(f)
    s = r.get("phhv", next(iter(r.values())))
    t = s["time_s"][:]
    phase = s["phase"][:]
    shift = t[phase >= 2]
    lo, hi = shift[0] - 0.3, t[np.argmax(phase == 8)] + 0.5 if (phase == 8).any() else t[-1]
    fig, ax = style.subplots(3, 2, figsize=(12, 10), sharex=True)
    ax = ax.ravel()
    ax[0].plot(t, s["engine_torque_Nm"][:], label="engine")
    ax[0].plot(t, s["hpm_torque_Nm"][:], label="HPM shaft")
    ax[0].set_ylabel("torque [N·m]")
    ax[1].plot(t, s["torque_engine_clutch_Nm"][:], label="engine clutch (engine → disc)")
    ax[1].plot(t, s["synchronizer_torque_Nm"][:], label="synchronizer (on the input shaft)")
    ax[1].set_ylabel("torque [N·m]")
    gear = s["gear"][:]
    ax[2].plot(t, s["speed_engine_rad_per_s"][:] * RPM, label="engine")
    ax[2].plot(t, s["speed_clutch_rad_per_s"][:] * RPM, label="clutch disc")
    ax[2].plot(t, s["speed_input_rad_per_s"][:] * RPM, "--", label="AMT input shaft")
    ax[2].set_ylabel("speed [rpm]")
    ax[3].plot(t, s["hpa_pressure_Pa"][:] / 1e6)
    ax[3].set_ylabel("HPA pressure [MPa]")
    for name, series in r.items():
        ax[4].plot(series["time_s"][:], series["vehicle_speed_m_per_s"][:] * 3.6, label=name)
        ax[5].plot(series["time_s"][:], series["vehicle_acceleration_m_per_s2"][:], label=name)
    ax[4].set_ylabel("vehicle speed [km/h]")
    ax[5].set_ylabel("vehicle acceleration [m/s²]")
    _phase_panels(ax, phase_edges(s), lo, hi)
    fig.suptitle(f"Power-on shift {int(gear[0])}→{int(gear[-1])} (thesis Fig. 6.6/6.7 analogue); dotted: phases")
    fig.tight_layout()
    return fig
