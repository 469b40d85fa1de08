#!/usr/bin/env python3
"""DPM's standard HEV example as a vectorized Python model on hhv's DP engine (docs/python.md).

The parallel hybrid car of DPM's hev.m on the Japanese 10-15 cycle (661 stages of 1 s): state the
battery's state of charge, control the torque split u in [-1, 1], stage cost the fuel mass. The
model is written the way DPM users write theirs, one call per stage over the whole grid, and
hhv.dp_solve runs the C++ backward and forward passes (with the boundary-line method) on it. The
tables are read from DPM's example data (../shared/data/dpm_hev_example, or DIR); the C++ port of
the same model is dp/problems/dpm_hev.cpp (`hhv dp-example dpm-hev`), and both give the same fuel.

    PYTHONPATH=build/python /usr/bin/python3 examples/dpm_hev_dp.py [--grid-soc 61] [--grid-u 21] [DIR]
"""
import argparse
import os
import pathlib
import time

import numpy as np

import hhv

# hev.m's constants (SI)
WHEEL_RADIUS = 0.3
GEAR_RATIOS = np.array([17.0, 9.6, 6.3, 4.6, 3.7, 3.5])
GEARBOX_EFFICIENCY = 0.95
ENGINE_INERTIA, MOTOR_INERTIA = 0.14, 0.03
ENGINE_MIN_SPEED = 100.0
FUEL_HEATING_VALUE = 42.5e6
SOC_PER_AMPERE = 1.0 / (6.0 * 3600.0)  # 1 s over the 6 Ah battery
CHARGE_EFFICIENCY = 0.9
MAX_DISCHARGE_A, MAX_CHARGE_A = 100.0, 125.0


def read_csv(path):
    """A CSV with a header line as {column: float array}."""
    table = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.asarray(table[name], dtype=float) for name in table.dtype.names}


def locate(x, xp, clamp=False):
    """The cell i and fraction t of x on the axis xp: linear inside, extrapolated outside (hev.m's
    interp1(..., 'linear', 'extrap')), or clamped to [xp[0], xp[-1]]."""
    x = np.clip(x, xp[0], xp[-1]) if clamp else np.asarray(x, dtype=float)
    i = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, len(xp) - 2)
    return i, (x - xp[i]) / (xp[i + 1] - xp[i])


def interp(x, xp, fp, clamp=False):
    i, t = locate(x, xp, clamp)
    return (1.0 - t) * fp[i] + t * fp[i + 1]


def interp2(x, y, xp, yp, table):
    """Bilinear interpolation of table[len(xp), len(yp)] at points inside the map."""
    (i, s), (j, t) = locate(x, xp), locate(y, yp)
    return ((1 - s) * (1 - t) * table[i, j] + (1 - s) * t * table[i, j + 1]
            + s * (1 - t) * table[i + 1, j] + s * t * table[i + 1, j + 1])


def load(folder):
    """The example's cycle and component tables."""
    folder = pathlib.Path(folder)
    data = {"cycle": read_csv(folder / "jn1015_stages.csv"), "engine": read_csv(folder / "engine.csv"),
            "motor_limit": read_csv(folder / "motor_torque_limit.csv"), "battery": read_csv(folder / "battery.csv")}
    motor = read_csv(folder / "motor_efficiency.csv")  # long format, speed-major
    speeds, torques = np.unique(motor["speed_rad_s"]), np.unique(motor["torque_abs_Nm"])
    data["motor"] = (speeds, torques, motor["efficiency"].reshape(len(speeds), len(torques)))
    return data


def hev_model(data):
    """model(x, u, k) -> (soc_next, fuel_kg, infeasible) of hev.m, vectorized over the states x
    (n_points, 1) and the torque splits u (n_controls, 1); results (n_controls, n_points)."""
    cycle, engine, battery, limit = data["cycle"], data["engine"], data["battery"], data["motor_limit"]
    motor_speeds, motor_torques, motor_map = data["motor"]
    stage = {}  # the last stage's per-control part: the grid call and the off-grid calls share it

    def drive(k, u):
        """Everything up to the motor's electric power depends on the stage and u, not on the SoC:
        per control, once per stage. None at standstill (every u is the same)."""
        v, a, gear = cycle["speed_mps"][k], cycle["accel_mps2"][k], int(cycle["gear"][k])
        ratio = GEAR_RATIOS[gear - 1] if gear > 0 else 0.0
        w, dw = ratio * v / WHEEL_RADIUS, ratio * a / WHEEL_RADIUS
        if not w > 0:
            return None
        wheel_torque = WHEEL_RADIUS * (144.0 + 0.48 * v * v + 1800.0 * a)
        if wheel_torque > 0:
            gearbox_torque = wheel_torque / (GEARBOX_EFFICIENCY * ratio)
        else:
            gearbox_torque = GEARBOX_EFFICIENCY * wheel_torque / ratio
        drag = interp(w, engine["speed_rad_s"], engine["drag_torque_Nm"], clamp=True)
        total = np.where(u != 1.0, ENGINE_INERTIA * dw + drag, 0.0) + MOTOR_INERTIA * dw + gearbox_torque
        engine_torque = np.where(total > 0, (1.0 - u) * total, 0.0)
        motor_torque = u * total
        on_map = (motor_speeds[0] <= w <= motor_speeds[-1]) & (np.abs(motor_torque) <= motor_torques[-1])
        bad = ((engine_torque > 0) & (w < ENGINE_MIN_SPEED)) | ((total < 0) & (motor_torque > 0))
        bad |= engine_torque > interp(w, engine["speed_rad_s"], engine["max_torque_Nm"])
        bad |= ~on_map | (np.abs(motor_torque) > interp(w, limit["speed_rad_s"], limit["max_abs_torque_Nm"]))
        fuel = engine_torque * w / (interp(w, engine["speed_rad_s"], engine["efficiency"]) * FUEL_HEATING_VALUE)
        eta = np.where(on_map, interp2(np.full_like(u, w), np.abs(motor_torque), motor_speeds, motor_torques,
                                       motor_map), 1.0)
        power = np.where(motor_torque < 0, w * motor_torque * eta, w * motor_torque / eta)
        discharging = power > 0
        # as columns (n_controls, 1), to broadcast against the states
        return {"fuel": fuel[:, None], "power": power[:, None], "bad": bad[:, None],
                "discharging": discharging[:, None],
                "current_numerator": (2.0 * np.where(discharging, 1.0, CHARGE_EFFICIENCY) * power)[:, None],
                "current_max": np.where(discharging, MAX_DISCHARGE_A, MAX_CHARGE_A)[:, None]}

    def model(x, u, k):
        soc, u = x[:, 0], u[:, 0]
        if stage.get("k") != k:
            stage.update(k=k, drive=drive(k, u))
        d = stage["drive"]
        if d is None:  # standstill: keep u = 0, the state stays
            return soc, 0.0, (u != u[np.argmin(np.abs(u))])[:, None]
        # The battery over (control, state): I = 2 e P / (V + sqrt(V^2 - 4 R P)), SoC+ = SoC - I Ts / Q.
        i, t = locate(soc, battery["soc"])  # the three battery tables share their axis
        voc, r_dis, r_chg = ((1.0 - t) * battery[c][i] + t * battery[c][i + 1]
                             for c in ("v_oc_V", "r_discharge_ohm", "r_charge_ohm"))
        r4 = np.where(d["discharging"], 4.0 * r_dis, 4.0 * r_chg)
        disc = voc * voc - r4 * d["power"]
        current = np.sqrt(np.maximum(disc, 0.0, out=r4), out=r4)  # in place: no new array per step
        current += voc
        np.divide(d["current_numerator"], current, out=current)
        infeasible = d["bad"] | (disc < 0) | (np.abs(current) > d["current_max"])
        current *= -SOC_PER_AMPERE
        current += soc
        return current, d["fuel"], infeasible

    return model


def solve(data, grid_soc=61, grid_u=21, threads=1):
    """The example's set-up (SoC in [0.4, 0.7] from 0.55, final SoC in [0.55, 0.56] with the
    boundary line); returns hhv.dp_solve's solution."""
    return hhv.dp_solve(hev_model(data), grid=(0.4, 0.7, grid_soc), controls=(-1.0, 1.0, grid_u),
                        steps=len(data["cycle"]["speed_mps"]), x0=0.55, final=(0.55, 0.56), boundary="line",
                        threads=threads)


def data_folder(given=None):
    """DIR, else dpm_hev_example/ along HHV_DATA_PATH, else ../shared/data/dpm_hev_example."""
    candidates = [given] if given else []
    candidates += [os.path.join(p, "dpm_hev_example") for p in os.environ.get("HHV_DATA_PATH", "").split(":") if p]
    candidates.append(pathlib.Path(__file__).resolve().parents[2] / "shared" / "data" / "dpm_hev_example")
    for c in candidates:
        if (pathlib.Path(c) / "jn1015_stages.csv").is_file():
            return pathlib.Path(c)
    raise SystemExit("dpm_hev_dp.py: DPM's example data not found in " + ", ".join(map(str, candidates)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", help="the folder of DPM's example tables")
    parser.add_argument("--grid-soc", type=int, default=61)
    parser.add_argument("--grid-u", type=int, default=21)
    parser.add_argument("--threads", type=int, default=1)
    args = parser.parse_args()
    data = load(data_folder(args.folder))
    t0 = time.perf_counter()
    solution = solve(data, args.grid_soc, args.grid_u, args.threads)
    seconds = time.perf_counter() - t0
    print(f"DPM HEV on {args.grid_soc} x {args.grid_u}: fuel {solution.cost:.7f} kg, final SoC "
          f"{solution.x[-1, 0]:.5f}, solve {solution.solve_seconds:.3f} s ({seconds:.3f} s with the set-up)")


if __name__ == "__main__":
    main()
