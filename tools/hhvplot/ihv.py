"""The in-wheel case study of chapter 7 (`hhv ihv-study -o F.h5`): the machines' working points
(Fig. 7.4, 7.6, 7.7, 7.9), the IHV's accumulator (Fig. 7.8), battery energy and SoC (Fig. 7.10)."""
import json

import numpy as np

from hhvplot import style

VEHICLES = ("cev", "iev", "ihv")


def _series(f):
    return json.loads(f["summary"].attrs["json"]), {k: f[k]["series"] for k in VEHICLES}


def _scatter(ax, speed, torque, title):
    moving = np.abs(torque) > 1e-6
    ax.scatter(speed[moving], torque[moving], s=4, alpha=0.5)
    ax.axhline(0.0, color="grey", lw=0.5)
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("torque [N·m]")
    ax.set_title(f"{title} ({moving.sum()} working points)")


def working_points(f):
    summary, s = _series(f)
    fig, ax = style.subplots(2, 4, figsize=(22, 9))
    for col, (kind, label) in enumerate((("cev", "CEM"), ("iev", "IEM"), ("ihv", "IHM"))):
        g = s[kind]
        _scatter(ax[0, col], g["front_speed_rpm"][:], g["front_torque_Nm"][:], f"{kind.upper()} front {label}")
        _scatter(ax[1, col], g["rear_speed_rpm"][:], g["rear_torque_Nm"][:], f"{kind.upper()} rear {label}")
    g = s["ihv"]
    _scatter(ax[0, 3], g["cem_speed_rpm"][:], g["cem_torque_Nm"][:], "IHV CEM")
    _scatter(ax[1, 3], g["chm_speed_rpm"][:], g["chm_torque_Nm"][:], "IHV CHM")
    return style.title(fig, f"Working points on {summary['cycle']} (Fig. 7.4, 7.6, 7.7, 7.9 analogues)")


def accumulator(f):
    _, s = _series(f)
    g = s["ihv"]
    fig, ax = style.subplots(3, 1, figsize=(12, 9), sharex=True)
    t = g["time_s"][:]
    ax[0].plot(t, g["speed_kmh"][:], color="k", lw=0.8)
    ax[0].set_ylabel("speed [km/h]")
    ax[1].plot(t, g["hpa_pressure_MPa"][:])
    ax[1].set_ylabel("HPA pressure [MPa]")
    ax[2].plot(t, g["hpa_gas_volume_L"][:])
    ax[2].set_ylabel("HPA gas volume [L]")
    ax[2].set_xlabel("time [s]")
    return style.title(fig, "IHV accumulator during the cycle (Fig. 7.8 analogue)")


def energy(f, figsize=(12, 8)):
    summary, s = _series(f)
    fig, ax = style.subplots(2, 1, figsize=figsize, sharex=True)
    for kind in VEHICLES:
        g = s[kind]
        t = g["time_s"][:]
        dt = np.diff(np.append(t, t[-1] + (t[-1] - t[-2])))
        e = np.cumsum(g["battery_power_kW"][:] * dt) / 3600.0
        ax[0].plot(t, e, label=f"{kind.upper()} {summary[kind]['energy_kWh']:.2f} kWh")
        ax[1].plot(t, g["soc"][:], label=kind.upper())
    ax[0].set_ylabel("battery energy at the terminals [kWh]")
    ax[0].legend()
    ax[1].set_ylabel("SoC [1]")
    ax[1].set_xlabel("time [s]")
    ax[1].legend()
    return style.title(fig, f"Energy and SoC (Fig. 7.10 analogue): IHV vs CEV {100 * summary['ihv_vs_cev']:+.1f} % "
                            f"(thesis +40 %), IHV vs IEV {100 * summary['ihv_vs_iev']:+.1f} % (thesis +34 %)")
