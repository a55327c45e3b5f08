#!/usr/bin/env python3
"""Whole runs on the scenes of docs/peer-comparison.md, timed by the solver, and
the D1 and D2 dynamic scenes (scenes/) against element count.

    /usr/bin/python3 benchmarks/peer_scenes.py [--ancf build/src/ancf] [--repeat 7]

Writes the scenes to a temporary folder, runs each `repeat` times with `ancf static` (or
`ancf dynamic`) and prints the median of summary.json's wall_time_s (the solve with the
solver's setup, not process start, scene reading or model building), next to the peer's
published figure. gerstmayr_irschik gauss_5_3 is the peer's element (epsilon = |r'| - 1,
K = r' x r'' / |r'|^2, Gauss 5/3). Static runs are timed with Newton (the default) and with
Ceres; dynamic runs with modified Newton (the default) and with a fresh matrix every step
("modified_newton": false).
"""

import argparse
import copy
import json
import pathlib
import statistics
import subprocess
import tempfile

# (name, elements, peer's solve time [ms], scene parameters)
CASES = [("self-weight, 1 step", n, ms, dict(L=2.0, EA=1e6, EI=833.333, rhoA=78.0, steps=1,
                                             load={"type": "gravity", "value": [0, -9.81]}))
         for n, ms in [(32, 2.3), (128, 5.7), (512, 22.6)]]
CASES += [("tip load 3EI/L^2, 10 steps", n, ms,
           dict(L=2.0, EA=2.07e9, EI=1.725e6, rhoA=0.0, steps=10,
                load={"type": "force", "beam": "c", "node": "end", "value": [0, -3 * 1.725e6 / 4]}))
          for n, ms in [(8, 3.6), (64, 15.2), (256, 54.9)]]
CASES += [("self-weight released, gen.-alpha 0.9, h = 1e-4, 1 s", n, ms,
           dict(L=2.0, EA=1e6, EI=833.333, rhoA=78.0, dynamic=True,
                load={"type": "gravity", "value": [0, -9.81]}))
          for n, ms in [(32, 1670), (128, 6580)]]


def scene(n, p):
    return {"beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": p["L"],
                       "elements": n, "EA": p["EA"], "EI": p["EI"], "rhoA": p["rhoA"],
                       "formulation": "gerstmayr_irschik", "quadrature": "gauss_5_3"}],
            "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
            "loads": [p["load"]],
            "analysis": ({"type": "dynamic", "end_time": 1.0, "time_step": 1e-4,
                          "rho_infinity": 0.9, "output_interval": 0.01}
                         if p.get("dynamic") else {"type": "static", "load_steps": p["steps"]}),
            "output": ({"nodes": [{"beam": "c", "node": "end"}]} if p.get("dynamic") else
                       {"nodes": [{"beam": "c", "node": "end"}], "shape": False, "load_path": False})}


def run(ancf, path, command, repeat):
    """Median solve time [ms] over `repeat` runs, and the last summary."""
    times = []
    for _ in range(repeat):
        subprocess.run([ancf, command, str(path), "-o", str(path.with_suffix(""))], check=True, capture_output=True)
        summary = json.loads((path.with_suffix("") / "summary.json").read_text())
        times.append(summary["wall_time_s"] * 1e3)
    return statistics.median(times), summary


def with_analysis(scene_dict, **fields):
    out = copy.deepcopy(scene_dict)
    out["analysis"].update(fields)
    return out


# D1 (flexible pendulum, 1 s at h = 5e-4) and D2 (spin-up at 6 rad/s, 30 s at h = 0.01, two
# multiplier joints and a drive) from scenes/, at these element counts.
SWEEPS = [("D1 flexible pendulum", "d1_flexible_pendulum.json", [4, 8, 16, 32]),
          ("D2 spin-up, w = 6", "d2_spin_up_w6.json", [5, 10, 20, 40])]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ancf", default="build/src/ancf")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    print("| scene | elements | iterations (factorizations) | ancf solve [ms] (median) | peer [ms] | peer / ancf |"
          " Ceres (static) or full Newton (dynamic) [ms] |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for k, (name, n, peer_ms, p) in enumerate(CASES):
            path = pathlib.Path(tmp) / f"peer_{k}.json"
            command = "dynamic" if p.get("dynamic") else "static"
            path.write_text(json.dumps(scene(n, p)))
            ms, summary = run(args.ancf, path, command, args.repeat)
            work = f"{summary['iterations']}" + (f" ({summary['factorizations']})" if p.get("dynamic") else "")
            other = with_analysis(scene(n, p), **({"modified_newton": False} if p.get("dynamic") else {"solver": "ceres"}))
            path.write_text(json.dumps(other))
            other_ms = run(args.ancf, path, command, args.repeat)[0]
            print(f"| {name} | {n} | {work} | {ms:.2f} | {peer_ms} | {peer_ms / ms:.1f} | {other_ms:.1f} |", flush=True)

        print()
        print("| scene | elements | steps | iterations (factorizations) | solve [ms] (median) | ns per element"
              " and step | full Newton [ms] | full / modified |")
        print("|---|---|---|---|---|---|---|---|")
        for name, file, counts in SWEEPS:
            base = json.loads((root / "scenes" / file).read_text())
            for n in counts:
                scene_dict = copy.deepcopy(base)
                scene_dict["beams"][0]["elements"] = n
                path = pathlib.Path(tmp) / f"sweep_{n}_{file}"
                path.write_text(json.dumps(scene_dict))
                ms, summary = run(args.ancf, path, "dynamic", args.repeat)
                path.write_text(json.dumps(with_analysis(scene_dict, modified_newton=False)))
                full_ms, _ = run(args.ancf, path, "dynamic", args.repeat)
                per = ms * 1e6 / (n * summary["steps"])
                print(f"| {name} | {n} | {summary['steps']} | {summary['iterations']} ({summary['factorizations']}) |"
                      f" {ms:.1f} | {per:.0f} | {full_ms:.1f} | {full_ms / ms:.2f} |", flush=True)


if __name__ == "__main__":
    main()
