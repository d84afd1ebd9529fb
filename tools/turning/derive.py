#!/usr/bin/env python3
"""Equations of motion of a turning two-wheeled inverted pendulum, derived twice (sympy).

Independent of twip: nothing here reads or shares Rust code.  The system (flat level ground,
rolling without slip, no lateral slip, body cannot roll) and every sign convention are those of
docs/TURNING.md.  Generalized coordinates X, Y (axle midpoint), psi (heading, CCW about Z),
theta (pitch, > 0 = centre of mass ahead of the axle), phi_L, phi_R (wheel spin angles about the
axle, measured in the heading frame).  Independent speeds (v = x_dot, theta_dot, psi_dot).

  (a) Kane's method with the three nonholonomic rolling constraints
      (sympy.physics.mechanics.KanesMethod, u_dependent / velocity_constraints), the constraints
      themselves taken from the velocity of the wheels' material contact points;
  (b) Lagrange's equations of the FULL unconstrained Lagrangian in (X, Y, psi, theta, phi_L,
      phi_R), written with plain rotation matrices (no sympy.physics), with Lagrange multipliers
      for the three rolling constraints, eliminated by projecting onto the constraint null space.
      The multipliers are recovered too: they are the longitudinal and lateral contact forces.

Both give  M(theta) [x_ddot, theta_ddot, psi_ddot]^T = F(theta, x_dot, theta_dot, psi_dot,
tau_L, tau_R); the script checks that M_a - M_b and F_a - F_b simplify to zero, shows what
Lagrange's equations of the REDUCED kinetic energy T(theta, x_dot, theta_dot, psi_dot) give and
how they differ, and derives the normal forces N_L, N_R by Newton-Euler on the whole vehicle,
cross-checked numerically (30 digits) against the multipliers of a third, extended Lagrangian
in which the axle height z and a roll angle are free coordinates held by the two contact
constraints.

Run from the repository root:  python3 tools/turning/derive.py   (writes equations.txt here)
Versions used: Python 3.11, sympy 1.14.0 (mpmath for the 30-digit checks).
"""
import functools
import os
import random
import sys
import time

import mpmath
import sympy as sp

HERE = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------------------------
# Symbols shared by every method (plain symbols, no time dependence)
# ---------------------------------------------------------------------------------------------
Mw, Jw, Mp, Jp, l, r, g, d, I1, I3, Jd = sp.symbols("M_w J_w M_p J_p l r g d I_1 I_3 J_d",
                                                    positive=True)
PARAMS = (Mw, Jw, Mp, Jp, l, r, g, d, I1, I3, Jd)
# JSON key names of the parameters, in the order of PARAMS
PARAM_KEYS = ("wheel_mass", "wheel_inertia", "body_mass", "body_inertia", "com_distance",
              "wheel_radius", "gravity", "track_width", "body_roll_inertia", "body_yaw_inertia",
              "wheel_diametral_inertia")
tauL, tauR = sp.symbols("tau_L tau_R", real=True)
th, v, thd, psid = sp.symbols("theta x_dot theta_dot psi_dot", real=True)
xdd, thdd, psidd = sp.symbols("x_ddot theta_ddot psi_ddot", real=True)
ACC = (xdd, thdd, psidd)
SPEEDS = (v, thd, psid)

pi1 = Mw + Mp + Jw / r**2
pi2 = Mp * l
pi3 = Jp + Mp * l**2
pi4 = Mp * g * l


def is_zero(expr):
    """True if expr simplifies to 0 (trig-aware)."""
    e = sp.expand(sp.expand_trig(sp.sympify(expr)))
    if e == 0:
        return True
    return sp.simplify(e) == 0


def mat_is_zero(m):
    return all(is_zero(e) for e in m)


def eom_from_residuals(res):
    """res: 3 residuals (= 0), linear in ACC  ->  (M, F) with M ACC = F."""
    A, b = sp.linear_eq_to_matrix([sp.expand(e) for e in res], ACC)
    M = A.applyfunc(lambda e: sp.simplify(e))
    F = b.applyfunc(lambda e: sp.simplify(e))
    return M, F


# ---------------------------------------------------------------------------------------------
# (a) Kane's method
# ---------------------------------------------------------------------------------------------
def kane():
    from sympy.physics.mechanics import (KanesMethod, Point, ReferenceFrame, RigidBody,
                                         dynamicsymbols, inertia)
    X, Y, psi, theta, phL, phR = dynamicsymbols("X Y psi theta phi_L phi_R")
    # u1 = forward speed, u2 = lateral speed of the axle midpoint, u3 = psi_dot, u4 = theta_dot,
    # u5, u6 = wheel spin rates (relative to the heading frame A)
    u1, u2, u3, u4, u5, u6 = dynamicsymbols("u1:7")
    N = ReferenceFrame("N")
    A = N.orientnew("A", "Axis", (psi, N.z))          # heading frame: A.x forward, A.y left
    B = A.orientnew("B", "Axis", (theta, A.y))        # body: B.z = body up axis
    WL = A.orientnew("WL", "Axis", (phL, A.y))
    WR = A.orientnew("WR", "Axis", (phR, A.y))
    A.set_ang_vel(N, u3 * N.z)
    B.set_ang_vel(A, u4 * A.y)
    WL.set_ang_vel(A, u5 * A.y)
    WR.set_ang_vel(A, u6 * A.y)

    O = Point("O")
    O.set_vel(N, 0)
    P = O.locatenew("P", X * N.x + Y * N.y + r * N.z)  # axle midpoint
    P.set_vel(N, u1 * A.x + u2 * A.y)
    G = P.locatenew("G", l * B.z)
    G.v2pt_theory(P, N, B)
    CL = P.locatenew("CL", d / 2 * A.y)
    CL.v2pt_theory(P, N, A)
    CR = P.locatenew("CR", -d / 2 * A.y)
    CR.v2pt_theory(P, N, A)
    KL = CL.locatenew("KL", -r * A.z)                  # material contact point of each wheel
    KL.v2pt_theory(CL, N, WL)
    KR = CR.locatenew("KR", -r * A.z)
    KR.v2pt_theory(CR, N, WR)

    kd = [X.diff() - (u1 * sp.cos(psi) - u2 * sp.sin(psi)),
          Y.diff() - (u1 * sp.sin(psi) + u2 * sp.cos(psi)),
          psi.diff() - u3, theta.diff() - u4, phL.diff() - u5, phR.diff() - u6]
    # rolling: both contact points have zero longitudinal velocity; zero lateral velocity
    # (the two lateral conditions coincide, only one is independent)
    vc = [KL.vel(N).dot(A.x), KR.vel(N).dot(A.x), KL.vel(N).dot(A.y)]
    assert is_zero(KR.vel(N).dot(A.y) - KL.vel(N).dot(A.y))

    body = RigidBody("body", G, B, Mp, (inertia(B, I1, Jp, I3), G))
    wl = RigidBody("wheel_L", CL, WL, Mw / 2, (inertia(WL, Jd / 2, Jw / 2, Jd / 2), CL))
    wr = RigidBody("wheel_R", CR, WR, Mw / 2, (inertia(WR, Jd / 2, Jw / 2, Jd / 2), CR))
    loads = [(G, -Mp * g * N.z), (CL, -Mw / 2 * g * N.z), (CR, -Mw / 2 * g * N.z),
             (WL, tauL * A.y), (WR, tauR * A.y), (B, -(tauL + tauR) * A.y)]

    km = KanesMethod(N, q_ind=[X, Y, psi, theta, phL, phR], u_ind=[u1, u4, u3],
                     kd_eqs=kd, u_dependent=[u2, u5, u6], velocity_constraints=vc)
    fr, frstar = km.kanes_equations([body, wl, wr], loads)

    dep = sp.solve(vc, [u2, u5, u6], dict=True)[0]
    t = dynamicsymbols._t
    dep_dot = {k.diff(t): sp.diff(val, t) for k, val in dep.items()}
    res = []
    for e in (fr + frstar):
        e = e.subs(dep_dot).subs(dep)
        e = e.subs({u1.diff(t): xdd, u4.diff(t): thdd, u3.diff(t): psidd})
        e = e.subs({u1: v, u4: thd, u3: psid}).subs({theta: th})
        res.append(e)
    # Kane: Fr + Fr* = 0 with Fr* = -M u' + ...  ->  -res = M u' - F
    M, F = eom_from_residuals([-e for e in res])
    return M, F, {k: sp.simplify(val.subs({u1: v, u3: psid})) for k, val in dep.items()}


# ---------------------------------------------------------------------------------------------
# (b) full Lagrangian + multipliers (plain matrices, chain-rule time derivatives)
# ---------------------------------------------------------------------------------------------
def Rz(a):
    return sp.Matrix([[sp.cos(a), -sp.sin(a), 0], [sp.sin(a), sp.cos(a), 0], [0, 0, 1]])


def Ry(a):
    return sp.Matrix([[sp.cos(a), 0, sp.sin(a)], [0, 1, 0], [-sp.sin(a), 0, sp.cos(a)]])


def Rx(a):
    return sp.Matrix([[1, 0, 0], [0, sp.cos(a), -sp.sin(a)], [0, sp.sin(a), sp.cos(a)]])


def unskew(S):
    return sp.Matrix([S[2, 1], S[0, 2], S[1, 0]])


class Coords:
    """Coordinates q, rates qd, accelerations qdd as plain symbols, and d/dt by the chain rule."""

    def __init__(self, names):
        self.q = sp.Matrix(sp.symbols(names, real=True))
        self.qd = sp.Matrix(sp.symbols([n + "_d" for n in names], real=True))
        self.qdd = sp.Matrix(sp.symbols([n + "_dd" for n in names], real=True))

    def ddt(self, expr):
        f = lambda e: sum((sp.diff(e, a) * b for a, b in
                           zip(list(self.q) + list(self.qd), list(self.qd) + list(self.qdd))),
                          sp.S(0))
        return expr.applyfunc(f) if isinstance(expr, sp.MatrixBase) else f(expr)


def lagrange_multipliers():
    C = Coords(["X", "Y", "psi", "theta", "phL", "phR"])
    X, Y, psi, theta, phL, phR = C.q
    RA = Rz(psi)
    RB = RA * Ry(theta)
    RWL, RWR = RA * Ry(phL), RA * Ry(phR)
    P = sp.Matrix([X, Y, r])
    G = P + RB * sp.Matrix([0, 0, l])
    CL = P + RA * sp.Matrix([0, d / 2, 0])
    CR = P + RA * sp.Matrix([0, -d / 2, 0])

    def omega_body(R):           # body-frame angular velocity from R^T R_dot
        return unskew(sp.simplify(R.T * C.ddt(R)))

    wB, wL, wR = omega_body(RB), omega_body(RWL), omega_body(RWR)
    IB = sp.diag(I1, Jp, I3)
    IW = sp.diag(Jd / 2, Jw / 2, Jd / 2)
    vG, vL, vR = C.ddt(G), C.ddt(CL), C.ddt(CR)
    T = (Mp * vG.dot(vG) + Mw / 2 * (vL.dot(vL) + vR.dot(vR))
         + (wB.T * IB * wB)[0] + (wL.T * IW * wL)[0] + (wR.T * IW * wR)[0]) / 2
    V = Mp * g * G[2] + Mw * g * r
    L = T - V

    # motor power tau . (omega_wheel - omega_body) about the axle (world components)
    axle = RA * sp.Matrix([0, 1, 0])
    wBN, wLN, wRN = RB * wB, RWL * wL, RWR * wR
    power = tauL * axle.dot(wLN - wBN) + tauR * axle.dot(wRN - wBN)
    Q = sp.Matrix([sp.diff(power, a) for a in C.qd])

    # constraints: velocity of each wheel's material contact point, heading / lateral components
    ef, el = RA * sp.Matrix([1, 0, 0]), RA * sp.Matrix([0, 1, 0])
    vKL = vL + wLN.cross(sp.Matrix([0, 0, -r]))
    vKR = vR + wRN.cross(sp.Matrix([0, 0, -r]))
    cons = [vKL.dot(ef), vKR.dot(ef), vKL.dot(el)]
    assert is_zero(vKR.dot(el) - vKL.dot(el))
    Acon = sp.Matrix([[sp.simplify(sp.diff(c, a)) for a in C.qd] for c in cons])

    # null space: q_dot = S u, u = (v, theta_dot, psi_dot), from A q_dot = 0 plus the definitions
    defs = sp.Matrix([[sp.cos(psi), sp.sin(psi), 0, 0, 0, 0],
                      [0, 0, 0, 1, 0, 0],
                      [0, 0, 1, 0, 0, 0]])
    S = sp.simplify(sp.Matrix.vstack(Acon, defs).inv() * sp.Matrix.vstack(sp.zeros(3, 3),
                                                                          sp.eye(3)))
    assert mat_is_zero(Acon * S)
    u = sp.Matrix(SPEEDS)
    ud = sp.Matrix(ACC)
    on_qd = dict(zip(C.qd, S * u))
    qdd_on = (C.ddt(S * u) + S * ud).subs(on_qd)  # ddt(S u) with u constant, then add S u'
    # C.ddt differentiates only through q, qd: S u depends on q only, so ddt gives dS/dt u
    on_qdd = dict(zip(C.qdd, qdd_on))

    E = sp.Matrix([C.ddt(sp.diff(L, a)) - sp.diff(L, b) for a, b in zip(C.qd, C.q)]) - Q
    E_on = E.subs(on_qdd).subs(on_qd)
    proj = (S.T * E_on).applyfunc(lambda e: sp.simplify(sp.expand_trig(e)))
    M, F = eom_from_residuals(list(proj))
    assert not (M.free_symbols | F.free_symbols) & {X, Y, psi, phL, phR}

    T_red = sp.simplify(T.subs(on_qd))
    assert not T_red.free_symbols & {X, Y, psi, phL, phR}
    power_red = sp.simplify(power.subs(on_qd))

    return dict(M=M, F=F, T_red=T_red, power_red=power_red, S=S, A=Acon, E_on=E_on, coords=C)


# ---------------------------------------------------------------------------------------------
# Lagrange's equations of the reduced kinetic energy (the shortcut)
# ---------------------------------------------------------------------------------------------
def reduced_lagrangian(T_red, power_red):
    # treat x and psi as ordinary coordinates with rates v and psi_dot
    x, psi = sp.symbols("x_red psi_red")
    qs, qds, qdds = (x, th, psi), SPEEDS, ACC
    Lr = T_red - Mp * g * l * sp.cos(th)

    def ddt(e):
        return sum((sp.diff(e, a) * b for a, b in zip(qs + qds, qds + qdds)), sp.S(0))

    res = [ddt(sp.diff(Lr, qd)) - sp.diff(Lr, q) - sp.diff(power_red, qd)
           for q, qd in zip(qs, qds)]
    return eom_from_residuals(res)


# ---------------------------------------------------------------------------------------------
# Normal forces: Newton-Euler on the whole vehicle
# ---------------------------------------------------------------------------------------------
def newton_euler_contact_forces(S):
    """Contact forces from the balance of momentum and of angular momentum about the ground point
    Q under the axle midpoint, as functions of (state, accelerations): no equation of motion is
    used.  Unknowns N_L, N_R, F_xL, F_xR (along the heading) and F_y (sum of both lateral forces;
    the split is statically indeterminate and does not enter: lateral forces act on the line
    through both contact points)."""
    C = Coords(["X", "Y", "psi", "theta", "phL", "phR"])
    X, Y, psi, theta, phL, phR = C.q
    RA = Rz(psi)
    RB = RA * Ry(theta)
    RW = {"L": RA * Ry(phL), "R": RA * Ry(phR)}
    P = sp.Matrix([X, Y, r])
    Qp = sp.Matrix([X, Y, 0])
    ez = sp.Matrix([0, 0, 1])
    ef, el = RA * sp.Matrix([1, 0, 0]), RA * sp.Matrix([0, 1, 0])
    # the same null-space map (q_dot = S u) as in (b), rebuilt on this method's own symbols
    S = S.subs(dict(zip(sp.symbols("X Y psi theta phL phR", real=True), C.q)))
    u, ud = sp.Matrix(SPEEDS), sp.Matrix(ACC)
    on_qd = dict(zip(C.qd, S * u))
    on_qdd = dict(zip(C.qdd, (C.ddt(S * u) + S * ud).subs(on_qd)))

    def on(e):
        return e.subs(on_qdd).subs(on_qd)

    def omega_world(R):
        return R * unskew(sp.simplify(R.T * C.ddt(R)))

    bodies = []   # (mass, centre, world inertia tensor about centre, world angular velocity)
    bodies.append((Mp, P + RB * sp.Matrix([0, 0, l]), RB * sp.diag(I1, Jp, I3) * RB.T,
                   omega_world(RB)))
    for side, y in (("L", d / 2), ("R", -d / 2)):
        bodies.append((Mw / 2, P + RA * sp.Matrix([0, y, 0]),
                       RW[side] * sp.diag(Jd / 2, Jw / 2, Jd / 2) * RW[side].T,
                       omega_world(RW[side])))
    grav = sp.Matrix([0, 0, -g])
    lhs_F = sp.zeros(3, 1)     # sum m a - sum m g
    lhs_M = sp.zeros(3, 1)     # about Q: sum (c - Q) x m (a - g) + dH/dt
    for m, c, Iw, w in bodies:
        a = on(C.ddt(C.ddt(c)))
        H = Iw * w
        Hdot = on(C.ddt(H))
        lhs_F += m * (a - grav)
        lhs_M += (c - Qp).cross(m * (a - grav)) + Hdot
    NL, NR, FxL, FxR, Fy = sp.symbols("N_L N_R F_xL F_xR F_y")
    KL, KR = Qp + el * d / 2, Qp - el * d / 2
    fL = NL * ez + FxL * ef + Fy * el
    fR = NR * ez + FxR * ef
    rhs_F = fL + fR
    rhs_M = (KL - Qp).cross(fL) + (KR - Qp).cross(fR)
    # components in the heading frame: forward, lateral, vertical
    eqs = []
    for vec_l, vec_r in ((lhs_F, rhs_F), (lhs_M, rhs_M)):
        for e in (ef, el, ez):
            eqs.append(sp.simplify(sp.expand_trig((vec_l - vec_r).dot(e))))
    # eqs: [F_f, F_l, F_z, M_f (roll), M_l (pitch), M_z (yaw)]; pitch holds no unknown
    unknowns = [NL, NR, FxL, FxR, Fy]
    assert not any(eqs[4].has(s) for s in unknowns)
    sol = sp.solve([eqs[i] for i in (0, 1, 2, 3, 5)], unknowns, dict=True)[0]
    out = {k: sp.simplify(val.subs(theta, th)) for k, val in sol.items()}
    pitch_residual = eqs[4].subs(theta, th)
    assert not any(e.free_symbols & {X, Y, psi, phL, phR} for e in out.values())
    return out, (NL, NR, FxL, FxR, Fy), pitch_residual


# ---------------------------------------------------------------------------------------------
# Extended Lagrangian: axle height z and roll angle free, held by the two contact constraints.
# Its multipliers of the vertical constraints are the normal forces (checked numerically).
# ---------------------------------------------------------------------------------------------
def extended_lagrangian():
    C = Coords(["X", "Y", "z", "psi", "chi", "theta", "phL", "phR"])
    X, Y, z, psi, chi, theta, phL, phR = C.q
    RA = Rz(psi)
    RK = RA * Rx(chi)            # rolled axle frame (roll chi about the heading axis through P)
    RB = RK * Ry(theta)
    RWL, RWR = RK * Ry(phL), RK * Ry(phR)
    P = sp.Matrix([X, Y, z])
    G = P + RB * sp.Matrix([0, 0, l])
    CL = P + RK * sp.Matrix([0, d / 2, 0])
    CR = P + RK * sp.Matrix([0, -d / 2, 0])

    def w_body(R):
        return unskew(sp.simplify(R.T * C.ddt(R)))

    wB, wL, wR = w_body(RB), w_body(RWL), w_body(RWR)
    IB, IW = sp.diag(I1, Jp, I3), sp.diag(Jd / 2, Jw / 2, Jd / 2)
    vG, vL, vR = C.ddt(G), C.ddt(CL), C.ddt(CR)
    T = (Mp * vG.dot(vG) + Mw / 2 * (vL.dot(vL) + vR.dot(vR))
         + (wB.T * IB * wB)[0] + (wL.T * IW * wL)[0] + (wR.T * IW * wR)[0]) / 2
    V = Mp * g * G[2] + Mw / 2 * g * (CL[2] + CR[2])
    L = T - V
    axle = RK * sp.Matrix([0, 1, 0])
    wBN, wLN, wRN = RB * wB, RWL * wL, RWR * wR
    power = tauL * axle.dot(wLN - wBN) + tauR * axle.dot(wRN - wBN)
    Q = sp.Matrix([sp.diff(power, a) for a in C.qd])
    E = sp.Matrix([C.ddt(sp.diff(L, a)) - sp.diff(L, b) for a, b in zip(C.qd, C.q)]) - Q
    # lowest point of each tilted wheel: centre - r * (wheel-plane unit vector closest to -Z),
    # which is -r RK e_z; velocity of the wheel's material point there
    ef, el, ez = RA * sp.Matrix([1, 0, 0]), RA * sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1])
    off = RK * sp.Matrix([0, 0, -r])
    vKL = vL + wLN.cross(off)
    vKR = vR + wRN.cross(off)
    cons = [vKL.dot(ez), vKR.dot(ez), vKL.dot(ef), vKR.dot(ef), vKL.dot(el)]
    Acon = sp.Matrix([[sp.diff(c, a) for a in C.qd] for c in cons])
    return C, E, Acon


@functools.lru_cache(maxsize=None)
def derive_all():
    """All symbolic results (cached; reference.py calls this)."""
    Ma, Fa, dep = kane()
    lag = lagrange_multipliers()
    Mr, Fr = reduced_lagrangian(lag["T_red"], lag["power_red"])
    ne, ne_syms, pitch_res = newton_euler_contact_forces(lag["S"])
    return dict(Ma=Ma, Fa=Fa, dep=dep, lag=lag, Mr=Mr, Fr=Fr, ne=ne, ne_syms=ne_syms,
                pitch_res=pitch_res)


# Hand-factored display forms (checked equal to the derived ones in main())
J_psi = I3 * sp.cos(th)**2 + (I1 + Mp * l**2) * sp.sin(th)**2 + Jd + (Mw + Jw / r**2) * d**2 / 4
K_gyro = I1 + Mp * l**2 - I3
M_DISPLAY = sp.Matrix([[pi1, pi2 * sp.cos(th), 0], [pi2 * sp.cos(th), pi3, 0], [0, 0, J_psi]])
F_DISPLAY = sp.Matrix([
    (tauL + tauR) / r + pi2 * sp.sin(th) * (thd**2 + psid**2),
    -(tauL + tauR) + pi4 * sp.sin(th) + K_gyro * sp.sin(th) * sp.cos(th) * psid**2,
    d / (2 * r) * (tauR - tauL) - 2 * K_gyro * sp.sin(th) * sp.cos(th) * thd * psid
    - pi2 * sp.sin(th) * v * psid,
])
N_SUM = (Mp + Mw) * g - Mp * l * (sp.sin(th) * thdd + sp.cos(th) * thd**2)
A_LAT = l * sp.sin(th) * psidd + 2 * l * sp.cos(th) * thd * psid + v * psid  # COM lateral acc.
ROLL = (-Mp * (r + l * sp.cos(th)) * A_LAT
        + (I3 - I1) * (sp.sin(th) * sp.cos(th) * psidd + sp.cos(2 * th) * thd * psid)
        - Jp * thd * psid
        - (Mw * r + Jw / r) * v * psid)
N_LEFT_DISPLAY = N_SUM / 2 + ROLL / d
N_RIGHT_DISPLAY = N_SUM / 2 - ROLL / d


def energy_expr(T_red):
    return T_red + Mp * g * l * sp.cos(th)


# ---------------------------------------------------------------------------------------------
def numeric_checks(res, n_points=4, seed=7):
    """30-digit checks at random points: Newton-Euler forces vs the multipliers of (b) and of
    the extended Lagrangian (z, roll free); the latter's equations are consistent only with the
    derived accelerations (a 3rd derivation of the EOM)."""
    mpmath.mp.dps = 30
    rng = random.Random(seed)
    lag = res["lag"]
    acc_sol = res["Ma"].LUsolve(res["Fa"])
    C, E, Acon = extended_lagrangian()
    NL, NR, FxL, FxR, Fy = res["ne_syms"]
    worst = {"N_ext": 0, "Fx_lag": 0, "Fy_lag": 0, "ext_residual": 0, "b_residual": 0, "pitch": 0}
    for _ in range(n_points):
        pv = {p: sp.Float(rng.uniform(0.05, 2.0), 30) for p in PARAMS}
        sv = {th: sp.Float(rng.uniform(-1.2, 1.2), 30), v: sp.Float(rng.uniform(-2, 2), 30),
              thd: sp.Float(rng.uniform(-2, 2), 30), psid: sp.Float(rng.uniform(-3, 3), 30),
              tauL: sp.Float(rng.uniform(-1, 1), 30), tauR: sp.Float(rng.uniform(-1, 1), 30)}
        psi0 = sp.Float(rng.uniform(-3, 3), 30)
        base = {**pv, **sv}
        acc = {a: sp.N(e.subs(base), 30) for a, e in zip(ACC, acc_sol)}
        full = {**base, **acc}
        ne = {k: sp.N(val.subs(full), 30) for k, val in res["ne"].items()}
        # multipliers of (b): lambda = [F_xL, F_xR, F_y]
        qb = lag["coords"]
        x0, y0, phl0, phr0 = (sp.Rational(n, 10) for n in (3, -2, 1, 7))  # floats: 15 digits
        lam_sub = {**full, qb.q[2]: psi0, qb.q[0]: x0, qb.q[1]: y0, qb.q[4]: phl0, qb.q[5]: phr0}
        Ab = mpmath.matrix([[sp.N(e.subs(lam_sub), 30) for e in row] for row in lag["A"].tolist()])
        Eb = mpmath.matrix([sp.N(e.subs(lam_sub), 30) for e in lag["E_on"]])
        lam = mpmath.lu_solve(Ab * Ab.T, Ab * Eb)
        worst["b_residual"] = max(worst["b_residual"], mpmath.norm(Ab.T * lam - Eb))
        worst["Fx_lag"] = max(worst["Fx_lag"], abs(lam[0] - ne[FxL]), abs(lam[1] - ne[FxR]))
        worst["Fy_lag"] = max(worst["Fy_lag"], abs(lam[2] - ne[Fy]))
        worst["pitch"] = max(worst["pitch"], abs(sp.N(res["pitch_res"].subs(full), 30)))
        # extended Lagrangian at chi = 0, z = r, on-shell rates/accelerations
        X, Y, z, psi, chi, theta, phL, phR = C.q
        cs, sn = sp.cos(psi0), sp.sin(psi0)
        qd_on = [v * cs, v * sn, 0, psid, 0, thd, (v - d * psid / 2) / r, (v + d * psid / 2) / r]
        qdd_on = [xdd * cs - v * psid * sn, xdd * sn + v * psid * cs, 0, psidd, 0, thdd,
                  (xdd - d * psidd / 2) / r, (xdd + d * psidd / 2) / r]
        sub = {X: x0, Y: y0, z: r, psi: psi0, chi: 0, theta: th, phL: phl0, phR: phr0}
        sub.update(dict(zip(C.qd, qd_on)))
        sub.update(dict(zip(C.qdd, qdd_on)))
        En = sp.Matrix([sp.N(e.subs(sub).subs(full), 30) for e in E])
        An = sp.Matrix([[sp.N(e.subs(sub).subs(full), 30) for e in row]
                        for row in Acon.tolist()])
        Am = mpmath.matrix(An.tolist())
        Em = mpmath.matrix(En.tolist())
        lam_ext = mpmath.lu_solve(Am * Am.T, Am * Em)     # least squares on A^T lam = E
        resid = mpmath.norm(Am.T * lam_ext - Em)
        worst["ext_residual"] = max(worst["ext_residual"], resid)
        worst["N_ext"] = max(worst["N_ext"], abs(lam_ext[0] - ne[NL]), abs(lam_ext[1] - ne[NR]))
    return {k: float(val) for k, val in worst.items()}


def fmt(e):
    return sp.sstr(e)


def main():
    t0 = time.time()
    res = derive_all()
    t_sym = time.time() - t0
    Ma, Fa, lag = res["Ma"], res["Fa"], res["lag"]
    Mb, Fb = lag["M"], lag["F"]
    out = []

    def say(s=""):
        print(s)
        out.append(s)

    say("Turning two-wheeled inverted pendulum: equations of motion (tools/turning/derive.py)")
    say("State order [X, Y, psi, x, theta, x_dot, theta_dot, psi_dot];  M(theta) a = F,")
    say("a = [x_ddot, theta_ddot, psi_ddot].  Parameters: M_w J_w (both wheels), M_p J_p l, r, g,")
    say("d (track), I_1 (body roll), I_3 (body yaw), J_d (both wheels, diametral).")
    say()
    say("rolling constraints (Kane, dependent speeds): " + fmt(res["dep"]))
    say()
    ok_ab = mat_is_zero(Ma - Mb) and mat_is_zero(Fa - Fb)
    say(f"(a) Kane  vs  (b) Lagrange + multipliers:  M_a - M_b == 0 and F_a - F_b == 0 -> {ok_ab}")
    ok_disp = mat_is_zero(Ma - M_DISPLAY) and mat_is_zero(Fa - F_DISPLAY)
    say(f"derived  vs  hand-factored display form below:                       -> {ok_disp}")
    say()
    say("Mass matrix M(theta):")
    for i in range(3):
        say(f"  M[{i}] = [" + ",  ".join(fmt(M_DISPLAY[i, j]) for j in range(3)) + "]")
    say("  with J_psi(theta) = " + fmt(J_psi))
    say("Right-hand side F:")
    for i, name in enumerate(("x", "theta", "psi")):
        say(f"  F_{name} = " + fmt(F_DISPLAY[i]))
    Bmat = sp.Matrix([[sp.diff(f, tt) for tt in (tauL, tauR)] for f in F_DISPLAY])
    say("Input map dF/d[tau_L, tau_R] = " + fmt(Bmat))
    say("  i.e. sum channel tau_L + tau_R -> [1/r, -1, 0];  difference tau_R - tau_L -> "
        "[0, 0, d/(2 r)]")
    say()
    say("LaTeX:")
    say("  M = " + sp.latex(M_DISPLAY))
    say("  F = " + sp.latex(F_DISPLAY))
    say("  J_\\psi = " + sp.latex(J_psi))
    say()

    # reduced Lagrangian
    Mr, Fr = res["Mr"], res["Fr"]
    T_red = lag["T_red"]
    say("Reduced kinetic energy T(theta, x_dot, theta_dot, psi_dot) = " + fmt(sp.factor_terms(
        sp.expand(T_red))))
    ok_T = is_zero(T_red - (pi1 * v**2 / 2 + pi2 * sp.cos(th) * v * thd + pi3 * thd**2 / 2
                            + J_psi * psid**2 / 2))
    say(f"  == pi1 x_dot^2/2 + pi2 cos(theta) x_dot theta_dot + pi3 theta_dot^2/2"
        f" + J_psi psi_dot^2/2 -> {ok_T}")
    say(f"Lagrange on T_red: mass matrix equal to M -> {mat_is_zero(Mr - Ma)}")
    dF = (Fa - Fr).applyfunc(sp.simplify)
    say("  F_correct - F_reduced = " + fmt(list(dF)))
    work = sp.simplify((sp.Matrix([[v, thd, psid]]) * dF)[0])
    say("  power of the difference [x_dot, theta_dot, psi_dot] . dF = " + fmt(work)
        + "  (no work: both models conserve energy)")
    say()

    # energy
    Eexpr = energy_expr(T_red)
    acc_a = Ma.LUsolve(Fa)
    acc_r = Mr.LUsolve(Fr)

    def Edot(acc):
        return sum((sp.diff(Eexpr, s) * sd for s, sd in
                    zip((th, v, thd, psid), (thd, acc[0], acc[1], acc[2]))), sp.S(0))
    motor_power = sp.simplify(lag["power_red"])
    say("Energy E = T_red + M_p g l cos(theta);  motor power = " + fmt(motor_power))
    say(f"  dE/dt - motor power == 0 along the correct EOM  -> {is_zero(Edot(acc_a) - motor_power)}")
    say(f"  dE/dt - motor power == 0 along the reduced EOM  -> {is_zero(Edot(acc_r) - motor_power)}")
    say()

    # planar reduction
    tau = sp.Symbol("tau")
    red = {tauL: tau / 2, tauR: tau / 2, psid: 0}
    planar_M = sp.Matrix([[pi1, pi2 * sp.cos(th)], [pi2 * sp.cos(th), pi3]])
    planar_F = sp.Matrix([tau / r + pi2 * sp.sin(th) * thd**2, -tau + pi4 * sp.sin(th)])
    ok_planar = (mat_is_zero(Ma[:2, :2] - planar_M) and mat_is_zero(Ma[:2, 2])
                 and mat_is_zero(Fa[:2, 0].subs(red) - planar_F) and is_zero(Fa[2].subs(red)))
    say(f"planar reduction (tau_L = tau_R = tau/2, psi_dot = 0) gives eqs 4.3/4.4 and psi_ddot = 0"
        f" -> {ok_planar}")
    say("turning sign: dF_psi/d(tau_R - tau_L) = d/(2 r) > 0 (tau_R > tau_L turns CCW)")
    say()

    # normal forces
    ne = res["ne"]
    NL, NR, FxL, FxR, Fy = res["ne_syms"]
    ok_N = is_zero(ne[NL] - N_LEFT_DISPLAY) and is_zero(ne[NR] - N_RIGHT_DISPLAY)
    say(f"Normal forces (Newton-Euler, whole vehicle, moments about the ground point under the"
        f" axle midpoint) == display form -> {ok_N}")
    say("  N_L + N_R = " + fmt(N_SUM))
    say("  N_L - N_R = (2/d) * ROLL,  ROLL = " + fmt(ROLL))
    say("  N_L = " + fmt(N_LEFT_DISPLAY))
    say("  N_R = " + fmt(N_RIGHT_DISPLAY))
    say("  LaTeX: N_{L,R} = " + sp.latex(N_SUM / 2) + r" \pm \frac{1}{d}\left(" + sp.latex(ROLL)
        + r"\right)")
    say("  traction (heading) forces F_xL + F_xR = " + fmt(sp.factor_terms(sp.simplify(
        ne[FxL] + ne[FxR]))))
    say("  lateral force (sum of both wheels) F_y = " + fmt(sp.factor_terms(ne[Fy])))
    say()
    t1 = time.time()
    chk = numeric_checks(res)
    t_num = time.time() - t1
    say("30-digit checks at 4 random points (parameters, state, torques, heading):")
    say(f"  |N(Newton-Euler) - multipliers of the extended Lagrangian (z, roll free)| <= "
        f"{chk['N_ext']:.1e}")
    say(f"  residual of the extended Lagrangian with the derived accelerations       <= "
        f"{chk['ext_residual']:.1e}")
    say(f"  residual of (b), A^T lambda = E, derived accelerations <= {chk['b_residual']:.1e}")
    say(f"  |F_x(Newton-Euler) - multipliers of (b)|                                  <= "
        f"{chk['Fx_lag']:.1e}")
    say(f"  |F_y(Newton-Euler) - multiplier of (b)|                                   <= "
        f"{chk['Fy_lag']:.1e}")
    say(f"  whole-vehicle pitch-moment balance with the derived accelerations          <= "
        f"{chk['pitch']:.1e}")
    say()
    say(f"time: symbolic derivations {t_sym:.1f} s, numeric checks {t_num:.1f} s")
    all_ok = (ok_ab and ok_disp and ok_T and ok_planar and ok_N
              and max(chk.values()) < 1e-20 and mat_is_zero(Mr - Ma))
    with open(os.path.join(HERE, "equations.txt"), "w") as fh:
        fh.write("\n".join(out[:-1]) + "\n")
    print("wrote tools/turning/equations.txt")
    if not all_ok:
        print("A CHECK FAILED")
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
