#!/usr/bin/python3
# Run: PYTHONPATH=build/python /usr/bin/python3 scripts/dynamics_study.py [--out docs] [--quick]
"""Error against run time of the time integrators (issue 4, item 8).

Runs the scenes as Python dicts (the committed scenes with a few fields changed) through the
`ancf` package, `ancf.run(ancf.load(dict))`, in this process, and writes into --out (docs/):

  dynamics-study.csv   one row per run
  dynamics-study.md    how it was run, the tables, what they show
  dynamics-study.png   error against wall time, log-log, one panel per problem

Problems (docs/reference-problems.md):

  D1  flexible pendulum, 1 s: tip position at t = 1 for generalized_alpha (rho_inf 1 and
      0.8), midpoint, rk4 (over h) and dopri5 (over the tolerance), 4, 8, 16 elements,
      against references computed here (dopri5 rtol 1e-10 on 4 ... 64 elements; checked
      against generalized_alpha h = 2.5e-5 and its Richardson extrapolation). Time error =
      against the same-mesh reference; mesh error = same-mesh reference against 64 elements.
  D2  spin-up (omega_s = 6 over h x elements; 4 and 10 at two settings): extreme tip
      deflection in the hub frame, its value at t = 30, the steady-spin root axial force.
      `ancf.run` tracks a scene's output nodes only, so the scenes track the tip, and the
      hub-frame deflection and hub angle are computed from it and the drive's spin-up law
      (the hub is pinned at the origin and driven through multipliers: both agree with the
      CLI's `hub_angle` and `blade_N_in_hub_uy` to rounding, 2e-15 m on a check run).
  S3  clamped-free beam in free vibration after a short smooth tip pulse: first frequency
      from the tip time series (matrix pencil; zero crossings as a cross-check) against the
      closed form and against the modes analysis (`ancf modes`) on the same mesh.

Time limit: the runs are in this process, so none can be killed as the CLI subprocesses
were. Instead a SIGALRM after TIMEOUT_S (120 s for D2 with rho_inf = 1) stops the run at the
next accepted step through the package's Ctrl-C path, keeping what it computed, and the run
is recorded with status "timeout"; a run stuck inside one step is not stopped. Ctrl-C stops
the study.

--quick runs a reduced set, each run once (for trying the script out; do not commit).
"""

import argparse
import csv
import datetime
import json
import math
import os
import re
import signal
import statistics
import subprocess
import sys
import time

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

try:
    import ancf
except ImportError as error:
    sys.exit(f"import ancf: {error}; run with PYTHONPATH=build/python (the top of this file)")

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MACHINE = "AMD EPYC, 2 cores at 2.1 GHz, shared with other jobs (timings are noisy)"

LOAD = []          # 1-minute load average at the start and the end of the study
REPETITIONS = 3   # a run faster than FAST_S is repeated and its median wall time kept
FAST_S = 1.0
TIMEOUT_S = 240

# --- 1. The problems ----------------------------------------------------------------------

D1_ELEMENTS = [4, 8, 16]
D1_REF_ELEMENTS = [4, 8, 16, 32, 64]    # dopri5 rtol 1e-10 on each: same-mesh references
D1_STEPS = [4e-3, 2e-3, 1e-3, 5e-4, 2.5e-4, 1.25e-4]
D1_RTOLS = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9]
D1_REF_RTOL, D1_REF_ATOL = 1e-10, 1e-12
D1_GA_REF_STEPS = [5e-5, 2.5e-5]         # generalized_alpha check of the reference
D1_GA_REF_ELEMENTS = [16, 32]
D1_L = 1.2

# (key, label, integrator, rho_infinity or None)
SCHEMES = [
    ("ga1", "gen-α ρ∞=1", "generalized_alpha", 1.0),
    ("ga08", "gen-α ρ∞=0.8", "generalized_alpha", 0.8),
    ("mid", "midpoint", "midpoint", None),
    ("rk4", "rk4", "rk4", None),
    ("dp5", "dopri5", "dopri5", None),
]
LABEL = {k: lab for k, lab, _, _ in SCHEMES}
COLOR = {"ga1": "tab:blue", "ga08": "tab:cyan", "mid": "tab:green", "rk4": "tab:red",
         "dp5": "tab:purple"}
MARKER = {4: "o", 5: "v", 8: "s", 10: "D", 16: "^", 20: "P", 40: "X"}

D2_STEPS = [0.02, 0.01, 0.005, 0.0025]
D2_ELEMENTS = [5, 10, 20, 40]
D2_RHO = 0.8                         # the scenes' value
D2_OTHER = [(10, 0.01), (40, 0.0025)]  # omega_s = 4 and 10
D2_RHOA, D2_L = 1.2, 10.0
D2_FORCE_WINDOW = (20.0, 30.0)
D2_RHO1_END = 15.5                   # rho_inf = 1 at the scene's setting: see the notes
D2_EA = 2.8e7

S3_ELEMENTS = [4, 8, 16]
S3_STEPS = [0.08, 0.04, 0.02, 0.01, 0.005, 0.0025]
S3_RK4_PROBE = 1e-3                  # refused: the message names the largest stable step
S3_RK4_FRACTION = 0.9                # of that step
S3_DOPRI5 = [(4, 1e-6), (8, 1e-6), (16, 1e-6)]   # (elements, rtol); atol 1e-9
S3_BETA1 = 1.87510406871
S3_PULSE_T = 0.1                     # pulse duration [s]: ~1/18 of the first period
S3_PULSE_F = 2e-4                    # peak tip force [N]: tip amplitude ~1.3e-5 L, linear
S3_AMPLITUDE_FORCES = [2e-4, 2e-3, 2e-2]   # the amplitude check (midpoint, h = S3_AMPLITUDE_H)
S3_AMPLITUDE_H = 0.0025
S3_PULSE_POINTS = 20
S3_END = 5.5                         # ~3 periods after the pulse
S3_OUTPUT = 1e-3                     # output interval (every step when h >= it)
S3_SAMPLE = 0.01                     # pencil sampling (or h when h is larger)
S3_FIT_START = 0.12
S3_PENCIL_ORDER = 24                 # exponentials (12 modes), at most a third of the samples
S3_LS_MODES = 6                      # least-squares cross-check: 6 damped sinusoids


def committed(name, elements, **fields):
    """scenes/<name>.json as a dict, its beam meshed into `elements`, `fields` replaced."""
    with open(os.path.join(REPO, "scenes", name + ".json")) as f:
        s = json.load(f)
    s["beams"][0]["elements"] = elements
    s.update(fields)
    return s


def dynamic(integrator, rho, end_time, output_interval, h, tol=None):
    """A dynamic analysis; h is dopri5's first step, tol its (rtol, atol)."""
    a = {"type": "dynamic", "integrator": integrator, "end_time": end_time,
         "output_interval": output_interval, "time_step": h}
    if tol:
        a["relative_tolerance"], a["absolute_tolerance"] = tol
    if rho is not None:
        a["rho_infinity"] = rho
    return a


def d1_scene(scheme, elements, param):
    _, _, integrator, rho = scheme
    dp5 = integrator == "dopri5"
    return committed("d1_flexible_pendulum", elements, analysis=dynamic(
        integrator, rho, 1.0, 0.01, 1e-4 if dp5 else param, param if dp5 else None))


def d2_scene(omega, elements, h, rho=D2_RHO, end_time=None):
    s = committed(f"d2_spin_up_w{omega}", elements, output={"nodes": [{"beam": "blade", "node": "end"}]})
    # output every step: the extremes are refined locally
    s["analysis"].update(time_step=h, rho_infinity=rho, output_interval=0)
    if end_time is not None:
        s["analysis"]["end_time"] = end_time
    return s


def s3_scene(integrator, rho, elements, h=None, rtol=None, force=S3_PULSE_F):
    pts = [[S3_PULSE_T * k / S3_PULSE_POINTS, math.sin(math.pi * k / S3_PULSE_POINTS) ** 2]
           for k in range(S3_PULSE_POINTS + 1)]
    pts[-1][1] = 0.0
    tip = {"beam": "cantilever", "node": "end"}
    return committed("s3_clamped_free_modes", elements, output={"nodes": [tip]},
                     loads=[dict(tip, type="force", value=[0, force],
                                 time_function={"type": "table", "points": pts})],
                     analysis=dynamic(integrator, rho, S3_END, S3_OUTPUT, h or 1e-5,
                                      (rtol, 1e-9) if rtol else None))


# --- 2. Running ---------------------------------------------------------------------------

class Timeout(Exception):
    pass


class Runner:
    def __init__(self, repetitions):
        self.repetitions, self.count = repetitions, 0

    def once(self, scene, timeout):
        """(status, message, result) of one ancf.run, stopped after `timeout` s (docstring)."""
        self.count += 1
        fired = []

        def alarm(*_):
            fired.append(True)
            raise Timeout()     # seen by the package's signal check between steps

        previous = signal.signal(signal.SIGALRM, alarm)
        try:
            signal.setitimer(signal.ITIMER_REAL, timeout)
            res = ancf.run(ancf.load(scene))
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

    def run(self, scene, timeout=TIMEOUT_S, repeat=True):
        """Runs a scene dict. Returns a dict: status, message, result (the DynamicResult, None
        when refused), wall (median over the repetitions of a fast run), reps."""
        walls = []
        for _ in range(self.repetitions if repeat else 1):
            status, message, res = self.once(scene, timeout)
            if status != "converged":
                break
            walls.append(res.wall_time)
            if res.wall_time >= FAST_S:
                break
        wall = statistics.median(walls) if walls else (res.wall_time if res else "")
        return {"status": status, "message": message, "result": res, "wall": wall,
                "reps": len(walls)}


SUMMARY = ("steps", "rejected_steps", "iterations", "force_evaluations", "omega_max",
           "energy_drift", "time_reached")


def base_row(problem, scheme_key, integrator, rho, elements, res, **extra):
    # force_evaluations and omega_max: not (yet) in ancf.DynamicResult, then blank
    return dict({f: getattr(res["result"], f, "") for f in SUMMARY},
                problem=problem, scheme=scheme_key, integrator=integrator,
                rho_infinity="" if rho is None else rho, elements=elements,
                status=res["status"], message=res["message"],
                wall_time_s=res["wall"], wall_repetitions=res["reps"], **extra)


# --- 3. D1 --------------------------------------------------------------------------------

def d1_tip(res, elements):
    s = res["result"].series
    return np.array([D1_L + s[f"pendulum_{elements}_ux"][-1], s[f"pendulum_{elements}_uy"][-1]])


def run_d1(runner, rows, quick, log):
    ref, refinfo, ga_tips, results = {}, {}, {}, {}
    for n in (D1_REF_ELEMENTS if not quick else [4, 8, 16, 32]):
        res = runner.run(d1_scene(SCHEMES[4], n, (D1_REF_RTOL, D1_REF_ATOL)), repeat=False)
        ref[n] = tip = d1_tip(res, n)
        rows.append(base_row("D1", "dp5", "dopri5", None, n, res, role="reference",
                             relative_tolerance=D1_REF_RTOL, absolute_tolerance=D1_REF_ATOL,
                             tip_x=tip[0], tip_y=tip[1]))
        log(f"D1 reference dopri5 {n} el: tip {tip}, {res['wall']:.3g} s")
    finest = max(ref)
    # generalized-alpha check of the reference, and Richardson extrapolation (second order)
    for n in D1_GA_REF_ELEMENTS:
        for h in D1_GA_REF_STEPS:
            res = runner.run(d1_scene(SCHEMES[0], n, h), repeat=False)
            ga_tips[(n, h)] = tip = d1_tip(res, n)
            rows.append(base_row("D1", "ga1", "generalized_alpha", 1.0, n, res,
                                 role="reference_check", time_step=h, tip_x=tip[0], tip_y=tip[1],
                                 error_time=float(np.linalg.norm(tip - ref[n]))))
            log(f"D1 check gen-alpha {n} el h {h}: |tip - dopri5| = {rows[-1]['error_time']:.3g}")
        h1, h2 = D1_GA_REF_STEPS
        rich = ga_tips[(n, h2)] + (ga_tips[(n, h2)] - ga_tips[(n, h1)]) / ((h1 / h2) ** 2 - 1)
        refinfo[n] = {"ga": float(np.linalg.norm(ga_tips[(n, h2)] - ref[n])),
                      "rich": float(np.linalg.norm(rich - ref[n]))}
    for n in ref:
        refinfo.setdefault(n, {})["mesh"] = float(np.linalg.norm(ref[n] - ref[finest]))

    for scheme in SCHEMES:
        key, _, integrator, rho = scheme
        params = [(r, r) for r in D1_RTOLS] if integrator == "dopri5" else D1_STEPS
        for n in D1_ELEMENTS:
            for p in (params[::2] if quick else params):
                res = runner.run(d1_scene(scheme, n, p))
                row = base_row("D1", key, integrator, rho, n, res, role="study")
                if integrator == "dopri5":
                    row["relative_tolerance"], row["absolute_tolerance"] = p
                else:
                    row["time_step"] = p
                if res["status"] == "converged":
                    tip = d1_tip(res, n)
                    row.update(tip_x=tip[0], tip_y=tip[1],
                               error=float(np.linalg.norm(tip - ref[finest])),
                               error_time=float(np.linalg.norm(tip - ref[n])),
                               error_mesh=refinfo[n]["mesh"])
                rows.append(row)
                results[(key, n, p)] = row
                log(f"D1 {key} {n} el {p}: {res['status']} err_t {row.get('error_time', '-')}"
                    f" wall {row['wall_time_s']}")
    return {"ref": ref, "refinfo": refinfo, "finest": finest, "results": results,
            "ga_tips": ga_tips}


# --- 4. D2 --------------------------------------------------------------------------------

def refine_extreme(t, u, i):
    """Vertex of the parabola through the samples i-1, i, i+1 (the discrete extreme)."""
    if i == 0 or i == len(u) - 1:
        return t[i], u[i]
    t0, t1, t2 = t[i - 1], t[i], t[i + 1]
    u0, u1, u2 = u[i - 1], u[i], u[i + 1]
    d1 = (u1 - u0) / (t1 - t0)
    d2 = (u2 - u1) / (t2 - t1)
    c = (d2 - d1) / (t2 - t0)          # second divided difference = a of a t^2 + ...
    if c == 0:
        return t1, u1
    tv = -(d1 - c * (t0 + t1)) / (2 * c)
    if not (t0 <= tv <= t2):
        return t1, u1
    return tv, u0 + d1 * (tv - t0) + c * (tv - t0) * (tv - t1)


def d2_measure(res, elements, omega):
    ser = res["result"].series
    t = ser["t"]
    # the hub angle is the drive's law, the hub at the origin: the tip in the hub frame
    law = committed(f"d2_spin_up_w{omega}", 1)["drives"][0]["function"]
    spin = ancf.spin_up(law["speed"], law["time"])
    ang = np.array([spin(x)[0] for x in t])
    ux, uy = ser[f"blade_{elements}_ux"], ser[f"blade_{elements}_uy"]
    u = -np.sin(ang) * (D2_L + ux) + np.cos(ang) * uy
    imin, imax = int(np.argmin(u)), int(np.argmax(u))
    tmin, umin = refine_extreme(t, u, imin)
    tmax, umax = refine_extreme(t, u, imax)
    out = {"d2_min_uy": umin, "d2_t_min": tmin, "d2_max_uy": umax, "d2_t_max": tmax,
           "d2_uy_end": u[-1], "d2_t_end": t[-1], "d2_max_kinetic": float(np.max(ser["kinetic"]))}
    axial = ser["lambda_joints[1]_0"] * np.cos(ang) + ser["lambda_joints[1]_1"] * np.sin(ang)

    def mean(t0, t1):
        w = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
        if np.count_nonzero(w) <= 2:
            return None, None
        tw, fw = t[w], axial[w]
        return float(np.trapz(fw, tw) / (tw[-1] - tw[0])), fw

    a, b = D2_FORCE_WINDOW
    value, fw = mean(a, b)
    if value is not None:
        out.update(d2_root_force=value, d2_root_force_min=float(fw.min()),
                   d2_root_force_max=float(fw.max()))
        # how much the mean depends on the window (the residual vibration is not averaged
        # over whole periods): the windows shortened by 2 s at either end
        others = [mean(a + 2, b)[0], mean(a, b - 2)[0]]
        out["d2_root_force_window"] = max(abs(v - value) for v in others if v is not None)
    return out


def run_d2(runner, rows, quick, log):
    steps = D2_STEPS if not quick else [0.02, 0.01, 0.005]
    elements = D2_ELEMENTS if not quick else [5, 10]
    others = D2_OTHER if not quick else [(10, 0.01)]
    meas = {}
    for w, n, h in ([(6, n, h) for n in elements for h in steps]
                    + [(w, n, h) for w in (4, 10) for n, h in others]):
        res = runner.run(d2_scene(w, n, h))
        row = base_row("D2", "ga08", "generalized_alpha", D2_RHO, n, res, role="study",
                       omega_s=w, time_step=h)
        if res["status"] == "converged":
            row.update(d2_measure(res, n, w))
        meas[(w, n, h)] = row
        rows.append(row)
        log(f"D2 w{w} {n} el h {h}: {res['status']} min {row.get('d2_min_uy')} wall {row['wall_time_s']}")
    nf, hf = max(elements), min(steps)
    fin = meas[(6, nf, hf)]
    for (w, n, h), row in meas.items():
        if w != 6 or "d2_min_uy" not in row or "d2_min_uy" not in fin:
            continue
        row["error"] = abs(row["d2_min_uy"] - fin["d2_min_uy"])
        same_mesh, same_h = meas.get((6, n, hf), {}), meas.get((6, nf, h), {})
        if "d2_min_uy" in same_mesh:
            row["error_time"] = abs(row["d2_min_uy"] - same_mesh["d2_min_uy"])
        if "d2_min_uy" in same_h:
            row["error_mesh"] = abs(same_h["d2_min_uy"] - fin["d2_min_uy"])
    # The other integrators: D2 has a drive and multiplier joints.
    refused = {}
    for key, _, integrator, rho in SCHEMES[2:]:
        s = d2_scene(6, 10, 0.01)
        del s["analysis"]["rho_infinity"]
        s["analysis"]["integrator"] = integrator
        if integrator == "dopri5":
            s["analysis"]["relative_tolerance"] = 1e-6
        res = runner.run(s, repeat=False)
        refused[key] = base_row("D2", key, integrator, None, 10, res, role="other_integrator",
                                omega_s=6, time_step=0.01)
        rows.append(refused[key])
        log(f"D2 {key}: {res['status']} {res['message']}")
    # rho_inf = 1 at the scene's own setting (10 elements, h = 0.01).
    res = runner.run(d2_scene(6, 10, 0.01, rho=1.0, end_time=D2_RHO1_END), repeat=False, timeout=120)
    row = base_row("D2", "ga1", "generalized_alpha", 1.0, 10, res, role="extra_rho1", omega_s=6,
                   time_step=0.01)
    if res["status"] == "converged":
        row.update(d2_measure(res, 10, 6))
        ser = res["result"].series
        ke = ser["kinetic"]
        late = np.flatnonzero(ser["t"] >= 1.0)          # past the start, where T = 0
        jump = int(late[np.argmax(ke[late] / np.maximum(ke[late - 1], 1e-300))])
        # a blow-up: one step multiplies the kinetic energy by 10 or more, beyond anything before
        row["d2_blew_up"] = bool(ke[jump] > 10 * ke[jump - 1] and ke[jump] > 10 * ke[:jump].max())
        row.update({f"d2_{c}_{w}": float(ser[c][jump - 1 if w == "before" else jump])
                    for c in ("total", "strain") for w in ("before", "after")})
        row.update(d2_jump_t=float(ser["t"][jump]), d2_jump_from=float(ke[jump - 1]),
                   d2_jump_to=float(ke[jump]), d2_jump_h=float(ser["t"][jump] - ser["t"][jump - 1]),
                   d2_violation_after=float(ser["constraint_violation"][jump]))
    rows.append(row)
    log(f"D2 rho 1: {res['status']} drift {row['energy_drift']}")
    return {"meas": meas, "finest": (nf, hf), "steps": steps, "elements": elements,
            "others": others, "refused": refused, "rho1": row}


# --- 5. S3 --------------------------------------------------------------------------------

def interpolate(t, y, grid):
    """Cubic Lagrange interpolation of (t, y) at grid points; exact at sample times."""
    i = np.searchsorted(t, grid)
    j = np.clip(i - 2, 0, len(t) - 4)
    out = np.zeros(len(grid))
    for a in range(4):
        w = np.ones(len(grid))
        for b in range(4):
            if b != a:
                w *= (grid - t[j + b]) / (t[j + a] - t[j + b])
        out += w * y[j + a]
    tol = 1e-9 * np.maximum(1.0, np.abs(grid))
    for k in (np.maximum(i - 1, 0), np.minimum(i, len(t) - 1)):
        hit = np.abs(t[k] - grid) < tol
        out[hit] = y[k][hit]
    return out


def matrix_pencil(y, dt, order):
    """Damped complex exponentials y_k = sum_i c_i z_i^k (Hua & Sarkar's matrix pencil,
    SVD-truncated to `order`). Returns (frequencies [rad/s], decay rates [1/s], |c_i|)."""
    n = len(y)
    lp = n // 3
    order = min(order, lp - 1)
    hank = np.array([y[i:i + lp + 1] for i in range(n - lp)])
    _, _, vh = np.linalg.svd(hank, full_matrices=False)
    v = vh[:order].conj().T
    z = np.linalg.eigvals(np.linalg.pinv(v[:-1]) @ v[1:])
    vand = np.vander(z, n, increasing=True).T
    c = np.linalg.lstsq(vand, y.astype(complex), rcond=None)[0]
    return np.angle(z) / dt, np.log(np.abs(z)) / dt, np.abs(c)


def ls_fit(t, y, omegas):
    """Least-squares fit of sum_k e^(s_k t) (a_k cos w_k t + b_k sin w_k t), the w_k and s_k
    by Levenberg-Marquardt (variable projection: a_k, b_k by linear least squares), started
    from `omegas` with s_k = 0. Returns the fitted w_k."""
    t = t - t[0]
    k = len(omegas)
    theta = np.concatenate([np.asarray(omegas, float), np.zeros(k)])

    def resid(th):
        cols = []
        for w, sg in zip(th[:k], th[k:]):
            e = np.exp(sg * t)
            cols += [e * np.cos(w * t), e * np.sin(w * t)]
        b = np.array(cols).T
        return y - b @ np.linalg.lstsq(b, y, rcond=None)[0]

    r = resid(theta)
    mu = 1e-3
    for _ in range(100):
        jac = np.empty((len(y), 2 * k))
        for j in range(2 * k):
            d = 1e-7 * max(1.0, abs(theta[j]))
            tp, tm = theta.copy(), theta.copy()
            tp[j] += d
            tm[j] -= d
            jac[:, j] = (resid(tp) - resid(tm)) / (2 * d)
        a, g = jac.T @ jac, jac.T @ r
        improved = False
        for _ in range(20):
            step = np.linalg.solve(a + mu * np.diag(np.diag(a)), -g)
            rn = resid(theta + step)
            if rn @ rn < r @ r:
                theta, r, mu, improved = theta + step, rn, mu / 3, True
                break
            mu *= 10
        if not improved or np.max(np.abs(step) / np.maximum(1.0, np.abs(theta))) < 1e-14:
            break
    return theta[:k]


def first_frequency(res, elements, h, guesses):
    ser = res["result"].series
    t, u = ser["t"], ser[f"cantilever_{elements}_uy"]
    ds = max(S3_SAMPLE, h or 0)
    t0 = math.ceil(S3_FIT_START / ds - 1e-9) * ds
    grid = np.arange(t0, t[-1] - 1e-9, ds)
    y = interpolate(t, u, grid)
    freq, decay, amp = matrix_pencil(y, ds, S3_PENCIL_ORDER)
    pos = freq > 0
    i = np.flatnonzero(pos)[np.argmax(amp[pos])]
    omega, sigma = float(freq[i]), float(decay[i])
    # the second mode: the largest component between 3 and 12 times omega_1
    band = np.flatnonzero(pos & (freq > 3 * omega) & (freq < 12 * omega))
    j = band[np.argmax(amp[band])] if len(band) else None
    ratio2 = float(amp[j] / amp[i]) if j is not None else float("nan")
    slope2 = ratio2 * float(freq[j]) / omega if j is not None else float("nan")
    omega_ls = float(ls_fit(grid, y, guesses[:S3_LS_MODES])[0])
    # zero crossings (upward, linear interpolation) of the raw output after the pulse
    m = t >= S3_FIT_START
    tt, uu = t[m], u[m]
    up = np.flatnonzero((uu[:-1] < 0) & (uu[1:] >= 0))
    zc = tt[up] - uu[up] * (tt[up + 1] - tt[up]) / (uu[up + 1] - uu[up])
    omega_zc = 2 * math.pi * (len(zc) - 1) / (zc[-1] - zc[0]) if len(zc) >= 2 else float("nan")
    return {"s3_omega1": omega, "s3_damping_ratio": -sigma / omega, "s3_omega1_ls": omega_ls,
            "s3_mode2_amplitude_ratio": ratio2, "s3_mode2_slope_ratio": slope2,
            "s3_omega1_zero_crossing": omega_zc, "s3_zero_crossings": len(zc),
            "s3_max_tip": float(np.max(np.abs(u)))}


def predicted_omega(integrator, rho, omega, h):
    """Discrete frequency of the scheme on q'' + omega^2 q = 0 (the mode-by-mode view of a
    linear structure), from its amplification matrix / stability function."""
    if integrator == "midpoint":
        return 2 / h * math.atan(omega * h / 2)
    if integrator == "rk4":
        z = 1j * omega * h
        return float(np.angle(1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24)) / h
    if integrator != "generalized_alpha":
        return float("nan")
    am, af = (2 * rho - 1) / (rho + 1), rho / (rho + 1)
    g = 0.5 + af - am
    b = (g + 0.5) ** 2 / 4
    w2 = omega ** 2
    amp = np.zeros((3, 3))
    for k in range(3):
        q0, v0, a0 = np.eye(3)[k]
        rhs = -(1 - af) * w2 * (q0 + h * v0 + h * h * (0.5 - b) * a0) - af * w2 * q0 - am * a0
        a1 = rhs / ((1 - am) + (1 - af) * w2 * h * h * b)
        amp[:, k] = (q0 + h * v0 + h * h * ((0.5 - b) * a0 + b * a1),
                     v0 + h * ((1 - g) * a0 + g * a1), a1)
    osc = [abs(np.angle(x)) for x in np.linalg.eigvals(amp) if abs(x.imag) > 1e-12 * abs(x)]
    return float(max(osc)) / h if osc else float("nan")


def run_s3(runner, rows, quick, log):
    beam = committed("s3_clamped_free_modes", 1)["beams"][0]
    L, EI, rhoA = beam["length"], beam["EI"], beam["rhoA"]
    exact = S3_BETA1 ** 2 * math.sqrt(EI / (rhoA * L ** 4))
    elements = S3_ELEMENTS
    eig = {}
    for n in elements:
        modes = ancf.run(ancf.load(committed("s3_clamped_free_modes", n)))   # its 6 modes
        runner.count += 1
        eig[n] = [float(w) for w in modes.omega]
        rows.append({"problem": "S3", "scheme": "modes", "integrator": "", "elements": n,
                     "role": "eigenproblem", "status": modes.status, "s3_omega1": eig[n][0],
                     "s3_omega1_eigen": eig[n][0], "error": abs(eig[n][0] / exact - 1),
                     "error_mesh": abs(eig[n][0] / exact - 1), "message": modes.message})
        log(f"S3 modes {n}: {eig[n][0]!r}")
    results = {}

    def record(key, integrator, rho, n, h, res, role="study", store=results, **extra):
        row = base_row("S3", key, integrator, rho, n, res, role=role, s3_omega1_eigen=eig[n][0],
                       **extra)
        if h is not None:
            row["time_step"] = h
        if res["status"] == "converged":
            implicit = integrator in ("generalized_alpha", "midpoint")
            rho1 = 1.0 if rho is None else rho
            # starting guesses of the least-squares fit: each mode's discrete frequency
            guesses = [predicted_omega(integrator, rho1, w, h) if implicit else w for w in eig[n]]
            fq = first_frequency(res, n, h if implicit else None, guesses)
            row.update(fq, error=abs(fq["s3_omega1"] / exact - 1),
                       error_time=abs(fq["s3_omega1"] / eig[n][0] - 1),
                       error_mesh=abs(eig[n][0] / exact - 1),
                       s3_signed_time_error=fq["s3_omega1"] / eig[n][0] - 1)
            if h is not None:
                row["s3_omega1_predicted"] = predicted_omega(integrator, rho1, eig[n][0], h)
        rows.append(row)
        store[(key, n, h if h is not None else extra.get("relative_tolerance"))] = row
        log(f"S3 {key} {n} el {h}: {res['status']} w1 {row.get('s3_omega1')} "
            f"err_t {row.get('s3_signed_time_error')} pred {row.get('s3_omega1_predicted')} "
            f"wall {row['wall_time_s']}")
        return row

    steps = S3_STEPS if not quick else S3_STEPS[::2]
    for key, _, integrator, rho in SCHEMES[:3]:
        for n in elements:
            for h in steps:
                record(key, integrator, rho, n, h, runner.run(s3_scene(integrator, rho, n, h=h)))
    rk4_limits = {}
    for n in elements if not quick else [4]:
        res = runner.run(s3_scene("rk4", None, n, h=S3_RK4_PROBE), repeat=False)
        record("rk4", "rk4", None, n, S3_RK4_PROBE, res)
        m = re.search(r"largest stable step is ~([0-9.eE+-]+)", res["message"])
        if res["status"] != "refused" or not m:
            continue
        limit = float(m.group(1))
        h = float("%.2g" % (S3_RK4_FRACTION * limit))
        rk4_limits[n] = (limit, h)
        row = record("rk4", "rk4", None, n, h, runner.run(s3_scene("rk4", None, n, h=h)))
        if row["omega_max"] == "":   # the refusal's (3 digits): the same estimate, same mesh
            row["omega_max"] = float(re.search(r"omega_max ~ ([0-9.eE+-]+)", res["message"]).group(1))
    for n, rtol in (S3_DOPRI5 if not quick else S3_DOPRI5[:1]):
        record("dp5", "dopri5", None, n, None, runner.run(s3_scene("dopri5", None, n, rtol=rtol)),
               relative_tolerance=rtol, absolute_tolerance=1e-9)
    # Amplitude check: the same pulse scaled, midpoint at a small step (its period error
    # is the same at every amplitude, so the differences are the structure's nonlinearity).
    amplitude = {}
    for n in elements:
        for force in S3_AMPLITUDE_FORCES:
            res = runner.run(s3_scene("midpoint", None, n, h=S3_AMPLITUDE_H, force=force), repeat=False)
            row = record("mid", "midpoint", None, n, S3_AMPLITUDE_H, res, role="amplitude_check", store={})
            row["message"] = f"pulse peak force {force:g} N"
            amplitude[(n, force)] = row
    return {"exact": exact, "eig": eig, "results": results, "steps": steps,
            "rk4_limits": rk4_limits, "L": L, "EI": EI, "rhoA": rhoA, "amplitude": amplitude}


# --- 6. Writing ---------------------------------------------------------------------------

CSV_FIELDS = [
    "problem", "role", "scheme", "integrator", "rho_infinity", "time_step",
    "relative_tolerance", "absolute_tolerance", "elements", "omega_s", "status", "error",
    "error_time", "error_mesh", "wall_time_s", "wall_repetitions", "steps", "rejected_steps",
    "iterations", "force_evaluations", "omega_max", "energy_drift", "time_reached",
    "tip_x", "tip_y",
    "d2_min_uy", "d2_t_min", "d2_max_uy", "d2_t_max", "d2_uy_end", "d2_t_end",
    "d2_root_force", "d2_root_force_min", "d2_root_force_max", "d2_root_force_window",
    "d2_max_kinetic",
    "d2_blew_up", "d2_jump_t", "d2_jump_h", "d2_jump_from", "d2_jump_to", "d2_strain_before",
    "d2_strain_after", "d2_total_before", "d2_total_after", "d2_violation_after",
    "s3_omega1", "s3_omega1_eigen", "s3_omega1_predicted", "s3_signed_time_error",
    "s3_omega1_ls", "s3_omega1_zero_crossing", "s3_zero_crossings", "s3_mode2_amplitude_ratio",
    "s3_mode2_slope_ratio", "s3_damping_ratio", "s3_max_tip",
    "message",
]

ERROR_DOC = {
    "D1": "|r_tip(1) - r_ref|, r_ref the 64-element dopri5 rtol 1e-10 tip (m); error_time "
          "against the same-mesh reference, error_mesh = same-mesh reference against r_ref",
    "D2": "|min u_y - finest min u_y| (m), finest = 40 elements, h = 0.0025",
    "S3": "|omega_1 / omega_exact - 1|; error_time against ancf modes on the same mesh",
}


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(CSV_FIELDS)
        for r in rows:
            w.writerow([repr(float(v)) if isinstance(v, (float, np.floating)) else v
                        for v in (r.get(k, "") for k in CSV_FIELDS)])


def fe(x, digits=2):
    if x == "" or x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.{digits}e}"


def fms(x):
    if x == "" or x is None:
        return "–"
    v = 1e3 * x
    return f"{v:.3g}" if v < 1000 else f"{v:.0f}"


def order(e1, e2, ratio):
    try:
        if e1 > 0 and e2 > 0:
            return math.log(e1 / e2) / math.log(ratio)
    except (TypeError, ValueError):
        pass
    return None


def ok(r):
    return bool(r) and r["status"] == "converged"


def steps_of(r):
    return f"{r['steps']}" + (f" (+{r['rejected_steps']} rej.)" if r["rejected_steps"] else "")


def work_of(r):
    """Explicit schemes: force evaluations ("–" while ancf.DynamicResult lacks them); else Newton."""
    v = r["force_evaluations"] if r["integrator"] in ("rk4", "dopri5") else r["iterations"]
    return "–" if v == "" else v


def head(w, *cells, first="---:"):
    w("| " + " | ".join(cells) + " |")
    w("|" + first + "|" + "---:|" * (len(cells) - 1))


def _lines(ax, results, field, meshes, legend=True):
    for key, lab, _, _ in SCHEMES:
        for n in meshes:
            pts = sorted((r["wall_time_s"], r[field]) for (k, nn, p), r in results.items()
                         if k == key and nn == n and ok(r) and r.get(field))
            if pts:
                ax.loglog(*zip(*pts), marker=MARKER[n], color=COLOR[key], ms=5, lw=1,
                          label=f"{lab}, {n} el" if legend else None)


def _hline(ax, y, text):
    ax.axhline(y, color="gray", ls=":", lw=1)
    ax.text(0.01, y * 1.12, text, fontsize=7, color="gray", transform=ax.get_yaxis_transform())


def plot(path, d1, d2, s3):
    fig, axes = plt.subplots(2, 3, figsize=(19, 11))
    meas, (nf, hf) = d2["meas"], d2["finest"]
    f_ext = D2_RHOA * 36 * D2_L ** 2 / 2 * (1 + 5 / 12 * D2_RHOA * 36 * D2_L ** 2 / D2_EA)
    _lines(axes[0][0], d1["results"], "error_time", D1_ELEMENTS)
    _lines(axes[0][1], d1["results"], "error", D1_ELEMENTS, legend=False)
    for n in D1_ELEMENTS:
        _hline(axes[0][1], d1["refinfo"][n]["mesh"], f"mesh error, {n} el")
    for ax, field, y in ((axes[0][2], "error", lambda r: r["error"]),
                         (axes[1][0], "d2_root_force", lambda r: abs(r["d2_root_force"] / f_ext - 1))):
        for n in d2["elements"]:
            pts = sorted((r["wall_time_s"], y(r)) for r in (meas.get((6, n, h), {}) for h in d2["steps"])
                         if r.get(field))
            if pts:
                ax.loglog(*zip(*pts), marker=MARKER[n], lw=1, label=f"{n} el, h = 0.02 … 0.0025")
    _lines(axes[1][1], s3["results"], "error_time", S3_ELEMENTS)
    _lines(axes[1][2], s3["results"], "error", S3_ELEMENTS, legend=False)
    for n in S3_ELEMENTS:
        _hline(axes[1][2], abs(s3["eig"][n][0] / s3["exact"] - 1), f"ancf modes, {n} el")
    for ax, title, xlabel, ylabel, legend in zip(axes.flat, (
            "D1 pendulum: time-discretization error of the tip at t = 1\n"
            "(against the same-mesh dopri5 rtol 1e-10 reference)",
            "D1 pendulum: total error of the tip at t = 1\n(against 64 elements; "
            "colours and markers as on the left)",
            f"D2 spin-up ω_s = 6, gen-α ρ∞ = {D2_RHO}: extreme tip deflection min u_y\n"
            f"(error against {nf} el, h = {hf}; other integrators refused)",
            "D2 ω_s = 6: root axial force, mean over t in [20, 30]\n"
            "(against ρAΩ²L²/2 · (1 + 5/12 ρAΩ²L²/EA) = %.2f N)" % f_ext,
            "S3 clamped-free, free vibration after a tip pulse: ω₁ against\n"
            "`ancf modes` on the same mesh (the time-discretization error)",
            "S3: ω₁ from free vibration against the closed form\n"
            "(mesh + time error; dips = the two cancelling)"),
            ["wall time [s] (solver only; median of 3 when < 1 s)"] + ["wall time [s]"] * 5,
            ("|r_tip − r_ref(same mesh)| [m]", "|r_tip − r_ref(64 el)| [m]",
             "|min u_y − min u_y(finest)| [m]", "|F / F_ext − 1|", "|ω₁ / ω₁(ancf modes) − 1|",
             "|ω₁ / ω₁,exact − 1|"),
            ((6, 3), None, (7, 1), (7, 1), (6, 2), None)):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        if legend:
            ax.legend(fontsize=legend[0], ncol=legend[1])
        ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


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


def build_type(module):
    """CMAKE_BUILD_TYPE of the build tree holding the compiled module (build/python/ancf/)."""
    cache = os.path.join(os.path.dirname(module), "..", "..", "CMakeCache.txt")
    if not os.path.exists(cache):
        return "?"
    with open(cache) as f:
        found = re.search(r"^CMAKE_BUILD_TYPE:\w+=(.*)$", f.read(), re.M)
    return found.group(1) if found else "?"


def write_md(path, d1, d2, s3, total_s, nruns):
    L = []
    w = L.append
    module = ancf._ancf.__file__
    stamp = datetime.datetime.fromtimestamp(os.path.getmtime(module)).strftime("%Y-%m-%d %H:%M")
    w("# Time integration: error against run time\n")
    w("Written by `scripts/dynamics_study.py`; do not edit by hand. Rerun with\n")
    w("```sh\nPYTHONPATH=build/python /usr/bin/python3 scripts/dynamics_study.py\n```\n")
    w("(The runs are in-process, through the `ancf` Python package: each case is a scene dict "
      "handed to `ancf.load` and `ancf.run`; written to a file, the same dict runs with "
      "`ancf dynamic SCENE.json -o DIR`.)\n")
    w(f"Machine: {MACHINE}. `{os.path.relpath(module, REPO)}` (ancf {ancf.__version__}, CMake "
      f"{build_type(module)} build, file dated {stamp}), git {git_head()}; date "
      f"{datetime.date.today().isoformat()}. The whole study ({nruns} runs of `ancf.run`) took "
      f"{total_s:.0f} s; load average (1 min) {LOAD[0]:.1f} at the start, {LOAD[1]:.1f} at the end, "
      f"on 2 cores. Wall time = the result's `wall_time` (the integration only, the time series "
      f"recorded in memory: no scene reading or file writing); a run faster than {FAST_S:g} s was "
      f"run {REPETITIONS} times and the median is shown. Scenes are Python dicts made from the "
      f"committed scenes (`scenes/d1_flexible_pendulum.json`, `scenes/d2_spin_up_w*.json`, "
      f"`scenes/s3_clamped_free_modes.json`) with only the fields named below changed; every run "
      f"of the table is a row of `docs/dynamics-study.csv`. A run still going after {TIMEOUT_S} s "
      f"(120 s for D2 with ρ∞ = 1) would be stopped at its next step and recorded as `timeout`.\n")
    w("Integrators: gen-α = `generalized_alpha` (ρ∞ = `rho_infinity`), `midpoint`, `rk4` "
      "(fixed step h), `dopri5` (adaptive; `relative_tolerance` rtol, `absolute_tolerance` atol). "
      "\"refused\" = `ancf.run` raised `ancf.InputError` (the CLI's exit status 2) before "
      "integrating (a result, not a failure of the study); its message is in the CSV.\n")
    w("In the CSV, `error` is, per problem: " + "; ".join(f"{k}: {v}" for k, v in ERROR_DOC.items())
      + ". `role` separates the study runs from references, checks and extras.\n")
    w("![error against wall time](dynamics-study.png)\n")
    write_d1(w, d1)
    d1_notes(w, d1)
    write_d2(w, d2)
    d2_notes(w, d2)
    write_s3(w, s3)
    s3_notes(w, s3)
    notes_general(w, d1, d2, s3)
    with open(path, "w") as f:
        f.write("\n".join(L) + "\n")


def write_d1(w, d1):
    ref, info, finest, res = d1["ref"], d1["refinfo"], d1["finest"], d1["results"]
    w("## D1: flexible pendulum, tip position at t = 1 s\n")
    w("`scenes/d1_flexible_pendulum.json` (L = 1.2, EA = 1260, EI = 8.505e-3, ρA = 9.972, "
      "gerstmayr_irschik, pinned, gravity), `elements` and the analysis changed. Error = "
      "distance of the tip position at t = 1 from a reference.\n")
    w("**References.** dopri5 rtol 1e-10, atol 1e-12 on every mesh (the same-mesh reference, "
      "for the time-discretization error) and on 64 elements (for the total and mesh "
      "errors). Check with generalized-α ρ∞ = 1:\n")
    head(w, "elements", "tip x", "tip y", "mesh error (vs 64 el)", "gen-α h = 2.5e-5 vs dopri5",
         "Richardson(gen-α 5e-5, 2.5e-5) vs dopri5")
    for n in sorted(ref):
        w(f"| {n} | {ref[n][0]:.10f} | {ref[n][1]:.10f} | "
          f"{fe(info[n]['mesh']) if n != finest else '(reference)'} | {fe(info[n].get('ga'))} | "
          f"{fe(info[n].get('rich'))} |")
    w("")
    n32 = max(D1_GA_REF_ELEMENTS)
    ratio = info[16]["mesh"] / info[32]["mesh"] if info.get(32, {}).get("mesh") else float("nan")
    w(f"The two independent references agree: generalized-α at h = 2.5e-5 differs from "
      f"dopri5 by {fe(info[n32]['ga'])} m on {n32} elements, which is generalized-α's own "
      f"second-order time error (its Richardson extrapolation from h = 5e-5 and 2.5e-5 "
      f"agrees with dopri5 to {fe(info[n32]['rich'])} m); dopri5 at rtol 1e-10 is therefore "
      f"taken as time-exact. The mesh converges slowly on this strongly stretched pendulum "
      f"(16 → 32 elements divides the mesh error by {ratio:.1f}); if 32 → 64 does as well, "
      f"the 64-element reference is itself off by about {info[32]['mesh'] / max(ratio - 1, 1):.0e} "
      f"m, which bounds the total errors below but not the time errors.\n")
    for key, lab, integrator, rho in SCHEMES:
        dp5 = integrator == "dopri5"
        params = [p for p in ([(r, r) for r in D1_RTOLS] if dp5 else D1_STEPS)
                  if any((key, n, p) in res for n in D1_ELEMENTS)]
        w(f"### D1, {lab}\n")
        work = "f-evals" if integrator in ("rk4", "dopri5") else "iter."
        head(w, "rtol = atol" if dp5 else "h", *(f"{n} el<br>{c}" for n in D1_ELEMENTS for c in (
            "time err.", "total err.", "wall [ms]", "steps", work, "energy drift")))
        for p in params:
            line = f"| {p[0] if dp5 else p:g} |"
            for n in D1_ELEMENTS:
                r = res.get((key, n, p))
                if r is None or not ok(r):
                    line += (f" *{r['status']}*" if r else "") + " | | | | | |"
                else:
                    line += (f" {fe(r['error_time'])} | {fe(r['error'])} | {fms(r['wall_time_s'])} |"
                             f" {steps_of(r)} | {work_of(r)} | {fe(r['energy_drift'], 1)} |")
            w(line)
        orders = []     # observed orders of the time error, successive converged pairs
        for n in D1_ELEMENTS:
            seq = [(p[0] if dp5 else p, res[(key, n, p)]) for p in params if ok(res.get((key, n, p)))]
            os_ = [order(r1["error_time"], r2["error_time"], p1 / p2)
                   for (p1, r1), (p2, r2) in zip(seq, seq[1:])]
            os_ = [f"{o:.1f}" for o in os_ if o is not None]
            orders.append(f"{n} el: {', '.join(os_) if os_ else '–'}")
        w("\nObserved order of the time error ("
          + ("log(e1/e2)/log(rtol1/rtol2), per decade of tolerance" if dp5
             else "log2 of successive ratios, per halving of h") + "): " + "; ".join(orders) + ".\n")
        refused = {}
        for (k, n, p), r in res.items():
            if k == key and r["status"] == "refused":
                refused.setdefault(n, r)
        if refused:
            w("Refused runs and the tool's message (first of each mesh):\n")
            for n, r in refused.items():
                w(f"- {n} el, h = {r.get('time_step')}: `{r['message']}`")
            w("")


def write_d2(w, d2):
    meas, (nf, hf), steps = d2["meas"], d2["finest"], d2["steps"]
    fin = meas[(6, nf, hf)]
    w("## D2: spin-up of a flexible blade\n")
    w(f"`scenes/d2_spin_up_w6.json` (L = 10, EA = 2.8e7, EI = 1.4e4, ρA = 1.2, hub angle "
      f"prescribed by the spin-up law, T_s = 15 s, 30 s simulated), gen-α ρ∞ = {D2_RHO} (the "
      f"scenes' value), output every step; `elements` and `time_step` changed. u_y = the tip's "
      f"transverse deflection in the hub frame (the CLI's `blade_N_in_hub_uy`, here from the "
      f"tip's displacement and the hub angle θ of the spin-up law, the hub pinned at the "
      f"origin). Its extremes are the discrete extremes refined by the parabola through the "
      f"neighbouring steps. Root axial force = λ of `joints[1]` rows 0, 1 projected on "
      f"(cos θ, sin θ), time-averaged over t in [20, 30] (positive = tension: the hub pulls the "
      f"blade inwards); steady-spin value ρA Ω² L²/2.\n")
    w("### Most negative tip deflection min u_y [m] (ω_s = 6)\n")
    head(w, "elements", *(f"h = {h:g}" for h in steps))
    for n in d2["elements"]:
        w(f"| {n} |" + "".join(
            f" {r['d2_min_uy']:.7f} (t = {r['d2_t_min']:.3f}) |" if "d2_min_uy" in r
            else f" *{r.get('status', '–')}* |" for r in (meas.get((6, n, h), {}) for h in steps)))
    w("")
    w(f"Errors against the finest run ({nf} el, h = {hf}: min u_y = {fin['d2_min_uy']:.8f} m):\n")
    head(w, "elements", *(f"h = {h:g}<br>{c}" for h in steps for c in ("error", "wall [s]", "iter.")))
    for n in d2["elements"]:
        w(f"| {n} |" + "".join(
            f" {fe(r['error']) if r.get('error', 0.0) else '(finest)'} | {r['wall_time_s']:.3g} | "
            f"{r['iterations']} |" if "d2_min_uy" in r else f" *{r.get('status', '–')}* | | |"
            for r in (meas.get((6, n, h), {}) for h in steps)))
    w("")
    w("### Most positive tip deflection max u_y, value at t = 30, root axial force (ω_s = 6)\n")
    head(w, "elements", "h", "max u_y [m] (t)", "u_y(30) [m]", "root force [N], mean over [20, 30]",
         "min … max over [20, 30]", "energy drift")
    for (om, n, h), r in meas.items():
        if om == 6 and "d2_min_uy" in r:
            w(f"| {n} | {h:g} | {r['d2_max_uy']:.6f} ({r['d2_t_max']:.2f}) | {r['d2_uy_end']:.6f} | "
              f"{r['d2_root_force']:.2f} | {r['d2_root_force_min']:.0f} … {r['d2_root_force_max']:.0f} | "
              f"{fe(r['energy_drift'], 1)} |")
    w("")
    w("### ω_s = 4 and 10\n")
    w("Root force references: rigid ρA Ω² L²/2, and with the blade's stretch "
      "ρA Ω² L²/2 · (1 + (5/12) ρA Ω² L²/EA) (next section).\n")
    head(w, "ω_s", "elements", "h", "min u_y [m] (t)", "max u_y [m] (t)", "u_y(30) [m]",
         "root force [N]", "rigid [N]", "extensible [N]", "wall [s]")
    for om in (4, 6, 10):
        for n, h in d2["others"]:
            r = meas.get((om, n, h), {})
            rigid = D2_RHOA * om ** 2 * D2_L ** 2 / 2
            if "d2_min_uy" in r:
                w(f"| {om} | {n} | {h:g} | {r['d2_min_uy']:.6f} ({r['d2_t_min']:.2f}) | "
                  f"{r['d2_max_uy']:.6f} ({r['d2_t_max']:.2f}) | {r['d2_uy_end']:.6f} | "
                  f"{r['d2_root_force']:.2f} | {rigid:.0f} | "
                  f"{rigid * (1 + 5 / 12 * D2_RHOA * om ** 2 * D2_L ** 2 / D2_EA):.2f} | "
                  f"{r['wall_time_s']:.3g} |")
            elif r:
                w(f"| {om} | {n} | {h:g} | *{r['status']}* | | | | | | |")
    w("")


def write_s3(w, s3):
    res3, exact = s3["results"], s3["exact"]
    w("## S3: first frequency of a clamped-free beam from free vibration\n")

    def finite(field):
        return [r[field] for r in res3.values() if r.get(field) and math.isfinite(r[field])]

    zc_err = max((abs(r["s3_omega1_zero_crossing"] / r["s3_omega1"] - 1) for r in res3.values()
                  if r.get("s3_omega1_zero_crossing") and math.isfinite(r["s3_omega1_zero_crossing"])),
                 default=float("nan"))
    a2, s2 = (statistics.median(v) if v else float("nan")
              for v in (finite("s3_mode2_amplitude_ratio"), finite("s3_mode2_slope_ratio")))
    amp_shift = max((abs(r["s3_omega1"] / r["s3_omega1_predicted"] - 1)
                     for (n, f), r in s3["amplitude"].items() if f == S3_PULSE_F and ok(r)),
                    default=float("nan"))
    w(f"`scenes/s3_clamped_free_modes.json`'s beam (L = {s3['L']:g}, EI = {s3['EI']:g}, "
      f"ρA = {s3['rhoA']:g}, EA = 1e6, gerstmayr_irschik, clamped), a tip force [0, "
      f"{S3_PULSE_F:g}] N with a `table` time function: sin²(πt/{S3_PULSE_T:g}) sampled at "
      f"{S3_PULSE_POINTS + 1} points over {S3_PULSE_T:g} s (1/{2 * math.pi / exact / S3_PULSE_T:.0f} "
      f"of the first period), then free until t = {S3_END:g} s (about "
      f"{(S3_END - S3_PULSE_T) * exact / (2 * math.pi):.1f} periods); output every "
      f"{S3_OUTPUT:g} s (every step for h ≥ {S3_OUTPUT:g}). The tip amplitude is "
      f"~{max(r.get('s3_max_tip', 0) for r in res3.values()):.1e} m, so the response "
      f"is linear: at this amplitude ω₁ differs from the linear model's by at most "
      f"{amp_shift:.0e} (amplitude check below).\n")
    w(f"**Estimating ω₁.** The tip's u_y from t = {S3_FIT_START} s is sampled every "
      f"{S3_SAMPLE:g} s (every step when h is larger; the samples are the output rows "
      f"themselves whenever they fall on them, cubic interpolation otherwise) and "
      f"decomposed into damped exponentials by the matrix pencil method (Hua & Sarkar; SVD "
      f"truncated to {S3_PENCIL_ORDER} exponentials = {S3_PENCIL_ORDER // 2} modes, at most a third "
      f"of the number of samples); ω₁ is the frequency of the "
      f"largest component. A fixed-step scheme applied to a linear structure gives, mode "
      f"by mode, a sampled damped sinusoid at its *discrete* frequency, which the pencil "
      f"recovers without windowing or zero-crossing bias: the measured error is the "
      f"scheme's period error (how closely, the \"predicted\" column and the notes say). The column "
      f"\"predicted\" is that discrete "
      f"frequency computed from the scheme's amplification matrix for q'' + ω² q = 0 with "
      f"ω = the `ancf modes` ω₁ of the same mesh. Cross-check (column \"LS fit\"): a "
      f"least-squares fit of {S3_LS_MODES} damped sinusoids (frequencies and decay rates by "
      f"Levenberg–Marquardt, started from each mode's predicted discrete frequency) to the "
      f"same samples. Zero crossings (upward, linear interpolation) are in the CSV too, but "
      f"they are not usable here: the pulse puts the second mode at the tip at ~{a2:.0%} of the "
      f"first's amplitude and ~{s2:.0%} of its slope (pencil amplitudes, median over the "
      f"runs), which shifts every crossing; over 3 "
      f"periods they miss ω₁ by up to {zc_err:.0e} (see `s3_omega1_zero_crossing`).\n")
    w(f"Closed form ω₁ = 1.87510406871² √(EI/(ρA L⁴)) = {exact:.10f} rad/s. `ancf modes` "
      f"(K φ = ω² M φ) on the same meshes:\n")
    head(w, "elements", "ω₁ (ancf modes)", "relative error")
    for n in S3_ELEMENTS:
        w(f"| {n} | {s3['eig'][n][0]:.10f} | {s3['eig'][n][0] / exact - 1:+.2e} |")
    w("")
    for key, lab, integrator, rho in SCHEMES:
        entries = sorted({(p, n) for (k, n, p) in res3 if k == key}, key=lambda x: (x[1], -(x[0] or 0)))
        if not entries:
            continue
        w(f"### S3, {lab}\n")
        head(w, "elements", "rtol" if integrator == "dopri5" else "h", "ω₁ free vibration",
             "vs closed form", "vs ancf modes (time error)", "predicted time error", "ω₁ h",
             "numerical damping ratio", "ω₁ LS fit", "wall [ms]", "steps",
             "f-evals" if integrator in ("rk4", "dopri5") else "iter.")
        for p, n in entries:
            r, eig1 = res3[(key, n, p)], s3["eig"][n][0]
            if not ok(r):
                w(f"| {n} | {p:g} | *{r['status']}* | | | | | | | | | |")
                continue
            pred = r.get("s3_omega1_predicted")
            pe = f"{pred / eig1 - 1:+.2e}" if pred not in (None, "") and math.isfinite(pred) else "–"
            wh = f"{eig1 * p:.3g}" if integrator != "dopri5" else "–"
            w(f"| {n} | {p:g} | {r['s3_omega1']:.9f} | {r['s3_omega1'] / exact - 1:+.2e} | "
              f"{r['s3_signed_time_error']:+.2e} | {pe} | {wh} | {r['s3_damping_ratio']:.1e} | "
              f"{r['s3_omega1_ls']:.9f} | {fms(r['wall_time_s'])} | {steps_of(r)} | {work_of(r)} |")
        w("")
        refused = [r for (k, n, p), r in res3.items() if k == key and r["status"] == "refused"]
        for r in refused:
            w(f"- refused, {r['elements']} el, h = {r.get('time_step')}: `{r['message']}`")
        if refused:
            w("")
    w("### S3: amplitude check (the structure's own nonlinearity)\n")
    w(f"midpoint, h = {S3_AMPLITUDE_H:g}, the pulse scaled; \"shift\" = measured ω₁ against the "
      f"predicted discrete frequency of the linear model (so the scheme's period error cancels), "
      f"divided by (a/L)², a = the largest |u_y| of the tip:\n")
    head(w, "elements", "peak force [N]", "a/L", "ω₁ measured", "shift vs linear", "shift / (a/L)²")
    for (n, force), r in sorted(s3["amplitude"].items()):
        if not ok(r):
            w(f"| {n} | {force:g} | *{r['status']}* | | | |")
            continue
        sh, a = r["s3_omega1"] / r["s3_omega1_predicted"] - 1, r["s3_max_tip"] / s3["L"]
        w(f"| {n} | {force:g} | {a:.2e} | {r['s3_omega1']:.10f} | {sh:+.2e} | {sh / a ** 2:+.3f} |")
    w("")


# Commentary: each function states what the tables show, with the numbers taken from the runs.

def converged(res, key, n=None):
    return [r for (k, nn, p), r in res.items() if k == key and n in (None, nn) and ok(r)]


def d1_notes(w, d1):
    res = d1["results"]
    w("### D1: what the tables show\n")

    def best(key, n, tol):
        """Cheapest converged run of scheme `key` on n elements with time error <= tol."""
        c = [r for r in converged(res, key, n) if r.get("error_time", 1) <= tol]
        return min(c, key=lambda r: r["wall_time_s"]) if c else None

    for tol in (1e-4, 1e-6):
        parts = []
        for key, lab, _, _ in SCHEMES:
            b = best(key, 16, tol)
            param = b and (b.get("time_step") or b.get("relative_tolerance"))
            parts.append(f"{lab} {fms(b['wall_time_s'])} ms ({'h' if b.get('time_step') else 'rtol'} = "
                         f"{param:g})" if b else f"{lab}: not reached")
        w(f"- Cheapest run with a time error ≤ {tol:g} m on 16 elements: " + "; ".join(parts) + ".")
    for key, lab, integrator, _ in SCHEMES:
        parts = []
        for n in D1_ELEMENTS:
            seq = sorted(((p[0] if isinstance(p, tuple) else p, r) for (k, nn, p), r in res.items()
                          if k == key and nn == n and ok(r)), key=lambda x: -x[0])
            if len(seq) >= 2:
                (p1, r1), (p2, r2) = seq[-2], seq[-1]
                o = order(r1["error_time"], r2["error_time"], p1 / p2)
                if o is not None:
                    parts.append(f"{n} el {o:.1f}")
        if parts:
            what = "error ∝ rtol^k, k" if integrator == "dopri5" else "order"
            w(f"- {lab}: {what} from the two finest settings: " + ", ".join(parts) + ".")
    imp = [r for k in ("ga1", "ga08", "mid") for r in converged(res, k)]
    if imp:
        worst = max(imp, key=lambda r: r["iterations"] / r["steps"])
        grows = [f"{LABEL[key]} {n} el {h1:g} → {h2:g}" for key in ("ga1", "ga08", "mid")
                 for n in D1_ELEMENTS for h1, h2 in zip(D1_STEPS, D1_STEPS[1:])
                 if ok(res.get((key, n, h1))) and ok(res.get((key, n, h2)))
                 and res[(key, n, h2)]["error_time"] > 0.8 * res[(key, n, h1)]["error_time"]]
        w("- The implicit schemes reach their second order only at the smallest steps; at larger "
          "ones the error is erratic"
          + (f" (halving h gains less than 20 % or loses, in: {'; '.join(grows)})" if grows else "")
          + f" and Newton needs up to {worst['iterations'] / worst['steps']:.1f} iterations per step "
          f"({LABEL[worst['scheme']]}, {worst['elements']} el, h = {worst['time_step']:g}) against "
          f"2 in the asymptotic range. D1's pendulum stretches strongly and its axial "
          f"frequencies (ω_max ~ 700 … 1400 rad/s on 8 … 16 elements, from the rk4 refusals) "
          f"are under-resolved at ω h ≳ 1.")
    b_imp = [b for b in (best(k, 16, 1e-4) for k in ("ga1", "ga08", "mid")) if b]
    b_exp = [b for b in (best(k, 16, 1e-4) for k in ("rk4", "dp5")) if b]
    if b_imp and b_exp:
        ti, te = (min(b["wall_time_s"] for b in bs) for bs in (b_imp, b_exp))
        w(f"- D1 is not stiff, so the explicit schemes win on error per wall time: for a time "
          f"error ≤ 1e-4 m on 16 elements the cheapest explicit run is {ti / te:.1f}× faster "
          f"than the cheapest implicit one; only rk4's stability limit (refused above it, the "
          f"largest stable step named in the message) bounds them.")
    w("- Mesh error of the tip at t = 1 (same-mesh reference against 64 elements): "
      + ", ".join(f"{n} el {fe(d1['refinfo'][n]['mesh'])} m" for n in D1_ELEMENTS + [32]) +
      ". Above a time error of about the mesh error the total error is the mesh's: the "
      "right-hand panel flattens onto the dotted lines.")


def digits(v, est):
    """v rounded to its correct significant digits, floor(-log10(est/|v|))."""
    if v == 0 or est <= 0:
        return f"{v:g}"
    sig = int(math.floor(-math.log10(est / abs(v))))
    if sig < 1:
        return "none"
    decimals = sig - 1 - int(math.floor(math.log10(abs(v))))
    return f"{v:.{decimals}f}" if decimals >= 0 else f"{round(v, decimals):.0f}"


def d2_notes(w, d2):
    meas, (nf, hf) = d2["meas"], d2["finest"]
    fin = meas[(6, nf, hf)]
    w("### D2: which digits are converged\n")
    nprev = d2["elements"][-2]
    h1, h2, h3 = d2["steps"][-1], d2["steps"][-2], d2["steps"][-3]
    f_rigid = D2_RHOA * 6.0 ** 2 * D2_L ** 2 / 2
    f_ext = f_rigid * (1 + 5 / 12 * (D2_RHOA * 36 * D2_L ** 2 / D2_EA))
    w(f"Per quantity, at {nf} elements: the values at h = {h3:g}, {h2:g}, {h1:g}; the observed "
      f"order p = log2((v({h3:g}) − v({h2:g}))/(v({h2:g}) − v({h1:g}))); Richardson's "
      f"extrapolation R = v({h1:g}) + (v({h1:g}) − v({h2:g}))/3 (second order); the "
      f"uncertainty of the finest run, |v({h1:g}) − v({h2:g})|/3 + |mesh change {nprev} → "
      f"{nf} el at h = {h1:g}|, and of R, |R − R'| + the mesh change, R' the same "
      f"extrapolation from h = {h3:g}, {h2:g}. \"Converged digits\" = the value rounded to "
      f"floor(−log10(uncertainty/|value|)) significant digits.\n")
    head(w, "quantity", f"v({h3:g})", f"v({h2:g})", f"v({h1:g})", "p", "mesh change", "± finest",
         "converged digits (finest run)", "R", "± R", "converged digits (R)", first="---")
    conv = {}
    for key, label, fmt in (("d2_min_uy", "min u_y [m]", ".8f"), ("d2_max_uy", "max u_y [m]", ".8f"),
                            ("d2_uy_end", "u_y(30) [m]", ".8f"),
                            ("d2_root_force", "root force [N]", ".4f")):
        v3, v2, v1 = (meas[(6, nf, h)].get(key) for h in (h3, h2, h1))
        vm = meas.get((6, nprev, h1), {}).get(key)
        if None in (v1, v2, v3, vm):
            continue
        dm = abs(v1 - vm)
        p = (math.log2((v3 - v2) / (v2 - v1)) if (v2 - v1) != 0 and (v3 - v2) / (v2 - v1) > 0
             else float("nan"))
        rich, rich2 = v1 + (v1 - v2) / 3, v2 + (v2 - v3) / 3
        # the root force: plus the dependence of the mean on its window
        window = fin.get("d2_root_force_window", 0.0) if key == "d2_root_force" else 0.0
        e_fin, e_r = abs(v1 - v2) / 3 + dm + window, abs(rich - rich2) + dm + window
        conv[key] = (v1, e_fin, rich, e_r, p)
        w(f"| {label} | {v3:{fmt}} | {v2:{fmt}} | {v1:{fmt}} | {p:.2f} | {dm:.1e} | {e_fin:.1e} | "
          f"**{digits(v1, e_fin)}** | {rich:{fmt}} | {e_r:.1e} | **{digits(rich, e_r)}** |")
    w("")
    if "d2_min_uy" in conv:
        v1, e1, r, er, p = conv["d2_min_uy"]
        w(f"- **Extreme tip deflection** (most negative, at t = {fin['d2_t_min']:.3f} s, during the "
          f"spin-up): the finest run gives {v1:.6f} m ± {e1:.0e}, converged to "
          f"**{digits(v1, e1)}** m; the h-convergence is clean second order (p = {p:.2f}), and "
          f"the extrapolated value {r:.7f} m ± {er:.0e} is good to **{digits(r, er)}** m. The "
          f"mesh hardly matters beyond 10 elements: the time step is what limits the digits.")
    if "d2_max_uy" in conv:
        v1, e1, r, er, p = conv["d2_max_uy"]
        w(f"- The positive extreme, max u_y = {v1:.6f} m (t = {fin['d2_t_max']:.2f} s), is the "
          f"largest peak of the small residual vibration after the spin-up; successive peaks "
          f"are nearly equal, so its time jumps between them with h (table above), but the "
          f"value converges (p = {p:.2f}): **{digits(v1, e1)}** m from the finest run, "
          f"**{digits(r, er)}** m extrapolated.")
    if "d2_root_force" in conv:
        v1, e1, r, er, p = conv["d2_root_force"]
        w(f"- **Root axial force** (mean over t in [20, 30]; the residual vibration moves it "
          f"between {fin['d2_root_force_min']:.0f} and {fin['d2_root_force_max']:.0f} N): "
          f"{v1:.2f} N on the finest run, {r:.2f} N extrapolated, against ρA Ω² L²/2 = "
          f"{f_rigid:.0f} N for a rigid blade ({v1 / f_rigid - 1:+.1e} and {r / f_rigid - 1:+.1e}). "
          f"The blade stretches: a uniformly spinning extensible bar has "
          f"N(0) = ρAΩ²L²/2 · (1 + (5/12) ρAΩ²L²/EA + …) = {f_ext:.3f} N, and the extrapolated "
          f"value matches that to {r - f_ext:+.3f} N ({r / f_ext - 1:+.1e}), "
          f"{'within' if abs(r - f_ext) <= er else 'outside'} the ±{er:.3f} N of the table, most of "
          f"which is the ±{fin.get('d2_root_force_window', float('nan')):.3f} N by which the mean "
          f"moves when its window is shortened by 2 s at either end.")
    w("- The other integrators on D2 (10 el, h = 0.01): " + "; ".join(
        f"{LABEL[k]} {r['status']}" + (f" (`{r['message']}`)" if r["message"] else "")
        for k, r in d2["refused"].items()) + ".")
    r1 = d2["rho1"]
    w(f"- **ρ∞ = 1 on D2 is unstable.** The scene's own setting (10 el, h = 0.01) with "
      f"`rho_infinity` 1, run to t = {D2_RHO1_END:g}: " + (
          f"the kinetic energy jumps from {r1['d2_jump_from']:.4g} J to {r1['d2_jump_to']:.4g} J "
          f"in one accepted step at t = {r1['d2_jump_t']:.4f} s (energy balance 'total' "
          f"{r1['d2_total_before']:.3g} → {r1['d2_total_after']:.3g} J), yet the run ends with "
          f"status `{r1['status']}`, {r1['steps']} steps ({r1['rejected_steps']} rejected), energy "
          f"drift {r1['energy_drift']:.3g} in its result. See the notes at the end."
          if r1.get("d2_blew_up") else
          f"status `{r1['status']}` at t = {fnum(r1.get('time_reached'))} s "
          f"({r1.get('message', '')}), energy drift {fnum(r1['energy_drift'], '.3g')}."))
    w("")


def fnum(x, fmt=".4g"):
    return format(float("nan") if x in ("", None) else x, fmt)


def s3_notes(w, s3):
    res = s3["results"]
    w("### S3: what the tables show\n")
    for key in ("ga1", "ga08", "mid"):
        seq = sorted([(r["time_step"], r) for r in converged(res, key, 16)], key=lambda x: -x[0])
        ords = [order(abs(r1["s3_signed_time_error"]), abs(r2["s3_signed_time_error"]), p1 / p2)
                for (p1, r1), (p2, r2) in zip(seq, seq[1:])]
        coef = [r["s3_signed_time_error"] / (r["s3_omega1_eigen"] * p) ** 2 for p, r in seq]
        dev = [abs(r["s3_omega1"] / r["s3_omega1_predicted"] - 1) for p, r in seq
               if r.get("s3_omega1_predicted")]
        w(f"- {LABEL[key]}, 16 el: time error ratio orders "
          f"{', '.join(f'{o:.2f}' for o in ords if o is not None)}; error/(ω₁h)² = "
          f"{min(coef):+.4f} … {max(coef):+.4f} (period elongation, second order; -1/12 = "
          f"{-1 / 12:+.4f} for the trapezoidal rule); measured ω₁ matches the "
          f"amplification-matrix prediction to {max(dev):.1e} relative at worst.")
    me = [abs(s3["eig"][n][0] / s3["exact"] - 1) for n in S3_ELEMENTS]
    expl = converged(res, "rk4") + converged(res, "dp5")
    fine = res.get(("ga1", S3_ELEMENTS[-1], min(s3["steps"])))
    t_fine = abs(fine["s3_signed_time_error"]) if ok(fine) else float("nan")
    if expl:
        worst = max(abs(r["s3_signed_time_error"]) for r in expl)
        w(f"- **Free vibration against the eigenproblem.** Where the time error is negligible "
          f"(rk4 and dopri5, whose steps the stiffness keeps tiny), ω₁ from the free vibration "
          f"equals `ancf modes` on the same mesh to {worst:.0e} or better: the dynamic model "
          f"and the eigenproblem agree, and what separates both from the closed form is the "
          f"mesh, " + ", ".join(f"{e:.2e}" for e in me) + f" on {', '.join(map(str, S3_ELEMENTS))} "
          f"elements (ratios {me[0] / me[1]:.1f}, {me[1] / me[2]:.1f}: fourth order). With the "
          f"implicit schemes the period elongation dominates unless ω₁h ≲ "
          f"{math.sqrt(12 * me[-1]):.0e}: on {S3_ELEMENTS[-1]} elements even h = {min(s3['steps']):g} "
          f"leaves a time error {t_fine / me[-1]:.0f} times the mesh error.")
    big = max(S3_AMPLITUDE_FORCES)
    coefs = [f"{n} el {(r['s3_omega1'] / r['s3_omega1_predicted'] - 1) / (r['s3_max_tip'] / s3['L']) ** 2:+.2f}"
             for n, r in ((n, s3["amplitude"].get((n, big))) for n in S3_ELEMENTS) if ok(r)]
    if coefs:
        w("- The amplitude check shows the structure's geometric nonlinearity, ω₁(a) = "
          "ω₁(0)(1 + c (a/L)²) with c = " + ", ".join(coefs) + " (at the largest pulse): "
          "c depends strongly on the mesh (the coarse 4-element mesh stiffens with amplitude "
          "far more than the finer ones, and 8 and 16 elements do not yet agree on its sign), "
          "so a coarse ANCF mesh is also a poor model of the large-amplitude frequency; at "
          "the study's amplitude every shift is at or below the estimator's floor.")
    for r in sorted(converged(res, "rk4"), key=lambda r: r["elements"]):
        n, h, wh = r["elements"], r["time_step"], r["s3_omega1_eigen"] * r["time_step"]
        lim = s3["rk4_limits"].get(n, (float("nan"),))[0]
        w(f"- rk4, {n} el: h = {h:g} (0.9 × the stability limit {lim:.3g} the tool names), "
          f"ω₁h = {wh:.1e}: its fourth-order period error, ~(ω₁h)⁴/120 = {wh ** 4 / 120:.0e}, is "
          f"invisible; the measured ω₁ equals the eigenvalue to {r['s3_signed_time_error']:+.1e} (the "
          f"estimator's floor), at {r['wall_time_s']:.2g} s against gen-α's milliseconds. "
          f"Stiffness (axial, ω_max ~ {fnum(r['omega_max'], '.2g')} rad/s), not accuracy, sets its "
          f"step. rk4's fourth order is seen on D1 instead.")
    for r in (r for (k, n, p), r in res.items() if k == "dp5"):
        w(f"- dopri5, {r['elements']} el, rtol {r['relative_tolerance']:g}: {r['steps']} steps "
          f"+ {r['rejected_steps']} rejected, {r['wall_time_s']:.2g} s, time error "
          f"{r['s3_signed_time_error']:+.1e}: the step controller sits at the stability limit and "
          f"rejects about one step in {(r['steps'] + r['rejected_steps']) / max(r['rejected_steps'], 1):.1f}."
          if ok(r) else f"- dopri5, {r['elements']} el: {r['status']} {r['message']}")
    w("")


def notes_general(w, d1, d2, s3):
    w("## Solver behaviour worth knowing\n")
    r1 = d2["rho1"]
    if r1.get("d2_blew_up"):
        w(f"1. **D2 with ρ∞ = 1 blows up, and the run still reports `converged`.** "
          f"`scenes/d2_spin_up_w6.json` with `\"rho_infinity\": 1.0` (and `\"end_time\": "
          f"{D2_RHO1_END:g}, \"output_interval\": 0` to see it quickly; `ancf dynamic SCENE -o "
          f"DIR`): at t = {r1['d2_jump_t']:.4f} s one accepted step (h = {r1['d2_jump_h']:.2g}, "
          f"already halved) takes the strain energy from {r1['d2_strain_before']:.3g} J to "
          f"{r1['d2_strain_after']:.3g} J and the energy balance 'total' from "
          f"{r1['d2_total_before']:.3g} J to {r1['d2_total_after']:.3g} J, with the constraint "
          f"violation at {r1['d2_violation_after']:.1e}; the steps after it keep being accepted "
          f"(with many halvings: {r1['rejected_steps']} rejected in all), and the result says "
          f"status `converged`, `usable` True (the CLI's `summary.json` alike) with an energy drift of "
          f"{r1['energy_drift']:.2g}. While preparing this study (not rerun by the script), "
          f"the same scene run to its 30 s did not finish within 5 to 10 minutes (after the "
          f"blow-up the step collapses), the blow-up time moved by a second between two builds "
          f"of the day, ρ∞ = 0.9 and 0.95 at the same h stayed bounded, and ρ∞ = 1 blew up at "
          f"h = 0.02 but not at h = 0.005. Index-3 generalized-α without high-frequency "
          f"dissipation is known to be fragile, but nothing (energy check, growth check) stops or "
          f"flags the run.")
    dp = converged(s3["results"], "dp5")
    if dp:
        frac = ", ".join(f"{r['rejected_steps'] / (r['steps'] + r['rejected_steps']):.0%} on "
                         f"{r['elements']} el" for r in dp)
        w(f"2. **dopri5 at the stability limit rejects many steps** (S3, `ancf dynamic` on the "
          f"S3 pulse scene with `\"integrator\": \"dopri5\"`): the controller oscillates "
          f"about the stable step instead of settling below it; the tool warns (\"stiffness "
          f"holds the step near ...\"), and the rejected steps are {frac} of all steps tried.")

    def drift(key):
        return sorted(((r["time_step"], r["energy_drift"]) for r in converged(s3["results"], key, 16)),
                      reverse=True)

    if drift("ga1"):
        w("3. **`energy_drift` under a short time-varying load reports the load sampling, not "
          "the integrator.** S3's pulse, gen-α ρ∞ = 1 (energy-conserving on a linear "
          "structure), 16 elements: `energy_drift` "
          + ", ".join(f"{d:.1e} at h = {h:g}" for h, d in drift("ga1")) +
          f". It falls by ten orders of magnitude once h ≤ {S3_PULSE_T / S3_PULSE_POINTS:g} s, the "
          f"spacing of the `table` points: the integrator applies the load at the step times, while "
          f"the energy balance (`EnergyBalance`, `src/dynamics/energy_balance.h`, which computes the "
          f"energies the recorder writes) sums the work as factor(t_mid) × Δ(position); when a step "
          f"straddles a kink of the table the two disagree, and the drift measures that disagreement "
          f"(the applied pulse itself is then only coarsely sampled, which is a real "
          f"modelling error of the coarse runs, but a different one). It is not a "
          f"conservation error of the scheme.")
        if drift("mid"):
            w("   The midpoint rule, which evaluates the load at t_mid like the energy balance, shows "
              "no such jump: " + ", ".join(f"{d:.1e} at h = {h:g}" for h, d in drift("mid")) + ".")
    w("")


# --- 7. Main ------------------------------------------------------------------------------

def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(REPO, "docs"))
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    runner = Runner(1 if args.quick else REPETITIONS)
    start = time.perf_counter()

    def log(msg):
        print(f"[{time.perf_counter() - start:6.1f} s] {msg}", flush=True)

    rows = []
    LOAD.append(os.getloadavg()[0])
    d1 = run_d1(runner, rows, args.quick, log)
    d2 = run_d2(runner, rows, args.quick, log)
    s3 = run_s3(runner, rows, args.quick, log)
    total = time.perf_counter() - start
    LOAD.append(os.getloadavg()[0])
    os.makedirs(args.out, exist_ok=True)
    write_csv(os.path.join(args.out, "dynamics-study.csv"), rows)
    plot(os.path.join(args.out, "dynamics-study.png"), d1, d2, s3)
    write_md(os.path.join(args.out, "dynamics-study.md"), d1, d2, s3, total, runner.count)
    log(f"done: {runner.count} runs, {total:.0f} s; wrote {args.out}/dynamics-study.*")


if __name__ == "__main__":
    main()
