#!/usr/bin/python3
"""Plots of the in-wheel case study (thesis Fig. 7.4, 7.6-7.10 analogues) from `hhv ihv-study -o F.h5`.

    tools/plot_ihv_study.py study.h5 [--out PREFIX]

Writes PREFIX_working_points.png (CEV front/rear CEM, IEV front/rear IEM, IHV front/rear IHM, and
the IHV's CEM and CHM: speed against torque, coloured by the machine's power), PREFIX_hpa.png (the
IHV's HPA pressure and gas volume, Fig. 7.8) and PREFIX_energy.png (cumulative battery energy and
SoC of the three vehicles, Fig. 7.10). Needs Debian's python3-h5py and python3-matplotlib
(/usr/bin/python3).
"""
import argparse
import json

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def scatter(ax, speed, torque, title):
    moving = np.abs(torque) > 1e-6
    ax.scatter(speed[moving], torque[moving], s=4, alpha=0.5)
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("torque [N m]")
    ax.set_title(f"{title} ({moving.sum()} working points)")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--out")
    args = ap.parse_args()
    prefix = args.out or args.file.rsplit(".", 1)[0]
    with h5py.File(args.file, "r") as f:
        summary = json.loads(f["summary"].attrs["json"])
        s = {k: f[k]["series"] for k in ("cev", "iev", "ihv")}

        fig, ax = plt.subplots(2, 4, figsize=(22, 9))
        for col, (kind, label) in enumerate((("cev", "CEM"), ("iev", "IEM"), ("ihv", "IHM"))):
            g = s[kind]
            scatter(ax[0, col], g["front_speed_rpm"][:], g["front_torque_Nm"][:], f"{kind.upper()} front {label}")
            scatter(ax[1, col], g["rear_speed_rpm"][:], g["rear_torque_Nm"][:], f"{kind.upper()} rear {label}")
        g = s["ihv"]
        scatter(ax[0, 3], g["cem_speed_rpm"][:], g["cem_torque_Nm"][:], "IHV CEM")
        scatter(ax[1, 3], g["chm_speed_rpm"][:], g["chm_torque_Nm"][:], "IHV CHM")
        fig.suptitle(f"Working points on {summary['cycle']} (Fig. 7.4, 7.6, 7.7, 7.9 analogues)")
        fig.tight_layout()
        fig.savefig(prefix + "_working_points.png", dpi=110)

        fig, ax = plt.subplots(3, 1, figsize=(12, 9), sharex=True)
        t = g["time_s"][:]
        ax[0].plot(t, g["speed_kmh"][:], color="k", lw=0.8)
        ax[0].set_ylabel("speed [km/h]")
        ax[1].plot(t, g["hpa_pressure_MPa"][:])
        ax[1].set_ylabel("HPA pressure [MPa]")
        ax[2].plot(t, g["hpa_gas_volume_L"][:])
        ax[2].set_ylabel("HPA gas volume [L]")
        ax[2].set_xlabel("time [s]")
        fig.suptitle("IHV accumulator during the cycle (Fig. 7.8 analogue)")
        fig.tight_layout()
        fig.savefig(prefix + "_hpa.png", dpi=110)

        fig, ax = plt.subplots(2, 1, figsize=(12, 8), sharex=True)
        for kind in ("cev", "iev", "ihv"):
            g = s[kind]
            t = g["time_s"][:]
            dt = np.diff(np.append(t, t[-1] + (t[-1] - t[-2])))
            e = np.cumsum(g["battery_power_kW"][:] * dt) / 3600.0
            ax[0].plot(t, e, label=f"{kind.upper()} {summary[kind]['energy_kWh']:.2f} kWh")
            ax[1].plot(t, g["soc"][:], label=kind.upper())
        ax[0].set_ylabel("battery energy at the terminals [kWh]")
        ax[0].legend()
        ax[1].set_ylabel("SoC")
        ax[1].set_xlabel("time [s]")
        ax[1].legend()
        fig.suptitle(
            f"Energy and SoC (Fig. 7.10 analogue): IHV vs CEV {100 * summary['ihv_vs_cev']:+.1f} % "
            f"(thesis +40 %), IHV vs IEV {100 * summary['ihv_vs_iev']:+.1f} % (thesis +34 %)")
        fig.tight_layout()
        fig.savefig(prefix + "_energy.png", dpi=110)
    print(prefix + "_working_points.png", prefix + "_hpa.png", prefix + "_energy.png")


if __name__ == "__main__":
    main()
