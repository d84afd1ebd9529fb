#!/usr/bin/env python3
"""Closed-loop poles of the paper's law applied literally (least-squares projection) on the real,
underactuated robot: linearizes x' = f(x, tau(x)) at the upright (hold reference at 0) by central
differences and prints the eigenvalues. Independent of twip's code (numpy only).

Run: python3 tools/analysis/literal_law_poles.py
"""
import numpy as np

mw, jw, mp, jp, l, r, g = 0.076, 3.42e-5, 0.6, 1.34e-2, 0.15, 0.03, 9.81
p1, p2, p3, p4 = mw + mp + jw / r**2, mp * l, jp + mp * l**2, mp * g * l
pi0 = np.array([p1, p2, p3, p4])


def tau_literal(s, lam, k, rho=0.3, eps=0.5):
    x, th, xd, thd = s
    qt, qtd = np.array([x, th]), np.array([xd, thd])
    qdr = -lam * qt
    qddr = -lam * qtd
    sig = qtd + lam * qt
    c, sn = np.cos(th), np.sin(th)
    Y = np.array([[qddr[0], c * qddr[1] - sn * thd * qdr[1], 0, 0], [0, c * qddr[0], qddr[1], -sn]])
    w = Y.T @ sig
    nw = np.linalg.norm(w)
    u = -rho * w / nw if nw > eps else -rho * w / eps
    tv = Y @ (pi0 + u) - k * sig
    b = np.array([1 / r, -1.0])
    return b @ tv / (b @ b)


def f(s, lam, k):
    x, th, xd, thd = s
    tau = tau_literal(s, lam, k)
    M = np.array([[p1, p2 * np.cos(th)], [p2 * np.cos(th), p3]])
    rhs = np.array([tau / r + p2 * np.sin(th) * thd**2, -tau + p4 * np.sin(th)])
    a = np.linalg.solve(M, rhs)
    return np.array([xd, thd, a[0], a[1]])


for gain in (20.0, 50.0):
    h = 1e-7
    J = np.zeros((4, 4))
    for j in range(4):
        e = np.zeros(4)
        e[j] = h
        J[:, j] = (f(e, gain, gain) - f(-e, gain, gain)) / (2 * h)
    ev = np.linalg.eigvals(J)
    print(f"Lambda = K = {gain:g}: closed-loop eigenvalues", np.round(np.sort_complex(ev), 4))
