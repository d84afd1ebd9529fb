#!/usr/bin/env python3
"""Reference values of the paper's Table-1 fuzzy system (docs/CONVENTIONS.md, "Fuzzy balance
controller") computed with scikit-fuzzy, for crates/twip-core/tests/fuzzy_skfuzzy.rs.

Pinned versions (the CSV in the repo was produced with exactly these):

    python 3.11, scikit-fuzzy==0.5.0, numpy==2.4.6, scipy==1.17.1, networkx==3.6.1,
    packaging==26.4 (skfuzzy 0.5.0 imports `packaging` without declaring it)

Setup and run from the repository root:

    python3 -m venv /tmp/skfuzzy-venv
    /tmp/skfuzzy-venv/bin/pip install scikit-fuzzy==0.5.0 numpy==2.4.6 scipy==1.17.1 \
        networkx==3.6.1 packaging==26.4
    /tmp/skfuzzy-venv/bin/python tools/reference/fuzzy_skfuzzy.py

Writes crates/twip-core/tests/data/fuzzy_skfuzzy.csv with columns e_n,de_n,centroid,bisector,mom.

What skfuzzy computes (read from skfuzzy 0.5.0, skfuzzy/defuzzify/defuzz.py), with the output
universe sampled on UNIVERSE_POINTS points of [-1, 1] and the aggregate evaluated on them:

* centroid: the exact centroid of the piecewise-LINEAR INTERPOLANT of the samples (trapezoid
  pieces). It differs from the exact centroid only in the sample intervals that contain a kink
  of the aggregate (clip corners, edge intersections): O(dy^2) each, dy = 1e-4 here.
* bisector: cumulative trapezoid areas, the first sample interval whose cumulative area reaches
  half, then the root of the linear/quadratic area inside that interval: error O(dy) at worst
  (the interpolant differs from the true aggregate near kinks). Where the half-area point is a
  whole gap (aggregate 0 on an interval) skfuzzy returns the gap's left end, twip the midpoint;
  with Table 1 the fired output sets are always contiguous, so no gap occurs on this grid.
  (skfuzzy 0.5.0 also leaves accum_area at 0 for zero-area segments, which would corrupt its
  sub-area if the half-area segment followed one; that cannot happen for these aggregates.)
* mom: np.mean(x[mfx == mfx.max()]), the mean of the SAMPLE POINTS at exactly the maximum. On a
  plateau this is the Lebesgue mean of the plateau to within one sample step (plateau ends
  off the sample grid are rounded inward); at clip height 1 the maximum is a single point (a set's centre), which is
  a sample here, so both definitions give that centre. The definitions part only where two
  clip heights tie in exact arithmetic but not in floating point (then skfuzzy drops one
  plateau); on this grid no two different output sets tie at the maximum except where the
  ties are exact binary fractions (inputs at +-0.25, +-0.75), which both codes compute exactly.

The cross-check at the end runs the same system through skfuzzy's high-level control API
(ControlSystem/ControlSystemSimulation), which inserts the clip corners into the universe, and
prints its largest difference from the low-level values written to the CSV (last run:
centroid 3.3e-9, bisector 1.9e-9, mom 1.0e-4, i.e. one sample step). On the 21 x 21 grid all clip
corners fall on samples, so skfuzzy is exact there to rounding; the off-grid EXTRA points are
where its sampling shows.
"""

import csv
import os
import sys

import numpy as np
import skfuzzy as fuzz
from skfuzzy import control as ctrl

UNIVERSE_POINTS = 20001
GRID = 21  # 21 x 21 over [-1, 1]^2, step 0.1
NAMES = ["NB", "NS", "Z", "PS", "PB"]
CENTRES = [-1.0, -0.5, 0.0, 0.5, 1.0]
TABLE1 = [
    ["NB", "NB", "NS", "NS", "Z"],
    ["NB", "NS", "NS", "Z", "PS"],
    ["NS", "NS", "Z", "PS", "PS"],
    ["NS", "Z", "PS", "PS", "PB"],
    ["Z", "PS", "PS", "PB", "PB"],
]
# Extra points: the hand-derived values of fuzzy_surface.rs, the exact-tie points, and
# off-grid points whose clip corners fall between universe samples (where sampling shows).
EXTRA = [
    (0.25, 0.0), (0.25, -0.25), (0.75, 0.3), (-0.6, 0.2), (-0.75, 0.25), (0.75, -0.75),
    (0.123456, -0.377777), (0.6180339887, 0.3141592654), (-0.2718281828, 0.8414709848),
    (-0.9012345, -0.0555555), (0.0333333, 0.0777777), (0.4444444, -0.5432109),
]

OUT = os.path.join(
    os.path.dirname(os.path.abspath(__file__)),
    "..", "..", "crates", "twip-core", "tests", "data", "fuzzy_skfuzzy.csv",
)


def abc(c):
    """Triangle [a, b, c] of the set centred at c, half-width 0.5 (ends are shoulders)."""
    return [max(c - 0.5, -1.0), c, min(c + 0.5, 1.0)]


def main():
    x = np.linspace(-1.0, 1.0, UNIVERSE_POINTS)
    mfs = {n: fuzz.trimf(x, abc(c)) for n, c in zip(NAMES, CENTRES)}

    def evaluate(e, de):
        mu_e = {n: fuzz.interp_membership(x, mfs[n], e) for n in NAMES}
        mu_d = {n: fuzz.interp_membership(x, mfs[n], de) for n in NAMES}
        agg = np.zeros_like(x)
        for i, ne in enumerate(NAMES):
            for j, nd in enumerate(NAMES):
                w = np.fmin(mu_e[ne], mu_d[nd])  # AND = min
                if w > 0:
                    clipped = np.fmin(w, mfs[TABLE1[i][j]])  # implication = min
                    agg = np.fmax(agg, clipped)  # aggregation = max
        return (
            fuzz.defuzz(x, agg, "centroid"),
            fuzz.defuzz(x, agg, "bisector"),
            fuzz.defuzz(x, agg, "mom"),
        )

    pts = [(-1.0 + 0.1 * i, -1.0 + 0.1 * j) for i in range(GRID) for j in range(GRID)]
    pts = [(round(e, 10), round(de, 10)) for e, de in pts] + EXTRA
    rows = [(e, de) + evaluate(e, de) for e, de in pts]

    os.makedirs(os.path.dirname(OUT), exist_ok=True)
    with open(OUT, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["e_n", "de_n", "centroid", "bisector", "mom"])
        for r in rows:
            w.writerow([repr(float(v)) for v in r])
    print(f"wrote {len(rows)} rows to {os.path.normpath(OUT)}")

    # Cross-check with skfuzzy's control API on the same universe.
    outs = {}
    for method in ("centroid", "bisector", "mom"):
        # Fresh variables per system: skfuzzy links rules to the variables' graph nodes.
        e_v = ctrl.Antecedent(x, "e")
        d_v = ctrl.Antecedent(x, "de")
        u_v = ctrl.Consequent(x, "u", defuzzify_method=method)
        for var in (e_v, d_v, u_v):
            for n, c in zip(NAMES, CENTRES):
                var[n] = fuzz.trimf(x, abc(c))
        rules = [
            ctrl.Rule(e_v[ne] & d_v[nd], u_v[TABLE1[i][j]])
            for i, ne in enumerate(NAMES)
            for j, nd in enumerate(NAMES)
        ]
        outs[method] = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules))
    worst = {m: 0.0 for m in outs}
    for r in rows:
        for k, m in enumerate(("centroid", "bisector", "mom")):
            sim = outs[m]
            sim.input["e"] = r[0]
            sim.input["de"] = r[1]
            sim.compute()
            worst[m] = max(worst[m], abs(sim.output["u"] - r[2 + k]))
    print("control API vs low-level API, max abs diff:", worst)


if __name__ == "__main__":
    sys.exit(main())
