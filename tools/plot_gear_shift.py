#!/usr/bin/python3
"""Plot of a power-on gear shift (thesis Fig. 6.6 / 6.7 analogue) from `hhv gearshift --compare -o F.h5`.

    tools/plot_gear_shift.py shift.h5 [--out fig6_6.png]

(a) engine and HPM torque; (b) engine clutch and synchronizer torque; (c) engine, clutch disc and AMT
input shaft speeds with the gears' speed in the old and new gear; (d) HPA pressure; (e) vehicle
speed and (f) acceleration of the PHHV beside the original truck. Needs Debian's python3-h5py and
python3-matplotlib (/usr/bin/python3).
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


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out")
    args = ap.parse_args()
    out = args.out or args.file.rsplit(".", 1)[0] + ".png"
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
