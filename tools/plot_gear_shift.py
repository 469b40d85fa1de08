#!/usr/bin/python3
"""Plots of a power-on gear shift from `hhv gearshift [--compare] [--estimator ekf] -o F.h5`.

    tools/plot_gear_shift.py shift.h5 [--out fig6_6.png]        the shift (Fig. 6.6 / 6.7 analogue)
    tools/plot_gear_shift.py shift.h5 --ekf [--out fig6_10.png]  the EKF's clutch estimates (Fig. 6.10)

(a) engine and HPM torque; (b) engine clutch and synchronizer torque; (c) engine, clutch disc and AMT
input shaft speeds with the gears' speed in the old and new gear; (d) HPA pressure; (e) vehicle
speed and (f) acceleration of the PHHV beside the original truck. Needs Debian's python3-h5py and
python3-matplotlib (/usr/bin/python3). With --ekf: the clutch disc's speed and the clutch torque during
the engagement, true (simulated), estimated by the EKF (±2σ band) and predicted by the model alone.
"""
import argparse

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

RPM = 60 / (2 * np.pi)


def runs(f):
    if "runs" in f:
        return {name: f["runs"][name]["series"] for name in f["runs"]}
    return {"phhv": f["series"]}


def plot_ekf(f, out):
    e = f["ekf"]
    s = runs(f).get("phhv", next(iter(runs(f).values())))
    t, te = s["time_s"][:], e["time_s"][:]
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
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
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    ax[1].set_xlabel("time [s]")
    fig.suptitle("EKF estimates during the clutch engagement (thesis Fig. 6.8-6.10 analogue)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--ekf", action="store_true", help="plot the EKF's clutch estimates (needs --estimator ekf)")
    ap.add_argument("--out")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ("_ekf" if args.ekf else "") + ".png"
    if args.ekf:
        with h5py.File(args.file, "r") as f:
            plot_ekf(f, out)
        print(out)
        return
    with h5py.File(args.file, "r") as f:
        r = runs(f)
        s = r.get("phhv", next(iter(r.values())))
        t = s["time_s"][:]
        phase = s["phase"][:]
        shift = t[phase >= 2]
        lo, hi = shift[0] - 0.3, t[np.argmax(phase == 8)] + 0.5 if (phase == 8).any() else t[-1]
        fig, ax = plt.subplots(3, 2, figsize=(12, 10), sharex=True)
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
        edges = t[1:][np.diff(phase) != 0]
        for a in ax:
            for e in edges:
                a.axvline(e, color="grey", lw=0.6, ls=":")
            a.set_xlim(lo, hi)
            a.grid(alpha=0.3)
            if a.get_legend_handles_labels()[0]:
                a.legend(fontsize=8)
        for a in ax[4:]:
            a.set_xlabel("time [s]")
        fig.suptitle(f"Power-on shift {int(gear[0])}→{int(gear[-1])} (thesis Fig. 6.6/6.7 analogue); dotted: phases")
        fig.tight_layout()
        fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
