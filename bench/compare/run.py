#!/usr/bin/env python3
"""Times the same work in twip and in established packages, after checking that it is the same.

    python3 bench/compare/run.py            # full run (about 2 minutes on 2 cores)
    python3 bench/compare/run.py --quick    # fewer repeats (about 30 s)

(a) One 25-rule Mamdani evaluation of the paper's Table 1 on normalized inputs (max-min inference,
    centroid): twip's exact centroid (`crates/twip-core/examples/bench_fuzzy.rs`) against
    scikit-fuzzy (its ControlSystemSimulation and its low-level API), pyfuzzylite, and fuzzylite's
    C++ library when Debian's `libfuzzylite-dev` is installed. Those integrate the output set
    numerically, so each runs at its default resolution (101 points) and at a resolution fine
    enough to agree with twip to 1e-6; only the rows that agree are equal work.
(b) A 10 s closed loop at 1 kHz of the paper's robot under the LQR state feedback that twip designs
    for `kind = "lqr"` (`crates/twip-sim/examples/bench_closed_loop.rs` prints the model constants
    and the gain, so every package integrates exactly that ODE): python-control's
    `input_output_response`, SciPy's `solve_ivp` and a plain-Python RK4 against twip's RK4 (the
    same ODE, feedback at every stage) and twip's sampled-data simulator (`run_scenario`, torque
    held over each 1 ms step). States every 0.1 s are compared before anything is timed.

The script creates its own virtual environment (bench/compare/.venv, pinned versions from
requirements.txt) on first use and re-runs itself inside it. Timings are medians over repeats,
ratios are relative to twip (= 1). Not part of .ci/run.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import platform
import shutil
import subprocess
import sys
import time
import venv
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
VENV = HERE / ".venv"
WORK = HERE / ".work"
REQUIREMENTS = HERE / "requirements.txt"

# Tolerances of the agreement checks.
FUZZY_TOL = 1e-6  # |u_n - u_n(twip)|, normalized output in [-1, 1]
ODE_TOL = 1e-6  # max |state - state(twip RK4)| every 0.1 s, same ODE
FINAL_TOL = 1e-3  # |final state - final state(twip)|
ZOH_TOL = 1e-2  # sampled-data loop vs the continuous-feedback ODE (a different system, by 1 ms ZOH)

TABLE1 = [[0, 0, 1, 1, 2], [0, 1, 1, 2, 3], [1, 1, 2, 3, 3], [1, 2, 3, 3, 4], [2, 3, 3, 4, 4]]
NAMES = ["NB", "NS", "Z", "PS", "PB"]
CENTRES = [-1.0, -0.5, 0.0, 0.5, 1.0]


# ----------------------------------------------------------------------------------------------
# Environment


def venv_python() -> Path:
    return VENV / ("Scripts/python.exe" if os.name == "nt" else "bin/python")


def ensure_venv() -> None:
    """Creates .venv with the pinned packages if needed, then re-runs this script inside it."""
    if Path(sys.prefix).resolve() == VENV.resolve():
        return
    stamp = VENV / ".requirements.sha256"
    want = hashlib.sha256(REQUIREMENTS.read_bytes()).hexdigest()
    if not venv_python().exists():
        print(f"== creating {VENV.relative_to(ROOT)}", flush=True)
        venv.create(VENV, with_pip=True)
    if not stamp.exists() or stamp.read_text().strip() != want:
        print("== installing pinned packages (requirements.txt)", flush=True)
        subprocess.run(
            [str(venv_python()), "-m", "pip", "install", "--quiet", "--disable-pip-version-check", "-r", str(REQUIREMENTS)],
            check=True,
        )
        stamp.write_text(want + "\n")
    os.execv(str(venv_python()), [str(venv_python()), str(Path(__file__).resolve()), *sys.argv[1:]])


def sh(cmd: list[str], **kw) -> str:
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout


def machine() -> dict:
    info = {"date": time.strftime("%Y-%m-%d %H:%M %Z"), "nproc": os.cpu_count(), "python": platform.python_version()}
    try:
        for line in sh(["lscpu"]).splitlines():
            if line.startswith("Model name:"):
                info["cpu"] = line.split(":", 1)[1].strip()
    except (OSError, subprocess.CalledProcessError):
        pass
    try:
        kb = int(next(l for l in open("/proc/meminfo") if l.startswith("MemTotal")).split()[1])
        info["memory_gib"] = round(kb / 2**20, 1)
    except (OSError, StopIteration, ValueError):
        pass
    return info


def load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


def median(xs: list[float]) -> float:
    s = sorted(xs)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def timed(f, repeats: int) -> float:
    """Median wall time [s] of `repeats` calls of `f` after one warm-up call."""
    f()
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        out.append(time.perf_counter() - t0)
    return median(out)


def cargo_example(package: str, example: str, args: list[str]) -> dict:
    cmd = ["cargo", "run", "--release", "--quiet", "-p", package, "--example", example, "--", *args]
    return json.loads(sh(cmd, cwd=ROOT))


def fmt_time(s: float) -> str:
    if s >= 1.0:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    if s >= 1e-6:
        return f"{s * 1e6:.3g} µs"
    return f"{s * 1e9:.3g} ns"


def table(header: list[str], rows: list[list[str]]) -> str:
    w = [max(len(str(r[i])) for r in [header, *rows]) for i in range(len(header))]
    line = lambda r: "| " + " | ".join(str(c).ljust(w[i]) for i, c in enumerate(r)) + " |"
    return "\n".join([line(header), "| " + " | ".join("-" * x for x in w) + " |", *map(line, rows)])


# ----------------------------------------------------------------------------------------------
# (a) Fuzzy


def skfuzzy_system(n: int):
    import numpy as np
    import skfuzzy as fuzz
    from skfuzzy import control as ctrl

    u = np.linspace(-1.0, 1.0, n)
    e = ctrl.Antecedent(u, "e")
    de = ctrl.Antecedent(u, "de")
    out = ctrl.Consequent(u, "u", defuzzify_method="centroid")
    for v in (e, de, out):
        for name, c in zip(NAMES, CENTRES):
            v[name] = fuzz.trimf(u, [c - 0.5, c, c + 0.5])
    rules = [ctrl.Rule(e[NAMES[i]] & de[NAMES[j]], out[NAMES[TABLE1[i][j]]]) for i in range(5) for j in range(5)]
    # cache=False: the simulation otherwise memoizes outputs by input, and the timed loops repeat inputs.
    sim = ctrl.ControlSystemSimulation(ctrl.ControlSystem(rules), cache=False)

    def evaluate(a: float, b: float) -> float:
        sim.input["e"] = a
        sim.input["de"] = b
        sim.compute()
        return float(sim.output["u"])

    return evaluate


def skfuzzy_lowlevel(n: int):
    import numpy as np
    import skfuzzy as fuzz

    u = np.linspace(-1.0, 1.0, n)
    mf = [fuzz.trimf(u, [c - 0.5, c, c + 0.5]) for c in CENTRES]

    def evaluate(a: float, b: float) -> float:
        me = [fuzz.interp_membership(u, m, a) for m in mf]
        md = [fuzz.interp_membership(u, m, b) for m in mf]
        agg = np.zeros_like(u)
        for i in range(5):
            for j in range(5):
                w = min(me[i], md[j])
                if w > 0.0:
                    agg = np.fmax(agg, np.fmin(w, mf[TABLE1[i][j]]))
        return float(fuzz.defuzz(u, agg, "centroid"))

    return evaluate


def pyfuzzylite_engine(resolution: int):
    import fuzzylite as fl

    def terms():
        return [fl.Triangle(n, c - 0.5, c, c + 0.5) for n, c in zip(NAMES, CENTRES)]

    engine = fl.Engine(
        name="table1",
        input_variables=[
            fl.InputVariable(name="e", minimum=-1.0, maximum=1.0, terms=terms()),
            fl.InputVariable(name="de", minimum=-1.0, maximum=1.0, terms=terms()),
        ],
        output_variables=[
            fl.OutputVariable(
                name="u",
                minimum=-1.0,
                maximum=1.0,
                aggregation=fl.Maximum(),
                defuzzifier=fl.Centroid(resolution),
                terms=terms(),
            )
        ],
        rule_blocks=[
            fl.RuleBlock(
                name="table1",
                conjunction=fl.Minimum(),
                disjunction=fl.Maximum(),
                implication=fl.Minimum(),
                activation=fl.General(),
                rules=[
                    fl.Rule.create(f"if e is {NAMES[i]} and de is {NAMES[j]} then u is {NAMES[TABLE1[i][j]]}")
                    for i in range(5)
                    for j in range(5)
                ],
            )
        ],
    )
    e, de, u = engine.input_variable("e"), engine.input_variable("de"), engine.output_variable("u")

    def evaluate(a: float, b: float) -> float:
        e.value = a
        de.value = b
        engine.process()
        return float(u.value[0]) if hasattr(u.value, "__len__") else float(u.value)

    def evaluate_batch(xs):
        import numpy as np

        e.value = xs[:, 0]
        de.value = xs[:, 1]
        engine.process()
        return np.asarray(u.value, dtype=float)

    return evaluate, evaluate_batch


def build_fuzzylite_cpp() -> Path | None:
    """Compiles fuzzylite_table1.cpp against Debian's libfuzzylite-dev; None if unavailable."""
    cxx = shutil.which("g++") or shutil.which("c++")
    if not cxx or not shutil.which("pkg-config"):
        return None
    if subprocess.run(["pkg-config", "--exists", "fuzzylite"]).returncode != 0:
        return None
    exe = WORK / "fuzzylite_table1"
    flags = sh(["pkg-config", "--cflags", "--libs", "fuzzylite"]).split()
    subprocess.run([cxx, "-O2", "-std=c++17", "-o", str(exe), str(HERE / "fuzzylite_table1.cpp"), *flags], check=True)
    return exe


def fuzzy_comparison(quick: bool) -> tuple[str, list[str]]:
    import numpy as np

    notes: list[str] = []
    n_inputs = 256
    rng = np.random.default_rng(1)
    xs = rng.uniform(-1.0, 1.0, size=(n_inputs, 2))
    path = WORK / "fuzzy_inputs.txt"
    path.write_text("".join(f"{a!r} {b!r}\n" for a, b in xs))
    print("== (a) fuzzy: twip", flush=True)
    tw = cargo_example("twip-core", "bench_fuzzy", [str(path), "100" if quick else "400"])
    ref = np.array(tw["outputs"])
    t_twip = tw["median_s"]
    rows = [["twip (Rust), exact centroid", "closed form", "0 (reference)", "yes", fmt_time(t_twip), "1"]]

    def row(name: str, setting: str, outs, seconds: float) -> None:
        err = float(np.max(np.abs(np.asarray(outs) - ref[: len(outs)])))
        ok = "yes" if err <= FUZZY_TOL else f"no (> {FUZZY_TOL:g})"
        rows.append([name, setting, f"{err:.1e}", ok, fmt_time(seconds), f"{seconds / t_twip:,.0f}"])

    def per_eval(f, pairs, repeats: int) -> float:
        return timed(lambda: [f(a, b) for a, b in pairs], repeats) / len(pairs)

    slow = xs[: (16 if quick else 48)]
    for n in (101, 2001):
        print(f"== (a) fuzzy: scikit-fuzzy ControlSystemSimulation, {n} points", flush=True)
        f = skfuzzy_system(n)
        row("scikit-fuzzy ControlSystemSimulation", f"universe of {n} points", [f(a, b) for a, b in slow],
            per_eval(f, slow, 3))
    for n in (101, 2001):
        print(f"== (a) fuzzy: scikit-fuzzy low-level API, {n} points", flush=True)
        f = skfuzzy_lowlevel(n)
        row("scikit-fuzzy low-level API (interp_membership, fmin/fmax, defuzz)", f"universe of {n} points",
            [f(a, b) for a, b in xs], per_eval(f, xs[:64], 3 if quick else 7))
    for res in (100, 2000):
        print(f"== (a) fuzzy: pyfuzzylite, Centroid({res})", flush=True)
        f, batch = pyfuzzylite_engine(res)
        row("pyfuzzylite, one input pair per call", f"Centroid({res})", [f(a, b) for a, b in xs],
            per_eval(f, xs[:64], 3 if quick else 7))
        row("pyfuzzylite, all 256 pairs in one vectorized call", f"Centroid({res})", batch(xs),
            timed(lambda: batch(xs), 3 if quick else 7) / n_inputs)
    exe = build_fuzzylite_cpp()
    if exe is None:
        rows.append(["fuzzylite 6 (C++)", "Centroid(100)", "not measured here", "—", "7.5 µs (prototype's published number, quoted, NOT measured here)", "—"])
        notes.append("fuzzylite C++ was not measured: install Debian's `libfuzzylite-dev` (and g++, pkg-config) to include it.")
    else:
        for res in (100, 2000):
            print(f"== (a) fuzzy: fuzzylite C++, Centroid({res})", flush=True)
            d = json.loads(sh([str(exe), str(path), str(res), "20" if quick else "100"]))
            row(f"fuzzylite {d['engine'].split()[1]} (C++, Debian libfuzzylite)", f"Centroid({res})", d["outputs"], d["median_s"])
    header = ["package", "setting", "max abs diff of u_n vs twip", f"agrees to {FUZZY_TOL:g}", "median per evaluation", "ratio (twip = 1)"]
    return table(header, rows), notes


# ----------------------------------------------------------------------------------------------
# (b) Closed loop


def closed_loop_comparison(quick: bool) -> tuple[str, list[str]]:
    import numpy as np
    import control as ct
    from scipy.integrate import solve_ivp

    print("== (b) closed loop: twip", flush=True)
    d = cargo_example("twip-sim", "bench_closed_loop", ["31" if quick else "1001"])
    p1, p2, p3, p4 = d["pi"]
    r = d["wheel_radius"]
    k0, k1, k2, k3 = d["k"]
    x0 = np.array(d["x0"])
    duration, dt = d["duration_s"], d["dt_s"]
    steps = d["steps"]
    every = int(round(d["every_s"] / dt))
    ref = np.array(d["continuous"]["states"])
    sampled = np.array(d["sampled"]["states"])
    t_ref = d["continuous"]["median_s"]

    def rhs(_t, s):
        x, th, xd, thd = s
        tau = -(k0 * x + k1 * th + k2 * xd + k3 * thd)
        sn, cs = math.sin(th), math.cos(th)
        m12 = p2 * cs
        rhs0 = tau / r + p2 * sn * thd * thd
        rhs1 = -tau + p4 * sn
        det = p1 * p3 - m12 * m12
        return [xd, thd, (p3 * rhs0 - m12 * rhs1) / det, (p1 * rhs1 - m12 * rhs0) / det]

    t_eval = np.linspace(0.0, duration, steps + 1)
    system = ct.nlsys(lambda t, x, u, params: rhs(t, x), None, inputs=0, outputs=4, states=4, name="twip_lqr")

    def rk4_python():
        s = list(x0)
        out = [s]
        h = dt
        for i in range(steps):
            t = i * h
            a = rhs(t, s)
            b = rhs(t + h / 2, [s[j] + a[j] * (h / 2) for j in range(4)])
            c = rhs(t + h / 2, [s[j] + b[j] * (h / 2) for j in range(4)])
            e = rhs(t + h, [s[j] + c[j] * h for j in range(4)])
            s = [s[j] + (a[j] + (b[j] + c[j]) * 2.0 + e[j]) * (h / 6.0) for j in range(4)]
            out.append(s)
        return np.array(out)

    runs = []
    for rtol, atol, label in ((1e-9, 1e-12, "rtol 1e-9, atol 1e-12"), (1e-3, 1e-6, "default rtol 1e-3, atol 1e-6")):
        kw = dict(rtol=rtol, atol=atol)
        runs.append((
            "python-control input_output_response",
            f"RK45, {label}, output at 1 kHz",
            lambda kw=kw: ct.input_output_response(system, t_eval, 0, X0=x0, solve_ivp_method="RK45", solve_ivp_kwargs=kw).states.T,
            3 if quick else 7,
        ))
        runs.append((
            "SciPy solve_ivp",
            f"RK45, {label}, output at 1 kHz",
            lambda kw=kw: solve_ivp(rhs, (0.0, duration), x0, method="RK45", t_eval=t_eval, **kw).y.T,
            5 if quick else 15,
        ))
    runs.append(("plain Python RK4 (same algorithm as twip)", "h = 1 ms, 10,000 steps", rk4_python, 3 if quick else 7))

    rows = [
        ["twip RK4, feedback at every stage (same ODE)", "h = 1 ms, 10,000 steps", "0 (reference)", "yes", "yes", fmt_time(t_ref), "1"],
    ]
    notes = []
    for name, setting, f, repeats in runs:
        print(f"== (b) closed loop: {name}, {setting}", flush=True)
        states = np.asarray(f())[::every]
        err = float(np.max(np.abs(states - ref)))
        fin = float(np.max(np.abs(states[-1] - ref[-1])))
        t = timed(f, repeats)
        rows.append([name, setting, f"{err:.1e}", "yes" if err <= ODE_TOL else "no", "yes" if fin <= FINAL_TOL else "no",
                     fmt_time(t), f"{t / t_ref:,.1f}"])
    zoh = float(np.max(np.abs(sampled - ref)))
    fin = float(np.max(np.abs(sampled[-1] - ref[-1])))
    rows.append(["twip sampled-data simulator (run_scenario)", "controller at 1 kHz, torque held, RK4 h = 1 ms",
                 f"{zoh:.1e}", f"no: a different system (ZOH), within {ZOH_TOL:g}" if zoh <= ZOH_TOL else "no", "yes" if fin <= FINAL_TOL else "no",
                 fmt_time(d["sampled"]["median_s"]), f"{d['sampled']['median_s'] / t_ref:,.2f}"])
    notes.append(
        f"Gain K = [{k0:.6g}, {k1:.6g}, {k2:.6g}, {k3:.6g}] (twip's `kind = \"lqr\"`, Q = diag(10, 10, 1, 0.1), r = 10), "
        f"from x0 = {list(x0)}, holding x = 0, {duration:g} s."
    )
    header = ["method", "setting", "max abs state diff every 0.1 s vs twip RK4", f"same ODE to {ODE_TOL:g}", f"final state to {FINAL_TOL:g}",
              "median per 10 s run", "ratio (twip = 1)"]
    return table(header, rows), notes


# ----------------------------------------------------------------------------------------------


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="fewer repeats")
    ap.add_argument("--only", choices=["fuzzy", "closed-loop"], help="run one comparison only")
    ap.add_argument("--markdown", type=Path, help="also write the tables to this file")
    args = ap.parse_args()
    ensure_venv()
    WORK.mkdir(exist_ok=True)
    import numpy as np  # noqa: F401  (inside the venv now)
    import control
    import scipy
    import skfuzzy

    import fuzzylite

    info = machine()
    load_before = load()
    out = []
    notes: list[str] = []
    if args.only in (None, "fuzzy"):
        t, n = fuzzy_comparison(args.quick)
        out.append("### (a) One 25-rule Mamdani evaluation (Table 1)\n\n" + t)
        notes += n
    if args.only in (None, "closed-loop"):
        t, n = closed_loop_comparison(args.quick)
        out.append("### (b) 10 s closed loop at 1 kHz (LQR on the paper's robot)\n\n" + t)
        notes += n
    versions = (
        f"scikit-fuzzy {skfuzzy.__version__}, pyfuzzylite {fuzzylite.__version__}, python-control {control.__version__}, "
        f"SciPy {scipy.__version__}, NumPy {np.__version__}, Python {info['python']}"
    )
    text = "\n\n".join(out)
    text += "\n\n" + "\n".join(f"- {n}" for n in notes)
    text += (
        f"\n- Machine: {info.get('cpu', '?')}, {info['nproc']} cores, {info.get('memory_gib', '?')} GiB; {info['date']}; "
        f"load average before {load_before}, after {load()}.\n- Versions: {versions}."
    )
    print("\n" + text)
    if args.markdown:
        args.markdown.write_text(text + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
