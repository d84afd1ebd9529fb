#!/usr/bin/env python3
"""Reference values for `twip_core::design`, computed with SciPy.

Pinned versions (the JSON records the versions actually used):
    Python 3.11, numpy==2.4.6, scipy==1.17.1

Run from the repository root:
    python3 -m venv /tmp/design-venv
    /tmp/design-venv/bin/pip install numpy==2.4.6 scipy==1.17.1
    /tmp/design-venv/bin/python tools/reference/design_scipy.py

Writes crates/twip-core/tests/data/design_scipy.json, read by crates/twip-core/tests/design_scipy.rs.

A and B are computed with the same formulas, in the same operation order, as
crates/twip-core/src/linearize.rs with `Params::paper()` (IEEE double arithmetic gives identical bits).
Reference solvers:
    CARE  scipy.linalg.solve_continuous_are   (generalized Schur / QZ, with balancing)
    DARE  scipy.linalg.solve_discrete_are     (generalized Schur / QZ, with balancing)
    ZOH   scipy.signal.cont2discrete(method="zoh")  (matrix exponential of the augmented matrix)
    place scipy.signal.place_poles             (single input: the unique gain)
    eig   numpy.linalg.eigvals                 (LAPACK dgeev)
Floats are written with Python's repr (shortest round-trip), so Rust parses the same doubles.
"""

import json
import pathlib
import platform
import re
import sys

import numpy as np
import scipy
import scipy.linalg as sla
import scipy.signal as sig

OUT = pathlib.Path(__file__).resolve().parents[2] / "crates/twip-core/tests/data/design_scipy.json"


def paper_model():
    """A, B of the upright linearization, as in linearize.rs with Params::paper()."""
    mw, jw, mp, jp, l, r, g = 0.076, 3.42e-5, 0.6, 1.34e-2, 0.15, 0.03, 9.81
    p1 = mw + mp + jw / (r * r)
    p2 = mp * l
    p3 = jp + mp * l * l
    p4 = mp * g * l
    det = p1 * p3 - p2 * p2
    a = np.array(
        [
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
            [0.0, -p2 * p4 / det, 0.0, 0.0],
            [0.0, p1 * p4 / det, 0.0, 0.0],
        ]
    )
    b = np.array([0.0, 0.0, (p3 / r + p2) / det, -(p1 + p2 / r) / det])
    return {"pi": [p1, p2, p3, p4], "r": r}, a, b


def care_residual(a, b, q, r, p):
    return a.T @ p + p @ a - (p @ b) @ (b.T @ p) / r + q


def dare_residual(a, b, q, r, p):
    s = r + (b.T @ p @ b).item()
    apb = a.T @ p @ b
    return a.T @ p @ a - p - apb @ apb.T / s + q


def eig_list(m):
    ev = np.linalg.eigvals(m)
    return [[float(z.real), float(z.imag)] for z in ev]


def mat(m):
    return [[float(x) for x in row] for row in np.asarray(m)]


def vec(v):
    return [float(x) for x in np.asarray(v).ravel()]


def care_case(a, b, q, r, name):
    b2 = b.reshape(4, 1)
    p = sla.solve_continuous_are(a, b2, q, np.array([[r]]))
    k = (b2.T @ p / r).ravel()
    res = care_residual(a, b2, q, r, p)
    return {
        "name": name,
        "a": mat(a),
        "b": vec(b),
        "q": mat(q),
        "r": r,
        "p": mat(p),
        "k": vec(k),
        "eig": eig_list(a - b2 @ k.reshape(1, 4)),
        "scipy_residual_fro": float(np.linalg.norm(res)),
    }


def dare_case(ad, bd, q, r, name, dt):
    b2 = bd.reshape(4, 1)
    p = sla.solve_discrete_are(ad, b2, q, np.array([[r]]))
    s = r + (b2.T @ p @ b2).item()
    k = (b2.T @ p @ ad / s).ravel()
    res = dare_residual(ad, b2, q, r, p)
    return {
        "name": name,
        "dt": dt,
        "a": mat(ad),
        "b": vec(bd),
        "q": mat(q),
        "r": r,
        "p": mat(p),
        "k": vec(k),
        "eig": eig_list(ad - b2 @ k.reshape(1, 4)),
        "scipy_residual_fro": float(np.linalg.norm(res)),
    }


def zoh(a, b, dt):
    ad, bd, _, _, _ = sig.cont2discrete((a, b.reshape(4, 1), np.zeros((1, 4)), np.zeros((1, 1))), dt, method="zoh")
    return ad, bd.ravel()


def main():
    params, a, b = paper_model()
    weights = [
        ("Q=diag(10,10,1,0.1), R=10", np.diag([10.0, 10.0, 1.0, 0.1]), 10.0),
        ("Q=diag(1,100,1,1), R=1", np.diag([1.0, 100.0, 1.0, 1.0]), 1.0),
    ]

    zohs = []
    care = []
    dare = []
    for name, q, r in weights:
        care.append(care_case(a, b, q, r, "paper " + name))
    for dt in (0.001, 0.01):
        ad, bd = zoh(a, b, dt)
        zohs.append({"name": f"paper dt={dt}", "a": mat(a), "b": vec(b), "dt": dt, "ad": mat(ad), "bd": vec(bd)})
        for name, q, r in weights:
            dare.append(dare_case(ad, bd, q, r, f"paper dt={dt} " + name, dt))

    # Generic systems (fixed seed): unstable, oscillatory, with cross terms in Q.
    rng = np.random.default_rng(20240611)
    eig_cases = [{"name": "paper A", "m": mat(a), "eig": eig_list(a)}]
    for i in range(3):
        ar = rng.normal(size=(4, 4))
        br = rng.normal(size=4)
        mq = rng.normal(size=(4, 4))
        qr = mq @ mq.T / 4.0 + 0.1 * np.eye(4)
        qr = 0.5 * (qr + qr.T)
        rr = float(rng.uniform(0.5, 2.0))
        care.append(care_case(ar, br, qr, rr, f"random {i}"))
        dt = 0.1
        ad, bd = zoh(ar, br, dt)
        zohs.append({"name": f"random {i} dt={dt}", "a": mat(ar), "b": vec(br), "dt": dt, "ad": mat(ad), "bd": vec(bd)})
        dare.append(dare_case(ad, bd, qr, rr, f"random {i} dt={dt}", dt))
        eig_cases.append({"name": f"random {i}", "m": mat(ar), "eig": eig_list(ar)})
    for i in range(3):
        m = rng.normal(size=(4, 4)) * 10.0 ** rng.integers(-2, 3)
        eig_cases.append({"name": f"random scaled {i}", "m": mat(m), "eig": eig_list(m)})

    place = []
    for poles in ([-1.0, -2.0, -3.0, -4.0], [-2.0 + 1.0j, -2.0 - 1.0j, -5.0 + 3.0j, -5.0 - 3.0j], [-3.0, -3.5, -8.0 + 2.0j, -8.0 - 2.0j]):
        res = sig.place_poles(a, b.reshape(4, 1), np.array(poles))
        k = res.gain_matrix.ravel()
        place.append(
            {
                "name": "paper",
                "a": mat(a),
                "b": vec(b),
                "poles": [[float(np.real(z)), float(np.imag(z))] for z in poles],
                "k": vec(k),
                "eig": eig_list(a - b.reshape(4, 1) @ k.reshape(1, 4)),
            }
        )

    out = {
        "generator": "tools/reference/design_scipy.py",
        "versions": {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__},
        "paper": {"pi": params["pi"], "r": params["r"], "a": mat(a), "b": vec(b)},
        "zoh": zohs,
        "care": care,
        "dare": dare,
        "place": place,
        "eig": eig_cases,
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(out, indent=1)
    # Keep each vector (and each matrix row) on one line.
    text = re.sub(r"\[\s+([-0-9.eE+,\s]+?)\s+\]", lambda m: "[" + ", ".join(x.strip() for x in m.group(1).split(",")) + "]", text)
    OUT.write_text(text + "\n")
    for c in care + dare:
        print(f"{c['name']:45s} scipy residual {c['scipy_residual_fro']:.3e}  K {np.array(c['k'])}", file=sys.stderr)
    print(f"wrote {OUT}", file=sys.stderr)


if __name__ == "__main__":
    main()
