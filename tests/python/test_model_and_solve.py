"""The Python API against the C++ library and the command line: the same numbers, the same
messages, results as NumPy arrays."""

import json
import math
import os
import subprocess
import sys

import numpy as np
import pytest

import ancf
from conftest import SOURCE, cantilever

ANCF_TOOL = os.environ.get("ANCF_TOOL", str(SOURCE / "build" / "src" / "ancf"))

S1_TIP_ALPHA3 = (-0.2544201846, -0.6032534411)  # elastica u/L, w/L at alpha = 3 (Mattiasson)


def test_builder_solve_matches_the_elastica():
    model, tip = cantilever(elements=16)
    result = ancf.solve_static(model, load_steps=10)
    assert result.status == "converged" and result.usable
    assert result.load_factors.shape == (11,)
    assert result.q.shape == (11, model.num_dofs)
    ux, uy = result.displacement(tip)[-1]
    # 16 gerstmayr_irschik elements against the inextensible elastica: discretization and
    # axial strain (P/EA = 3e-7) leave ~4e-4 (docs/static-study.md).
    assert abs(ux - S1_TIP_ALPHA3[0]) < 1e-3 and abs(uy - S1_TIP_ALPHA3[1]) < 1e-3
    assert result.shape().shape == (17, 4)


def test_arcs_and_curves_are_the_scene_files_and_stress_free():
    """An arc and a curve from Python are the ones a scene file builds (same reference, bit for
    bit), unloaded they stay put, and a field of another shape is refused by name."""
    b = ancf.ModelBuilder()
    b.add_beam("arch", start=(0, 0), direction=(1, 0), radius=2, angle=-1.0, elements=8, EA=1e6,
               EI=1, formulation="gerstmayr_irschik", quadrature="lobatto_3_3")
    b.add_beam("p", points=[(3, 0), (3.5, 0.125), (4, 0.5)], tangents=[(1, 0), (1, 0.5), (1, 1)],
               EA=1e4, EI=1, formulation="berzeri_shabana")
    from_python = b.build()
    scene = ancf.load({"beams": [
        {"name": "arch", "start": [0, 0], "direction": [1, 0], "radius": 2, "angle": -1.0,
         "elements": 8, "EA": 1e6, "EI": 1, "formulation": "gerstmayr_irschik",
         "quadrature": "lobatto_3_3"},
        {"name": "p", "points": [[3, 0], [3.5, 0.125], [4, 0.5]],
         "tangents": [[1, 0], [1, 0.5], [1, 1]], "EA": 1e4, "EI": 1,
         "formulation": "berzeri_shabana"}], "analysis": {"type": "static"}})
    assert np.array_equal(from_python.reference, scene.model.reference)
    tip = from_python.reference[32:34]  # the arch's last node, clockwise on radius 2
    assert np.allclose(tip, (2 * math.sin(1.0), -2 * (1 - math.cos(1.0))), atol=1e-15)
    b.add_support("clamp", b.start(0))
    b.add_support("clamp", b.start(1))
    result = ancf.solve_static(b.build())
    assert result.status == "converged"
    assert np.abs(result.x[-1] - from_python.reference).max() < 1e-14  # no load: no motion
    with pytest.raises(ancf.InputError, match=r"beams\[0\]\.length: does not apply to an arc"):
        ancf.ModelBuilder().add_beam("a", direction=(1, 0), radius=1, angle=1, length=1, EA=1, EI=1)


def test_dict_json_and_file_give_the_cli_answer(tmp_path):
    path = SOURCE / "examples" / "cantilever_tip_load" / "cantilever_tip_load.json"
    scene_dict = json.loads(path.read_text())
    results = [ancf.run(ancf.load(source)) for source in (scene_dict, path.read_text(), str(path))]
    cli = tmp_path / "cli"
    subprocess.run([ANCF_TOOL, "run", str(path), "-o", str(cli)], check=True, capture_output=True)
    summary = json.loads((cli / "summary.json").read_text())
    expected = summary["nodes"][0]["displacement"]
    for result in results:
        model = result.model  # the tip is the last node of beam 0
        v = model.raw_index(0, model.beam_elements(0))
        u = result.x[-1, v:v + 2] - model.reference[v:v + 2]
        # Same library, same options: equal to the 17 digits the CLI prints.
        assert u == pytest.approx(expected, rel=1e-15, abs=1e-15)
        assert result.iterations == summary["iterations"]


def test_bad_input_raises_input_error_with_the_cli_message():
    b = ancf.ModelBuilder()
    with pytest.raises(ancf.InputError) as error:
        b.add_beam("c", direction=(1, 0), length=1, EA=1e7, EI=-1)
    assert str(error.value) == "beams[0].EI: must be >= 0, got -1"
    assert isinstance(error.value, ValueError)
    with pytest.raises(ancf.InputError, match=r"^beams\[0\]\.EA: must be a number"):
        ancf.load({"beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 1,
                              "elements": 2, "EA": "abc", "EI": 1}], "analysis": {"type": "static"}})
    with pytest.raises(ancf.InputError, match=r"StaticOptions\.tolerence: unknown option"):
        ancf.solve_static(cantilever()[0], tolerence=1e-8)


def test_a_stopped_solve_raises_nothing_and_says_why():
    # alpha = 1e5 with one load step and a tiny step budget: Newton cannot get there.
    model, _ = cantilever(tip=(0.0, -1e5))
    result = ancf.solve_static(model, load_steps=1, max_iterations=3, min_step=0.5)
    assert result.status != "converged" and not result.usable
    assert result.message
    assert result.load_factors[0] == 0  # the converged part (the reference) is kept


def test_element_level_access_agrees_with_finite_differences():
    element = ancf.Element(0.5, 1e4, 10, rhoA=2, formulation="gerstmayr_irschik")
    e = ancf.rigid_placement(0.1, -0.2, 0.3, 0.5) + np.array([0, 0, -0.05, 0.22, 0.015, 0.004, 0.07, -0.25])
    U, force, stiffness = element.energy_force_stiffness(e)
    assert U == pytest.approx(element.energy(e), rel=1e-15)
    h = 1e-6
    for k in range(8):
        d = np.zeros(8)
        d[k] = h
        # Central differences: error ~ h^2 U''' ~ 1e-8 relative to the force scale.
        assert (element.energy(e + d) - element.energy(e - d)) / (2 * h) == pytest.approx(force[k], abs=1e-5 * np.abs(force).max())
        assert (element.force(e + d) - element.force(e - d)) / (2 * h) == pytest.approx(stiffness[:, k], abs=1e-5 * np.abs(stiffness).max())
    M = element.mass_matrix()
    # The mass matrix integrates rhoA over the length: a rigid x-translation has mass rhoA l.
    tx = np.array([1, 0, 0, 0, 1, 0, 0, 0.0])
    assert tx @ M @ tx == pytest.approx(2 * 0.5, rel=1e-14)
    assert ("gerstmayr_irschik", "gauss_5_3") in ancf.formulations()


def test_modes_of_the_clamped_free_beam(scenes):
    result = ancf.run(str(scenes / "s3_clamped_free_modes.json"))
    # Euler-Bernoulli: omega_n = (beta_n L)^2 sqrt(EI / (rhoA L^4)), beta_1 L = 1.875104069.
    scene = json.loads((scenes / "s3_clamped_free_modes.json").read_text())
    beam = scene["beams"][0]
    exact = 1.875104069 ** 2 * math.sqrt(beam["EI"] / (beam["rhoA"] * beam["length"] ** 4))
    assert result.omega[0] == pytest.approx(exact, rel=1e-6)
    assert result.kinds[0] == "vibration" and result.omega_squared[0] == pytest.approx(exact**2, rel=1e-6)
    assert result.warning == ""
    assert "has 65 dofs, all given" in ancf.modes(result.model, count=100).warning
    assert result.frequency[0] == pytest.approx(exact / (2 * math.pi), rel=1e-6)
    assert result.shape(0).shape[1] == 4


def test_buckling_of_the_pinned_column(scenes):
    # B1 without its preload: about the reference the linear buckling load of the extensible
    # column is P_E / (1 - 2 P_E/EA), P_E = pi^2 EI/L^2 (docs/eigen-analyses.md); 40 elements
    # leave ~5e-8 (h^4 from 7e-6 at 24 elements, the clamped-clamped worst case).
    scene = json.loads((scenes / "b1_pinned_column_buckling.json").read_text())
    del scene["analysis"]["preload"]
    result = ancf.run(scene)
    beam = scene["beams"][0]
    euler = math.pi**2 * beam["EI"] / beam["length"] ** 2
    exact = euler / (1 - 2 * euler / beam["EA"])
    assert isinstance(result, ancf.BucklingResult)
    assert result.load_factors[0] == pytest.approx(exact, rel=1e-6)
    assert len(result.factors) == 3 and result.base_load_factor == 0
    assert result.method == "sparse" and result.reversed == 0 and result.warning == ""
    assert result.shape(0).shape == (41, 4)
    scene["analysis"]["preload"] = 5
    with pytest.raises(ancf.InputError, match="analysis.preload"):
        ancf.run(scene)


def test_simulate_series_by_column_and_energy_balance(scenes):
    result = ancf.run(str(scenes / "d1_flexible_pendulum.json"))
    assert result.status == "converged"
    t, total = result["t"], result["total"]
    assert t[0] == 0 and t[-1] == pytest.approx(1.0)
    # The balance drift is the summary's (docs/dynamics.md; D1 under error control: 7.8e-6).
    drift = np.abs(total - total[0]).max() / result["kinetic"].max()
    assert drift == pytest.approx(result.energy_drift, rel=1e-12)
    assert drift < 1e-4


def test_step_control_and_energy_momentum_from_python(scenes):
    # D1 under error control (the default), at fixed steps, and with the energy-momentum
    # scheme, whose energy balance holds to the Newton tolerance (docs/dynamics.md).
    scene = ancf.load(str(scenes / "d1_flexible_pendulum.json"))
    adaptive = ancf.simulate(scene.model, scene.analysis.dynamic, end_time=0.5)
    assert adaptive.step_control == "error" and adaptive.smallest_step < adaptive.largest_step
    fixed = ancf.simulate(scene.model, scene.analysis.dynamic, end_time=0.5, step_control="fixed")
    assert fixed.step_control == "fixed" and fixed.steps == 1000
    em = ancf.simulate(scene.model, scene.analysis.dynamic, end_time=0.5, integrator="energy_momentum",
                       step_control="fixed")
    total = em["total"]
    assert np.abs(total - total[0]).max() < 1e-9 * em["kinetic"].max()
    with pytest.raises(ancf.InputError, match="dynamic_options.step_control"):
        ancf.simulate(scene.model, scene.analysis.dynamic, step_control="sometimes")


def test_python_time_function_is_called_and_matches_the_builtin():
    def run(function):
        b = ancf.ModelBuilder()
        c = b.add_beam("c", direction=(1, 0), length=1, elements=4, EA=1e5, EI=1, rhoA=1,
                       formulation="gerstmayr_irschik")
        b.add_support("clamp", b.start(c))
        b.add_load("force", node=b.end(c), value=(0, -1), time_function=function)
        return ancf.simulate(b.build(), end_time=0.05, time_step=1e-3)

    calls = []

    def ramp(t):
        calls.append(t)
        return (2 * t, 2.0, 0.0)

    python = run(ramp)
    builtin = run(ancf.ramp(2.0))
    assert calls, "the callable was never called"
    assert python["strain"] == pytest.approx(builtin["strain"], rel=1e-14, abs=1e-300)


def test_ctrl_c_stops_a_long_static_path_and_keeps_it(tmp_path):
    script = tmp_path / "interrupt_static.py"
    script.write_text(
        "import os, signal, threading, ancf\n"
        "from conftest import cantilever\n"
        "model, tip = cantilever(elements=200)\n"
        "threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "r = ancf.solve_static(model, load_steps=100000)\n"
        "print(r.status, r.interrupted, 0 < r.load_factor < 1, len(r.load_factors) > 1, r.message)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=120,
                         cwd=str(SOURCE / "tests" / "python"))
    assert out.stdout.split()[:4] == ["not_converged", "True", "True", "True"], out.stdout + out.stderr
    assert "interrupted (Ctrl-C)" in out.stdout


def test_ctrl_c_stops_a_long_run_and_keeps_what_was_computed(tmp_path):
    script = tmp_path / "interrupt.py"
    script.write_text(
        "import os, signal, threading, ancf\n"
        "from conftest import cantilever\n"
        "model, tip = cantilever(rhoA=1, tip=(0, -1))\n"
        "threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()\n"
        "r = ancf.simulate(model, end_time=1e2, time_step=1e-4)\n"
        "print(r.status, r.interrupted, r.time_reached > 0, len(r['t']) > 1, r.message)\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, env=env, timeout=120,
                         cwd=str(SOURCE / "tests" / "python"))
    assert out.stdout.split()[:4] == ["not_converged", "True", "True", "True"], out.stdout + out.stderr
    assert "interrupted (Ctrl-C)" in out.stdout


def test_keyword_overrides_leave_the_options_object_alone(scenes):
    scene = ancf.load(str(scenes / "d1_flexible_pendulum.json"))
    before = scene.analysis.dynamic.end_time
    result = ancf.simulate(scene.model, scene.analysis.dynamic, end_time=0.01)
    assert result.time_reached == pytest.approx(0.01)
    assert scene.analysis.dynamic.end_time == before


def test_arc_length_through_the_von_mises_snap():
    # The repository's truss scene under a dead load of 4 (above its limit load 2.9605) with
    # arc-length control: both limit points of the truss formula, located to round-off.
    scene = json.loads((SOURCE / "scenes" / "von_mises_truss_snap_through.json").read_text())
    scene["loads"] = [{"type": "force", "beam": "left", "node": "end", "value": [0, -4]}]
    scene["analysis"] = {"type": "static", "control": "arc_length", "load_steps": 20}
    result = ancf.run(json.dumps(scene))
    assert result.status == "converged" and result.load_factor == 1.0
    a, h, EA = 1.0, 0.2, 1000.0
    L0 = math.hypot(a, h)

    def load(v):  # the downward load holding the apex at depth v
        L = math.hypot(a, h - v)
        return -2 * EA * (L / L0 - 1) * (h - v) / L

    def limit(lo, hi):  # the extremum of load(v) in (lo, hi), by golden-section search
        g = (math.sqrt(5) - 1) / 2
        sign = 1 if lo < h else -1
        for _ in range(200):
            m1, m2 = hi - g * (hi - lo), lo + g * (hi - lo)
            if sign * load(m1) > sign * load(m2):
                hi = m2
            else:
                lo = m1
        return load(0.5 * (lo + hi)) / 4

    kinds = [c["kind"] for c in result.critical_points]
    assert kinds == ["limit", "limit"]
    # Golden section finds the extremum's value to ~eps of it (the value is flat there).
    assert abs(result.critical_points[0]["load_factor"] - limit(0, h)) < 1e-12
    assert abs(result.critical_points[1]["load_factor"] - limit(h, 2 * h)) < 1e-12
    assert set(result.negative_pivots.tolist()) == {0, 1}
    assert np.all(np.diff(result.path_length) > 0)
