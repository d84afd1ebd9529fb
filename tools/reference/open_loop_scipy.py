#!/usr/bin/env python3
"""Independent reference trajectories for twip's open-loop scenarios.

Integrates eqs 4.3/4.4 of the paper (as fixed in docs/CONVENTIONS.md) with scipy's DOP853 at
rtol = atol = 1e-13, written here from scratch (no twip code), and writes one CSV per scenario
into crates/twip-sim/tests/data/ with the state every 10 ms. twip's RK4 at 1 ms must agree to
1e-6 in every state (crates/twip-sim/tests/open_loop_reference.rs).

Versions used: Python 3.11, numpy 2.2.6, scipy 1.14.1.
Run from the repository root:  python3 tools/reference/open_loop_scipy.py
"""
import numpy as np
from scipy.integrate import solve_ivp


def params(mw=0.076, jw=3.42e-5, mp=0.6, jp=1.34e-2, l=0.15, r=0.03, g=9.81):
    pi = (mw + mp + jw / r**2, mp * l, jp + mp * l**2, mp * g * l)
    return pi, r


def rhs_factory(pi, r, torque):
    p1, p2, p3, p4 = pi

    def f(t, s):
        x, th, xd, thd = s
        tau = torque(t)
        m = np.array([[p1, p2 * np.cos(th)], [p2 * np.cos(th), p3]])
        b = np.array([tau / r + p2 * np.sin(th) * thd**2, -tau + p4 * np.sin(th)])
        xdd, thdd = np.linalg.solve(m, b)
        return [xd, thd, xdd, thdd]

    return f


CASES = {
    # name: (plant kwargs, initial state, torque(t), duration)
    "open-loop-sine": ({}, [0.0, 0.05, 0.0, 0.0], lambda t: 0.05 * np.sin(20.0 * t), 0.5),
    "open-loop-constant": ({}, [0.1, 0.3, 0.2, -1.0], lambda t: 0.01, 0.4),
    "open-loop-file": (
        {"mp": 0.8, "l": 0.12},
        [0.0, -0.02, 0.0, 0.0],
        lambda t: np.interp(t, [0.0, 0.05, 0.1, 0.2, 0.3, 0.4], [0.0, 0.02, 0.02, -0.03, 0.01, 0.0]),
        0.4,
    ),
}


def main():
    for name, (kw, s0, torque, dur) in CASES.items():
        pi, r = params(**kw)
        # The file torque has kinks every 50 ms: integrate piecewise so DOP853 never steps over one,
        # reporting the state every 10 ms (5 intervals per piece).
        state = np.array(s0, dtype=float)
        rows = [[0.0, *state]]
        for k in range(int(round(dur / 0.05))):
            a, b = k * 0.05, (k + 1) * 0.05
            t_eval = [a + j * 0.01 for j in range(1, 5)] + [b]
            sol = solve_ivp(rhs_factory(pi, r, torque), (a, b), state, method="DOP853",
                            rtol=1e-13, atol=1e-13, t_eval=t_eval)
            assert sol.success, sol.message
            for i in range(len(sol.t)):
                rows.append([round(sol.t[i], 10), *sol.y[:, i]])
            state = sol.y[:, -1]
        path = f"crates/twip-sim/tests/data/{name}.csv"
        with open(path, "w") as fh:
            fh.write("t,x,theta,x_dot,theta_dot\n")
            for row in rows:
                fh.write(",".join(repr(float(v)) for v in row) + "\n")
        print(f"wrote {path}: {len(rows)} rows")


if __name__ == "__main__":
    main()
