#!/usr/bin/env python3
"""Fault injection on the command-line tool's results folder (docs/results-folder.md).

    faults.py CASE --ancf PATH --work DIR [--runs N]

CASE: kill_static, kill_dynamic, concurrent, full_disk, unwritable, ranges. Each case runs the
tool many times, injects its fault (signals at seeded random moments, several runs into one
folder, a file system or file size limit too small, targets that cannot be written, settings
out of range) and after every run checks the folder against the rules: it holds exactly one
run's files, each whole, and its summary.json's record agrees with the exit status and with
the files present; a run refused at its start leaves the folder as it was. Prints a line per
case outcome and exits 1 on the first inconsistency (77: skipped, with the reason).
"""

import argparse
import collections
import copy
import fcntl
import hashlib
import json
import os
import random
import resource
import signal
import subprocess
import sys
import tempfile
import time

SKIP = 77
HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))


class Inconsistent(Exception):
    pass


def require(condition, folder, what):
    if not condition:
        raise Inconsistent(f"{folder}: {what}")


# --- scenes -----------------------------------------------------------------------------

def load_scene(name):
    with open(os.path.join(SOURCE, "scenes", name)) as f:
        return json.load(f)


def static_scene():
    """S1 on 256 elements in 400 load steps (~0.5 s, three quarters of it solving): a signal
    lands in the solve most of the time."""
    scene = load_scene("s1_tip_load_gerstmayr_irschik.json")
    scene["beams"][0]["elements"] = 256
    del scene["analysis"]["load_factors"]
    scene["analysis"]["load_steps"] = 400
    return scene


def dynamic_scene():
    """D1 on 16 elements over 2 s with VTK frames (~0.2 s; ~3 s under ASan): rows and frames
    stream out as it goes."""
    scene = load_scene("d1_flexible_pendulum.json")
    scene["beams"][0]["elements"] = 16
    scene["analysis"]["end_time"] = 2.0
    scene["output"]["vtk"] = True
    return scene


def write_scene(work, name, scene):
    path = os.path.join(work, name + ".json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


# --- the folder's rules -----------------------------------------------------------------

def snapshot(folder):
    """Every file of the folder (recursively) with a hash of its bytes; None if absent."""
    if not os.path.exists(folder):
        return None
    state = {}
    for root, _, files in os.walk(folder):
        for name in files:
            path = os.path.join(root, name)
            with open(path, "rb") as f:
                state[os.path.relpath(path, folder)] = hashlib.sha1(f.read()).hexdigest()
    return state


def lock_is_free(folder):
    parent, name = os.path.split(os.path.abspath(folder))
    path = os.path.join(parent, "." + name + ".lock")
    if not os.path.exists(path):
        return True
    with open(path) as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            return False
        fcntl.flock(f, fcntl.LOCK_UN)
    return True


def check_csv(folder, name, strictly_increasing_first=False, killed=False):
    """Whole rows only, one column count, no NUL bytes; returns the data rows. A killed run's
    last row may be cut (SIGKILL can stop a write at a page boundary: docs/results-folder.md);
    what precedes it must be whole."""
    path = os.path.join(folder, name)
    with open(path, "rb") as f:
        data = f.read()
    require(b"\0" not in data, folder, f"{name} holds NUL bytes")
    require(killed or data.endswith(b"\n"), folder, f"{name} does not end at a row boundary")
    lines = data.decode().split("\n")[:-1]
    require(len(lines) >= 1, folder, f"{name} has no header")
    width = len(lines[0].split(","))
    rows = []
    for k, line in enumerate(lines[1:], start=2):
        cells = line.split(",")
        require(len(cells) == width, folder, f"{name} line {k} has {len(cells)} cells, the header {width}")
        rows.append(cells)
    if strictly_increasing_first:
        times = [float(r[0]) for r in rows]
        require(all(b > a for a, b in zip(times, times[1:])), folder, f"{name}: t does not increase")
    return rows


def listed_files(folder):
    """What the folder holds, in the form of summary.json's run.files."""
    files = {}
    for entry in sorted(os.listdir(folder)):
        path = os.path.join(folder, entry)
        if entry in ("summary.json", ".ancf-run", ".ancf-reserve"):
            continue
        if os.path.isdir(path):
            sizes = [os.path.getsize(os.path.join(r, n)) for r, _, ns in os.walk(path) for n in ns]
            files[entry + "/"] = {"files": len(sizes), "bytes": sum(sizes)}
        else:
            files[entry] = os.path.getsize(path)
    return files


def check_contents(folder, summary):
    """Each result file whole and in agreement with the others."""
    names = set(os.listdir(folder))
    killed = summary["run"]["state"] == "running"
    if "time_series.csv" in names:
        rows = check_csv(folder, "time_series.csv", strictly_increasing_first=True, killed=killed)
        require(not rows or float(rows[0][0]) == 0.0, folder, "time_series.csv does not start at t = 0")
        if "vtk" in names and "series.pvd" in names and not killed:
            frames = len(os.listdir(os.path.join(folder, "vtk")))
            with open(os.path.join(folder, "series.pvd")) as f:
                listed = f.read().count("<DataSet")
            # A series index that could not be rewritten lists a prefix of the frames.
            complete = summary["run"]["state"] != "output_error"
            require(frames == listed or (not complete and listed <= frames), folder,
                    f"{frames} VTK frames, series.pvd lists {listed}")
            require(frames == len(rows), folder, f"{frames} VTK frames for {len(rows)} rows")
    if "load_path.csv" in names:
        rows = check_csv(folder, "load_path.csv")
        if "steps" in summary:
            require(len(rows) == summary["steps"] + 1, folder,
                    f"load_path.csv has {len(rows)} rows for {summary['steps']} steps")
    if "shape.csv" in names:
        rows = check_csv(folder, "shape.csv")
        if "elements" in summary:
            require(len(rows) == summary["elements"] + 1, folder,
                    f"shape.csv has {len(rows)} nodes for {summary['elements']} elements")
    for name in names:
        require(".tmp" not in name or killed, folder,
                f"a finished run left the temporary {name}")


def check_folder(folder, exit_code, pid, before, stderr):
    """The rules of docs/results-folder.md after one run; returns the outcome's name."""
    summary_path = os.path.join(folder, "summary.json")
    if not os.path.exists(summary_path) or json.load(open(summary_path))["run"]["pid"] != pid:
        # The run never took the folder: refused, or killed before it got there.
        require(snapshot(folder) == before, folder, "a run that never took the folder changed it")
        require(exit_code in (2, -signal.SIGKILL, -signal.SIGINT, -signal.SIGTERM, 130, 143), folder,
                f"a run that never took the folder exited {exit_code}")
        if exit_code == 2:
            require("error: " in stderr, folder, "a refused run said nothing")
            return "refused"
        return "untouched"
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    run = summary["run"]
    require(run["pid"] == pid, folder, f"summary.json is process {run['pid']}'s, not {pid}'s")
    with open(os.path.join(folder, ".ancf-run")) as f:
        require(json.load(f)["pid"] == pid, folder, "the marker is another run's")
    check_contents(folder, summary)
    if run["state"] == "running":  # killed before it could record its end
        require(exit_code < 0, folder, f"a summary still 'running' after exit {exit_code}")
        require(lock_is_free(folder), folder, "the lock is held after the run ended")
        require("killed" in run["detail"], folder, "a killed run's summary does not say so")
        series = os.path.join(folder, "time_series.csv")
        cut = os.path.exists(series) and not open(series, "rb").read().endswith(b"\n")
        return "killed, row cut" if cut else "killed"
    if exit_code == -signal.SIGKILL:  # killed after it had recorded its end: the folder is whole
        exit_code = run["exit_code"]
        killed_late = True
    else:
        killed_late = False
    require(run["exit_code"] == exit_code, folder, f"run.exit_code {run['exit_code']}, the process {exit_code}")
    require(run["files"] == listed_files(folder), folder,
            f"run.files {run['files']} differ from the folder {listed_files(folder)}")
    expected = {0: "finished", 1: "finished", 2: "bad_input", 3: "output_error",
                130: "interrupted", 143: "interrupted"}
    require(run["state"] == expected.get(exit_code), folder, f"state {run['state']} with exit {exit_code}")
    require(exit_code != 0 or summary["status"] == "converged", folder, "exit 0 but not converged")
    if run["state"] == "interrupted":
        require("interrupted by SIG" in summary["message"], folder, "an interrupted summary does not say so")
    if run["state"] == "output_error":
        require(": " in run["detail"] and "cannot" in run["detail"], folder, "an output error without its reason")
    return run["state"] + (" (then killed)" if killed_late else "")


class Runner:
    def __init__(self, ancf, work):
        self.ancf, self.work = ancf, work
        self.outcomes = collections.Counter()

    def start(self, scene, folder, limit=None):
        preexec = None
        if limit is not None:
            preexec = lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
        return subprocess.Popen([self.ancf, "run", scene, "-o", folder], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, preexec_fn=preexec)

    def finish(self, process, folder, before, case):
        out, err = process.communicate(timeout=600)
        outcome = check_folder(folder, process.returncode, process.pid, before, err)
        self.outcomes[(case, outcome, process.returncode)] += 1
        return outcome, err

    def run(self, scene, folder, case, limit=None):
        before = snapshot(folder)
        return self.finish(self.start(scene, folder, limit), folder, before, case)

    def report(self):
        for (case, outcome, code), count in sorted(self.outcomes.items()):
            print(f"{case:28s} {outcome:13s} exit {code:4d}: {count} runs, 0 inconsistent")


# --- cases ------------------------------------------------------------------------------

def timed(runner, scene, folder):
    start = time.monotonic()
    outcome, _ = runner.run(scene, folder, "baseline")
    require(outcome == "finished", folder, f"the baseline run ended {outcome}")
    return time.monotonic() - start


def kill_case(runner, scene, folder, runs, seed, case):
    duration = timed(runner, scene, folder)
    rng = random.Random(seed)
    signals = [signal.SIGKILL, signal.SIGINT, signal.SIGTERM]
    for k in range(runs):
        before = snapshot(folder)
        process = runner.start(scene, folder)
        time.sleep(rng.uniform(0, 1.1 * duration))
        sig = signals[k % 3]
        process.send_signal(sig)
        runner.finish(process, folder, before, f"{case} {signal.Signals(sig).name}")
        if k % 2 == 1:  # and a complete run into the same folder
            runner.run(scene, folder, f"{case} rerun")


def kill_static(runner, args):
    kill_case(runner, write_scene(args.work, "static", static_scene()), os.path.join(args.work, "static.out"),
              args.runs, 1, "kill static")


def kill_dynamic(runner, args):
    kill_case(runner, write_scene(args.work, "dynamic", dynamic_scene()), os.path.join(args.work, "dynamic.out"),
              args.runs, 2, "kill dynamic")


def concurrent(runner, args):
    """Several runs into one folder at once: one at a time gets it, the others are refused."""
    for name, scene in (("static", static_scene()), ("dynamic", dynamic_scene())):
        path = write_scene(args.work, "concurrent_" + name, scene)
        folder = os.path.join(args.work, "concurrent_" + name + ".out")
        for _ in range(max(1, args.runs // 4)):
            processes = [runner.start(path, folder) for _ in range(8)]
            results = [p.communicate(timeout=600) + (p.returncode, p.pid) for p in processes]
            codes = [r[2] for r in results]
            require(0 in codes, folder, f"no concurrent run finished: exits {codes}")
            for out, err, code, pid in results:
                require(code in (0, 2), folder, f"a concurrent run exited {code}: {err}")
                if code == 2:
                    require("is in use by another run" in err, folder, f"a refused run said {err!r}")
                runner.outcomes[(f"concurrent {name}", "finished" if code == 0 else "refused", code)] += 1
            with open(os.path.join(folder, "summary.json")) as f:
                winner = json.load(f)["run"]["pid"]
            require(winner in [r[3] for r in results if r[2] == 0], folder, "the folder is no finished run's")
            check_folder(folder, 0, winner, None, "")
        # Eight runs into eight folders at once: unique temporary names, no collisions.
        processes = [(runner.start(path, f"{folder}{k}"), f"{folder}{k}") for k in range(8)]
        for p, target in processes:
            runner.finish(p, target, None, f"parallel {name} folders")


def mount_tmpfs(path, size, read_only=False):
    os.makedirs(path, exist_ok=True)
    options = f"size={size}" + (",ro" if read_only else "")
    result = subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", path], capture_output=True, text=True)
    return result.returncode == 0, result.stderr.strip()


def full_disk(runner, args):
    """A file system too small, then a file size limit: every run whole or refused."""
    tried = False
    for kind, scene in (("static", static_scene()), ("dynamic", dynamic_scene())):
        path = write_scene(args.work, "full_" + kind, scene)
        if os.geteuid() == 0:
            for size in ("16k", "48k", "64k", "256k", "1m"):
                mount = os.path.join(args.work, f"tmpfs_{kind}_{size}")
                ok, why = mount_tmpfs(mount, size)
                if not ok:
                    print(f"full disk on tmpfs: skipped ({why})")
                    break
                tried = True
                try:
                    for _ in range(2):  # twice: the second replaces the first's folder
                        runner.run(path, os.path.join(mount, "out"), f"tmpfs {size} {kind}")
                finally:
                    subprocess.run(["umount", mount])
        for limit in (1024, 40000, 100000, 1000000):
            tried = True
            runner.run(path, os.path.join(args.work, f"fsize_{kind}"), f"file size {limit} {kind}", limit)
    return tried


def unwritable(runner, args):
    path = write_scene(args.work, "unwritable", static_scene())
    a_file = os.path.join(args.work, "a_file")
    open(a_file, "w").write("not a folder\n")
    foreign = os.path.join(args.work, "foreign")
    os.makedirs(foreign, exist_ok=True)
    open(os.path.join(foreign, "notes.txt"), "w").write("mine\n")
    link = os.path.join(args.work, "link")
    if not os.path.lexists(link):
        os.symlink(foreign, link)
    for target, expected in (("/proc/ancf-cannot-write", "cannot create directory"),
                             (os.path.join(a_file, "out"), "cannot create directory"),
                             (a_file, "is not a folder"),
                             (foreign, "\"notes.txt\", which is not an ancf run's file"),
                             (link, "is a symbolic link")):
        outcome, err = runner.run(path, target, "unwritable " + os.path.basename(target))
        require(outcome == "refused" and expected in err, target, f"expected {expected!r}, got {err!r}")
    require(open(os.path.join(foreign, "notes.txt")).read() == "mine\n", foreign, "a foreign file was touched")
    if os.geteuid() == 0:
        mount = os.path.join(args.work, "read_only")
        ok, why = mount_tmpfs(mount, "1m", read_only=True)
        if ok:
            try:
                outcome, err = runner.run(path, os.path.join(mount, "out"), "unwritable read-only tmpfs")
                require(outcome == "refused" and "Read-only file system" in err, mount, err)
            finally:
                subprocess.run(["umount", mount])
        else:
            print(f"read-only mount: skipped ({why})")


# Settings out of range: (what to change, the field the error must name). Each is refused
# before the run, so the folder of the earlier run stays as it was.
RANGES = [
    (("analysis", "tolerance", 1e308), "analysis.tolerance"),
    (("analysis", "tolerance", 0.5), "analysis.tolerance"),
    (("analysis", "tolerance", 0.0), "analysis.tolerance"),
    (("analysis", "load_steps", 10**9), "analysis.load_steps"),
    (("analysis", "load_steps", 0), "analysis.load_steps"),
    (("analysis", "max_iterations", 0), "analysis.max_iterations"),
    (("analysis", "min_step", -1), "analysis.min_step"),
    (("beam", "EI", "1e-400"), "beams[0].EI"),
    (("beam", "EA", 1e308), "beams[0].EA"),
    (("beam", "EA", "1e400"), "beams[0].EA"),
    (("beam", "elements", 0), "beams[0].elements"),
    (("beam", "elements", 10**9), "beams[0].elements"),
    (("beam", "length", -1), "beams[0].length"),
    (("beam", "name", "a\nb"), "beams[0].name"),
    (("beam", "EA", 1e20), "beams[0].EI"),  # EA L^3/(EI l) beyond what double resolves
]
# The same for a dynamic run.
DYNAMIC_RANGES = [
    (("analysis", "output_interval", 1e-9), "analysis.output_interval"),
    (("analysis", "time_step", 1e-12), "analysis.min_time_step"),
    (("analysis", "tolerance", 1.0), "analysis.tolerance"),
    (("analysis", "max_iterations", 10**6), "analysis.max_iterations"),
    (("analysis", "rho_infinity", 2), "analysis.rho_infinity"),
    (("beam", "rhoA", 1e31), "beams[0].rhoA"),
]


def ranges(runner, args):
    for kind, base, cases in (("static", static_scene(), RANGES), ("dynamic", dynamic_scene(), DYNAMIC_RANGES)):
        check_ranges(runner, args, kind, base, cases)


def check_ranges(runner, args, kind, base, cases):
    folder = os.path.join(args.work, f"ranges_{kind}.out")
    runner.run(write_scene(args.work, f"ranges_{kind}", base), folder, f"ranges {kind} baseline")
    for (where, field, value), path in cases:
        scene = copy.deepcopy(base)
        target = scene["analysis"] if where == "analysis" else scene["beams"][0]
        target[field] = 0 if isinstance(value, str) and value[0].isdigit() else value
        text = json.dumps(scene)
        if isinstance(value, str) and value[0].isdigit():  # a literal JSON cannot carry as a float
            text = text.replace(f'"{field}": 0', f'"{field}": {value}')
        scene_path = os.path.join(args.work, "range.json")
        open(scene_path, "w").write(text)
        outcome, err = runner.run(scene_path, folder, f"range {kind} {field}={value!r}")
        require(outcome == "refused" and f"error: {path}:" in err, folder,
                f"{field} = {value!r}: expected an error naming {path}, got {err!r}")


CASES = {"kill_static": kill_static, "kill_dynamic": kill_dynamic, "concurrent": concurrent,
         "full_disk": full_disk, "unwritable": unwritable, "ranges": ranges}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("case", choices=sorted(CASES))
    parser.add_argument("--ancf", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--runs", type=int, default=12)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    args.work = tempfile.mkdtemp(dir=args.work, prefix=args.case + "-")
    runner = Runner(args.ancf, args.work)
    try:
        tried = CASES[args.case](runner, args)
    except Inconsistent as error:
        runner.report()
        print(f"INCONSISTENT: {error}")
        return 1
    runner.report()
    if tried is False:
        print("SKIPPED: no way to fill a file system here")
        return SKIP
    print(f"{args.case}: every folder consistent")
    return 0


if __name__ == "__main__":
    sys.exit(main())
