#!/usr/bin/python3
# Run: PYTHONPATH=build/python /usr/bin/python3 scripts/long_run_study.py [--quick] > section.md
"""Long runs of D1 (the flexible pendulum) over 10 s and 100 s: every integrator, fixed steps
and error control, against a tight dopri5 reference (docs/dynamics-study.md, "Long runs").

Runs `scenes/d1_flexible_pendulum.json` in this process through the `ancf` package
(`ancf.read_scene`, then `ancf.simulate` with the scene's options and the fields named below
overridden) and writes:

  stdout        the section "## Long runs: D1 over 10 s and 100 s" as Markdown (its generated
                part: the hand-written reading that follows it in the doc is not touched)
  --png FILE    error against wall time, and the tip error against time (matplotlib)
  --doc FILE    optionally, the same section spliced into FILE between the markers
                <!-- long_run_study.py: begin --> and <!-- long_run_study.py: end -->
  stderr        progress

Reference: dopri5 at relative_tolerance 1e-11, absolute_tolerance 1e-13, every step recorded
(output_interval 0); its own error is its distance from the same run at 1e-10 / 1e-12. Both
are cached in --cache (an .npz under /tmp by default, keyed by the scene file, the compiled
module and the settings), so reruns skip them.

Comparison: every study run samples at output_interval 0.01. A sample lands on the first step
at or past the previous sample + 0.01 (src/dynamics/energy_balance.cc), so only fixed-step
runs sample at k * 0.01 (up to round-off); adaptive runs sample at their own step times. The
tip error is taken at each run's own sample times against the reference interpolated there:
4-point (cubic) Lagrange interpolation in the reference's steps (median 4e-5 s); its error,
estimated by interpolating every other reference step from the rest, is reported.

Time limit: a run is stopped by SIGALRM after TIMEOUT_S through the package's Ctrl-C path
(at its next accepted step) and recorded as "timeout"; a 100 s run that the 10 s run of the
same setting predicts to take more than SKIP_S is not started (reported as skipped).

--quick: 2 s and 5 s, a few settings, references at 1e-10 / 1e-9, each run once (for trying
the script out; do not paste its output into the doc).
"""

import argparse
import datetime
import hashlib
import math
import os
import signal
import statistics
import subprocess
import sys
import time

import numpy as np

try:
    import ancf
except ImportError as error:
    sys.exit(f"import ancf: {error}; run with PYTHONPATH=build/python (the top of this file)")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENE = os.path.join(REPO, "scenes", "d1_flexible_pendulum.json")
L = 1.2                      # the pendulum's length [m]

TIMES = [10.0, 100.0]
OUTPUT = 0.01                # the study runs' output_interval
STEPS = [5e-4, 2.5e-4, 1.25e-4]     # fixed steps; 5e-4 is the scene's
RTOLS = [1e-5, 1e-6, 1e-7, 1e-8]    # error control; absolute_tolerance stays 1e-9 (default)
REF_TOL = (1e-11, 1e-13)     # the reference
CHECK_TOL = (1e-10, 1e-12)   # its check
TIMEOUT_S = 300
SKIP_S = 120
REPETITIONS = 3              # a run faster than FAST_S is repeated and its median wall kept
FAST_S = 1.0
THRESHOLD = 0.01             # "t(err > 1 cm)": the first sample with a tip error above it [m]
WINDOW = 1.0                 # "max over [0, WINDOW]": where the references agree far better than any run
DIVERGENCE_LEVELS = [1e-6, 1e-4, 1e-2, 0.1, 1.0]   # of the two references [m]

# (key, label, integrator, rho_infinity or None, controls)
SCHEMES = [
    ("ga0", "gen-α ρ∞=0", "generalized_alpha", 0.0, ("fixed", "error")),
    ("ga05", "gen-α ρ∞=0.5", "generalized_alpha", 0.5, ("fixed", "error")),
    ("ga08", "gen-α ρ∞=0.8", "generalized_alpha", 0.8, ("fixed", "error")),
    ("ga1", "gen-α ρ∞=1", "generalized_alpha", 1.0, ("fixed", "error")),
    ("mid", "midpoint", "midpoint", None, ("fixed", "error")),
    ("em", "energy-momentum", "energy_momentum", None, ("fixed", "error")),
    ("rk4", "rk4", "rk4", None, ("fixed",)),
    ("dp5", "dopri5", "dopri5", None, ("error",)),
]
COLOR = {"ga0": "tab:brown", "ga05": "tab:orange", "ga08": "tab:cyan", "ga1": "tab:blue",
         "mid": "tab:green", "em": "tab:olive", "rk4": "tab:red", "dp5": "tab:purple"}


def log(msg):
    print(f"[{time.perf_counter() - START:7.1f} s] {msg}", file=sys.stderr, flush=True)


START = time.perf_counter()

# --- Running ------------------------------------------------------------------------------


class Timeout(Exception):
    pass


class Runner:
    def __init__(self, repetitions):
        self.scene = ancf.read_scene(SCENE)
        self.repetitions, self.count = repetitions, 0
        self.tip = f"pendulum_{self.scene.model.beam_elements(0)}"

    def once(self, overrides, timeout):
        """(status, message, result) of one ancf.simulate of the scene with `overrides`."""
        self.count += 1
        fired = []

        def alarm(*_):
            fired.append(True)
            raise Timeout()     # seen by the package's signal check between steps

        previous = signal.signal(signal.SIGALRM, alarm)
        s = self.scene
        try:
            signal.setitimer(signal.ITIMER_REAL, timeout)
            res = ancf.simulate(s.model, s.analysis.dynamic, s.analysis.initial, output=s.output,
                                **overrides)
            signal.setitimer(signal.ITIMER_REAL, 0)
        except ancf.InputError as e:
            return "refused", f"error: {e}", None
        except Timeout:
            return "timeout", f"stopped after {timeout} s", None
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)
        if res.interrupted and not fired:
            raise KeyboardInterrupt
        if res.interrupted:
            return "timeout", f"stopped after {timeout} s at t = {res.time_reached:g}", res
        return res.status, res.message, res

    def run(self, overrides, repeat=True, timeout=TIMEOUT_S):
        walls = []
        for _ in range(self.repetitions if repeat else 1):
            status, message, res = self.once(overrides, timeout)
            if res is None:
                break
            walls.append(res.wall_time)
            if status != "converged" or res.wall_time >= FAST_S:
                break
        return status, message, res, (statistics.median(walls) if walls else None)


def overrides_of(integrator, rho, control, param, end_time, output=OUTPUT, atol=None):
    o = {"integrator": integrator, "end_time": end_time, "output_interval": output,
         "step_control": control}
    if rho is not None:
        o["rho_infinity"] = rho
    if control == "fixed":
        o["time_step"] = param
    else:
        o["relative_tolerance"] = param       # the first step: the scene's 5e-4
        if atol is not None:
            o["absolute_tolerance"] = atol
    return o


# --- The reference ------------------------------------------------------------------------

def fingerprint(tol, end_time):
    h = hashlib.sha256()
    with open(SCENE, "rb") as f:
        h.update(f.read())
    module = ancf._ancf.__file__
    st = os.stat(module)
    h.update(f"{module} {st.st_size} {st.st_mtime_ns} {tol} {end_time}".encode())
    return h.hexdigest()[:16]


def reference(runner, tol, end_time, cache):
    """dopri5 at `tol`, every step: dict of arrays t, ux, uy, kinetic, strain, total, and its
    summary; from the cache when it holds this run."""
    key = fingerprint(tol, end_time)
    name = f"ref_{key}"
    store = dict(np.load(cache)) if os.path.exists(cache) else {}
    if name + "_t" in store:
        log(f"reference dopri5 rtol {tol[0]:g}, {end_time:g} s: from {cache}")
        ref = {k: store[f"{name}_{k}"] for k in ("t", "ux", "uy", "kinetic", "strain", "total")}
        ref.update({k: float(v) for k, v in zip(("wall", "steps", "rejected"), store[name + "_info"])})
        return ref
    log(f"reference dopri5 rtol {tol[0]:g}, atol {tol[1]:g}, {end_time:g} s, every step ...")
    status, message, res, wall = runner.run(
        overrides_of("dopri5", None, "error", tol[0], end_time, output=0, atol=tol[1]), repeat=False,
        timeout=3600)
    if status != "converged":
        sys.exit(f"the reference did not converge: {status} {message}")
    s = res.series
    t = s["t"]
    keep = np.concatenate([[True], np.diff(t) > 0])   # (no repeated times expected)
    ref = {"t": t[keep], "ux": s[f"{runner.tip}_ux"][keep], "uy": s[f"{runner.tip}_uy"][keep],
           "kinetic": s["kinetic"][keep], "strain": s["strain"][keep], "total": s["total"][keep],
           "wall": wall, "steps": float(res.steps), "rejected": float(res.rejected_steps)}
    del res, s
    for k in ("t", "ux", "uy", "kinetic", "strain", "total"):
        store[f"{name}_{k}"] = ref[k]
    store[name + "_info"] = np.array([ref["wall"], ref["steps"], ref["rejected"]])
    np.savez(cache, **store)
    log(f"  {int(ref['steps'])} steps (+{int(ref['rejected'])} rejected), {wall:.1f} s; cached in {cache}")
    return ref


def lagrange4(t, y, tq):
    """y (1-D, at increasing t) at tq by the cubic through the 4 nearest samples."""
    n = len(t)
    i = np.searchsorted(t, tq)
    j0 = np.clip(i - 2, 0, n - 4)
    idx = j0[:, None] + np.arange(4)
    T, Y = t[idx], y[idx]
    out = np.zeros(len(tq))
    for k in range(4):
        w = np.ones(len(tq))
        for m in range(4):
            if m != k:
                w *= (tq - T[:, m]) / (T[:, k] - T[:, m])
        out += w * Y[:, k]
    return out


def ref_tip(ref, tq):
    return np.stack([lagrange4(ref["t"], ref["ux"], tq), lagrange4(ref["t"], ref["uy"], tq)], axis=1)


def interpolation_error(ref, end_time):
    """Largest error of ref_tip between steps, estimated: every other step interpolated from
    the others (twice the spacing) is off by about 16 times what the full grid leaves."""
    t = ref["t"]
    w = t <= end_time
    t, ux, uy = t[w], ref["ux"][w], ref["uy"][w]
    even, odd = slice(0, None, 2), slice(1, None, 2)
    ex = lagrange4(t[even], ux[even], t[odd]) - ux[odd]
    ey = lagrange4(t[even], uy[even], t[odd]) - uy[odd]
    e = np.hypot(ex, ey)
    return float(np.max(e)) / 16, float(np.median(e)) / 16


def energy_figures(kinetic, strain, total):
    """(largest rise, largest drop) of `total` from its first value, over the energy in play
    max(kinetic, strain) over the samples; and the energy in play."""
    play = float(np.max(np.maximum(kinetic, strain)))
    d = total - total[0]
    return max(0.0, float(np.max(d))) / play, max(0.0, float(-np.min(d))) / play, play


# --- The study ----------------------------------------------------------------------------

def measure(runner, ref, key, label, integrator, rho, control, param, end_time, predicted=None):
    row = {"key": key, "label": label, "integrator": integrator, "rho": rho, "control": control,
           "param": param, "T": end_time}
    if predicted is not None and predicted > SKIP_S:
        row.update(status="skipped", message=f"predicted {predicted:.0f} s from the {TIMES[0]:g} s run "
                   f"(more than {SKIP_S} s)", wall=None)
        log(f"{end_time:g} s {label} {control} {param:g}: skipped (predicted {predicted:.0f} s)")
        return row
    status, message, res, wall = runner.run(overrides_of(integrator, rho, control, param, end_time))
    row.update(status=status, message=message, wall=wall)
    if res is None:
        log(f"{end_time:g} s {label} {control} {param:g}: {status} {message}")
        return row
    s = res.series
    t = s["t"]
    tip = np.stack([s[f"{runner.tip}_ux"], s[f"{runner.tip}_uy"]], axis=1)
    err = np.linalg.norm(tip - ref_tip(ref, t), axis=1)
    rise, drop, play = energy_figures(s["kinetic"], s["strain"], s["total"])
    above = np.nonzero(err > THRESHOLD)[0]
    win = t <= WINDOW + 1e-9
    play_ = play if play > 0 else 1.0
    row.update(err_window=float(np.max(err[win])) if t[-1] >= WINDOW - 1e-9 else None,
               energy_series=(s["total"] - s["total"][0]) / play_,
               steps=res.steps, rejected=res.rejected_steps, energy_rejected=res.energy_rejected_steps,
               smallest=res.smallest_step, largest=res.largest_step, iterations=res.iterations,
               factorizations=res.factorizations, energy_drift=res.energy_drift,
               time_reached=res.time_reached, warning=getattr(res, "warning", ""),
               err_max=float(np.max(err)), err_end=float(err[-1]),
               t_threshold=float(t[above[0]]) if len(above) else None,
               rise=rise, drop=drop, play=play, t_series=t, err_series=err)
    log(f"{end_time:g} s {label} {control} {param:g}: {status} t {res.time_reached:g} wall {wall:.3g} "
        f"steps {res.steps} (+{res.rejected_steps}) err max {row['err_max']:.2e} end {row['err_end']:.2e} "
        f"rise {rise:.1e} drop {drop:.1e} {message[:80]}")
    return row


def study(runner, ref, times, steps, rtols):
    rows = []
    for T in times:
        for key, label, integrator, rho, controls in SCHEMES:
            for control in controls:
                for p in (steps if control == "fixed" else rtols):
                    predicted = None
                    if T != times[0]:
                        prev = [r for r in rows if r["T"] == times[0] and r["key"] == key
                                and r["control"] == control and r["param"] == p]
                        if prev and prev[0].get("wall"):
                            predicted = prev[0]["wall"] * T / times[0]
                    rows.append(measure(runner, ref, key, label, integrator, rho, control, p, T, predicted))
    return rows


def divergence(ref, chk, end_time):
    """|tip_ref - tip_chk| at k * OUTPUT up to end_time."""
    tq = np.arange(0, end_time + OUTPUT / 2, OUTPUT)
    tq = tq[tq <= min(ref["t"][-1], chk["t"][-1])]
    return tq, np.linalg.norm(ref_tip(ref, tq) - ref_tip(chk, tq), axis=1)


def first_above(t, e, level):
    i = np.nonzero(e > level)[0]
    return float(t[i[0]]) if len(i) else None


def growth_rate(t, e, lo=1e-8, hi=1e-3):
    """Least-squares slope of ln e against t while e grows from lo to hi (the first passage):
    the largest Lyapunov exponent, roughly. None if the window is too short."""
    t0, t1 = first_above(t, e, lo), first_above(t, e, hi)
    if t0 is None or t1 is None or t1 - t0 < 0.5:
        return None
    w = (t >= t0) & (t <= t1) & (e > 0)
    # the envelope: the running maximum (e oscillates with the motion)
    env = np.maximum.accumulate(e[w])
    return float(np.polyfit(t[w], np.log(env), 1)[0])


# --- Writing ------------------------------------------------------------------------------

def fe(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{digits}e}"


def fs(x):
    if x is None:
        return "–"
    return f"{x:.3g}" if x < 100 else f"{x:.0f}"


def setting(r):
    return f"h = {r['param']:g}" if r["control"] == "fixed" else f"rtol = {r['param']:g}"


def status_cell(r):
    if r["status"] == "converged":
        return "completes"
    if r["status"] == "skipped":
        return "*skipped*"
    if r["status"] in ("refused", "timeout") and "t_series" not in r:
        return f"*{r['status']}*"
    return f"**stops at t = {r['time_reached']:.4g}** ({short_reason(r['message'])})"


def short_reason(message):
    m = message
    if "energy balance is lost" in m and "lost, not gained" in m:
        return "energy balance lost: dissipated"
    if "energy balance is lost" in m:
        return "energy balance lost: gained"
    if "max_steps" in m:
        return "max_steps reached"
    if "Newton" in m:
        return "Newton failed"
    if "timeout" in m or "stopped after" in m:
        return "timeout"
    return m[:60]


def machine():
    model = "unknown"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return model


def nproc():
    try:
        return subprocess.run(["nproc"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return str(len(os.sched_getaffinity(0)))


def uptime():
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "?"


def git_head():
    try:
        git = ["git", "-C", REPO]
        head = subprocess.run(git + ["rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip()
        dirty = subprocess.run(git + ["status", "--porcelain", "--", "src", "include", "python",
                                      "generated", "codegen", "CMakeLists.txt"],
                               capture_output=True, text=True).stdout.strip()
        return head + (" with uncommitted changes to the sources" if dirty else "")
    except OSError:
        return "?"


def write_section(w, args, rows, refs, div, info, total_s, loads, png):
    times = sorted({r["T"] for r in rows})
    ref_tol, chk_tol = args.ref_tol, args.check_tol
    w("## Long runs: D1 over 10 s and 100 s\n" if not args.quick else
      f"## Long runs (quick): D1 over {' s and '.join(f'{T:g}' for T in times)} s\n")
    w("<!-- long_run_study.py: begin -->")
    w("Written by `scripts/long_run_study.py` (not by `scripts/dynamics_study.py`, which rewrites "
      "the rest of this file: splice this part back with `--doc docs/dynamics-study.md`). Rerun "
      "with\n")
    w("```sh\nPYTHONPATH=build/python /usr/bin/python3 scripts/long_run_study.py "
      "--doc docs/dynamics-study.md\n```\n")
    w(f"Machine: {machine()}, {nproc()} cores (`nproc`), a VM shared with other jobs; "
      f"`uptime` at the start: `{loads[0]}`; at the end: `{loads[1]}`. ancf {ancf.__version__}, "
      f"git {git_head()}; date {datetime.date.today().isoformat()}. The whole study "
      f"({args.runner_count} runs of `ancf.simulate`, "
      f"{'the two references included' if info['ref_computed'] else 'the references read from the cache'}) took "
      f"{total_s:.0f} s. Wall time = the result's `wall_time` (the integration, the series in memory); "
      f"a run under {FAST_S:g} s was run {args.repetitions} times and the median is shown.\n")
    w(f"Scene: `scenes/d1_flexible_pendulum.json` as committed (8 gerstmayr_irschik elements, "
      f"L = {L}, pinned, gravity, released horizontal at rest), with `end_time`, `integrator`, "
      f"`rho_infinity`, `step_control`, `time_step` (fixed) or `relative_tolerance` (error "
      f"control; `absolute_tolerance` the default 1e-9, the first step the scene's 5e-4) and "
      f"`output_interval` = {OUTPUT:g} changed. Fixed: `\"step_control\": \"fixed\"` (a step whose "
      f"Newton iteration fails is still halved and regrown); error: `\"step_control\": \"error\"` "
      f"(what `automatic` means for all but rk4). The headline fixed step is the scene's "
      f"h = 5e-4.\n")
    rmax, rmed = info["interp"]
    w(f"**Reference**: dopri5, relative_tolerance {ref_tol[0]:g}, absolute_tolerance {ref_tol[1]:g}, "
      f"over {max(times):g} s with every step recorded ({int(refs['ref']['steps'])} steps, "
      f"+{int(refs['ref']['rejected'])} rejected, {refs['ref']['wall']:.0f} s); the check, "
      f"{chk_tol[0]:g} / {chk_tol[1]:g}: {int(refs['chk']['steps'])} steps, {refs['chk']['wall']:.0f} s. "
      f"The tip error of a run is |r_tip − r_ref| at the run's own sample times (fixed steps: "
      f"k · {OUTPUT:g}; error control and dopri5: the first step past the previous sample + "
      f"{OUTPUT:g}), the reference interpolated there by the cubic through its 4 nearest steps "
      f"(median step {info['ref_median_step']:.1e} s); that interpolation is off by at most "
      f"{rmax:.1e} m (median {rmed:.1e} m), estimated from every other step interpolated from the "
      f"rest, divided by 16. \"max\" is the largest over the samples, \"end\" at t = T; "
      f"\"t(> 1 cm)\" the first sample with a tip error above {THRESHOLD:g} m. Energy: the balance "
      f"`total` (T + U − W_gravity) at the samples; \"rise\" = max(total − total(0)), \"drop\" = "
      f"max(total(0) − total), both over the energy in play max over the samples of max(kinetic, "
      f"strain) (about {info['play']:.0f} J). Runs that stop: the figures cover the part computed.\n")

    # the reference's own error
    w(f"**The reference's own error and chaos.** |tip({ref_tol[0]:g}) − tip({chk_tol[0]:g})| at "
      f"k · {OUTPUT:g}:\n")
    tq, e = div
    cells = ["quantity"] + [f"t ≤ {T:g}" for T in times]
    w("| " + " | ".join(cells) + " |")
    w("|---|" + "---:|" * len(times))
    w(f"| largest difference for t ≤ {WINDOW:g} [m] | " + " | ".join(
        fe(float(np.max(e[tq <= WINDOW + 1e-9]))) for T in times) + " |")
    w("| largest difference [m] | " + " | ".join(fe(float(np.max(e[tq <= T + 1e-9]))) for T in times) + " |")
    w("| difference at t = T [m] | " + " | ".join(fe(float(e[np.argmin(abs(tq - T))])) for T in times) + " |")
    w("| reference energy rise / drop | " + " | ".join(
        f"{fe(info['ref_energy'][T][0], 1)} / {fe(info['ref_energy'][T][1], 1)}" for T in times) + " |")
    w("")
    w("First time the two references differ by more than: " + "; ".join(
        f"{lv:g} m: " + (f"t = {first_above(tq, e, lv):.2f} s" if first_above(tq, e, lv) is not None
                         else "never") for lv in DIVERGENCE_LEVELS)
      + (f". While it grows, the difference's running maximum grows as exp(λ t) with λ ≈ "
         f"{info['lambda']:.2f} 1/s (a factor 10 every {math.log(10) / info['lambda']:.1f} s), fitted from "
         f"1e-8 m to 1e-3 m." if info["lambda"] else ".") + "\n")

    for T in times:
        w(f"### D1 over {T:g} s\n")
        w(f"| integrator | steps | setting | status | wall [s] | steps | rejected (energy) | "
          f"smallest h | tip error max, t ≤ {WINDOW:g} [m] | tip error max [m] | tip error at T [m] | "
          f"t(> 1 cm) [s] | energy rise | energy drop |")
        w("|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
        for r in (r for r in rows if r["T"] == T):
            if "t_series" not in r:
                w(f"| {r['label']} | {r['control']} | {setting(r)} | {status_cell(r)} | "
                  f"{fs(r['wall'])} | | | | | | | | | |")
                continue
            small = fe(r["smallest"], 1) if r["integrator"] not in ("rk4", "dopri5") and r["control"] != "fixed" \
                or (r["control"] == "fixed" and r["smallest"] and r["smallest"] < 0.99 * r["param"]) else "–"
            w(f"| {r['label']} | {r['control']} | {setting(r)} | {status_cell(r)} | {fs(r['wall'])} | "
              f"{r['steps']} | {r['rejected']} ({r['energy_rejected']}) | {small} | "
              f"{fe(r['err_window'])} | {fe(r['err_max'])} | {fe(r['err_end'])} | "
              f"{'–' if r['t_threshold'] is None else format(r['t_threshold'], '.2f')} | "
              f"{fe(r['rise'], 1)} | {fe(r['drop'], 1)} |")
        w("")
    pairs = [(a, b) for a in rows for b in rows if a["T"] == times[0] and b["T"] == times[-1]
             and len(times) > 1 and (a["key"], a["control"], a["param"]) == (b["key"], b["control"], b["param"])
             and a.get("err_window") and b.get("err_window")]
    if pairs:
        def rel(sel):
            return max((abs(a["err_window"] / b["err_window"] - 1) for a, b in pairs if sel(a)), default=0.0)
        w(f"The {times[0]:g} s and {times[-1]:g} s runs of a setting take the same steps up to "
          f"t = {times[0]:g}, the end time entering only the last step (their tip errors for t ≤ "
          f"{WINDOW:g} differ by at most {rel(lambda a: a['key'] != 'dp5'):.1e} relative), except "
          f"dopri5's: its absolute tolerance on velocities is `absolute_tolerance` × L / `end_time` "
          f"(`src/solvers/error_control.cc`), so its {times[-1]:g} s runs hold the velocities "
          f"{times[-1] / times[0]:g} times more loosely where they are small (tip errors for t ≤ "
          f"{WINDOW:g} up to {rel(lambda a: a['key'] == 'dp5'):.1e} relative apart). The reference is "
          f"the one {max(times):g} s run for both tables.\n")
    stopped = [r for r in rows if r["status"] not in ("converged", "skipped")]
    if stopped:
        w("Runs that stop, and the tool's message:\n")
        for r in stopped:
            w(f"- {r['T']:g} s, {r['label']}, {r['control']}, {setting(r)}: `{r['message']}`")
        w("")
    skipped = [r for r in rows if r["status"] == "skipped"]
    if skipped:
        w("Not run: " + "; ".join(f"{r['T']:g} s {r['label']} {setting(r)} ({r['message']})"
                                  for r in skipped) + ".\n")
    if png:
        w(f"![D1 long runs: error against wall time; tip error against time]({os.path.basename(png)})\n")
    w("<!-- long_run_study.py: end -->")


def plot(path, rows, div):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib not available: no figure")
        return False
    times = sorted({r["T"] for r in rows})
    short, long_ = times[0], times[-1]
    fig, axes = plt.subplots(2, 2, figsize=(12, 8.5))

    def wall_plot(ax, T, field):
        for key, label, _, _, controls in SCHEMES:
            for control, marker, ls in (("fixed", "o", "-"), ("error", "s", "--")):
                sel = [r for r in rows if r["T"] == T and r["key"] == key and r["control"] == control
                       and field(r) is not None]
                good = sorted((r["wall"], field(r)) for r in sel if r["status"] == "converged")
                bad = [(r["wall"], field(r)) for r in sel if r["status"] != "converged"]
                if good:
                    ax.loglog(*zip(*good), marker=marker, ls=ls, color=COLOR[key], ms=4, lw=1,
                              label=f"{label}, {control}")
                if bad:
                    ax.loglog(*zip(*bad), marker="x", ls="none", color=COLOR[key], ms=8, mew=1.5)
        ax.set_xlabel(f"wall time of the {T:g} s run [s]")
        ax.grid(True, which="both", alpha=0.3)

    ax = axes[0][0]
    wall_plot(ax, short, lambda r: r.get("err_window"))
    ax.set_title(f"tip error, max over t ≤ {WINDOW:g} s, against the wall time of the {short:g} s run",
                 fontsize=9)
    ax.set_ylabel(f"max over t ≤ {WINDOW:g} s of |r_tip − r_ref| [m]")
    ax.legend(fontsize=6, ncol=2)
    ax = axes[0][1]
    wall_plot(ax, long_, lambda r: max(r["rise"], r["drop"], 1e-16) if "rise" in r else None)
    ax.set_title(f"energy balance over {long_:g} s: max |total − total(0)| / energy in play\n"
                 "(x: runs that stop, over the part computed)", fontsize=9)
    ax.set_ylabel("largest rise or drop / max(kinetic, strain)")
    tq, e = div
    ax = axes[1][0]
    w = tq <= short + 1e-9
    ax.semilogy(tq[w], np.maximum(e[w], 1e-16), color="black", lw=2, label="reference against its check")
    headline = [r for r in rows if r["T"] == long_ and "t_series" in r and
                ((r["control"] == "error" and r["param"] == 1e-7) or (r["control"] == "fixed" and r["param"] == 5e-4))]
    for r in headline:
        w = r["t_series"] <= short + 1e-9
        ax.semilogy(r["t_series"][w], np.maximum(r["err_series"][w], 1e-16), color=COLOR[r["key"]],
                    ls="-" if r["control"] == "fixed" else "--", lw=0.7, label=f"{r['label']}, {setting(r)}")
    ax.axhline(THRESHOLD, color="gray", ls=":", lw=1)
    ax.set_title(f"tip error against time, h = 5e-4 (solid) and rtol = 1e-7 (dashed), first {short:g} s",
                 fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("|r_tip − r_ref| [m]")
    ax.set_ylim(1e-12, 10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=6, ncol=2)
    ax = axes[1][1]
    for r in headline:
        ax.plot(r["t_series"][::5], r["energy_series"][::5], color=COLOR[r["key"]],
                ls="-" if r["control"] == "fixed" else "--", lw=0.8)
    ax.set_yscale("symlog", linthresh=1e-8, linscale=0.5)
    ticks = [10.0 ** k for k in range(-8, 1, 2)]
    ax.set_yticks([-x for x in ticks[::-1]] + [0] + ticks)
    ax.set_yticklabels([f"−1e{k}" for k in range(0, -9, -2)] + ["0"] + [f"1e{k}" for k in range(-8, 1, 2)])
    ax.minorticks_off()
    ax.set_title(f"energy balance (total − total(0)) / energy in play over {long_:g} s, same runs", fontsize=9)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("(total − total(0)) / max(kinetic, strain)")
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=64)
    plt.close(fig)
    return True


def splice(doc, text):
    """Replace the generated part of the section in `doc` (between the markers), or append
    the whole section if it is not there."""
    begin, end = "<!-- long_run_study.py: begin -->", "<!-- long_run_study.py: end -->"
    with open(doc) as f:
        old = f.read()
    if begin in old and end in old:
        i, j = old.index(begin), old.index(end) + len(end)
        new = old[:i] + text[text.index(begin):text.index(end) + len(end)] + old[j:]
    else:
        new = old.rstrip("\n") + "\n\n" + text.rstrip("\n") + "\n"
    with open(doc, "w") as f:
        f.write(new)
    log(f"wrote the section into {doc}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cache", default="/tmp/ancf-long-run-reference.npz",
                    help="the references' .npz cache (default %(default)s)")
    ap.add_argument("--png", default=os.path.join(REPO, "docs", "dynamics-long-runs.png"),
                    help="the figure ('' for none; default %(default)s)")
    ap.add_argument("--doc", default=None, help="splice the section into this Markdown file")
    args = ap.parse_args()
    if args.quick:
        times, steps, rtols = [2.0, 5.0], [5e-4], [1e-5, 1e-7]
        args.ref_tol, args.check_tol = (1e-10, 1e-12), (1e-9, 1e-11)
        args.repetitions = 1
        if args.png == ap.get_default("png"):
            args.png = "/tmp/ancf-long-runs-quick.png"
    else:
        times, steps, rtols = TIMES, STEPS, RTOLS
        args.ref_tol, args.check_tol = REF_TOL, CHECK_TOL
        args.repetitions = REPETITIONS
    loads = [uptime()]
    runner = Runner(args.repetitions)
    ref = reference(runner, args.ref_tol, max(times), args.cache)
    chk = reference(runner, args.check_tol, max(times), args.cache)
    info = {"ref_computed": runner.count > 0}
    div = divergence(ref, chk, max(times))
    info["interp"] = interpolation_error(ref, max(times))
    info["ref_median_step"] = float(np.median(np.diff(ref["t"])))
    info["lambda"] = growth_rate(*div)
    info["ref_energy"] = {}
    for T in times:
        w = ref["t"] <= T + 1e-12
        info["ref_energy"][T] = energy_figures(ref["kinetic"][w], ref["strain"][w], ref["total"][w])
    info["play"] = info["ref_energy"][max(times)][2]
    log(f"references differ by {np.max(div[1]):.2e} m at most; interpolation error ≲ {info['interp'][0]:.1e} m")
    rows = study(runner, ref, times, steps, rtols)
    loads.append(uptime())
    total = time.perf_counter() - START
    args.runner_count = runner.count
    png = args.png if args.png and plot(args.png, rows, div) else None
    if png:
        log(f"wrote {png} ({os.path.getsize(png) // 1024} KB)")
    lines = []
    write_section(lines.append, args, rows, {"ref": ref, "chk": chk}, div, info, total, loads, png)
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.doc:
        splice(args.doc, text)
    log(f"done: {runner.count} runs, {total:.0f} s")


if __name__ == "__main__":
    main()
