"""Every plot type renders a real PNG (checked by its signature and size), from results and
from an output folder of the `ancf` tool (`ancf plot OUTDIR`)."""

import os
import subprocess

import numpy as np
import pytest

import ancf
from ancf import plot
from conftest import SOURCE, cantilever

PNG = b"\x89PNG\r\n\x1a\n"


def saved(fig, path):
    fig.savefig(path)
    data = path.read_bytes()
    # A PNG signature and more than a blank canvas's bytes (a 6 x 4.5 in figure with axes).
    assert data[:8] == PNG and len(data) > 10000, path
    return data


@pytest.fixture(scope="module")
def static():
    model, tip = cantilever(elements=8)
    return ancf.solve_static(model, load_steps=5), tip


def test_deformed_shapes_and_load_displacement(static, tmp_path):
    result, tip = static
    saved(plot.deformed_shapes(result), tmp_path / "shapes.png")
    saved(plot.load_displacement(result.load_factors, result.displacement(tip)), tmp_path / "path.png")


def test_time_history_and_energy_balance(scenes, tmp_path):
    result = ancf.run(str(scenes / "d1_flexible_pendulum.json"))
    saved(plot.time_history(result, ["kinetic", "strain"]), tmp_path / "history.png")
    saved(plot.energy_balance(result), tmp_path / "energy.png")


def test_mode_shapes(scenes, tmp_path):
    saved(plot.modes(ancf.run(str(scenes / "s3_clamped_free_modes.json"))), tmp_path / "modes.png")


def test_error_against_run_time(tmp_path):
    times = np.array([1e-3, 2e-3, 4e-3])
    saved(plot.error_against_time({"newton": (times, 1e-2 * times ** -2 * 1e-6)}), tmp_path / "error.png")


@pytest.mark.parametrize("scene, expected", [
    ("s1_tip_load_gerstmayr_irschik.json", {"shape.png", "load_path.png"}),
    ("d1_flexible_pendulum.json", {"energy.png", "time_series.png"}),
    ("s3_clamped_free_modes.json", {"modes.png"}),
])
def test_ancf_plot_turns_an_output_folder_into_pngs(scene, expected, tmp_path):
    tool = os.environ.get("ANCF_TOOL", str(SOURCE / "build" / "src" / "ancf"))
    out = tmp_path / "out"
    subprocess.run([tool, "run", str(SOURCE / "scenes" / scene), "-o", str(out)], check=True, capture_output=True)
    done = subprocess.run([tool, "plot", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    written = {os.path.basename(line) for line in done.stdout.split()}
    assert expected <= written
    for name in expected:
        data = (out / name).read_bytes()
        assert data[:8] == PNG and len(data) > 10000


def test_ancf_plot_of_a_missing_folder_fails_loudly(tmp_path):
    assert plot.main([str(tmp_path / "nothing")]) == 2
