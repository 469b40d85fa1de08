#!/usr/bin/python3
"""Plots result files of the driveline-vibration commands, one PNG per file, by what it holds:
  hhv excitation engine|hpm -o e.h5   torque over one period and its order spectrum (Fig. 4.2, 4.4, 4.5)
  hhv response ... -o r.h5            response to 1 N*m mean excitation over speed (Fig. 4.16)
  hhv sensitivity ... -o s.h5         FRF of every DOF for each parameter value (Fig. 4.17, 4.18)
  hhv quarter-car ... -o q.h5         the four road FRFs (Fig. 7.12)
  hhv frf ... -o f.h5                 receptance of every DOF (Fig. 4.14, 4.15)

usage: tools/plot_vibration.py FILE.h5 [FILE.h5 ...] [-o OUTDIR]   (Debian's python3-h5py, python3-matplotlib)
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def names(f, group):
    return f[group].attrs["dof_names"].decode() if isinstance(f[group].attrs["dof_names"], bytes) else str(f[group].attrs["dof_names"])


def plot_excitation(f, ax):
    a, b = ax
    a.plot(f["/excitation/angle_deg"][()], f["/excitation/torque_Nm"][()])
    a.set_xlabel("angle [deg]")
    a.set_ylabel("torque [N·m]")
    orders, amps = f["/spectrum/orders"][()], f["/spectrum/amplitudes_Nm"][()]
    keep = orders <= (12 if str(f["/excitation"].attrs["source"]) in ("engine", "b'engine'") else 72)
    b.bar(orders[keep], amps[keep], width=0.4)
    b.set_xlabel("order")
    b.set_ylabel("amplitude [N·m]")


def plot_lines(ax, x, rows, labels, xlabel, ylabel, logy=True):
    for r, n in zip(rows, labels):
        ax.plot(x, r, label=n)
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("files", nargs="+")
    ap.add_argument("-o", "--outdir", default=".")
    args = ap.parse_args()
    os.makedirs(args.outdir, exist_ok=True)
    for path in args.files:
        with h5py.File(path, "r") as f:
            if "excitation" in f:
                fig, ax = plt.subplots(1, 2, figsize=(11, 4))
                plot_excitation(f, ax)
            elif "response" in f:
                fig, ax = plt.subplots(figsize=(7, 5))
                dofs = names(f, "/response").split(",")
                plot_lines(ax, f["/series/source_speed_rpm"][()], f["/response/amplitude"][()], dofs,
                           "source speed [rpm]", "amplitude [rad per N·m mean torque]")
                ax.set_xscale("log")
            elif "points" in f and "frf" in f:
                dofs = names(f, "/points").split(",")
                vals = [k for k in f["/points"].keys() if k.isdigit()]
                fig, axes = plt.subplots(2, (len(dofs) + 1) // 2, figsize=(12, 6), squeeze=False)
                fr = f["/frf/frequencies_Hz"][()]
                pv = [k for k in f["/points"].keys() if k.endswith("_kg") or k.endswith("_rad")]
                values = f["/points/" + pv[0]][()] if pv else range(len(vals))
                for d, name in enumerate(dofs):
                    a = axes.flat[d]
                    for i in sorted(vals, key=int):
                        a.semilogy(fr, f[f"/points/{i}/frf_amplitude"][()][d], label=f"{values[int(i)]:g}")
                    a.set_title(name, fontsize=9)
                    a.set_xlabel("frequency [Hz]")
                axes.flat[0].legend(fontsize=7)
            elif "quarter_car" in f:
                fig, axes = plt.subplots(2, 2, figsize=(10, 7))
                fr = f["/frf/frequencies_Hz"][()]
                for a, key in zip(axes.flat, ["sprung_acceleration", "unsprung_acceleration", "suspension_deflection",
                                              "tyre_deflection"]):
                    a.plot(fr, f["/frf/" + key][()])
                    a.set_title(key.replace("_", " "))
                    a.set_xlabel("frequency [Hz]")
            elif "frf" in f:
                fig, ax = plt.subplots(figsize=(7, 5))
                plot_lines(ax, f["/frf/frequencies_Hz"][()], f["/frf/amplitude"][()], names(f, "/frf").split(","),
                           "frequency [Hz]", "receptance [rad/(N·m)]")
            else:
                print(f"{path}: nothing to plot")
                continue
            fig.suptitle(os.path.basename(path))
            fig.tight_layout()
            out = os.path.join(args.outdir, os.path.splitext(os.path.basename(path))[0] + ".png")
            fig.savefig(out, dpi=110)
            plt.close(fig)
            print(out)


if __name__ == "__main__":
    main()
