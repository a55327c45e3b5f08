"""Sweeps give the same rows, bit for bit, serially, on a process pool, on MPI and on Dask;
a failing case is reported in its row without losing the others."""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import ancf
from ancf.sweeps import cases
from sweep_cases import BASE, PARAMETERS

HERE = os.path.dirname(os.path.abspath(__file__))


def as_text(rows):
    """Rows with floats as repr (equal text is equal bits), without the wall time."""
    return [{k: (repr(v) if isinstance(v, float) else v) for k, v in row.items() if k != "wall_time"}
            for row in rows]


@pytest.fixture(scope="module")
def serial():
    return ancf.sweep(BASE, PARAMETERS, executor=ancf.SerialExecutor(), progress=False)


def test_serial_rows_solve_and_report_failures(serial, tmp_path):
    assert len(serial) == 7
    good = [r for r in serial if r["status"] == "converged"]
    assert len(good) == 6
    bad = serial[-1]
    assert bad["status"] == "error" and "beams[0].EI: must be >= 0, got -1" in bad["message"]
    # Each row is the scene solved directly: alpha = 3 on 8 elements, the tip of ancf.run.
    scene = json.loads(json.dumps(BASE))
    scene["beams"][0]["elements"] = 8
    scene["loads"][0]["value"][1] = -3
    direct = ancf.run(scene)
    row = serial[5]
    tip = ancf.load(scene).output.nodes[0]
    assert (row["c_8_ux"], row["c_8_uy"]) == tuple(direct.displacement(tip)[-1])
    table = serial.table()
    assert table["beams[0].elements"][:6].tolist() == [2, 2, 4, 4, 8, 8]
    assert np.isnan(table["c_8_ux"][0])  # a 2-element row has no node 8
    serial.to_csv(tmp_path / "sweep.csv")
    assert (tmp_path / "sweep.csv").read_text().splitlines()[0].startswith("beams[0].elements,")


def test_grid_expands_every_combination():
    grid = cases({"a": [1, 2], "b": [3, 4, 5]})
    assert grid == [{"a": 1, "b": 3}, {"a": 1, "b": 4}, {"a": 1, "b": 5},
                    {"a": 2, "b": 3}, {"a": 2, "b": 4}, {"a": 2, "b": 5}]


def test_process_pool_is_bit_identical(serial, capsys):
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=2) as pool:
        rows = ancf.sweep(BASE, PARAMETERS, executor=pool, progress=True)
    assert as_text(rows) == as_text(serial)
    assert "sweep: 7/7" in capsys.readouterr().err


@pytest.mark.skipif(shutil.which("mpiexec") is None, reason="no mpiexec (Debian: openmpi-bin)")
def test_mpi_is_bit_identical(serial, tmp_path):
    out = tmp_path / "mpi.json"
    # As root OpenMPI wants --allow-run-as-root; --oversubscribe lets 3 ranks share 2 cores.
    command = ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", "3", "-x", "PYTHONPATH",
               sys.executable, "-m", "mpi4py.futures", os.path.join(HERE, "sweep_mpi_main.py"), str(out)]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([HERE] + sys.path))
    done = subprocess.run(command, capture_output=True, text=True, timeout=300, env=env, cwd=HERE)
    assert done.returncode == 0, done.stdout + done.stderr
    assert as_text(json.loads(out.read_text())) == as_text(serial)


def test_dask_is_bit_identical(serial):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with distributed.Client(cluster) as client:
            rows = ancf.sweep(BASE, PARAMETERS, executor=client.get_executor(), progress=False)
    assert as_text(rows) == as_text(serial)
