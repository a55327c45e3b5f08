#!/usr/bin/env python3
"""Whole runs on the scenes of ../shared/reference/peer-figures.md, timed by the solver.

    /usr/bin/python3 benchmarks/peer_scenes.py [--ancf build/src/ancf] [--repeat 7]

Writes the scenes to a temporary folder, runs each `repeat` times with `ancf static` (or
`ancf dynamic`) and prints the median of summary.json's wall_time_s (the solve, not process
start or scene reading), next to the peer's published figure. gerstmayr_irschik gauss_5_3 is the peer's
element (epsilon = |r'| - 1, K = r' x r'' / |r'|^2, Gauss 5/3).
"""

import argparse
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ancf", default="build/src/ancf")
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    print("| scene | elements | iterations | ancf solve [ms] (median) | peer [ms] | peer / ancf |")
    print("|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name, n, peer_ms, p in CASES:
            path = pathlib.Path(tmp) / f"scene_{len(name)}_{n}.json"
            path.write_text(json.dumps(scene(n, p)))
            times = []
            for _ in range(args.repeat):
                command = "dynamic" if p.get("dynamic") else "static"
                subprocess.run([args.ancf, command, str(path), "-o", str(path.with_suffix(""))],
                               check=True, capture_output=True)
                summary = json.loads((path.with_suffix("") / "summary.json").read_text())
                times.append(summary["wall_time_s"] * 1e3)
            ms = statistics.median(times)
            print(f"| {name} | {n} | {summary['iterations']} | {ms:.2f} | {peer_ms} | {peer_ms / ms:.1f} |",
                  flush=True)


if __name__ == "__main__":
    main()
