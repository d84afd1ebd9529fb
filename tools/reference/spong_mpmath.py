#!/usr/bin/env python3
"""Independent high-precision evaluation of Spong's robust law (paper eqs 2.3-2.8, corrected as in
docs/CONVENTIONS.md: rho/eps in the boundary layer) for random cases in both branches.

Written from docs/CONVENTIONS.md with mpmath at 50 significant digits, no twip code. Writes
crates/twip-core/tests/data/spong_mpmath.csv; crates/twip-core/tests/spong_reference.rs checks
twip's f64 law against it to 1e-12 relative.

Versions: Python 3.11, mpmath 1.3.0.  Run from the repository root:
    python3 tools/reference/spong_mpmath.py
"""
import random
from mpmath import mp, mpf, sin, cos, sqrt

mp.dps = 50
random.seed(20261213)

COLS = ["x", "theta", "x_dot", "theta_dot", "xd", "xd_dot", "xd_ddot", "l0", "l1", "k0", "k1",
        "rho", "eps", "p1", "p2", "p3", "p4", "branch", "f_x", "f_theta"]


def law(c):
    x, th, xdot, thdot = c["x"], c["theta"], c["x_dot"], c["theta_dot"]
    qt = [x - c["xd"], th]
    qtd = [xdot - c["xd_dot"], thdot]
    lam = [c["l0"], c["l1"]]
    k = [c["k0"], c["k1"]]
    qdr = [c["xd_dot"] - lam[0] * qt[0], -lam[1] * qt[1]]
    qddr = [c["xd_ddot"] - lam[0] * qtd[0], -lam[1] * qtd[1]]
    sig = [qtd[0] + lam[0] * qt[0], qtd[1] + lam[1] * qt[1]]
    s, co = sin(th), cos(th)
    Y = [[qddr[0], co * qddr[1] - s * thdot * qdr[1], 0, 0],
         [0, co * qddr[0], qddr[1], -s]]
    w = [Y[0][j] * sig[0] + Y[1][j] * sig[1] for j in range(4)]
    nw = sqrt(sum(v * v for v in w))
    if nw > c["eps"]:
        u = [-c["rho"] * v / nw for v in w]
        branch = 1
    else:
        u = [-c["rho"] * v / c["eps"] for v in w]
        branch = 0
    p = [c["p1"], c["p2"], c["p3"], c["p4"]]
    pu = [p[j] + u[j] for j in range(4)]
    f = [sum(Y[i][j] * pu[j] for j in range(4)) - k[i] * sig[i] for i in range(2)]
    return branch, f


def f64(v):
    return float(v)


rows = []
counts = [0, 0]
while min(counts) < 100:
    small = counts[0] < 100 and random.random() < 0.5
    sc = 0.01 if small else 1.0
    c = {
        "x": random.uniform(-2, 2) * sc, "theta": random.uniform(-1.5, 1.5) * sc,
        "x_dot": random.uniform(-3, 3) * sc, "theta_dot": random.uniform(-5, 5) * sc,
        "xd": random.uniform(-2, 2) * sc, "xd_dot": random.uniform(-2, 2) * sc,
        "xd_ddot": random.uniform(-3, 3) * sc,
        "l0": random.uniform(1, 60), "l1": random.uniform(1, 60),
        "k0": random.uniform(1, 60), "k1": random.uniform(1, 60),
        "rho": random.uniform(0, 2), "eps": random.uniform(0.01, 5),
        "p1": random.uniform(0.1, 100), "p2": random.uniform(0.01, 70),
        "p3": random.uniform(0.01, 70), "p4": random.uniform(0.1, 700),
    }
    # Round the inputs to f64 first so both sides evaluate the same numbers.
    c = {k: mpf(f64(v)) for k, v in c.items()}
    branch, f = law(c)
    if counts[branch] >= 100:
        continue
    counts[branch] += 1
    rows.append([repr(f64(c[k])) for k in COLS[:17]] + [str(branch), mp.nstr(f[0], 25), mp.nstr(f[1], 25)])

with open("crates/twip-core/tests/data/spong_mpmath.csv", "w") as fh:
    fh.write(",".join(COLS) + "\n")
    for r in rows:
        fh.write(",".join(r) + "\n")
print("wrote", len(rows), "cases", counts)
