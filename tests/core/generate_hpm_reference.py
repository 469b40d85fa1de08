#!/usr/bin/env python3
"""Reference values of tests/core/hpm_test.cpp, computed without the C++.

The HPM of thesis §2.2.2: eq (2.15) shaft torque T_h = V_m Δp/(2π) · η_mh (motor) or
V_m Δp/(2π η_mh) (pump), with V_m = x·D. The mechanical and volumetric losses are the
Wilson / McCandlish–Dorey terms with the Pourmovahed et al. (1992b) coefficients, read here from
../shared/data/hydraulics/pump_motor_loss_coefficients.csv (column loss_term_as_used_in_source):

    d      = D/(2π)                                    m³/rad
    μ      = ν·ρ                                       Pa·s
    T_loss = Cv·μ·d·|ω| + Cf·d·|Δp| + |x|·Ch·ρ·d^(5/3)·ω²/2
    Q_loss = Cs·d·|Δp|/μ + Cst·d^(2/3)·√(2|Δp|/ρ) + |x·d·ω|·|Δp|/B

Motor (x·ω > 0): T_shaft = x·d·Δp − T_loss,  Q_from_HPA = x·d·ω + Q_loss,
                 η_mh = T_shaft/T_ideal,      η_v = Q_ideal/Q_from_HPA.
Pump  (x·ω < 0): |T_shaft| = |x|·d·Δp + T_loss, |Q_to_HPA| = |x·d·ω| − Q_loss,
                 η_mh = T_ideal/T_shaft,      η_v = Q_from_HPA/Q_ideal.
η = η_mh·η_v. At x = 0 with the isolation valve closed only the viscous drag Cv·μ·d·|ω| acts;
with it open the leakage flows and the Coulomb friction acts as well.

Run by hand (tests do not run it) from the repository root:

    /usr/bin/python3 tests/core/generate_hpm_reference.py [DATA_DIR]

DATA_DIR defaults to $HHV_DATA_PATH, then ../shared/data. It prints every reference value the
test pins, with the digits the test uses; paste them into hpm_test.cpp when the model changes.
"""
import csv
import os
import sys
from pathlib import Path

import numpy as np

SET_ID = "pourmovahed1992b_107cc"


def load_coefficients(data_dir: Path) -> dict:
    rows = {}
    with open(data_dir / "hydraulics" / "pump_motor_loss_coefficients.csv", newline="") as f:
        for row in csv.DictReader(f):
            if row["set_id"] == SET_ID:
                rows[row["parameter"]] = float(row["value"])
    return {
        "D": rows["displacement_D"] * 1e-6,  # cm³/rev → m³/rev
        "Cs": rows["Cs"],
        "Cst": rows["Cst"],
        "Cv": rows["Cv"],
        "Cf": rows["Cf"],
        "Ch": rows["Ch"],
        "nu": rows["fluid_kinematic_viscosity"],
        "rho": rows["fluid_density_rho"],
        "B": rows["fluid_bulk_modulus_B"],
    }


def operating_point(c: dict, x: float, dp: float, omega: float, isolate: bool = True) -> dict:
    """Loss terms and efficiencies at displacement fraction x, pressure difference dp [Pa] > 0 and
    shaft speed omega [rad/s] != 0, straight from the equations in the module docstring."""
    d = c["D"] / (2.0 * np.pi)
    mu = c["nu"] * c["rho"]
    t_visc = c["Cv"] * mu * d * abs(omega)
    if x == 0.0 and isolate:
        return {"torque_shaft": -np.sign(omega) * t_visc, "flow_from_hpa": 0.0}
    t_coul = c["Cf"] * d * abs(dp)
    t_hydro = abs(x) * c["Ch"] * c["rho"] * d ** (5.0 / 3.0) * omega**2 / 2.0
    t_loss = t_visc + t_coul + t_hydro
    q_ideal = x * d * omega
    q_loss = (c["Cs"] * d * abs(dp) / mu + c["Cst"] * d ** (2.0 / 3.0) * np.sqrt(2.0 * abs(dp) / c["rho"])
              + abs(q_ideal) * abs(dp) / c["B"])
    t_ideal = x * d * dp
    t_shaft = t_ideal - np.sign(omega) * t_loss
    q_hpa = q_ideal + q_loss
    p = {"torque_ideal": t_ideal, "torque_loss": t_loss, "torque_shaft": t_shaft, "flow_ideal": q_ideal,
         "flow_loss": q_loss, "flow_from_hpa": q_hpa, "t_visc": t_visc, "t_coul": t_coul}
    if x == 0.0:
        return p
    if x * omega > 0.0:  # motor
        p["eta_mech"] = t_shaft / t_ideal
        p["eta_vol"] = q_ideal / q_hpa
    else:  # pump
        p["eta_mech"] = t_ideal / t_shaft
        p["eta_vol"] = q_hpa / q_ideal
    p["eta"] = p["eta_mech"] * p["eta_vol"]
    return p


def rpm(n: float) -> float:
    return n * 2.0 * np.pi / 60.0


def main() -> None:
    if len(sys.argv) > 1:
        data_dir = Path(sys.argv[1])
    elif os.environ.get("HHV_DATA_PATH"):
        data_dir = Path(os.environ["HHV_DATA_PATH"])
    else:
        data_dir = Path(__file__).resolve().parents[2].parent / "shared" / "data"
    c = load_coefficients(data_dir)
    mpa = 1e6

    print("MotorPointMatchesLossTerms: x = 0.6, 20 MPa, 1500 rpm")
    m = operating_point(c, 0.6, 20 * mpa, rpm(1500))
    for k in ("torque_ideal", "torque_loss", "torque_shaft"):
        print(f"  {k:14s} {m[k]:.6f}")
    for k in ("flow_ideal", "flow_loss", "flow_from_hpa"):
        print(f"  {k:14s} {m[k]:.9e}")
    for k in ("eta_mech", "eta_vol", "eta"):
        print(f"  {k:14s} {m[k]:.6f}")

    print("PumpPointMatchesLossTerms: x = -0.6, 20 MPa, 1500 rpm")
    p = operating_point(c, -0.6, 20 * mpa, rpm(1500))
    print(f"  {'torque_shaft':14s} {p['torque_shaft']:.6f}")
    print(f"  {'flow_from_hpa':14s} {p['flow_from_hpa']:.9e}")
    for k in ("eta_mech", "eta_vol", "eta"):
        print(f"  {k:14s} {p[k]:.6f}")

    print("ZeroDisplacement*: x = 0, 30 MPa, 2000 rpm")
    iso = operating_point(c, 0.0, 30 * mpa, rpm(2000), isolate=True)
    con = operating_point(c, 0.0, 30 * mpa, rpm(2000), isolate=False)
    print(f"  isolated torque_shaft   {iso['torque_shaft']:.4f}")
    print(f"  connected flow_from_hpa {con['flow_from_hpa']:.4e}")
    print(f"  connected viscous       {con['t_visc']:.4f}")
    print(f"  connected Coulomb       {con['t_coul']:.4f}")
    print(f"  connected torque_shaft  {con['torque_shaft']:.4f}")

    print("EfficiencyRisesWithDisplacement: 20 MPa, 1500 rpm")
    for x in (0.2, 0.6, 1.0):
        print(f"  eta(x = {x}) {operating_point(c, x, 20 * mpa, rpm(1500))['eta']:.3f}")


if __name__ == "__main__":
    main()
