"""Planar ANCF beams from Python: build, solve, plot and sweep (docs/python.md).

    import ancf
    b = ancf.ModelBuilder()
    c = b.add_beam("c", direction=(1, 0), length=1, elements=16, EA=1e7, EI=1,
                   formulation="gerstmayr_irschik")
    b.add_support("clamp", b.start(c))
    b.add_load("force", node=b.end(c), value=(0, -3))
    result = ancf.solve_static(b.build(), load_steps=10)
    print(result.status, result.displacement(b.end(c))[-1])

Bad input raises ancf.InputError (a ValueError) naming the item and field; a solve that stops
raises nothing and says why in its result's `status` and `message`.
"""

import json as _json
import os as _os

import numpy as _np

from ._ancf import (  # noqa: F401  (the compiled module's API, re-exported)
    __version__, InputError, Element, Model, ModelBuilder, Node, Point, Scene, TimeFunction,
    StaticOptions, DynamicOptions, DampingOptions, InitialMotion, formulations, rigid_placement,
    constant, ramp, spin_up, harmonic, table, node_point, body_point, ground_point,
    parse_scene, read_scene)
from . import _ancf


def _options(cls, options, overrides):
    """A copy of `options` (None: the defaults) with keyword overrides; `options` itself, a
    Scene's included, is left as it was."""
    result = cls() if options is None else cls(options)
    for key, value in overrides.items():
        if not hasattr(result, key):
            raise InputError(f"{cls.__name__}.{key}: unknown option")
        setattr(result, key, value)
    return result


class StaticResult:
    """A static load path: summary fields as attributes, the path as NumPy arrays.

    load_factors[k], q[k] (free coordinates) and x[k] (raw coordinates: 4 per node, beams
    in order, then 3 per body) for each converged point k, the reference first.
    """

    def __init__(self, model, fields):
        self.model = model
        self.__dict__.update(fields)

    def __repr__(self):
        return (f"StaticResult(status={self.status!r}, load_factor={self.load_factor}, "
                f"steps={self.steps}, iterations={self.iterations})")

    def shape(self, step=-1):
        """Every beam node's (x, y, slope_x, slope_y) at path point `step`: (nodes, 4)."""
        return _beam_nodes(self.model, self.x[step])

    def displacement(self, node):
        """A node's displacement (ux, uy) at every path point: (points, 2)."""
        v = self.model.raw_index(node.beam, node.node)
        return self.x[:, v:v + 2] - self.model.reference[v:v + 2]


class DynamicResult:
    """A time integration: summary fields, and the time series by column name.

    `series["t"]`, `series["kinetic"]`, ... as NumPy arrays (the columns of the CLI's
    time_series.csv), `q` the last state's free coordinates.
    """

    def __init__(self, model, fields):
        self.model = model
        table_ = fields.pop("table")
        self.__dict__.update(fields)
        self.series = {name: table_[:, k] for k, name in enumerate(self.columns)}

    def __getitem__(self, column):
        return self.series[column]

    def __repr__(self):
        return (f"DynamicResult(status={self.status!r}, time_reached={self.time_reached}, "
                f"steps={self.steps})")


class ModesResult:
    """Modes: omega [rad/time] ascending (negative: an unstable mode, its growth rate),
    omega_squared as computed, kinds ("vibration", "rigid_body", "mechanism", "unstable"),
    frequency [1/time], shapes (raw, per column), `unstable` (the state's unstable modes, all),
    `method`; `warning` when fewer modes exist than were asked for."""

    def __init__(self, model, fields, count):
        self.model = model
        self.warning = fields["warning"]
        self.unstable = fields["unstable"]
        self.method = fields["method"]
        self.omega = fields["omega"][:count]
        self.omega_squared = fields["omega_squared"][:count]
        self.kinds = fields["kinds"][:count]
        self.frequency = self.omega / (2 * _np.pi)
        self.shapes = fields["shapes"][:, :count]
        self.raw_shapes = fields["raw_shapes"][:, :count]
        self.status = "converged"
        self.message = ""

    def shape(self, mode):
        """Mode `mode`'s (x, y, slope_x, slope_y) amplitudes at every beam node: (nodes, 4)."""
        return _beam_nodes(self.model, self.raw_shapes[:, mode])


class BucklingResult:
    """Linear buckling: load_factors (base + factor), factors mu > 0 ascending, the base load
    factor, shapes (free coordinates, K_A-normalized) and raw_shapes, `reversed` (factors of the
    reversed load below the highest reported), method, warning (docs/eigen-analyses.md)."""

    def __init__(self, model, fields):
        self.model = model
        for key in ("base_load_factor", "factors", "load_factors", "shapes", "raw_shapes", "reversed", "step",
                    "method", "warning"):
            setattr(self, key, fields[key])
        self.status = "converged"
        self.message = ""

    def shape(self, mode):
        """Mode `mode`'s (x, y, slope_x, slope_y) amplitudes at every beam node: (nodes, 4)."""
        return _beam_nodes(self.model, self.raw_shapes[:, mode])


def _beam_nodes(model, x):
    nodes = sum(model.beam_elements(b) + 1 for b in range(len(model.beam_names)))
    return _np.asarray(x[:4 * nodes]).reshape(nodes, 4)


def load(source):
    """A Scene from a dict, a JSON string or a file name (docs/scene-format.md)."""
    if isinstance(source, dict):
        return parse_scene(_json.dumps(source))
    if isinstance(source, (str, _os.PathLike)) and _os.path.exists(source):
        return read_scene(str(source))
    if isinstance(source, str):
        return parse_scene(source)
    raise InputError(f"scene: must be a dict, JSON text or a file name, got {type(source).__name__}")


def solve_static(model, options=None, **overrides):
    """The static load path of `model` (StaticOptions fields as keywords)."""
    return StaticResult(model, _ancf.solve_static(model, _options(StaticOptions, options, overrides)))


def modes(model, count=10, state=None):
    """The `count` lowest modes about the reference, or about a StaticResult's last point."""
    if state is None:
        q, factor = model.reference_dofs(), 0.0
    else:
        q, factor = state.q[-1], state.load_factors[-1]
    return ModesResult(model, _ancf.compute_modes(model, q, factor, count), count)


def buckling(model, count=4, state=None, method="auto"):
    """The `count` lowest linear buckling factors about the reference, or about a
    StaticResult's last point."""
    if state is None:
        q, factor = model.reference_dofs(), 0.0
    else:
        q, factor = state.q[-1], state.load_factors[-1]
    return BucklingResult(model, _ancf.compute_buckling(model, q, factor, count, method))


def simulate(model, options=None, initial=None, nodes=(), output=None, **overrides):
    """Time integration (DynamicOptions fields as keywords); `nodes` are tracked in the series
    (or everything a scene's `output` asks for: nodes, bodies, nodes seen from a body)."""
    options = _options(DynamicOptions, options, overrides)
    return DynamicResult(model, _ancf.simulate(model, options, initial or InitialMotion(), list(nodes), output))


def run(scene):
    """A Scene's own analysis with its options: a StaticResult, ModesResult, BucklingResult or
    DynamicResult."""
    scene = load(scene) if not isinstance(scene, Scene) else scene
    model, analysis = scene.model, scene.analysis
    if analysis.type == "dynamic":
        return simulate(model, analysis.dynamic, analysis.initial, output=scene.output)
    if analysis.type == "static":
        return solve_static(model, analysis.statics)
    if analysis.type == "buckling":
        if analysis.preload != 0:
            raise InputError("analysis.preload: ancf.run follows no preload yet (the command line does): "
                             "solve_static a model loaded to it and pass state= to ancf.buckling")
        return buckling(model, analysis.modes, None, analysis.eigen_method)
    state = solve_static(model, analysis.statics) if model.has_loads else None
    if state is not None and not state.usable:
        return state
    return modes(model, analysis.modes, state)


from .sweeps import sweep, SerialExecutor  # noqa: E402,F401  (needs the names above)
