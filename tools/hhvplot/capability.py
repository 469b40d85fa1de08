"""The HPM's torque-compensation capability at gear changes (thesis Fig. 6.11-6.13) from
`hhv shift-capability -o F.h5`: per cycle, the traction force each gear change needs (the engine's
wheel force before it) against the vehicle speed, with the HPM's available force at each evaluated
pressure and at the pressure the rule-based run had (markers: compensable or not)."""
import numpy as np

from hhvplot import style


def shift_capability(f):
    pressures = f["pressures_MPa"][:]
    cycles = list(f["cycles"].keys())
    fig, ax = style.subplots(1, len(cycles), figsize=(6 * len(cycles), 5), squeeze=False)
    for a, name in zip(ax[0], cycles):
        e = f["cycles"][name]["shift_events"]
        v = e["speed_kmh"][:]
        req = e["required_N"][:] / 1e3
        avail = e["available_N"][:] / 1e3
        order = np.argsort(v)
        for j, p in enumerate(pressures):
            a.plot(v[order], avail[order, j], lw=1.5, label=f"HPM available at {p:g} MPa")
        a.scatter(v, e["available_actual_N"][:] / 1e3, s=8, color="grey", label="HPM available at the run's pressure")
        ok = e["compensable_actual"][:] > 0
        a.scatter(v[ok], req[ok], s=14, marker="o", color="tab:green", label="required, compensable at the run's pressure")
        a.scatter(v[~ok], req[~ok], s=14, marker="x", color="tab:red", label="required, not compensable")
        a.set_title(f"{name}: {len(v)} gear changes")
        a.set_xlabel("vehicle speed [km/h]")
        a.set_ylabel("traction force [kN]")
        a.grid(alpha=0.3)
        a.legend(fontsize=7)
    fig.suptitle("HPM torque-compensation capability at gear changes (thesis Fig. 6.11-6.13 analogue)")
    fig.tight_layout()
    return fig
