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


def test_names_with_commas_and_quotes_survive_the_csv_files(tmp_path):
    """A beam named `tip, "A"` is quoted in shape.csv and load_path.csv (RFC 4180); the plots
    read the files with the csv module and keep the name whole."""
    import csv
    import json
    name = 'tip, "A"'
    scene = {"beams": [{"name": name, "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 4,
                        "EA": 1e4, "EI": 1, "formulation": "gerstmayr_irschik"}],
             "supports": [{"type": "clamp", "beam": name, "node": "start"}],
             "loads": [{"type": "force", "beam": name, "node": "end", "value": [0, -1]}],
             "analysis": {"type": "static", "load_steps": 2},
             "output": {"nodes": [{"beam": name, "node": "end"}]}}
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    tool = os.environ.get("ANCF_TOOL", str(SOURCE / "build" / "src" / "ancf"))
    out = tmp_path / "out"
    subprocess.run([tool, "run", str(tmp_path / "scene.json"), "-o", str(out)], check=True, capture_output=True)
    with open(out / "shape.csv", newline="") as f:
        rows = list(csv.reader(f))
    assert all(len(row) == 6 for row in rows) and {row[0] for row in rows[1:]} == {name}
    assert plot._read_csv(out / "load_path.csv")[0][5:] == [name + "_4_ux", name + "_4_uy", name + "_4_rotation"]
    assert list(plot._shape_polylines(out / "shape.csv")) == [name]
    assert {p.name for p in plot.plot_output_dir(out)} == {"shape.png", "load_path.png"}
