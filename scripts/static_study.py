#!/usr/bin/python3
"""Error against run time of the static solver on the S1 and S2 cantilevers.

Run from the repository root: PYTHONPATH=build/python /usr/bin/python3 scripts/static_study.py

Solves (in-process, with the `ancf` Python package) every combination of problem, formulation
(+ quadrature rule), solver and element count, compares the tip with the closed-form answers
of docs/reference-problems.md and writes, into --out (default docs/):

  static-study.csv   one row per run
  static-study.md    how it was run, one table per problem, observed convergence orders
  static-study.png   error against wall time, log-log, one panel per problem

Usage (Debian's Python, matplotlib from python3-matplotlib):

  PYTHONPATH=build/python /usr/bin/python3 scripts/static_study.py [--out docs] [--quick]

--quick runs element counts up to 32 only and each run once (for trying it out).

There is no per-run time limit (an in-process solve cannot be cut off): every run is simply
run. The slowest, S2 with Ceres at 256 elements, takes 1-2.5 s; the whole study ~50 s.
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

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from study_support import git_revision, machine, write_csv  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# --- 1. The study -------------------------------------------------------------------------

L, EI, EA = 1.0, 1.0, 1e7
ELEMENTS = [1, 2, 4, 8, 16, 32, 64, 128, 256]
QUICK_MAX_ELEMENTS = 32
REPETITIONS = 3
MAX_ITERATIONS = 50

# (formulation, quadrature); None = no rule given (the formulation's default rule).
FORMULATIONS = [
    ("chord_frame", None),
    ("gerstmayr_irschik", "gauss_5_3"),
    ("gerstmayr_irschik", "gauss_4_2"),
    ("berzeri_shabana", "gauss_5_3"),
]
DEFAULT_RULE = {"chord_frame": "exact"}  # what an omitted quadrature means (scene-format.md)
SHORT = {
    ("chord_frame", None): "cf",
    ("gerstmayr_irschik", "gauss_5_3"): "gi53",
    ("gerstmayr_irschik", "gauss_4_2"): "gi42",
    ("berzeri_shabana", "gauss_5_3"): "bs53",
}
SOLVERS = ["newton", "ceres"]

# S1: elastica, alpha = P L^2 / EI = 3 (docs/reference-problems.md, table S1).
S1_ALPHA = 3.0
S1_U_OVER_L = 0.2544201846
S1_W_OVER_L = 0.6032534411
# S2: tip moment M = 2 pi k EI / L, k = 1 (docs/reference-problems.md, S2).
S2_K = 1.0
S2_EXACT_TIP = (L * math.sin(2 * math.pi * S2_K) / (2 * math.pi * S2_K),
                L * (1 - math.cos(2 * math.pi * S2_K)) / (2 * math.pi * S2_K))

PROBLEMS = {
    "S1": {
        "title": "S1: cantilever, dead tip force [0, -3] (alpha = P L^2/EI = 3), 3 load steps",
        "load": ("force", (0, -S1_ALPHA * EI / L ** 2)),
        "load_steps": 3,
        "error_doc": "max(|u/L - 0.2544201846|, |w/L - 0.6032534411|), u = -ux, w = -uy of the tip",
        "error_label": "tip error max(|Δu|, |Δw|)/L [–]",
    },
    "S2": {
        "title": "S2: cantilever, tip moment 2π EI/L (k = 1, a full circle), 8 load steps",
        "load": ("moment", 2 * math.pi * S2_K * EI / L),
        "load_steps": 8,
        "error_doc": "|r_tip - r_exact|, r_exact = (L sin 2πk/(2πk), L(1 - cos 2πk)/(2πk)) = (0, 0)",
        "error_label": "tip position error |r − r_exact| [length, L = 1]",
    },
}


def cantilever(problem, formulation, rule, elements):
    """The model of one run, and its tip node."""
    b = ancf.ModelBuilder()
    c = b.add_beam("cantilever", direction=(1, 0), length=L, elements=elements, EA=EA, EI=EI,
                   formulation=formulation, quadrature=rule or "")
    b.add_support("clamp", b.start(c))
    kind, value = PROBLEMS[problem]["load"]
    b.add_load(kind, node=b.end(c), value=value)
    return b.build(), b.end(c)


def tip_error(problem, result, tip):
    """Error of the tip node at the end of the load path."""
    if problem == "S1":
        ux, uy = result.displacement(tip)[-1]
        return max(abs(-ux / L - S1_U_OVER_L), abs(-uy / L - S1_W_OVER_L))
    v = result.model.raw_index(tip.beam, tip.node)
    x, y = result.x[-1, v:v + 2]
    return math.hypot(x - S2_EXACT_TIP[0], y - S2_EXACT_TIP[1])


def run_case(problem, formulation, rule, solver, elements, repetitions):
    model, tip = cantilever(problem, formulation, rule, elements)
    options = ancf.StaticOptions()
    options.solver, options.max_iterations = solver, MAX_ITERATIONS
    options.load_steps = PROBLEMS[problem]["load_steps"]
    r = ancf.solve_static(model, options)
    row = {"problem": problem, "formulation": formulation,
           "rule": rule if rule is not None else DEFAULT_RULE[formulation],
           "solver": solver, "elements": elements, "dofs": model.num_dofs, "status": r.status,
           "error": "", "wall_time_s": r.wall_time, "message": r.message}
    row.update({k: getattr(r, k) for k in ("iterations", "steps", "rejected_steps", "residual_norm")})
    if r.status == "converged":
        row["error"] = float(tip_error(problem, r, tip))
        times = [r.wall_time] + [s.wall_time for s in (ancf.solve_static(model, options)
                                                       for _ in range(1, repetitions))
                                 if s.status == "converged"]
        row["wall_time_s"] = statistics.median(times)
    return row


# --- 2. Writing ---------------------------------------------------------------------------

CSV_FIELDS = ["problem", "formulation", "rule", "solver", "elements", "dofs", "status",
              "error", "wall_time_s", "iterations", "steps", "rejected_steps", "residual_norm"]


def fmt_err(x):
    return f"{x:.2e}"


def fmt_ms(seconds):
    ms = 1000 * seconds
    return f"{ms:.3g}" if ms < 100 else f"{ms:.0f}"


def problem_table(rows, problem, elements):
    groups = [(f, q, s) for (f, q) in FORMULATIONS for s in SOLVERS]
    by_key = {(r["formulation"], r["rule"], r["solver"], r["elements"]): r
              for r in rows if r["problem"] == problem}
    head = ["elements", "dofs"]
    for f, q, s in groups:
        g = f"{SHORT[(f, q)]} {s}"
        head += [f"{g}<br>error", f"{g}<br>time [ms]", f"{g}<br>iter."]
    lines = ["| " + " | ".join(head) + " |", "|" + "---:|" * len(head)]
    for n in elements:
        cells = [str(n), ""]
        for f, q, s in groups:
            r = by_key.get((f, q or DEFAULT_RULE[f], s, n))
            if r is None:
                cells += ["", "", ""]
                continue
            cells[1] = str(r["dofs"])
            if r["status"] == "converged":
                cells += [fmt_err(r["error"]), fmt_ms(r["wall_time_s"]), str(r["iterations"])]
            else:
                cells += [f"*{r['status']}*", "—", str(r["iterations"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def order_table(rows, problem, elements):
    pairs = [(n, 2 * n) for n in elements if n >= 8 and 2 * n in elements]
    head = ["formulation (newton)"] + [f"{a}→{b}" for a, b in pairs]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * len(pairs)]
    for f, q in FORMULATIONS:
        rule = q or DEFAULT_RULE[f]
        err = {r["elements"]: r["error"] for r in rows
               if r["problem"] == problem and r["formulation"] == f and r["rule"] == rule
               and r["solver"] == "newton" and r["status"] == "converged"}
        cells = [f"{f} {rule}"]
        for a, b in pairs:
            if a in err and b in err and err[a] > 0 and err[b] > 0:
                cells.append(f"{math.log2(err[a] / err[b]):.2f}")
            else:
                cells.append("—")
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_md(path, rows, elements, repetitions, command, study_seconds):
    model, cpus = machine()
    module = ancf._ancf.__file__
    built = datetime.datetime.fromtimestamp(os.path.getmtime(module)).strftime("%Y-%m-%d %H:%M")
    if repetitions == 1:
        timing = "Each converged run was run once; time is the solver's `wall_time_s`"
    else:
        timing = (f"Each converged run was run {repetitions} times in all; time is the median "
                  "of the solver's `wall_time_s`")
    out = [
        "# Static solver: error against run time\n",
        "Written by `scripts/static_study.py`; do not edit by hand. Rerun with\n\n"
        f"```sh\n{command}\n```\n",
        f"Cantilever L = {L:g}, EI = {EI:g}, EA = {EA:g}, clamped at the start, the tip tracked; "
        f"element counts {', '.join(map(str, elements))}; solvers newton and ceres; "
        f"`max_iterations` {MAX_ITERATIONS}; no time limit (every run solved in-process by the "
        "`ancf` Python package). "
        "References from `docs/reference-problems.md`; S1's is the inextensible elastica, "
        "so its error also holds the axial-strain effect, of order P/EA = 3e-7 (see there). "
        f"{timing} (the solve only, not model building). `chord_frame` runs omit "
        "`quadrature` (its default, `exact`).\n",
        f"Machine: {model}, {cpus} CPUs (shared, noisy), `{os.path.relpath(module, REPO)}` "
        f"(CMake Release build, file dated {built}), git {git_revision(REPO)}; "
        f"date {datetime.date.today().isoformat()}; the whole study took {study_seconds:.0f} s.\n",
        "Column groups: cf = chord_frame exact, gi53 = gerstmayr_irschik gauss_5_3, "
        "gi42 = gerstmayr_irschik gauss_4_2, bs53 = berzeri_shabana gauss_5_3; "
        "iter. = total solver iterations over all load steps. A status in italics "
        "means the run did not converge (no error, no time).\n",
    ]
    for p, spec in PROBLEMS.items():
        out += [f"## {spec['title']}\n", f"Error = {spec['error_doc']}.\n",
                problem_table(rows, p, elements) + "\n"]
    out += ["## Observed convergence order\n",
            "log2(err_n / err_2n) of the newton runs, over consecutive element counts "
            "from 8 up where both runs converged.\n"]
    for p in PROBLEMS:
        out += [f"### {p}\n", order_table(rows, p, elements) + "\n"]
    failed = [r for r in rows if r["status"] != "converged"]
    out.append("## Runs that did not converge\n")
    for r in failed:
        out.append(f"- {r['problem']} {r['formulation']} {r['rule']} {r['solver']} "
                   f"{r['elements']} elements: {r['status']}"
                   + (f" — {r['message']}" if r["message"] else ""))
    out.append("" if failed else "None.\n")
    with open(path, "w") as f:
        f.write("\n".join(out))


def write_png(path, rows):
    fig, axes = plt.subplots(1, 2, figsize=(12, 6))
    colors = {("chord_frame", "exact"): "tab:blue",
              ("gerstmayr_irschik", "gauss_5_3"): "tab:orange",
              ("gerstmayr_irschik", "gauss_4_2"): "tab:green",
              ("berzeri_shabana", "gauss_5_3"): "tab:red"}
    style = {"newton": ("-", "o"), "ceres": ("--", "s")}
    for ax, (p, spec) in zip(axes, PROBLEMS.items()):
        for f, q in FORMULATIONS:
            rule = q or DEFAULT_RULE[f]
            for s in SOLVERS:
                pts = sorted((r["elements"], r["wall_time_s"], r["error"]) for r in rows
                             if r["problem"] == p and r["formulation"] == f
                             and r["rule"] == rule and r["solver"] == s
                             and r["status"] == "converged" and r["error"] > 0)
                if not pts:
                    continue
                ls, mk = style[s]
                ax.loglog([t for _, t, _ in pts], [e for _, _, e in pts], linestyle=ls,
                          marker=mk, markersize=4, color=colors[(f, rule)],
                          label=f"{f} {rule}, {s}")
        ax.set_title(p + ": " + ("tip force, α = 3" if p == "S1" else "tip moment, k = 1"))
        ax.set_xlabel("wall time per solve [s] (median)")
        ax.set_ylabel(spec["error_label"])
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=4, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(path, dpi=130)
    plt.close(fig)


# --- 3. Main ------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(REPO, "docs"),
                    help="folder for static-study.{csv,md,png} (default: docs)")
    ap.add_argument("--quick", action="store_true",
                    help=f"element counts up to {QUICK_MAX_ELEMENTS}, one repetition")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    elements = [n for n in ELEMENTS if not args.quick or n <= QUICK_MAX_ELEMENTS]
    repetitions = 1 if args.quick else REPETITIONS
    command = "PYTHONPATH=build/python " + shlex.join(
        ["/usr/bin/python3", "scripts/static_study.py"] + sys.argv[1:])

    start = time.monotonic()
    rows = []
    for p in PROBLEMS:
        for f, q in FORMULATIONS:
            for s in SOLVERS:
                for n in elements:
                    r = run_case(p, f, q, s, n, repetitions)
                    rows.append(r)
                    err = fmt_err(r["error"]) if r["error"] != "" else "-"
                    print(f"{p} {f:17s} {r['rule']:9s} {s:6s} {n:4d}  {r['status']:13s} "
                          f"error {err:>9s}  {fmt_ms(r['wall_time_s']):>7s} ms  {r['message']}",
                          file=sys.stderr, flush=True)
    study_seconds = time.monotonic() - start

    write_csv(os.path.join(args.out, "static-study.csv"), rows, CSV_FIELDS)
    write_md(os.path.join(args.out, "static-study.md"), rows, elements, repetitions, command,
             study_seconds)
    write_png(os.path.join(args.out, "static-study.png"), rows)
    print(f"study took {study_seconds:.0f} s; wrote static-study.csv, .md, .png in {args.out}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
