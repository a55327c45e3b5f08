"""How far the default Newton stopping rule leaves the answer from the fully converged one.

Each case is solved twice with the same load path or time steps: at the default tolerance and
at a tight one (1e-15; 1e-14 if the tight solve fails to converge there). The error is the
largest difference of the raw coordinates (every path point both solves reached, every time
step's tracked node displacements and the last state), relative to the structure's size for
positions and to 1 for slopes and angles: what Newton leaves, not the discretization.

    PYTHONPATH=build/python /usr/bin/python3 scripts/stopping_study.py [--quick] [--csv FILE]

Prints one row per case: error, iterations (and factorizations for dynamics) and solve time,
default and tight (times are medians of --repeat runs).
"""

import argparse
import glob
import json
import math
import os
import statistics

import numpy as np

import ancf

from study_support import git_revision, machine, write_csv

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIGHT = (1e-15, 1e-14, 1e-13)


def structure_size(model):
    """The largest beam length, from the reference nodes (as Model::length_scale, for the
    straight and gently curved beams here)."""
    ref = model.reference
    size, start = 0.0, 0
    for b in range(len(model.beam_names)):
        nodes = model.beam_elements(b) + 1
        xy = ref[start:start + 4 * nodes].reshape(nodes, 4)[:, :2]
        size = max(size, float(np.sum(np.linalg.norm(np.diff(xy, axis=0), axis=1))))
        start += 4 * nodes
    return size


def raw_scale(model):
    """Per raw coordinate: the structure's size for positions, 1 for slopes and body angles."""
    size = structure_size(model)
    scale = []
    for b in range(len(model.beam_names)):
        scale += [size, size, 1.0, 1.0] * (model.beam_elements(b) + 1)
    scale += [size, size, 1.0] * len(model.body_names)
    return np.array(scale), size


def static_error(model, a, b):
    scale, _ = raw_scale(model)
    fa = {round(f, 12): k for k, f in enumerate(a.load_factors)}
    worst = 0.0
    for k, f in enumerate(b.load_factors):
        j = fa.get(round(f, 12))
        if j is not None:
            worst = max(worst, float(np.max(np.abs(a.x[j] - b.x[k]) / scale)))
    return worst


def dynamic_error(model, a, b):
    scale, size = raw_scale(model)
    worst = float(np.max(np.abs(model.expand(a.q) - model.expand(b.q)) / scale))
    for c in a.series:
        if c.endswith("_ux") or c.endswith("_uy"):
            if len(a.series[c]) == len(b.series[c]):
                worst = max(worst, float(np.max(np.abs(a.series[c] - b.series[c]))) / size)
    return worst


def timed(solve, repeat):
    runs = [solve() for _ in range(repeat)]
    return runs[-1], statistics.median(r.wall_time for r in runs)


def compare(name, solve, error, repeat, dynamic):
    default, t_default = timed(lambda: solve(None), repeat)
    tight, tol = None, None
    for tol in TIGHT:
        tight, t_tight = timed(lambda: solve(tol), repeat)
        # Dynamics compare step by step: the tight run must take the default's steps.
        if tight.usable and (not dynamic or (tight.steps, tight.rejected_steps) == (default.steps, 0)):
            break
    row = {"case": name, "default_status": default.status, "tight_tolerance": tol, "tight_status": tight.status,
           "error": error(default, tight) if default.usable and tight.usable else math.nan,
           "iterations": default.iterations, "tight_iterations": tight.iterations,
           "steps": default.steps, "rejected": default.rejected_steps, "tight_rejected": tight.rejected_steps, "ms": 1e3 * t_default, "tight_ms": 1e3 * t_tight}
    if dynamic:
        row["factorizations"] = default.factorizations
        row["tight_factorizations"] = tight.factorizations
    return row


def static_case(name, model, options, repeat, **fields):
    def solve(tol):
        extra = dict(fields)
        if tol is not None:
            extra["tolerance"] = tol
        return ancf.solve_static(model, options, **extra)

    return compare(name, solve, lambda a, b: static_error(model, a, b), repeat, False)


def dynamic_case(name, model, options, initial, output, repeat, **fields):
    def solve(tol):
        extra = dict(fields)
        if tol is not None:
            extra["tolerance"] = tol
        return ancf.simulate(model, options, initial, output=output, **extra)

    return compare(name, solve, lambda a, b: dynamic_error(model, a, b), repeat, True)


def cantilever(formulation, elements, ratio, load, rhoA=0.0):
    """S1/S2 of docs/reference-problems.md: L = 1, EI = 1, EA = ratio; `load` ("force", P) or
    ("moment", M) at the tip."""
    b = ancf.ModelBuilder()
    c = b.add_beam("c", start=(0, 0), direction=(1, 0), length=1, elements=elements, EA=ratio, EI=1, rhoA=rhoA,
                   formulation=formulation)
    b.add_support("clamp", b.start(c))
    kind, value = load
    b.add_load(kind, node=b.end(c), value=(0, -value) if kind == "force" else value)
    return b.build(), b.end(c)


def static_cases(quick, repeat):
    rows = []
    for path in sorted(glob.glob(os.path.join(REPO, "scenes", "*.json"))):
        if json.load(open(path))["analysis"]["type"] != "static":
            continue
        scene = ancf.load(path)
        rows.append(static_case(os.path.basename(path)[:-5], scene.model, scene.analysis.statics, repeat))
    formulations = ("chord_frame", "gerstmayr_irschik", "berzeri_shabana")  # default quadratures
    ratios = (1e3, 1e7) if quick else (1e3, 1e5, 1e7, 1e9)
    for f in formulations:
        for ratio in ratios:
            for n in ((16, 64) if quick else (16, 64, 256)):
                model, _ = cantilever(f, n, ratio, ("force", 3.0))
                rows.append(static_case(f"S1 {f} a=3 1 step n={n} EAL2/EI={ratio:g}", model,
                                        None, repeat, load_steps=1))
                model, _ = cantilever(f, n, ratio, ("force", 10.0))
                rows.append(static_case(f"S1 {f} a=10 10 steps n={n} EAL2/EI={ratio:g}", model,
                                        None, repeat, load_steps=10))
            model, _ = cantilever(f, 32, ratio, ("moment", 2 * math.pi))
            rows.append(static_case(f"S2 {f} k=1 8 steps n=32 EAL2/EI={ratio:g}", model,
                                    None, repeat, load_steps=8))
            model, _ = cantilever(f, 64, ratio, ("moment", 4 * math.pi))
            rows.append(static_case(f"S2 {f} k=2 16 steps n=64 EAL2/EI={ratio:g}", model,
                                    None, repeat, load_steps=16))
    return rows


def dynamic_cases(quick, repeat):
    rows = []
    for path in sorted(glob.glob(os.path.join(REPO, "scenes", "d*.json")) +
                       glob.glob(os.path.join(REPO, "scenes", "slider*.json"))):
        if quick and "d2_spin_up_w" in path and not path.endswith("w6.json"):
            continue
        scene = ancf.load(path)
        rows.append(dynamic_case(os.path.basename(path)[:-5], scene.model, scene.analysis.dynamic,
                                 scene.analysis.initial, scene.output, repeat))
    # A step load: the tip force P = EI/L^2 applied at t = 0 to the cantilever at rest.
    for ratio in ((1e4,) if quick else (1e4, 1e7)):
        for h in (1e-2, 1e-3):
            model, tip = cantilever("gerstmayr_irschik", 16, ratio, ("force", 1.0), rhoA=1.0)
            for integrator, rho in (("generalized_alpha", 1.0), ("generalized_alpha", 0.8), ("midpoint", 1.0)):
                for modified in (True, False):
                    name = (f"step load {integrator} rho={rho:g} h={h:g} EAL2/EI={ratio:g}"
                            f"{'' if modified else ' full Newton'}")
                    rows.append(dynamic_case(name, model, None, None, None, repeat, nodes=[tip], integrator=integrator,
                                             rho_infinity=rho, time_step=h, end_time=1.0, modified_newton=modified))
    return rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a subset of the cases")
    parser.add_argument("--repeat", type=int, default=3, help="runs per timing (median)")
    parser.add_argument("--csv", help="write the rows here")
    parser.add_argument("--only", choices=("static", "dynamic"))
    args = parser.parse_args()
    cpu, cpus = machine()
    print(f"# {cpu}, {cpus} CPUs, commit {git_revision(REPO)}, load {os.getloadavg()[0]:.2f}")
    rows = []
    if args.only != "dynamic":
        rows += static_cases(args.quick, args.repeat)
    if args.only != "static":
        rows += dynamic_cases(args.quick, args.repeat)
    print(f"{'case':58s} {'error':>8s} {'iter':>11s} {'fact':>11s} {'ms':>15s}  tight")
    for r in rows:
        fact = f"{r['factorizations']:5d}/{r['tight_factorizations']:<5d}" if "factorizations" in r else ""
        note = "" if r["tight_status"] == "converged" and r["default_status"] == "converged" else \
            f" default {r['default_status']}, tight {r['tight_status']}"
        if r["rejected"] or r["tight_rejected"]:
            note += f" rejected steps {r['rejected']}/{r['tight_rejected']}"
        print(f"{r['case']:58s} {r['error']:8.1e} {r['iterations']:5d}/{r['tight_iterations']:<5d} {fact:>11s} "
              f"{r['ms']:7.2f}/{r['tight_ms']:<7.2f}  {r['tight_tolerance']:g}{note}")
    if args.csv:
        write_csv(args.csv, rows, list(rows[-1].keys()))


if __name__ == "__main__":
    main()
