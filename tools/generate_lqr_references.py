#!/usr/bin/python3
"""Reference solutions of the continuous algebraic Riccati equation for tests/controllers/control.

    AᵀP + PA − (PB + N) R⁻¹ (BᵀP + Nᵀ) + Q = 0

Random stabilizable systems (n up to 6, m up to 2; some with a cross term N), solved once with
SciPy's scipy.linalg.solve_continuous_are (its `s` argument is N) from a fixed seed, written to
tests/controllers/control/data/lqr_references.csv, one matrix a row:

    case,matrix,rows,cols,v11,v21,...   (column-major, shortest round-trip repr)

with matrices A, B, Q, R, N and the solution P of each case. Run with Debian's Python, which has
SciPy:

    /usr/bin/python3 tools/generate_lqr_references.py
"""
import pathlib

import numpy as np
import scipy.linalg

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUT = ROOT / "tests" / "controllers" / "control" / "data" / "lqr_references.csv"
SEED = 20240611
# (name, n, m, cross term)
CASES = [
    ("n2_m1", 2, 1, False),
    ("n3_m1", 3, 1, False),
    ("n4_m2", 4, 2, False),
    ("n4_m2_cross", 4, 2, True),
    ("n5_m2", 5, 2, False),
    ("n6_m2", 6, 2, False),
    ("n6_m2_cross", 6, 2, True),
]


def weights(rng, n, m, cross):
    """Q, R, N from W = ZᵀZ + 0.1 I, which is positive definite, so R > 0 and Q − N R⁻¹ Nᵀ > 0."""
    z = rng.standard_normal((n + m, n + m))
    w = z.T @ z + 0.1 * np.eye(n + m)
    w = 0.5 * (w + w.T)
    q, n_cross, r = w[:n, :n], w[:n, n:], w[n:, n:]
    if not cross:
        n_cross = np.zeros((n, m))
    return q, r, n_cross


def case(rng, n, m, cross):
    a = rng.standard_normal((n, n))  # generally with unstable eigenvalues
    b = rng.standard_normal((n, m))  # generically controllable
    q, r, n_cross = weights(rng, n, m, cross)
    p = scipy.linalg.solve_continuous_are(a, b, q, r, s=n_cross)
    p = 0.5 * (p + p.T)
    k = np.linalg.solve(r, b.T @ p + n_cross.T)
    assert np.all(np.linalg.eigvals(a - b @ k).real < 0), "not stabilizing"
    residual = a.T @ p + p @ a - (p @ b + n_cross) @ k + q
    assert np.linalg.norm(residual) <= 1e-10 * np.linalg.norm(p) * (1 + np.linalg.norm(a)), "residual"
    return {"A": a, "B": b, "Q": q, "R": r, "N": n_cross, "P": p}


def main():
    rng = np.random.default_rng(SEED)
    lines = []
    for name, n, m, cross in CASES:
        for key, mat in case(rng, n, m, cross).items():
            values = ",".join(repr(float(v)) for v in mat.flatten(order="F"))
            lines.append(f"{name},{key},{mat.shape[0]},{mat.shape[1]},{values}")
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"{OUT.relative_to(ROOT)}: {len(CASES)} cases (seed {SEED}, scipy {scipy.__version__})")


if __name__ == "__main__":
    main()
