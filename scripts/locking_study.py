#!/usr/bin/python3
"""Membrane locking: tip error against element count and slenderness, for every quadrature rule.

Run from the repository root: PYTHONPATH=build/python /usr/bin/python3 scripts/locking_study.py

Solves (in-process, with the `ancf` Python package) the S1 cantilever (dead tip force,
alpha = P L^2/EI = 3.7) and the S2 cantilever (tip moment 2 pi EI/L, k = 1) for every
(formulation, rule) of `ancf.formulations()`, slenderness EA L^2/EI = 1e3 ... 1e11 and element
counts 4 ... 512. The error of a run is the distance of its tip from the SAME model's tip on a
fine reference mesh (same formulation, rule and slenderness), so the extensibility of the beam
and the differences between the elastic models are not counted as error: what is left is the
discretization error, and locking shows as an error that grows with slenderness. Writes, into
--out (default docs/):

  locking-study.csv   one row per run (the reference meshes included)
  locking-study.md    how it was run, the headline table against the target, a reading, the
                      references, one error table per scene and rule with observed orders,
                      timings
  locking-study.png   error against element count, log-log, one panel per scene and rule,
                      one line per slenderness

Usage (Debian's Python, matplotlib from python3-matplotlib):

  PYTHONPATH=build/python /usr/bin/python3 scripts/locking_study.py [--out docs] [--quick]

--quick runs element counts up to 32 against a 256-element reference, each run once (for
trying it out).

There is no per-run time limit (an in-process solve cannot be cut off): every run is simply
run. The slowest, a 2048-element reference, takes up to ~1 s; the whole study ~40 s.
"""

import argparse
import datetime
import math
import os
import shlex
import statistics
import sys
import time

import ancf
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from study_support import git_revision, machine, write_csv  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# --- 1. The study -------------------------------------------------------------------------

L, EI = 1.0, 1.0
SLENDERNESS = [1e3, 1e5, 1e7, 1e9, 1e11]  # EA L^2 / EI; with L = EI = 1 this is EA
ELEMENTS = [4, 8, 16, 32, 64, 128, 256, 512]
# The reference mesh. 2048 is the finest that every rule and slenderness allows: at 1e11 the
# solver's pivot check calls the 4096-element tangent of the lobatto_3_3 rules singular (each
# run checks this again: the finer-mesh probe). Its accuracy is measured, not assumed: the
# chain N/4, N/2, N gives an observed order and a Richardson estimate of the reference's error.
REFERENCE = 2048
QUICK_MAX_ELEMENTS, QUICK_REFERENCE = 32, 256
REPETITIONS = 3  # table runs only: time is the median; the answer is the same every time
LOAD_STEPS = 10
RETRY_STEPS = 40  # a run that fails with LOAD_STEPS is tried once more with this many
ORDER_FROM, ORDER_TO = 16, 64  # observed order p = log2(e(16)/e(64)) / 2
HEADLINE_SLENDERNESS = 1e9
TARGET = {16: 1e-6, 32: 5e-8}  # headline meshes; S1 at 1e9: error <= this [L] ...
TARGET_GROWTH = 2.0            # ... and error(s)/error(1e3) <= this at every slenderness s

RULES = [tuple(fq) for fq in ancf.formulations()]
SHORT = {"chord_frame": "cf", "gerstmayr_irschik": "gi", "berzeri_shabana": "bs"}

SCENES = {
    "S1": {"title": "S1: cantilever, dead tip force (0, −3.7) (α = P L²/EI = 3.7)",
           "load": ("force", (0, -3.7 * EI / L ** 2))},
    "S2": {"title": "S2: cantilever, tip moment 2π EI/L (k = 1, closes into a circle)",
           "load": ("moment", 2 * math.pi * 1.0 * EI / L)},
}


def cantilever(scene, formulation, rule, slenderness, elements):
    """The model of one run, and its tip node."""
    b = ancf.ModelBuilder()
    c = b.add_beam("c", direction=(1, 0), length=L, elements=elements,
                   EA=slenderness * EI / L ** 2, EI=EI, formulation=formulation, quadrature=rule)
    b.add_support("clamp", b.start(c))
    kind, value = SCENES[scene]["load"]
    b.add_load(kind, node=b.end(c), value=value)
    return b.build(), b.end(c)


def solve(scene, formulation, rule, slenderness, elements, repetitions):
    """One run: the tip at the end of the load path, the solver's summary, the median time.

    A failed path is tried once more with more load steps, so that a too-large first step is
    not reported as a failure of the element; the steps actually used are recorded.
    """
    model, tip = cantilever(scene, formulation, rule, slenderness, elements)
    first = None  # the first attempt, when it failed: (status, load factor reached)
    for steps in (LOAD_STEPS, RETRY_STEPS):
        r = ancf.solve_static(model, solver="newton", load_steps=steps)
        if r.status == "converged":
            break
        first = first or (r.status, r.load_factor)
    ux, uy = r.displacement(tip)[-1]
    slope = np.hypot(*r.shape(-1)[:, 2:4].T)  # |r'| at the nodes, the tangent's stretch
    times = [r.wall_time]
    if r.status == "converged":
        times += [ancf.solve_static(model, solver="newton", load_steps=steps).wall_time
                  for _ in range(1, repetitions)]
    return {"scene": scene, "formulation": formulation, "rule": rule,
            "slenderness": slenderness, "elements": elements, "dofs": model.num_dofs,
            "load_steps": steps, "status": r.status, "load_factor": r.load_factor,
            "ux": float(ux), "uy": float(uy), "error": "",
            "slope_min": float(slope.min()), "slope_max": float(slope.max()),
            "wall_time_s": statistics.median(times), "iterations": r.iterations,
            "steps": r.steps, "rejected_steps": r.rejected_steps,
            "first_attempt": f"{first[0]} with {LOAD_STEPS} steps" if first else "",
            "first_load_factor": first[1] if first else "", "message": r.message}


# --- 2. Analysis --------------------------------------------------------------------------

def index(rows):
    return {(r["scene"], r["formulation"], r["rule"], r["slenderness"], r["elements"]): r
            for r in rows}


def tip_distance(a, b):
    return math.hypot(a["ux"] - b["ux"], a["uy"] - b["uy"])


def set_errors(rows, reference):
    """error = |tip(n) - tip(reference)| / L, where both converged."""
    by = index(rows)
    for r in rows:
        ref = by[(r["scene"], r["formulation"], r["rule"], r["slenderness"], reference)]
        if r["status"] == "converged" and ref["status"] == "converged":
            r["error"] = tip_distance(r, ref) / L


def reference_check(by, key, reference):
    """(d, p, estimate): d = |tip(N) - tip(N/2)|, p = log2(|tip(N/2) - tip(N/4)| / d), and the
    Richardson estimate of the reference's own error d / (2^p - 1); None where not available."""
    tips = [by[key + (reference // k,)] for k in (4, 2, 1)]
    if any(t["status"] != "converged" for t in tips):
        return None
    d1, d2 = (tip_distance(a, b) for a, b in zip(tips, tips[1:]))
    if d2 == 0:
        return d2, math.inf, 0.0
    p = math.log2(d1 / d2)
    return d2, p, d2 / (2 ** p - 1) if p > 0.5 else math.nan


def error_of(by, scene, f, q, s, n):
    r = by.get((scene, f, q, s, n))
    return r["error"] if r is not None and r["error"] != "" else None


def order(by, scene, f, q, s):
    a, b = error_of(by, scene, f, q, s, ORDER_FROM), error_of(by, scene, f, q, s, ORDER_TO)
    if a and b:
        return math.log2(a / b) / math.log2(ORDER_TO / ORDER_FROM)
    return None


def growth(by, scene, f, q, n):
    """max over slenderness of error(s, n) / error(1e3, n); None if a run is missing."""
    base = error_of(by, scene, f, q, SLENDERNESS[0], n)
    errs = [error_of(by, scene, f, q, s, n) for s in SLENDERNESS]
    if not base or any(e is None for e in errs):
        return None
    return max(e / base for e in errs)


def headline(by, scene, f, q, elements):
    """The headline numbers of one rule, and whether it meets the S1 target."""
    h = {"err": {n: error_of(by, scene, f, q, HEADLINE_SLENDERNESS, n) for n in TARGET},
         "growth": {n: growth(by, scene, f, q, n) for n in TARGET}}
    all_g = [(growth(by, scene, f, q, n), n) for n in elements]
    h["max_growth"] = max(((g, n) for g, n in all_g if g is not None), default=None)
    h["meets"] = all(h["err"][n] is not None and h["err"][n] <= TARGET[n]
                     and h["growth"][n] is not None and h["growth"][n] <= TARGET_GROWTH
                     for n in TARGET)
    return h


# --- 3. Writing ---------------------------------------------------------------------------

CSV_FIELDS = ["scene", "formulation", "rule", "slenderness", "elements", "role", "dofs",
              "load_steps", "status", "load_factor", "ux", "uy", "error", "slope_min",
              "slope_max", "wall_time_s", "iterations", "steps", "rejected_steps",
              "first_attempt", "first_load_factor", "message"]


def fmt_err(x):
    return f"{x:.1e}"  # 2 significant digits


def fmt_ms(seconds):
    ms = 1000 * seconds
    return f"{ms:.2g}" if ms < 10 else f"{ms:.0f}"


def fmt_ratio(g):
    return f"{g:.2f}" if g < 10 else f"{g:.2g}"


def fmt_s(s):
    return f"{s:.0e}".replace("e+0", "e").replace("e+", "e")


def rule_name(f, q):
    return f"{f} {q}"


def cell(by, key):
    r = by.get(key)
    if r is None:
        return ""
    if r["status"] != "converged":
        return f"*{r['status']}*"
    if r["error"] == "":
        return "—"  # the run converged, its reference did not
    return fmt_err(r["error"])


def md_table(head, rows):
    return "\n".join(["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
                     + ["| " + " | ".join(r) + " |" for r in rows])


def error_table(by, scene, f, q, elements):
    rows = []
    for s in SLENDERNESS:
        p = order(by, scene, f, q, s)
        rows.append([fmt_s(s)] + [cell(by, (scene, f, q, s, n)) for n in elements]
                    + ["—" if p is None else f"{p:.2f}"])
    head = ["EA L²/EI"] + [str(n) for n in elements] + [f"p {ORDER_FROM}→{ORDER_TO}"]
    return md_table(head, rows)


def reference_table(by, scene, reference):
    rows = []
    for f, q in RULES:
        cells = [rule_name(f, q)]
        for s in SLENDERNESS:
            ref = by[(scene, f, q, s, reference)]
            check = reference_check(by, (scene, f, q, s), reference)
            if check is None:
                cells.append(f"*{ref['status']}* (λ = {ref['load_factor']:.3g})")
                continue
            d, p, est = check
            cells.append(f"({ref['ux']:.8f}, {ref['uy']:.8f})<br>d {d:.1e}, p {p:.1f}, "
                         f"est. {est:.0e}")
        rows.append(cells)
    return md_table(["rule"] + [fmt_s(s) for s in SLENDERNESS], rows)


def headline_table(by, scene, elements):
    head = (["rule"] + [f"error {fmt_s(HEADLINE_SLENDERNESS)}, {n} el." for n in TARGET]
            + [f"growth {n} el." for n in TARGET]
            + [f"max growth {elements[0]}–{elements[-1]} el."])
    if scene == "S1":
        head.append("meets the target")
    rows = []
    for f, q in RULES:
        h = headline(by, scene, f, q, elements)
        g = h["max_growth"]
        r = [rule_name(f, q)] + [fmt_err(h["err"][n]) if h["err"][n] is not None else "—"
                                 for n in TARGET]
        r += [fmt_ratio(h["growth"][n]) if h["growth"][n] is not None else "—" for n in TARGET]
        r.append(f"{fmt_ratio(g[0])} (at {g[1]})" if g else "—")
        if scene == "S1":
            r.append("**yes**" if h["meets"] else "no")
        rows.append(r)
    return md_table(head, rows)


def timing_table(by, elements):
    n = elements[-1]
    rows = []
    for f, q in RULES:
        r = [rule_name(f, q)]
        for scene in SCENES:
            for s in SLENDERNESS:
                run = by[(scene, f, q, s, n)]
                r.append(fmt_ms(run["wall_time_s"]) + ("" if run["status"] == "converged"
                                                       else f" *{run['status']}*"))
        rows.append(r)
    head = ["rule"] + [f"{scene} {fmt_s(s)}" for scene in SCENES for s in SLENDERNESS]
    return md_table(head, rows)


def reading(by, rows, elements, reference):
    """The short reading: each sentence is built from this run's numbers, so that a rerun
    that comes out differently cannot leave a stale claim behind."""
    out = []
    gi, cf = ("gerstmayr_irschik", "gauss_5_3"), ("chord_frame", "exact")
    s_lo, s_hi = SLENDERNESS[0], SLENDERNESS[-1]

    # The target, rule by rule, with the conditions a rule misses.
    heads = {(f, q): headline(by, "S1", f, q, elements) for f, q in RULES}
    met = [fq for fq in RULES if heads[fq]["meets"]]
    missed = []
    for fq in RULES:
        h = heads[fq]
        if h["meets"]:
            continue
        why = [f"e({n}) = {fmt_err(h['err'][n])} > {TARGET[n]:g}" for n in TARGET
               if h["err"][n] is None or h["err"][n] > TARGET[n]]
        slow = [f"growth at {n} = {fmt_ratio(h['growth'][n])}" for n in TARGET
                if h["growth"][n] is None or h["growth"][n] > TARGET_GROWTH]
        if not slow and met and h["err"][16]:
            # it does not lock: what it misses by is its error constant
            why.append(f"growth within {TARGET_GROWTH:g}× at {' and '.join(map(str, TARGET))}, "
                       f"no locking there: its error is "
                       f"{h['err'][16] / heads[met[0]]['err'][16]:.2g}× that of "
                       f"{rule_name(*met[0])}")
        missed.append(f"{rule_name(*fq)} ({'; '.join(why + slow)})")
    out.append(f"- **The S1 target is met by "
               f"{', '.join(rule_name(*fq) for fq in met) or 'no rule'}**; not met by "
               + ", ".join(missed) + ".")

    # Locking: which rules keep the error within TARGET_GROWTH of the 1e3 error at every mesh.
    for scene in SCENES:
        free, locked, unknown = [], [], []
        for f, q in RULES:
            g = headline(by, scene, f, q, elements)["max_growth"]
            if g is None:
                unknown.append(rule_name(f, q))
            elif g[0] <= TARGET_GROWTH:
                free.append(f"{rule_name(f, q)} ({fmt_ratio(g[0])})")
            else:
                locked.append(f"{rule_name(f, q)} ({fmt_ratio(g[0])} at {g[1]} el.)")
        out.append(f"- {scene}, largest growth with slenderness over every mesh "
                   f"{elements[0]}–{elements[-1]}: within {TARGET_GROWTH:g}× for "
                   f"{', '.join(free) or 'none'}; above for {', '.join(locked) or 'none'}"
                   + (f"; not assessed for {', '.join(unknown)} (no {fmt_s(s_lo)} reference)"
                      if unknown else "") + ".")

    # Orders: the observed p 16→64 over slenderness, and the local orders of a locked rule.
    for scene in SCENES:
        parts = []
        for f, q in RULES:
            ps = [p for p in (order(by, scene, f, q, s) for s in SLENDERNESS) if p is not None]
            if ps:
                parts.append(f"{rule_name(f, q)} {min(ps):.2f}–{max(ps):.2f}")
        local = []
        for n in elements[:-1]:
            a, b = error_of(by, scene, *gi, s_hi, n), error_of(by, scene, *gi, s_hi, 2 * n)
            if a and b:
                local.append(f"{math.log2(a / b):.1f}")
        out.append(f"- {scene}, observed order p {ORDER_FROM}→{ORDER_TO} (range over "
                   f"slenderness): {'; '.join(parts)}. Local orders log2(e(n)/e(2n)) of "
                   f"{rule_name(*gi)} at {fmt_s(s_hi)}, n = {elements[0]}…{elements[-2]}: "
                   f"{', '.join(local)}.")

    # What the reference can resolve.
    cells = []  # (scene, rule, slenderness, d, p, est)
    for scene in SCENES:
        for f, q in RULES:
            for s in SLENDERNESS:
                check = reference_check(by, (scene, f, q, s), reference)
                if check is not None:
                    cells.append((scene, f, q, s) + check)
    others = [c for c in cells if c[1] != "chord_frame"]
    if others:
        worst = max(others, key=lambda c: c[4])
        smallest = min(e for e in (error_of(by, *worst[:4], n) for n in elements) if e)
        locked_p = [c[5] for c in others if c[2].startswith("gauss") and c[3] >= 1e9]
        out.append(f"- Reference accuracy, Gauss and Lobatto rules: the largest chain difference "
                   f"d is {worst[4]:.1e} ({worst[0]} {rule_name(worst[1], worst[2])} "
                   f"{fmt_s(worst[3])}, chain p {worst[5]:.1f}); even if the chain went on at "
                   f"only second order that reference would be off by ≤ {worst[4] / 3:.0e}, "
                   f"against a smallest table error of {fmt_err(smallest)} in its row. The "
                   f"locked Gauss rules' local orders (above) fall to about 2 while locked and "
                   f"rise as the mesh refines out of locking; on the reference chain "
                   f"({reference // 4}–{reference} elements, ≥ 1e9) their p is "
                   f"{min(locked_p):.1f}–{max(locked_p):.1f}"
                   + (", so their references are far better than that second-order bound."
                      if min(locked_p) > 3 else
                      ", so for some of them the second-order bound is the one that applies."))
    mine = [c for c in cells if c[1] == "chord_frame"]
    if mine:
        out.append(f"- chord_frame converges at second order on its reference chain too (p "
                   f"{min(c[5] for c in mine):.1f}–{max(c[5] for c in mine):.1f}), so its "
                   "reference is the least accurate: est. up to "
                   + ", ".join(f"{max(c[6] for c in mine if c[0] == sc):.0e} ({sc})"
                               for sc in SCENES if any(c[0] == sc for c in mine))
                   + f", and its errors at {elements[-1]} elements are understated by about "
                   f"{100 * (elements[-1] / reference) ** 2:.0f} %.")
    # Round-off: a table error within 10x of its reference chain's d, on a chain converging
    # more slowly than its row did from 16 to 64 elements, is reference noise, not error.
    floor = []
    for scene, f, q, s, d, p, est in cells:
        p_row = order(by, scene, f, q, s)
        near = [f"{n} el. {fmt_err(e)}" for n, e in
                ((n, error_of(by, scene, f, q, s, n)) for n in elements) if e and e < 10 * d]
        if p_row is not None and p < p_row - 0.5 and near:
            floor.append(f"{scene} {rule_name(f, q)} {fmt_s(s)}: {', '.join(near)} against d "
                         f"{d:.1e} (chain p {p:.1f}, row p {p_row:.2f})")
    if floor:
        out.append("- Round-off floor, where the table no longer resolves the error (within "
                   "10× of a reference chain's d that converges more slowly than its row, so "
                   "round-off has reached the reference): " + "; ".join(floor) + ". Such a "
                   "cell is not evidence of locking.")

    # The chord-frame model: its mesh-converged answer, and the runs that went astray.
    for scene in SCENES:
        parts = []
        for s in SLENDERNESS:
            a, b = by[(scene, *cf, s, reference)], by[(scene, *gi, s, reference)]
            rng = f"|r′| {a['slope_min']:.4f}…{a['slope_max']:.4f}"
            if a["status"] == b["status"] == "converged":
                parts.append(f"{fmt_s(s)}: {tip_distance(a, b):.1e} L ({rng}; "
                             f"{rule_name(*gi)} {b['slope_min']:.4f}…{b['slope_max']:.4f})")
            else:
                parts.append(f"{fmt_s(s)}: *{a['status']}* at λ = {a['load_factor']:.3g} "
                             f"({rng} there)")
        out.append(f"- {scene}, chord_frame against {rule_name(*gi)}, both on {reference} "
                   f"elements: tip distance, and the nodal |r′| ranges: " + "; ".join(parts)
                   + ". A distance far above chord_frame's reference est. (above) is the two "
                   "elastic models differing, not discretization error; the tables do not "
                   "count it.")
    astray = [r for r in rows if r["role"] == "table" and r["status"] == "converged"
              and r["slope_min"] < 0.5]
    if astray:
        out.append("- Converged to an equilibrium with a collapsed nodal slope (|r′| < 0.5): "
                   + "; ".join(f"{r['scene']} {rule_name(r['formulation'], r['rule'])} "
                               f"{fmt_s(r['slenderness'])} {r['elements']} el. (|r′| min "
                               f"{r['slope_min']:.1e}, error {fmt_err(r['error'])})"
                               for r in astray) + ".")

    # Runs that did not converge, grouped by case.
    failed = [r for r in rows
              if r["status"] != "converged" and r["role"] != "finer-mesh probe"]
    cases = sorted({(r["scene"], r["formulation"], r["rule"], r["slenderness"]) for r in failed})
    for case in cases:
        runs = [r for r in failed if (r["scene"], r["formulation"], r["rule"],
                                      r["slenderness"]) == case]
        moved = max(abs(r["load_factor"] - r["first_load_factor"]) for r in runs)
        out.append(f"- Did not converge, {case[0]} {rule_name(case[1], case[2])} "
                   f"{fmt_s(case[3])}: " + ", ".join(
                       f"{r['elements']} el. {r['status']} at λ = {r['load_factor']:.3g}"
                       for r in runs)
                   + f" (the {RETRY_STEPS}-step retries; the {LOAD_STEPS}-step attempts "
                   f"stopped within {moved:.1e} of the same load factors"
                   + (", so it is not a step-size problem" if moved < 1e-2 else "")
                   + "). The solver reports a limit or bifurcation point there: a singular "
                   "tangent, or a step failing at the smallest step size.")

    # Cost.
    big = [r for r in rows if r["role"] == "table" and r["elements"] == elements[-1]
           and r["status"] == "converged"]
    if big:
        lo = min(big, key=lambda r: r["wall_time_s"])
        hi = max(big, key=lambda r: r["wall_time_s"])
        out.append(f"- Cost at {elements[-1]} elements: {fmt_ms(lo['wall_time_s'])}–"
                   f"{fmt_ms(hi['wall_time_s'])} ms per solve; the slowest is {hi['scene']} "
                   f"{rule_name(hi['formulation'], hi['rule'])} {fmt_s(hi['slenderness'])} "
                   f"({hi['iterations']} Newton iterations, {hi['steps']} steps).")
    return "\n".join(out)


def write_md(path, rows, elements, reference, repetitions, command, study_seconds, loads):
    model, cpus = machine()
    by = index(rows)
    module = ancf._ancf.__file__
    built = datetime.datetime.fromtimestamp(os.path.getmtime(module)).strftime("%Y-%m-%d %H:%M")
    n_max = elements[-1]
    retried = [r for r in rows if r["load_steps"] != LOAD_STEPS]
    probes = [r for r in rows if r["role"] == "finer-mesh probe"]
    big = [r for r in rows if r["role"] == "table" and r["elements"] == n_max]
    out = [
        "# Membrane locking: tip error against element count and slenderness\n",
        "Written by `scripts/locking_study.py`; do not edit by hand. Rerun with\n\n"
        f"```sh\n{command}\n```\n",
        "## How it was run\n",
        f"Cantilever L = {L:g}, EI = {EI:g}, clamped at the start, loaded at the tip; "
        f"EA L²/EI = {', '.join(fmt_s(s) for s in SLENDERNESS)}; element counts "
        f"{', '.join(map(str, elements))}; every (formulation, rule) of `ancf.formulations()`. "
        "Newton (`solve_static`, solver newton, default `max_iterations` 50, `tolerance` 1e-10, "
        f"`min_step` 1e-4) with {LOAD_STEPS} uniform load steps; a run that did not converge "
        f"was tried once more with {RETRY_STEPS} ({len(retried)} run"
        f"{'s' if len(retried) != 1 else ''} were; the steps used are the csv's `load_steps`, "
        "the first attempt's outcome its `first_attempt`).\n",
        f"**Error** = |r_tip(n) − r_tip(ref)| / L, the Euclidean distance of the tip from the "
        f"tip of the same formulation, rule and slenderness on {reference} elements, so the "
        "extensible beam's own answer and the differences between the elastic models are not "
        f"error, only the discretization is. Observed order p {ORDER_FROM}→{ORDER_TO} = "
        f"log2(e({ORDER_FROM}) / e({ORDER_TO})) / 2. Growth with slenderness at a mesh = max "
        f"over EA L²/EI of e(EA L²/EI) / e({fmt_s(SLENDERNESS[0])}).\n",
        f"Timing: each table run was solved {repetitions} time{'s' if repetitions > 1 else ''} "
        f"and `wall_time_s` is {'the median of ' if repetitions > 1 else ''}the solver's own "
        "time (the solve only, not model building); reference runs were solved once.\n",
        f"Machine: {model}, {cpus} CPUs (shared, noisy; load average {loads[0]:.2f} at the "
        f"start, {loads[1]:.2f} at the end), `{os.path.relpath(module, REPO)}` (CMake Release "
        f"build, file dated {built}), git {git_revision(REPO)}; date "
        f"{datetime.date.today().isoformat()}.\n",
        "## Headline\n",
        f"Error at EA L²/EI = {fmt_s(HEADLINE_SLENDERNESS)}, and growth with slenderness at the "
        f"same mesh. **Target** (S1): at {fmt_s(HEADLINE_SLENDERNESS)} error ≤ "
        + " and ≤ ".join(f"{TARGET[n]:g} L at {n} elements" for n in TARGET)
        + f", and at those meshes growth ≤ {TARGET_GROWTH:g}. The max growth column is over "
        f"every mesh {elements[0]}–{n_max}.\n",
    ]
    for scene, spec in SCENES.items():
        out += [f"### {spec['title']}\n", headline_table(by, scene, elements) + "\n"]
    out += ["## Reading\n", reading(by, rows, elements, reference) + "\n",
            "## The reference mesh\n",
            f"Why {reference} elements: the next finer mesh, {2 * reference} elements, on S1 at "
            f"EA L²/EI = {fmt_s(SLENDERNESS[-1])}: "
            + ", ".join(f"{rule_name(r['formulation'], r['rule'])} *{r['status']}*"
                        + (f" at λ = {r['load_factor']:.3g}" if r["status"] != "converged"
                           else "") for r in probes)
            + (f". *singular* is the solver's pivot check rejecting the tangent; {reference} "
               "is therefore the finest mesh usable for every rule at every slenderness"
               if any(r["status"] == "singular" for r in probes) else "")
            + ". Per cell below: the reference tip (ux, uy); d = "
            f"|r_tip({reference}) − r_tip({reference // 2})|; p = "
            f"log2(|r_tip({reference // 2}) − r_tip({reference // 4})| / d), the order observed "
            "there; est. = d / (2^p − 1), the "
            "Richardson estimate of the reference's own error. An error in the tables is "
            "meaningful only well above est.; for a rule converging at second order the errors "
            f"at the finer meshes are also understated by the factor 1 − (n/{reference})² "
            f"({100 * (n_max / reference) ** 2:.0f} % at {n_max} elements).\n"]
    for scene, spec in SCENES.items():
        out += [f"### {spec['title']}\n", reference_table(by, scene, reference) + "\n"]
    out += ["## Error tables\n",
            "Error in units of L, 2 significant digits. A status in italics: the run did not "
            "converge; —: the run converged but its reference did not.\n"]
    for scene, spec in SCENES.items():
        out.append(f"### {spec['title']}\n")
        for f, q in RULES:
            out += [f"#### {scene} {rule_name(f, q)}\n",
                    error_table(by, scene, f, q, elements) + "\n"]
    out += ["## Wall time\n",
            md_table(["", "wall time"], [
                ["the whole study (solving, repeating, plotting)", f"{study_seconds:.0f} s"],
                [f"solver time of all {len(rows)} runs (one solve each)",
                 f"{sum(r['wall_time_s'] for r in rows):.1f} s"],
                [f"the {len(big)} runs with {n_max} elements",
                 f"{sum(r['wall_time_s'] for r in big):.2f} s"],
                [f"the {reference}-element reference runs",
                 f"{sum(r['wall_time_s'] for r in rows if r['elements'] == reference):.1f} s"]])
            + "\n",
            f"Per solve with {n_max} elements [ms] (a status: the attempt with {RETRY_STEPS} "
            "steps, which did not converge):\n",
            timing_table(by, elements) + "\n"]
    with open(path, "w") as f:
        f.write("\n".join(out))


def write_png(path, rows, elements):
    by = index(rows)
    fig, axes = plt.subplots(len(SCENES), len(RULES), figsize=(3.2 * len(RULES), 3.4 * len(SCENES)),
                             sharex=True, sharey=True, squeeze=False)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(SLENDERNESS)))
    n = np.array(elements, dtype=float)
    for i, scene in enumerate(SCENES):
        for j, (f, q) in enumerate(RULES):
            ax = axes[i][j]
            for s, color in zip(SLENDERNESS, colors):
                pts = [(m, error_of(by, scene, f, q, s, m)) for m in elements]
                pts = [(m, e) for m, e in pts if e]
                if pts:
                    ax.loglog(*zip(*pts), marker="o", markersize=3, color=color,
                              label=f"EA L²/EI = {fmt_s(s)}")
            # slope guides through a fixed point, so panels can be compared by eye
            ax.loglog(n, 1e-2 * (n / n[0]) ** -2, ":", color="gray", lw=0.8)
            ax.loglog(n, 1e-2 * (n / n[0]) ** -4, "--", color="gray", lw=0.8)
            if scene == "S1":
                ax.plot(list(TARGET), list(TARGET.values()), "kx", markersize=7)
            ax.set_xscale("log", base=2)
            ax.set_xticks(elements, [str(m) for m in elements], fontsize=7)
            ax.minorticks_off()
            ax.set_title(f"{scene} {SHORT[f]} {q}", fontsize=9)
            ax.grid(True, which="both", alpha=0.3)
            if i == len(SCENES) - 1:
                ax.set_xlabel("elements")
            if j == 0:
                ax.set_ylabel("tip error |r − r_ref| / L")
    handles, labels = axes[0][1].get_legend_handles_labels()
    handles += [plt.Line2D([], [], ls=":", color="gray"), plt.Line2D([], [], ls="--", color="gray"),
                plt.Line2D([], [], ls="", marker="x", color="k")]
    labels += ["slope −2", "slope −4", "S1 target at 1e9"]
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.05, 1, 1))
    fig.savefig(path, dpi=110)
    plt.close(fig)


# --- 4. Main ------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(REPO, "docs"),
                    help="folder for locking-study.{csv,md,png} (default: docs)")
    ap.add_argument("--quick", action="store_true",
                    help=f"element counts up to {QUICK_MAX_ELEMENTS}, a {QUICK_REFERENCE}-element "
                         "reference, one repetition")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    elements = [n for n in ELEMENTS if not args.quick or n <= QUICK_MAX_ELEMENTS]
    reference = QUICK_REFERENCE if args.quick else REFERENCE
    repetitions = 1 if args.quick else REPETITIONS
    command = "PYTHONPATH=build/python " + shlex.join(
        ["/usr/bin/python3", "scripts/locking_study.py"] + sys.argv[1:])
    # The table meshes, then the reference chain N/4, N/2, N (a mesh in both is solved once).
    meshes = [(n, "table") for n in elements]
    meshes += [(n, "reference") for n in (reference // 4, reference // 2, reference)
               if n not in elements]
    # Why not a finer reference: the next mesh, tried on S1 at the largest slenderness.
    probe = ("S1", SLENDERNESS[-1], 2 * reference)

    loads = [os.getloadavg()[0]]
    start = time.monotonic()
    rows = []
    for scene in SCENES:
        for f, q in RULES:
            for s in SLENDERNESS:
                for n, role in meshes:
                    r = solve(scene, f, q, s, n, repetitions if role == "table" else 1)
                    r["role"] = role
                    rows.append(r)
                    print(f"{scene} {f:17s} {q:11s} {fmt_s(s):4s} {n:5d}  {r['status']:13s} "
                          f"steps {r['load_steps']:2d}  tip ({r['ux']:+.10f}, {r['uy']:+.10f})  "
                          f"{fmt_ms(r['wall_time_s']):>5s} ms  {r['message']}",
                          file=sys.stderr, flush=True)
    for f, q in RULES:
        r = solve(probe[0], f, q, probe[1], probe[2], 1)
        r["role"] = "finer-mesh probe"
        rows.append(r)
        print(f"probe {probe[0]} {f} {q} {fmt_s(probe[1])} {probe[2]}: {r['status']}",
              file=sys.stderr, flush=True)
    set_errors(rows, reference)
    loads.append(os.getloadavg()[0])

    write_csv(os.path.join(args.out, "locking-study.csv"), rows, CSV_FIELDS)
    write_png(os.path.join(args.out, "locking-study.png"), rows, elements)
    study_seconds = time.monotonic() - start
    write_md(os.path.join(args.out, "locking-study.md"), rows, elements, reference, repetitions,
             command, study_seconds, loads)
    print(f"study took {study_seconds:.0f} s; wrote locking-study.csv, .md, .png in {args.out}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
