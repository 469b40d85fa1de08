"""Component maps from `hhv maps -o maps.h5`: the engine's BSFC (Fig. 2.4), the HPM's efficiency (Fig. 2.7)."""
import numpy as np

from hhvplot import style


def engine(f):
    """The engine's BSFC map with its full-load and drag curves (Fig. 2.4)."""
    speed = f["/engine/speed_rpm"][()]
    torque = f["/engine/torque_Nm"][()]
    bsfc = f["/engine/bsfc_g_per_kWh"][()]
    fig, ax = style.subplots(figsize=(7, 5))
    levels = [195, 200, 205, 210, 215, 220, 230, 240, 260, 280, 300, 350]
    cs = ax.contour(speed, torque, bsfc.T, levels=levels, cmap="viridis")
    ax.clabel(cs, fmt="%d", fontsize=8)
    ax.plot(speed, f["/engine/max_torque_Nm"][()], "k-", lw=2, label="full load")
    ax.plot(speed, f["/engine/drag_torque_Nm"][()], "k--", lw=1, label="drag (motoring)")
    ax.set_xlabel("engine speed [rpm]")
    ax.set_ylabel("torque [N·m]")
    ax.set_title("Engine BSFC [g/kWh]")
    ax.legend(loc="lower right")
    return fig


def hpm(f):
    """The HPM's overall efficiency at 20, 60 and 100 % displacement (Fig. 2.7)."""
    x = f["/hpm/displacement_fraction"][()]
    dp = f["/hpm/pressure_difference_MPa"][()]
    n = f["/hpm/speed_rpm"][()]
    eta = f["/hpm/efficiency_overall"][()]
    fig, axes = style.subplots(1, 3, figsize=(15, 4.5), sharey=True)
    for ax, frac in zip(axes, (0.2, 0.6, 1.0)):
        i = int(np.argmin(abs(x - frac)))
        cs = ax.contourf(n, dp, eta[i], levels=np.arange(0.3, 0.96, 0.05), cmap="viridis")
        lines = [lv for lv in (0.75, 0.85, 0.9) if np.nanmin(eta[i]) < lv < np.nanmax(eta[i])]
        if lines:
            ax.contour(n, dp, eta[i], levels=lines, colors="w", linewidths=0.8)
        ax.set_title(f"HPM efficiency, {x[i]:.0%} displacement")
        ax.set_xlabel("HPM speed [rpm]")
    axes[0].set_ylabel("pressure difference [MPa]")
    fig.colorbar(cs, ax=axes, shrink=0.9, label="overall efficiency")
    return fig
