#!/usr/bin/env python3
"""Reference trajectories of the turning robot, for crates/twip-core/tests/spatial_reference.rs.

Independent of twip: nothing here reads or shares Rust code.  The equations of motion are the
ones derive.py derives (Kane's method with the nonholonomic rolling constraints, checked there
against Lagrange + multipliers of the full Lagrangian), used as derived, not retyped:

  M(theta) [x_ddot, theta_ddot, psi_ddot]^T = F    Kane's M and F (derive.kane)
  N_L, N_R (state, accelerations)                  Newton-Euler on the whole robot
                                                   (derive.newton_euler_contact_forces)
  E = T_red + M_p g l cos(theta)                   reduced kinetic energy of (b) + potential

The symbolic derivation takes minutes, so its results are cached in eom_cache.json (sympy srepr
strings) together with the SHA-256 of derive.py; a changed derive.py, a missing cache or
`--rebuild` re-derives (its run time varies from run to run, 1 to >10 min here: sympy's
simplification takes different paths depending on hashing).
The cached expressions are lambdified (math module) and integrated with scipy's
solve_ivp(method="DOP853", rtol=1e-12, atol=1e-12), piecewise between the samples (no
dense-output interpolation), in the state order [X, Y, psi, x, theta, x_dot, theta_dot,
psi_dot] with X_dot = x_dot cos(psi), Y_dot = x_dot sin(psi), psi_dot, x_dot, theta_dot as the
kinematic rows.  Torques are constant per case.  Every 0.05 s over 1.5 s (31 samples) the JSON
holds the full state, [N_L, N_R] from the Newton-Euler expressions with the accelerations of
that state, and the energy E.  The run also repeats each integration at rtol = atol = 1e-13 and
prints the largest difference (the reference's own error), and the energy drift of the
unforced case.

Parameters (JSON keys = derive.PARAM_KEYS):
  paper   the paper's robot, crates/twip-core/src/params.rs Params::paper(): wheel_mass 0.076,
          wheel_inertia 3.42e-5, body_mass 0.6, body_inertia 1.34e-2, com_distance 0.15,
          wheel_radius 0.03, gravity 9.81; spatial values of docs/TURNING.md
          (SpatialParams::paper()): track_width 0.16, body_roll_inertia 1.34e-2,
          body_yaw_inertia 2.0e-3, wheel_diametral_inertia 1.71e-5 (= wheel_inertia / 2).
  person  scenarios/segway-person.toml's plant: wheel_mass 10, wheel_inertia 0.3,
          wheel_radius 0.24, body_mass 80, body_inertia 10, com_distance 0.9, gravity 9.81;
          track_width 0.55, body_roll_inertia 10.0, body_yaw_inertia 2.0,
          wheel_diametral_inertia 0.15 (= wheel_inertia / 2) (docs/TURNING.md gives the sources).

Initial states: the open-loop robot is unstable (pole +7.5 rad/s for the paper robot, +5.9 for
the person-sized one), so a start near the upright falls within ~0.5 s.  Each case's
theta_dot(0) was chosen with `--tune` (bisection on theta_dot(0) for the trajectory that falls
neither way, then offset by 1e-4 rad/s, person-sized 1e-3, so that it starts to fall near the
end: max |theta| 0.53 to 0.72 rad) and is written below rounded; `--tune [CASE ...]` prints
those numbers again.  The exception is unforced_spin, whose start was given (theta 0.05,
theta_dot 0.1, x_dot 0.3, psi_dot 2): it falls over within 0.5 s and the body swings around the
axle (theta reaches 6.2 rad), through the ground, which the model does not know of; it stays a
valid test of the equations and of energy conservation, not of physics.
unforced_spin_upright is the same start with theta_dot(0) from --tune.

Run from the repository root (versions used: Python 3.11.7, sympy 1.14.0, mpmath 1.3.0,
numpy 2.4.6, scipy 1.17.1):
    python3 -m venv /tmp/turning-venv
    /tmp/turning-venv/bin/pip install sympy==1.14.0 numpy==2.4.6 scipy==1.17.1
    /tmp/turning-venv/bin/python tools/turning/reference.py [--rebuild] [--tune [CASE ...]]
Writes tools/turning/reference.json (deterministic: json.dump(indent=1), Python repr floats).
"""
import hashlib
import json
import math
import os
import platform
import sys
import time

import numpy as np
import scipy
import sympy as sp
from scipy.integrate import solve_ivp

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import derive  # noqa: E402  (the independent sympy derivation, same folder)

CACHE = os.path.join(HERE, "eom_cache.json")
OUT = os.path.join(HERE, "reference.json")
STATE_ORDER = ["X", "Y", "psi", "x", "theta", "x_dot", "theta_dot", "psi_dot"]
DT_SAMPLE, N_SAMPLES = 0.05, 30          # 31 samples, t = 0 .. 1.5 s
RTOL = ATOL = 1e-12

PAPER = dict(wheel_mass=0.076, wheel_inertia=3.42e-5, body_mass=0.6, body_inertia=1.34e-2,
             com_distance=0.15, wheel_radius=0.03, gravity=9.81, track_width=0.16,
             body_roll_inertia=1.34e-2, body_yaw_inertia=2.0e-3, wheel_diametral_inertia=1.71e-5)
PERSON = dict(wheel_mass=10.0, wheel_inertia=0.3, body_mass=80.0, body_inertia=10.0,
              com_distance=0.9, wheel_radius=0.24, gravity=9.81, track_width=0.55,
              body_roll_inertia=10.0, body_yaw_inertia=2.0, wheel_diametral_inertia=0.15)

# name: (params, tau_left, tau_right, initial state [X, Y, psi, x, theta, x_dot, theta_dot,
# psi_dot], description).  theta_dot(0) from --tune except unforced_spin.
CASES = [
    ("straight", PAPER, 0.005, 0.005, [0.0, 0.0, 0.3, 0.0, 0.1, 0.2, -0.3087838, 0.0],
     "equal torques, heading 0.3 rad, no yaw rate: the planar model along a straight line"),
    ("spin_in_place", PAPER, -0.0015, 0.0015, [0.0, 0.0, 0.0, 0.0, 0.02, 0.0, -0.1506375, 0.0],
     "opposite torques from standstill with a small tilt: the yaw rate grows, the turn's "
     "forces pull the tilt and the wheels"),
    ("turn_while_driving", PAPER, 0.003, 0.006, [0.5, -0.2, 1.0, 0.0, 0.05, 0.5, 0.01357942,
                                                 1.0],
     "unequal torques, driving at 0.5 m/s and turning at 1 rad/s"),
    ("unforced_spin", PAPER, 0.0, 0.0, [0.0, 0.0, 0.0, 0.0, 0.05, 0.3, 0.1, 2.0],
     "no torque, spinning at 2 rad/s while driving and tilting: energy is conserved"),
    ("unforced_spin_upright", PAPER, 0.0, 0.0, [0.0, 0.0, 0.0, 0.0, 0.05, 0.3, -0.3873876, 2.0],
     "unforced_spin's start with theta_dot(0) from --tune: stays near the upright"),
    ("person_sized", PERSON, 13.0, 17.0, [0.0, 0.0, 0.0, 0.0, 0.2, 2.0, -0.1424056, 0.5],
     "person-sized Segway turning while driving (2 m/s, 0.5 rad/s)"),
]


# ---------------------------------------------------------------------------------------------
# Symbolic equations from derive.py (cached)
# ---------------------------------------------------------------------------------------------
def derive_hash():
    with open(os.path.join(HERE, "derive.py"), "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def symbolic(rebuild=False):
    """{"M": 3x3 list, "F": 3 list, "N": [N_L, N_R], "E": energy} as sympy expressions."""
    h = derive_hash()
    if not rebuild and os.path.exists(CACHE):
        with open(CACHE) as fh:
            c = json.load(fh)
        if c.get("derive_sha256") == h:
            return {k: (sp.sympify(v) if isinstance(v, str) else
                        [sp.sympify(e) if isinstance(e, str) else [sp.sympify(x) for x in e]
                         for e in v]) for k, v in c["expr"].items()}
        print("eom_cache.json is stale (derive.py changed): re-deriving")
    t0 = time.time()
    res = derive.derive_all()
    NL, NR = res["ne_syms"][:2]
    expr = {"M": [[res["Ma"][i, j] for j in range(3)] for i in range(3)],
            "F": [res["Fa"][i] for i in range(3)],
            "N": [res["ne"][NL], res["ne"][NR]],
            "E": derive.energy_expr(res["lag"]["T_red"])}
    print(f"derived in {time.time() - t0:.1f} s")
    ser = {"M": [[sp.srepr(e) for e in row] for row in expr["M"]],
           "F": [sp.srepr(e) for e in expr["F"]],
           "N": [sp.srepr(e) for e in expr["N"]],
           "E": sp.srepr(expr["E"])}
    with open(CACHE, "w") as fh:
        json.dump({"derive_sha256": h, "note": "sympy srepr of derive.py's Kane M, F, "
                   "Newton-Euler N_L, N_R and energy; written by reference.py",
                   "expr": ser}, fh, indent=1)
        fh.write("\n")
    return expr


class Plant:
    """Lambdified equations for one parameter set."""

    def __init__(self, expr, params):
        sub = {sym: params[key] for sym, key in zip(derive.PARAMS, derive.PARAM_KEYS)}
        args = (derive.th, derive.v, derive.thd, derive.psid, derive.tauL, derive.tauR)
        acc = derive.ACC

        def lam(e, extra=()):
            e = sp.sympify(e).subs(sub)
            free = e.free_symbols - set(args) - set(extra)
            assert not free, free
            return sp.lambdify(args + tuple(extra), e, modules="math")

        self._M = [[lam(e) for e in row] for row in expr["M"]]
        self._F = [lam(e) for e in expr["F"]]
        self._N = [lam(e, acc) for e in expr["N"]]
        self._E = lam(expr["E"])

    def accelerations(self, s, tl, tr):
        a = (s[4], s[5], s[6], s[7], tl, tr)
        M = np.array([[f(*a) for f in row] for row in self._M])
        F = np.array([f(*a) for f in self._F])
        return np.linalg.solve(M, F)

    def rhs(self, tl, tr):
        def f(_t, s):
            xdd, tdd, pdd = self.accelerations(s, tl, tr)
            return [s[5] * math.cos(s[2]), s[5] * math.sin(s[2]), s[7], s[5], s[6], xdd, tdd, pdd]
        return f

    def normal_forces(self, s, tl, tr):
        acc = self.accelerations(s, tl, tr)
        a = (s[4], s[5], s[6], s[7], tl, tr, *acc)
        return [float(f(*a)) for f in self._N]

    def energy(self, s):
        return float(self._E(s[4], s[5], s[6], s[7], 0.0, 0.0))


def integrate(plant, tl, tr, s0, tol=RTOL, n=N_SAMPLES, t_end=None):
    """States at t = k * DT_SAMPLE, k = 0..n (piecewise DOP853 between samples)."""
    s = np.array(s0, dtype=float)
    out = [s.copy()]
    f = plant.rhs(tl, tr)
    for k in range(n):
        sol = solve_ivp(f, (k * DT_SAMPLE, (k + 1) * DT_SAMPLE), s, method="DOP853",
                        rtol=tol, atol=tol)
        assert sol.success, sol.message
        s = sol.y[:, -1].copy()
        out.append(s.copy())
    return out


# ---------------------------------------------------------------------------------------------
# --tune: theta_dot(0) for a trajectory that stays up about 1.5 s
# ---------------------------------------------------------------------------------------------
def fall_side(plant, tl, tr, s0, t_max=4.0, limit=1.2):
    """+1 falls forward (theta reaches +limit), -1 backward, 0 neither by t_max."""
    def up(_t, s):
        return s[4] - limit

    def down(_t, s):
        return s[4] + limit
    up.terminal = down.terminal = True
    sol = solve_ivp(plant.rhs(tl, tr), (0.0, t_max), s0, method="DOP853", rtol=1e-10,
                    atol=1e-10, events=(up, down))
    if sol.t_events[0].size:
        return 1
    if sol.t_events[1].size:
        return -1
    return 0


def tune(expr, only=None):
    for name, params, tl, tr, s0, _ in CASES:
        if only and name not in only:
            continue
        if name == "unforced_spin":     # its start is fixed (it falls over and spins the body
            continue                    # around the axle, a test of the equations, not physics)
        plant = Plant(expr, params)
        s = list(s0)
        lo, hi = -20.0, 20.0
        s[6] = lo
        side_lo = fall_side(plant, tl, tr, s)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            s[6] = mid
            if fall_side(plant, tl, tr, s) == side_lo:
                lo = mid
            else:
                hi = mid
        crit = 0.5 * (lo + hi)
        # offset from the separatrix so that |theta| reaches about 0.5..1 rad near t = 1.5 s
        for off in (1e-7, 3e-7, 1e-6, 3e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3):
            s[6] = float(f"{crit + off:.7g}")
            peak = max(abs(x[4]) for x in integrate(plant, tl, tr, s, tol=1e-10))
            if peak > 0.5:
                break
        print(f"{name}: separatrix theta_dot(0) = {crit!r}; use {s[6]!r} "
              f"(max |theta| over 1.5 s = {peak:.3f})")


# ---------------------------------------------------------------------------------------------
def main():
    rebuild, do_tune = "--rebuild" in sys.argv, "--tune" in sys.argv
    t0 = time.time()
    expr = symbolic(rebuild)
    t_sym = time.time() - t0
    if do_tune:
        tune(expr, [a for a in sys.argv[1:] if not a.startswith("--")])
        return
    cases, report = [], []
    t1 = time.time()
    for name, params, tl, tr, s0, desc in CASES:
        plant = Plant(expr, params)
        states = integrate(plant, tl, tr, s0)
        finer = integrate(plant, tl, tr, s0, tol=1e-13)
        self_err = max(float(np.max(np.abs(a - b))) for a, b in zip(states, finer))
        nf = [plant.normal_forces(s, tl, tr) for s in states]
        en = [plant.energy(s) for s in states]
        drift = max(abs(e - en[0]) for e in en) / abs(en[0])
        peak = max(abs(float(s[4])) for s in states)
        report.append(f"{name:22s} max|theta| {peak:.3f} rad, |rtol 1e-12 - 1e-13| "
                      f"{self_err:.1e}, energy drift {drift:.1e}"
                      + (" (torque input: not conserved)" if tl or tr else "")
                      + f", min N {min(min(n) for n in nf):.4g} N")
        cases.append({
            "name": name,
            "description": desc,
            "params": {k: params[k] for k in derive.PARAM_KEYS},
            "tau_left": tl,
            "tau_right": tr,
            "initial_state": [float(v) for v in s0],
            "t": [round(k * DT_SAMPLE, 10) for k in range(N_SAMPLES + 1)],
            "states": [[float(v) for v in s] for s in states],
            "normal_forces": nf,
            "energy": en,
        })
    t_int = time.time() - t1
    doc = {
        "description": "Open-loop trajectories of the turning two-wheeled robot: tools/turning/"
                       "reference.py, equations of tools/turning/derive.py (sympy, Kane's method "
                       "with the rolling constraints; normal forces by Newton-Euler), scipy "
                       "solve_ivp DOP853 rtol=atol=1e-12. Constant torques [N m].",
        "versions": {"python": platform.python_version(), "sympy": sp.__version__,
                     "numpy": np.__version__, "scipy": scipy.__version__},
        "state_order": STATE_ORDER,
        "normal_force_order": ["N_left", "N_right"],
        "sample_dt": DT_SAMPLE,
        "duration": DT_SAMPLE * N_SAMPLES,
        "rtol": RTOL,
        "atol": ATOL,
        "cases": cases,
    }
    with open(OUT, "w") as fh:
        json.dump(doc, fh, indent=1)
        fh.write("\n")
    for line in report:
        print(line)
    how = "derived, eom_cache.json rewritten" if rebuild else "from eom_cache.json unless stale"
    print(f"time: equations {t_sym:.1f} s ({how}), integration {t_int:.1f} s")
    print(f"wrote {os.path.relpath(OUT)}")


if __name__ == "__main__":
    main()
