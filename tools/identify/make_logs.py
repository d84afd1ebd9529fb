#!/usr/bin/env python3
"""Independent closed-loop experiment logs of a planar two-wheeled inverted pendulum.

Purpose: test data for twip's parameter identification, made by a program that shares NO code
with twip (nothing here reads, imports or was translated from twip's Rust sources).

What it does, per robot (paper, segway, hobby):
  1. Derives the equations of motion with sympy (Lagrange's equations in (x, theta) from the
     kinetic energy of wheel translation + rotation and body translation + rotation, potential
     Mp g l cos(theta)); the generalized forces of the motor torque, the rolling resistance and
     the bearing friction come from virtual work (partial angular / linear velocities).  The
     script CHECKS that the result equals
         pi1 x'' + pi2 cos(th) th'' - pi2 sin(th) th'^2 = tau/r + F_x
         pi2 cos(th) x'' + pi3 th'' - pi4 sin(th)      = -tau  + F_th
     (symbolic difference zero) and stops otherwise.
  2. Designs a discrete LQR (200 Hz, ZOH) on the linearization at the upright of a WRONG model
     (Mw, Jw, Mp, Jp, l each off by 20..25 %), checks the true delayed closed loop is stable.
  3. Simulates 60 s of closed loop: plant integrated with scipy solve_ivp (DOP853, rtol 1e-10,
     atol 1e-12) over every 5 ms interval with the torque held; the torque commanded at sample
     k is applied over [(k+d)T, (k+d+1)T).  Sensors: 2048-count encoder (x rounded to counts,
     x_dot by differencing), tilt with +0.003 rad bias and N(0, 0.002) noise, gyro with
     N(0, 0.02) noise (noise from default_rng([seed, 1]), excitation from default_rng(seed)).
     Excitation: random-sign PRBS of amplitude A held 1..20 samples, plus
     random position setpoint steps of +-0.3..1 m every 3..5 s.
  4. Writes logs/<robot>_noisy.csv and logs/<robot>_clean.csv (the same controller, excitation,
     friction and delay, but the controller sees the true state: no quantization, noise or
     bias) and logs/truth.json.

Invariant checks run first (and the script stops if one fails): sympy derivation vs the known
form; the hand-coded right-hand side vs the sympy one at random states; energy conservation with
tau = 0 and no friction; the work-energy balance with torque and friction; the linearization vs
finite differences; closed-loop stability of the true plant with delay.

Run from the repository root:  python3 tools/identify/make_logs.py
Deterministic: the same files every run (fixed seeds, printed).
Versions used: Python 3.11, numpy 2.4, scipy 1.17, sympy 1.14.
"""
import json
import math
import os
import sys
import time

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.linalg import expm, solve_discrete_are

HERE = os.path.dirname(os.path.abspath(__file__))
LOGDIR = os.path.join(HERE, "logs")

G = 9.81
T = 0.005  # control period [s]
DURATION = 60.0
N = int(round(DURATION / T))  # number of intervals; N + 1 samples logged
SMOOTH = 0.01  # tanh smoothing of Coulomb friction
ENC_COUNTS = 2048
THETA_BIAS = 0.003
THETA_NOISE = 0.002
GYRO_NOISE = 0.02
RTOL, ATOL = 1e-10, 1e-12
THETA_LIMIT = 0.3  # fail loudly if |theta| ever exceeds this

ROBOTS = {
    "paper": dict(
        phys=dict(Mw=0.076, Jw=3.42e-5, Mp=0.6, Jp=1.34e-2, l=0.15, r=0.03),
        friction=dict(bw=0.05, cw=0.02, bb=5e-4, cb=0.002),
        delay=2, seed=20240601,
        wrong=[1.22, 0.8, 1.2, 0.77, 1.25],
        # LQR weights on [x - x_ref, theta, x_dot, theta_dot] and torque (Bryson-style maxima)
        qmax=[1.0, 0.1, 1.0, 1.0], umax=0.1,
        amp=0.07, theta0=0.02,
    ),
    "segway": dict(
        phys=dict(Mw=10.0, Jw=0.3, Mp=80.0, Jp=10.0, l=0.9, r=0.24),
        friction=dict(bw=5.0, cw=2.0, bb=0.5, cb=0.5),
        delay=1, seed=20240602,
        wrong=[0.78, 1.23, 0.8, 1.21, 0.76],
        qmax=[1.0, 0.1, 1.0, 1.0], umax=80.0,
        amp=50.0, theta0=0.02,
    ),
    "hobby": dict(
        phys=dict(Mw=0.12, Jw=6e-5, Mp=1.1, Jp=4e-3, l=0.07, r=0.0325),
        friction=dict(bw=0.03, cw=0.01, bb=3e-4, cb=1e-3),
        delay=2, seed=20240603,
        wrong=[0.8, 1.24, 1.21, 0.79, 0.77],
        qmax=[1.0, 0.1, 1.0, 1.0], umax=0.1,
        amp=0.07, theta0=0.02,
    ),
}
PHYS_NAMES = ["Mw", "Jw", "Mp", "Jp", "l"]  # the ones the wrong model perturbs (r, g exact)


# --------------------------------------------------------------------------------------------
# 1. Derivation (sympy)
# --------------------------------------------------------------------------------------------
def derive():
    """Lagrange's equations in (x, theta) with virtual-work generalized forces.

    Returns a dict with sympy objects and lambdified numeric functions."""
    t = sp.symbols("t")
    Mw, Jw, Mp, Jp, l, r, g = sp.symbols("M_w J_w M_p J_p l r g", positive=True)
    bw, cw, bb, cb, s = sp.symbols("b_w c_w b_b c_b s", positive=True)
    tau = sp.symbols("tau")
    x = sp.Function("x")(t)
    th = sp.Function("theta")(t)
    xd, thd = x.diff(t), th.diff(t)

    # positions in the vertical plane (X forward, Z up); angles clockwise-positive seen from the
    # side such that theta > 0 leans the body toward +X and the wheel angle phi = x / r grows as
    # the robot rolls toward +X (both angles measured in the same sense, relative to the ground).
    phi = x / r
    axle = sp.Matrix([x, 0])
    com = sp.Matrix([x + l * sp.sin(th), l * sp.cos(th)])
    v_axle = axle.diff(t)
    v_com = com.diff(t)
    w_wheel = phi.diff(t)
    w_body = thd

    Tk = (sp.Rational(1, 2) * Mw * v_axle.dot(v_axle)
          + sp.Rational(1, 2) * Jw * w_wheel**2
          + sp.Rational(1, 2) * Mp * v_com.dot(v_com)
          + sp.Rational(1, 2) * Jp * w_body**2)
    V = Mp * g * l * sp.cos(th)
    L = Tk - V

    # Replace functions by plain symbols for the partial derivatives
    X, TH, XD, THD, XDD, THDD = sp.symbols("x theta xd thd xdd thdd")
    to_sym = {x.diff(t, 2): XDD, th.diff(t, 2): THDD, xd: XD, thd: THD, x: X, th: TH}

    def S(e):
        return sp.simplify(e.subs(to_sym))

    qs, qds = [x, th], [xd, thd]
    lhs = []
    for q, qd in zip(qs, qds):
        e = sp.diff(sp.diff(L, qd), t) - sp.diff(L, q)
        lhs.append(sp.expand(sp.simplify(e.subs(to_sym))))

    # Generalized forces from virtual work: Q_j = sum F . dv/dq'_j + sum M . dw/dq'_j
    v = XD  # axle speed
    w_rel = S(w_wheel - w_body)  # wheel rate relative to the body
    F_roll = -(bw * v + cw * sp.tanh(v / s))
    T_b = -(bb * w_rel + cb * sp.tanh(w_rel / s))
    w_wheel_s, w_body_s, v_axle_s = S(w_wheel), S(w_body), S(v_axle[0])
    Q = []
    for qd_sym in (XD, THD):
        dww = sp.diff(w_wheel_s, qd_sym)
        dwb = sp.diff(w_body_s, qd_sym)
        dva = sp.diff(v_axle_s, qd_sym)
        Qj = ((tau + T_b) * dww          # motor + bearing torque on the wheel
              - (tau + T_b) * dwb        # reaction on the body
              + F_roll * dva)            # rolling resistance on the axle
        Q.append(sp.expand(Qj))

    # Known form
    pi1 = Mw + Mp + Jw / r**2
    pi2 = Mp * l
    pi3 = Jp + Mp * l**2
    pi4 = Mp * g * l
    known_lhs = [pi1 * XDD + pi2 * sp.cos(TH) * THDD - pi2 * sp.sin(TH) * THD**2,
                 pi2 * sp.cos(TH) * XDD + pi3 * THDD - pi4 * sp.sin(TH)]
    known_Q = [tau / r + F_roll + T_b / r, -tau - T_b]
    for i in range(2):
        d1 = sp.simplify(lhs[i] - known_lhs[i])
        d2 = sp.simplify(Q[i] - known_Q[i])
        if d1 != 0 or d2 != 0:
            sys.exit(f"DERIVATION CHECK FAILED in equation {i + 1}: lhs diff {d1}, force diff {d2}")
    # also the relative rate is what the brief says
    if sp.simplify(w_rel - (XD / r - THD)) != 0:
        sys.exit("DERIVATION CHECK FAILED: relative wheel rate")

    # Solve for accelerations (numeric reference, used to check the fast hand-coded rhs)
    sol = sp.solve([lhs[0] - Q[0], lhs[1] - Q[1]], [XDD, THDD], dict=True)[0]
    params = (Mw, Jw, Mp, Jp, l, r, g, bw, cw, bb, cb, s)
    state = (X, TH, XD, THD)
    acc = sp.Matrix([sol[XDD], sol[THDD]])
    f_acc = sp.lambdify((state, tau, params), [acc[0], acc[1]], "math")

    # Linearization at the upright without friction: d/dt [x th xd thd] = A z + B tau
    nofric = {bw: 0, cw: 0, bb: 0, cb: 0}
    acc0 = acc.subs(nofric)
    fvec = sp.Matrix([XD, THD, acc0[0], acc0[1]])
    up = {X: 0, TH: 0, XD: 0, THD: 0, tau: 0}
    A = sp.simplify(fvec.jacobian(sp.Matrix(state)).subs(up))
    B = sp.simplify(fvec.diff(tau).subs(up))
    f_AB = sp.lambdify(((Mw, Jw, Mp, Jp, l, r, g),), (A, B), "numpy")

    # energy (numeric)
    E = (Tk + V).subs(to_sym)
    f_E = sp.lambdify((state, (Mw, Jw, Mp, Jp, l, r, g)), E, "math")
    return dict(f_acc=f_acc, f_AB=f_AB, f_E=f_E, A=A, B=B, lhs=lhs, Q=Q)


# --------------------------------------------------------------------------------------------
# 2. Fast plant right-hand side (hand-coded from the verified pi form)
# --------------------------------------------------------------------------------------------
def pis(p, g=G):
    return (p["Mw"] + p["Mp"] + p["Jw"] / p["r"] ** 2, p["Mp"] * p["l"],
            p["Jp"] + p["Mp"] * p["l"] ** 2, p["Mp"] * g * p["l"])


def make_rhs(p, fr, work=False):
    p1, p2, p3, p4 = pis(p)
    r = p["r"]
    bw, cw, bb, cb = fr["bw"], fr["cw"], fr["bb"], fr["cb"]
    s = SMOOTH
    cos, sin, tanh = math.cos, math.sin, math.tanh

    def rhs(t, y, tau):
        x, th, xd, thd = y[0], y[1], y[2], y[3]
        w = xd / r - thd
        f_roll = -(bw * xd + cw * tanh(xd / s))
        t_b = -(bb * w + cb * tanh(w / s))
        c, sn = cos(th), sin(th)
        b1 = tau / r + f_roll + t_b / r + p2 * sn * thd * thd
        b2 = -tau - t_b + p4 * sn
        det = p1 * p3 - p2 * p2 * c * c
        xdd = (p3 * b1 - p2 * c * b2) / det
        thdd = (p1 * b2 - p2 * c * b1) / det
        if work:  # power of all non-conservative forces: motor + friction
            pw = tau * w + f_roll * xd + t_b * w
            return [xd, thd, xdd, thdd, pw]
        return [xd, thd, xdd, thdd]

    return rhs


def step(rhs, y, tau):
    sol = solve_ivp(rhs, (0.0, T), y, method="DOP853", rtol=RTOL, atol=ATOL, args=(tau,))
    if not sol.success:
        raise RuntimeError(sol.message)
    return sol.y[:, -1]


# --------------------------------------------------------------------------------------------
# 3. Controller design
# --------------------------------------------------------------------------------------------
def zoh(A, B, h):
    n, m = A.shape[0], B.shape[1]
    M = np.zeros((n + m, n + m))
    M[:n, :n], M[:n, n:] = A, B
    E = expm(M * h)
    return E[:n, :n], E[:n, n:]


def design(der, cfg):
    p = cfg["phys"]
    wp = dict(p)
    for name, f in zip(PHYS_NAMES, cfg["wrong"]):
        wp[name] = p[name] * f
    A, B = der["f_AB"]((wp["Mw"], wp["Jw"], wp["Mp"], wp["Jp"], wp["l"], wp["r"], G))
    A, B = np.array(A, float), np.array(B, float)
    Ad, Bd = zoh(A, B, T)
    Q = np.diag([1.0 / m**2 for m in cfg["qmax"]])
    R = np.array([[1.0 / cfg["umax"] ** 2]])
    P = solve_discrete_are(Ad, Bd, Q, R)
    K = np.linalg.solve(R + Bd.T @ P @ Bd, Bd.T @ P @ Ad)
    return K.ravel(), wp, Q, R


def true_loop_radius(der, cfg, K, differenced):
    """Spectral radius of the TRUE linearized plant (no friction) with delay d under u = -K y.

    y = [x, th, x_dot_est, th_dot]; x_dot_est = (x_k - x_{k-1})/T if differenced else x_dot."""
    p, d = cfg["phys"], cfg["delay"]
    A, B = der["f_AB"]((p["Mw"], p["Jw"], p["Mp"], p["Jp"], p["l"], p["r"], G))
    Ad, Bd = zoh(np.array(A, float), np.array(B, float), T)
    # augmented state: [s (4), u_{k-1} .. u_{k-d} (d), x_{k-1} (1)]
    n = 4 + d + 1
    # u_k = -K C z where C maps z to y
    C = np.zeros((4, n))
    C[0, 0] = C[1, 1] = C[3, 3] = 1.0
    if differenced:
        C[2, 0], C[2, 4 + d] = 1.0 / T, -1.0 / T
    else:
        C[2, 2] = 1.0
    Kz = -(K @ C)  # u_k = Kz z_k
    F = np.zeros((n, n))
    F[:4, :4] = Ad
    if d == 0:
        F[:4, :] += np.outer(Bd[:, 0], Kz)
    else:
        F[:4, 4 + d - 1] += Bd[:, 0]  # u_{k-d} applied
        F[4, :] = Kz  # new u_{k-1} := u_k
        for i in range(1, d):
            F[4 + i, 4 + i - 1] = 1.0
    F[4 + d, 0] = 1.0  # x_{k-1} := x_k
    return float(max(abs(np.linalg.eigvals(F))))


# --------------------------------------------------------------------------------------------
# 4. Excitation and experiment
# --------------------------------------------------------------------------------------------
def excitation(rng, amp):
    """PRBS (random sign, held 1..20 samples) and setpoint steps, for samples 0..N."""
    prbs = np.empty(N + 1)
    k = 0
    while k <= N:
        hold = int(rng.integers(1, 21))
        prbs[k:k + hold] = amp * (1.0 if rng.random() < 0.5 else -1.0)
        k += hold
    xref = np.zeros(N + 1)
    tcur, ref = 2.0, 0.0
    while tcur < DURATION:
        size = rng.uniform(0.3, 1.0)
        sign = 1.0 if rng.random() < 0.5 else -1.0
        if abs(ref + sign * size) > 1.5:
            sign = -sign
        ref += sign * size
        k0 = int(round(tcur / T))
        xref[k0:] = ref
        tcur += rng.uniform(3.0, 5.0)
    return prbs, xref


def run(cfg, K, prbs, xref, noisy, noise_seed):
    p, fr, d = cfg["phys"], cfg["friction"], cfg["delay"]
    rhs = make_rhs(p, fr)
    q = 2.0 * math.pi * p["r"] / ENC_COUNTS
    nrng = np.random.default_rng(noise_seed)
    th_noise = nrng.normal(0.0, THETA_NOISE, N + 1)
    gy_noise = nrng.normal(0.0, GYRO_NOISE, N + 1)

    y = np.array([0.0, cfg["theta0"], 0.0, 0.0])
    out = np.zeros((N + 1, 10))
    tau_cmd = np.zeros(N + 1)
    x_prev = None
    for k in range(N + 1):
        if noisy:
            xm = round(y[0] / q) * q
            xdm = 0.0 if k == 0 else (xm - x_prev) / T
            thm = y[1] + THETA_BIAS + th_noise[k]
            thdm = y[3] + gy_noise[k]
            x_prev = xm
        else:
            xm, thm, xdm, thdm = y[0], y[1], y[2], y[3]
        u = -(K[0] * (xm - xref[k]) + K[1] * thm + K[2] * xdm + K[3] * thdm) + prbs[k]
        tau_cmd[k] = u
        ua = tau_cmd[k - d] if k >= d else 0.0
        out[k] = [k * T, xm, thm, thdm, u, y[0], y[1], y[2], y[3], ua]
        if abs(y[1]) > THETA_LIMIT:
            raise RuntimeError(f"FELL: |theta| = {abs(y[1]):.3f} > {THETA_LIMIT} at t = {k * T:.3f}")
        if k < N:
            y = step(rhs, y, ua)
    return out


def verify_log(path, cfg, noisy, rng):
    """Re-read a written log and check its invariants (delay, sensors, dynamics)."""
    a = np.loadtxt(path, delimiter=",", skiprows=1)
    d = cfg["delay"]
    if a.shape != (N + 1, 10):
        sys.exit(f"{path}: shape {a.shape}")
    if not np.array_equal(a[d:, 9], a[:-d, 4]) or np.any(a[:d, 9] != 0):
        sys.exit(f"{path}: tau_applied is not tau delayed by {d}")
    if not np.allclose(a[:, 0], np.arange(N + 1) * T, rtol=0, atol=1e-12):
        sys.exit(f"{path}: time column")
    if noisy:
        q = 2.0 * math.pi * cfg["phys"]["r"] / ENC_COUNTS
        counts = a[:, 1] / q
        if abs(counts - np.round(counts)).max() > 1e-6 or abs(a[:, 1] - a[:, 5]).max() > q / 2 * (1 + 1e-9):
            sys.exit(f"{path}: encoder quantization")
        e_th = a[:, 2] - a[:, 6] - THETA_BIAS
        e_gy = a[:, 3] - a[:, 8]
        if abs(e_th.mean()) > 4 * THETA_NOISE / math.sqrt(N) or abs(e_th.std() / THETA_NOISE - 1) > 0.05:
            sys.exit(f"{path}: theta noise/bias statistics")
        if abs(e_gy.std() / GYRO_NOISE - 1) > 0.05:
            sys.exit(f"{path}: gyro noise statistics")
    elif not (np.array_equal(a[:, 1], a[:, 5]) and np.array_equal(a[:, 2], a[:, 6])
              and np.array_equal(a[:, 3], a[:, 8])):
        sys.exit(f"{path}: clean log measured != true")
    # replay 40 random intervals from the logged true state with the logged applied torque
    rhs = make_rhs(cfg["phys"], cfg["friction"])
    worst = 0.0
    for k in rng.integers(0, N, 40):
        y1 = step(rhs, a[k, 5:9].copy(), a[k, 9])
        worst = max(worst, float(abs(y1 - a[k + 1, 5:9]).max()))
    if worst > 1e-9:
        sys.exit(f"{path}: replay mismatch {worst}")
    return worst


HEADER = "t,x,theta,theta_dot,tau,true_x,true_theta,true_x_dot,true_theta_dot,tau_applied"


def write_csv(path, out):
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for row in out:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


LOG_COLUMNS = 5  # t, x, theta, theta_dot, tau: what a robot's firmware streams


def write_log_only(path, out):
    """The committed log: the five logged columns at 10 significant digits (the verification
    above read the exact file with the true state; TWIP_LOGS_WITH_TRUTH=1 keeps that one)."""
    with open(path, "w") as f:
        f.write(",".join(HEADER.split(",")[:LOG_COLUMNS]) + "\n")
        for row in out:
            f.write(",".join("%.10g" % float(v) for v in row[:LOG_COLUMNS]) + "\n")


# --------------------------------------------------------------------------------------------
# 5. Invariant checks
# --------------------------------------------------------------------------------------------
def checks(der):
    rng = np.random.default_rng(12345)
    for name, cfg in ROBOTS.items():
        p, fr = cfg["phys"], cfg["friction"]
        pt = (p["Mw"], p["Jw"], p["Mp"], p["Jp"], p["l"], p["r"], G)
        allp = pt + (fr["bw"], fr["cw"], fr["bb"], fr["cb"], SMOOTH)
        rhs = make_rhs(p, fr)
        # (a) hand-coded rhs == sympy-solved accelerations
        for _ in range(50):
            st = rng.normal(0, [1.0, 0.8, 1.0, 2.0])
            tau = float(rng.normal(0, 1.0)) * pis(p)[3] * 0.1
            a_ref = np.array(der["f_acc"](tuple(st), tau, allp), float).ravel()
            a = np.array(rhs(0.0, st, tau)[2:])
            if not np.allclose(a, a_ref, rtol=1e-11, atol=1e-11 * (1 + abs(a_ref).max())):
                sys.exit(f"CHECK FAILED ({name}): rhs vs sympy {a} {a_ref}")
        # (b) energy conservation, tau = 0, no friction
        rhs0 = make_rhs(p, dict(bw=0, cw=0, bb=0, cb=0))
        y0 = [0.0, 0.4, 0.5, -1.0]
        sol = solve_ivp(rhs0, (0, 2.0), y0, method="DOP853", rtol=RTOL, atol=ATOL, args=(0.0,))
        E = np.array([der["f_E"](tuple(sol.y[:, i]), pt) for i in range(sol.y.shape[1])])
        scale = pis(p)[3]
        drift = float(abs(E - E[0]).max() / scale)
        if drift > 1e-8:
            sys.exit(f"CHECK FAILED ({name}): energy drift {drift}")
        # (c) work-energy balance with torque and friction (E(t) - E(0) = work done)
        rhsw = make_rhs(p, fr, work=True)
        y = [0.0, 0.1, 0.3, 0.5, 0.0]
        E0 = der["f_E"](tuple(y[:4]), pt)
        for k in range(100):
            tau = 0.05 * scale * math.sin(0.3 * k)
            sol = solve_ivp(rhsw, (0, T), y, method="DOP853", rtol=RTOL, atol=ATOL, args=(tau,))
            y = sol.y[:, -1]
        bal = float(abs(der["f_E"](tuple(y[:4]), pt) - E0 - y[4]) / scale)
        if bal > 1e-8:
            sys.exit(f"CHECK FAILED ({name}): work-energy balance {bal}")
        # (d) linearization vs central finite differences of the frictionless rhs
        A, B = der["f_AB"](pt)
        A, B = np.array(A, float), np.array(B, float)
        J = np.zeros((4, 5))
        h = 1e-6
        for j in range(5):
            e = np.zeros(5)
            e[j] = h
            fp = np.array(rhs0(0, e[:4], e[4]))
            fm = np.array(rhs0(0, -e[:4], -e[4]))
            J[:, j] = (fp - fm) / (2 * h)
        err = abs(J - np.hstack([A, B])).max() / abs(np.hstack([A, B])).max()
        if err > 1e-6:
            sys.exit(f"CHECK FAILED ({name}): linearization {err}")
        print(f"  checks {name:7s}: rhs==sympy ok, energy drift {drift:.1e}, "
              f"work balance {bal:.1e}, linearization {err:.1e}")


# --------------------------------------------------------------------------------------------
def rms(a):
    return float(np.sqrt(np.mean(np.square(a))))


def main():
    t0 = time.time()
    print("deriving equations of motion with sympy ...")
    der = derive()
    print(f"  derivation matches the known pi form (symbolic difference 0)   [{time.time() - t0:.1f} s]")
    print("  linearization A =", der["A"].tolist())
    print("                B =", der["B"].tolist())
    checks(der)
    os.makedirs(LOGDIR, exist_ok=True)
    truth = {}
    for name, cfg in ROBOTS.items():
        t1 = time.time()
        seed = cfg["seed"]
        print(f"{name}: seed {seed} (excitation: default_rng({seed}), noise: default_rng([{seed}, 1]))")
        K, wp, Q, R = design(der, cfg)
        rho_n = true_loop_radius(der, cfg, K, differenced=True)
        rho_c = true_loop_radius(der, cfg, K, differenced=False)
        print(f"  LQR K = {K.tolist()}")
        print(f"  true delayed loop spectral radius: {rho_n:.5f} (differenced x_dot), "
              f"{rho_c:.5f} (true x_dot)")
        # robustness: also stable with two more samples of delay than the experiment has
        rho_m = max(true_loop_radius(der, dict(cfg, delay=cfg["delay"] + 2), K, dif)
                    for dif in (True, False))
        print(f"  with delay {cfg['delay'] + 2} (margin check): spectral radius {rho_m:.5f}")
        if max(rho_n, rho_c, rho_m) >= 0.9995:
            sys.exit(f"{name}: closed loop with the true plant is not (robustly) stable")
        prbs, xref = excitation(np.random.default_rng(seed), cfg["amp"])
        entry = dict(
            physical=dict(cfg["phys"], g=G),
            pi=dict(zip(["pi1", "pi2", "pi3", "pi4"], pis(cfg["phys"]))),
            friction=dict(cfg["friction"], smoothing=SMOOTH),
            delay_samples=cfg["delay"], theta_bias=THETA_BIAS,
            theta_noise_std=THETA_NOISE, gyro_noise_std=GYRO_NOISE,
            encoder_counts_per_rev=ENC_COUNTS,
            sample_rate_hz=1.0 / T, duration_s=DURATION, samples=N + 1,
            seed=seed, excitation_rng=f"default_rng({seed})", noise_rng=f"default_rng([{seed}, 1])",
            initial_state=[0.0, cfg["theta0"], 0.0, 0.0],
            wrong_model_factors=dict(zip(PHYS_NAMES, cfg["wrong"])),
            wrong_model=wp, wrong_model_pi=dict(zip(["pi1", "pi2", "pi3", "pi4"], pis(wp))),
            lqr_gain=K.tolist(), lqr_Q_diag=np.diag(Q).tolist(), lqr_R=float(R[0, 0]),
            loop_spectral_radius=dict(noisy=rho_n, clean=rho_c, delay_plus_2=rho_m),
            excitation_amplitude=cfg["amp"],
            prbs_hold_samples=[1, 20], setpoint_step_m=[0.3, 1.0], setpoint_interval_s=[3.0, 5.0],
        )
        for kind, noisy in (("noisy", True), ("clean", False)):
            out = run(cfg, K, prbs, xref, noisy, [seed, 1])
            path = os.path.join(LOGDIR, f"{name}_{kind}.csv")
            write_csv(path, out)
            worst = verify_log(path, cfg, noisy, np.random.default_rng(7))
            print(f"  {kind}: log re-read and verified (delay, sensors, replay error {worst:.1e})")
            if not os.environ.get("TWIP_LOGS_WITH_TRUTH"):
                write_log_only(path, out)
            th, x, tau = out[:, 6], out[:, 5], out[:, 4]
            w = out[:, 7] / cfg["phys"]["r"] - out[:, 8]
            fr = cfg["friction"]
            fric_visc = rms(fr["bb"] * w + fr["bw"] * cfg["phys"]["r"] * out[:, 7])
            entry[kind] = dict(max_abs_theta=float(abs(th).max()), rms_theta=rms(th),
                               rms_x=rms(x), max_abs_x=float(abs(x).max()),
                               rms_tau=rms(tau), max_abs_tau=float(abs(tau).max()),
                               rms_viscous_friction_torque=fric_visc)
            print(f"  {kind}: max|theta| {abs(th).max():.4f} rad, rms theta {rms(th):.4f}, "
                  f"rms x {rms(x):.3f} m, rms tau {rms(tau):.4g}, "
                  f"rms viscous friction torque {fric_visc:.3g}  -> {os.path.relpath(path)}")
        entry["max_abs_theta"] = entry["noisy"]["max_abs_theta"]
        entry["rms_theta"] = entry["noisy"]["rms_theta"]
        entry["rms_x"] = entry["noisy"]["rms_x"]
        truth[name] = entry
        print(f"  [{time.time() - t1:.1f} s]")
    with open(os.path.join(LOGDIR, "truth.json"), "w") as f:
        json.dump(truth, f, indent=2)
        f.write("\n")
    print(f"done in {time.time() - t0:.1f} s")


if __name__ == "__main__":
    main()
