"""Parameter sweeps: a base scene varied over a grid or a list of parameter sets, each case
solved independently on any concurrent.futures.Executor (docs/python.md, "Sweeps"):

    rows = ancf.sweep(base, {"beams[0].elements": [4, 8, 16], "loads[0].value[1]": [-1, -2]})
    rows = ancf.sweep(base, params, executor=MPIPoolExecutor())        # mpi4py, a cluster
    rows = ancf.sweep(base, params, executor=client.get_executor())    # Dask

`base` is a scene as a dict (docs/scene-format.md); a parameter's name is a path into it
("analysis.load_steps", "beams[0].EI"). Every case is one single-threaded solve, so a case's
numbers do not depend on where it ran. A case that fails (bad input, an exception) is reported
in its row; the others go on.
"""

import concurrent.futures
import copy
import csv
import itertools
import os
import re
import sys
import time

import numpy as np

_STEP = re.compile(r"([^.\[\]]+)|\[(\d+)\]")


def _set(scene, path, value):
    """scene[path] = value for a path such as "beams[0].EI" or "loads[0].value[1]"."""
    keys = [name if name else int(index) for name, index in _STEP.findall(path)]
    if not keys:
        raise ValueError(f"{path!r}: not a parameter path")
    target = scene
    for key in keys[:-1]:
        target = target[key]
    target[keys[-1]] = value


def cases(parameters):
    """The parameter sets of a sweep: a dict of lists is a grid (every combination, the last
    name varying fastest); a list of dicts is taken as it is."""
    if isinstance(parameters, dict):
        names = list(parameters)
        return [dict(zip(names, values)) for values in itertools.product(*(parameters[n] for n in names))]
    return [dict(p) for p in parameters]


def run_case(base, parameters):
    """One case: the base scene with `parameters` applied, solved; a flat dict of results.

    Static: the tracked nodes' final displacement (<beam>_<node>_ux, _uy) and the load factor
    reached; modes: omega_1 ...; dynamic: the tracked columns' final values and the energy
    drift. Always: status, message, wall_time, iterations."""
    import ancf  # in the worker

    row = dict(parameters)
    scene_dict = copy.deepcopy(base)
    try:
        for path, value in parameters.items():
            _set(scene_dict, path, value)
        scene = ancf.load(scene_dict)
        result = ancf.run(scene)
    except Exception as error:  # noqa: BLE001: a failing case is data, not the end of the sweep
        row.update(status="error", message=f"{type(error).__name__}: {error}")
        return row
    row.update(status=result.status, message=result.message)
    if isinstance(result, ancf.ModesResult):
        row.update({f"omega_{k + 1}": w for k, w in enumerate(result.omega)})
        return row
    row.update(wall_time=result.wall_time, iterations=result.iterations)
    if isinstance(result, ancf.DynamicResult):
        row.update(time_reached=result.time_reached, steps=result.steps, energy_drift=result.energy_drift)
        row.update({c: result[c][-1] for c in result.columns if c.endswith(("_ux", "_uy"))})
        return row
    row.update(load_factor=result.load_factor, steps=result.steps)
    names = scene.model.beam_names
    for node in scene.output.nodes:
        ux, uy = result.displacement(node)[-1]
        label = f"{names[node.beam]}_{node.node}"
        row.update({f"{label}_ux": ux, f"{label}_uy": uy})
    return row


class SerialExecutor(concurrent.futures.Executor):
    """Runs each case at once, in this process: the reference the parallel runs are held to."""

    def submit(self, fn, *args, **kwargs):
        future = concurrent.futures.Future()
        future.set_result(fn(*args, **kwargs))
        return future


class SweepResult(list):
    """The rows of a sweep (one dict per case, in the order of `cases`), with a table view."""

    def columns(self):
        names = []
        for row in self:
            names += [k for k in row if k not in names]
        return names

    def table(self):
        """A NumPy structured array: numbers as float64 (NaN where a case has none), text as str."""
        names = self.columns()
        text = {n for n in names for row in self if n in row and isinstance(row[n], str)}
        dtype = [(n, object if n in text else np.float64) for n in names]
        data = np.empty(len(self), dtype=dtype)
        for i, row in enumerate(self):
            for n in names:
                data[n][i] = row.get(n, "" if n in text else np.nan)
        return data

    def to_csv(self, path):
        names = self.columns()
        with open(path, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=names)
            writer.writeheader()
            for row in self:
                writer.writerow({n: repr(v) if isinstance(v, float) else v for n, v in row.items()})


def sweep(base, parameters, executor=None, progress=True, csv_path=None):
    """Every case of `parameters` applied to `base`, on `executor` (a process pool of one
    worker per core by default); returns a SweepResult in case order. `progress`: True prints
    "sweep: k/n" to stderr as cases finish, a callable gets (done, total)."""
    sets = cases(parameters)
    own = executor is None
    if own:
        executor = concurrent.futures.ProcessPoolExecutor(max_workers=os.cpu_count())
    report = progress if callable(progress) else (_print_progress if progress else None)
    start = time.perf_counter()
    try:
        futures = {executor.submit(run_case, base, p): k for k, p in enumerate(sets)}
        rows = [None] * len(sets)
        for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
            k = futures[future]
            try:
                rows[k] = future.result()
            except Exception as error:  # noqa: BLE001: e.g. a worker that died
                rows[k] = dict(sets[k], status="error", message=f"{type(error).__name__}: {error}")
            if report:
                report(done, len(sets))
    finally:
        if own:
            executor.shutdown()
    result = SweepResult(rows)
    result.wall_time = time.perf_counter() - start
    if csv_path:
        result.to_csv(csv_path)
    return result


def _print_progress(done, total):
    print(f"\rsweep: {done}/{total}", end="\n" if done == total else "", file=sys.stderr, flush=True)
