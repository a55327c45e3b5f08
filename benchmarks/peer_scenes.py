#!/usr/bin/env python3
"""Whole runs on the scenes of docs/peer-comparison.md, timed by the solver, and
the D1 and D2 dynamic scenes (scenes/) against element count.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/peer_scenes.py [--repeat 7]

Solves each scene `repeat` times in-process with the `ancf` package and prints the median of
the result's wall_time (the CLI's wall_time_s: the solve with the solver's setup, not scene
reading or model building), next to the peer's published figure. gerstmayr_irschik gauss_5_3
is the peer's element (epsilon = |r'| - 1, K = r' x r'' / |r'|^2, Gauss 5/3). Static runs are
timed with Newton (the default) and with Ceres; dynamic runs at the peer's fixed h = 1e-4
("step_control": "fixed") with modified Newton (the default) and with a fresh matrix every
step ("modified_newton": false).

    benchmarks/peer_scenes.py --baseline BASE/build/src/ancf [--now build/src/ancf] [--repeat 5]

Side by side against another build (the commit the peer's figures were measured with, 220423f,
which has no Python package): each run of either build is one CLI process, the two builds
alternated, timed by summary.json's wall_time_s as in docs/peer-comparison.md; prints the
medians, the speed-up baseline / now, the ratio to the peer it implies ((peer / ancf) of the
published run times (baseline / now) of today's) and how far the two builds' tips differ.
Dynamic runs ask for fixed steps (the peer's h = 1e-4) from a build that knows "step_control"
(error control is the default since then).
"""

import argparse
import copy
import json
import pathlib
import statistics
import subprocess
import tempfile

# The peer's sections (docs/peer-comparison.md): self-weight EI = 1e6/1200 exactly (833.333...).
GRAVITY = {"type": "gravity", "value": [0, -9.81]}
SELF_WEIGHT = dict(L=2.0, EA=1e6, EI=1e6 / 1200, rhoA=78.0, load=GRAVITY)
TIP_EI, TIP_L = 1.725e6, 2.0
# (name, elements, peer's solve time [ms], scene parameters)
# The peer's solve times: the faster of its two runs in docs/peer-comparison.md (2026-12-16).
CASES = [("self-weight, 1 step", n, ms, dict(SELF_WEIGHT, steps=1))
         for n, ms in [(32, 2.52), (128, 6.86), (512, 25.9)]]
CASES += [("tip load 3EI/L^2, 10 steps", n, ms,
           dict(L=TIP_L, EA=2.07e9, EI=TIP_EI, rhoA=0.0, steps=10,
                load={"type": "force", "beam": "c", "node": "end",
                      "value": [0, -3 * TIP_EI / TIP_L ** 2]}))
          for n, ms in [(8, 3.76), (64, 17.3), (256, 59.0)]]
CASES += [("self-weight released, gen.-alpha 0.9, h = 1e-4, 1 s", n, ms,
           dict(SELF_WEIGHT, dynamic=True))
          for n, ms in [(32, 1710), (128, 7370)]]
# ancf's solve times [ms] at commit 220423f in the same run as each peer time above
# (docs/peer-comparison.md), by case.
PUBLISHED_ANCF = [0.374, 1.26, 4.67, 0.342, 1.98, 7.61, 154, 643]


def scene(n, p):
    return {"beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": p["L"],
                       "elements": n, "EA": p["EA"], "EI": p["EI"], "rhoA": p["rhoA"],
                       "formulation": "gerstmayr_irschik", "quadrature": "gauss_5_3"}],
            "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
            "loads": [p["load"]],
            "analysis": ({"type": "dynamic", "end_time": 1.0, "time_step": 1e-4,
                          "rho_infinity": 0.9, "output_interval": 0.01}
                         if p.get("dynamic") else {"type": "static", "load_steps": p["steps"]}),
            "output": {"nodes": [{"beam": "c", "node": "end"}]}}


def timed(scene_dict, repeat, **analysis):
    """Median solve time [ms] over `repeat` runs of the scene (analysis fields overridden),
    and the last result."""
    import ancf  # the single-build mode's package (the side-by-side mode runs executables)
    scene_dict = copy.deepcopy(scene_dict)
    scene_dict["analysis"].update(analysis)
    scene = ancf.load(scene_dict)
    times = []
    for _ in range(repeat):
        result = ancf.run(scene)
        if not result.usable:
            raise SystemExit(f"peer_scenes.py: {result.status}: {result.message}")
        times.append(result.wall_time * 1e3)
    return statistics.median(times), result


# D1 (flexible pendulum, 1 s at h = 5e-4) and D2 (spin-up at 6 rad/s, 30 s at h = 0.01, two
# multiplier joints and a drive) from scenes/, at these element counts.
SWEEPS = [("D1 flexible pendulum", "d1_flexible_pendulum.json", [4, 8, 16, 32]),
          ("D2 spin-up, w = 6", "d2_spin_up_w6.json", [5, 10, 20, 40])]


def run_cli(exe, scene_dict, folder):
    """One process of `exe` on the scene (`ancf run`, or the analysis type's command of a
    build from before `run`): its exit status, summary.json and stderr."""
    scene_file = folder / "scene.json"
    scene_file.write_text(json.dumps(scene_dict))
    usage = subprocess.run([str(exe), "--help"], capture_output=True, text=True).stdout
    command = "run" if "\n  run " in usage else scene_dict["analysis"]["type"]
    quiet = ["--quiet"] if "--quiet" in usage else []  # no progress lines (older builds print none)
    done = subprocess.run([str(exe), command, str(scene_file), "-o", str(folder / "out"), *quiet],
                          capture_output=True, text=True)
    summary_file = folder / "out" / "summary.json"
    summary = json.loads(summary_file.read_text()) if summary_file.exists() else {}
    return done.returncode, summary, done.stderr


def knows_step_control(exe, folder):
    """Whether the build reads "step_control" (a short fixed-step dynamic run succeeds)."""
    probe = scene(2, dict(SELF_WEIGHT, dynamic=True))
    probe["analysis"].update(end_time=1e-3, output_interval=1e-3, step_control="fixed")
    code, summary, _ = run_cli(exe, probe, folder)
    return code == 0 and summary.get("usable", False)


def side_by_side(builds, repeat):
    """Prints, per case, each build's median wall_time_s over `repeat` alternated processes
    (after one warm-up each), baseline / now and the peer ratio it implies."""
    with tempfile.TemporaryDirectory() as tmp:
        folder = pathlib.Path(tmp)
        fixed = {name: knows_step_control(exe, folder) for name, exe in builds.items()}
        print("| scene | elements | baseline [ms] | now [ms] | baseline / now | peer [ms] |"
              " peer / ancf published | implied peer / now | tip difference |")
        print("|---|---|---|---|---|---|---|---|---|")
        for (name, n, peer_ms, p), published in zip(CASES, PUBLISHED_ANCF):
            times = {build: [] for build in builds}
            tips = {}
            for k in range(repeat + 1):  # k = 0: the warm-up
                order = list(builds) if k % 2 == 0 else list(builds)[::-1]
                for build in order:
                    scene_dict = scene(n, p)
                    if p.get("dynamic") and fixed[build]:
                        scene_dict["analysis"]["step_control"] = "fixed"
                    code, summary, err = run_cli(builds[build], scene_dict, folder)
                    if code != 0 or not summary.get("usable", False):
                        raise SystemExit(f"peer_scenes.py: {build} on {name}, {n} elements: {err.strip()}")
                    if k > 0:
                        times[build].append(summary["wall_time_s"] * 1e3)
                    if summary.get("nodes"):  # static runs: the tip's position
                        tips[build] = summary["nodes"][0]["position"]
            base, now = (statistics.median(times[b]) for b in ("baseline", "now"))
            tip = (f"{max(abs(a - b) for a, b in zip(tips['baseline'], tips['now'])):.1e}"
                   if len(tips) == 2 else "")
            print(f"| {name} | {n} | {base:.3g} | {now:.3g} | {base / now:.2f} | {peer_ms} |"
                  f" {peer_ms / published:.1f} | {peer_ms / published * base / now:.1f} | {tip} |", flush=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--baseline", type=pathlib.Path,
                        help="another build's ancf executable: time both side by side")
    parser.add_argument("--now", type=pathlib.Path,
                        help="this tree's ancf executable for --baseline (default build/src/ancf)")
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    if args.baseline:
        if args.repeat < 5:
            raise SystemExit("peer_scenes.py: --baseline wants medians of at least 5 (--repeat)")
        now = args.now or root / "build" / "src" / "ancf"
        side_by_side({"baseline": args.baseline.resolve(), "now": now.resolve()}, args.repeat)
        return
    print("| scene | elements | iterations (factorizations) | ancf solve [ms] (median) | peer [ms] | peer / ancf |"
          " Ceres (static) or full Newton (dynamic) [ms] |")
    print("|---|---|---|---|---|---|---|")
    for name, n, peer_ms, p in CASES:
        dynamic = p.get("dynamic")
        fixed = {"step_control": "fixed"} if dynamic else {}  # the peer's h = 1e-4
        ms, result = timed(scene(n, p), args.repeat, **fixed)
        work = f"{result.iterations}" + (f" ({result.factorizations})" if dynamic else "")
        other_ms, _ = timed(scene(n, p), args.repeat,
                            **({"modified_newton": False, **fixed} if dynamic else {"solver": "ceres"}))
        print(f"| {name} | {n} | {work} | {ms:.2f} | {peer_ms} | {peer_ms / ms:.1f} | {other_ms:.1f} |", flush=True)

    print()
    print("| scene | elements | steps | iterations (factorizations) | solve [ms] (median) | ns per element"
          " and step | full Newton [ms] | full / modified |")
    print("|---|---|---|---|---|---|---|---|")
    for name, file, counts in SWEEPS:
        base = json.loads((root / "scenes" / file).read_text())
        for n in counts:
            base["beams"][0]["elements"] = n
            ms, result = timed(base, args.repeat)
            full_ms, _ = timed(base, args.repeat, modified_newton=False)
            per = ms * 1e6 / (n * result.steps)
            print(f"| {name} | {n} | {result.steps} | {result.iterations} ({result.factorizations}) |"
                  f" {ms:.1f} | {per:.0f} | {full_ms:.1f} | {full_ms / ms:.2f} |", flush=True)


if __name__ == "__main__":
    main()
