"""Plots of results (matplotlib): deformed shapes along a load path, load-displacement curves,
time histories, the energy balance, mode shapes, error against run time; and every plot an
output folder of the `ancf` tool allows (`ancf plot OUTDIR`, or `python3 -m ancf.plot OUTDIR`).

Each function takes a result (ancf.StaticResult, DynamicResult, ModesResult) or plain arrays,
draws into `ax` (a new figure when None) and returns the figure.
"""

import csv
import json
import pathlib
import sys

import matplotlib

if __name__ == "__main__" or not matplotlib.get_backend().lower().startswith(("qt", "tk", "gtk", "wx", "mac")):
    matplotlib.use("Agg")  # files, not windows, unless the user chose an interactive backend
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _axes(ax, **labels):
    if ax is None:
        fig, ax = plt.subplots(figsize=(6, 4.5))
    ax.set(**labels)
    return ax.figure, ax


def _split_beams(shape_rows, beam_of_row):
    """Consecutive rows (x, y, slope_x, slope_y) of the same beam: one curve per beam."""
    beams = {}
    for row, beam in zip(shape_rows, beam_of_row):
        beams.setdefault(beam, []).append(row)
    return [_hermite(np.array(rows)) for rows in beams.values()]


_U = np.linspace(0, 1, 9)[:-1]  # 8 points per element
_HERMITE = np.stack([1 - 3 * _U**2 + 2 * _U**3, _U - 2 * _U**2 + _U**3, 3 * _U**2 - 2 * _U**3, _U**3 - _U**2], 1)


def _hermite(nodes):
    """A beam through its nodes (rows x, y, slope_x, slope_y) as cubic Hermite curves (Eq. 2),
    so that a coarse curved mesh is drawn curved. Each element's parameter length is taken as
    its chord: a drawing between the nodes, exact at them, not the model's interpolation."""
    if len(nodes) < 2 or nodes.shape[1] < 4:
        return nodes[:, :2]
    parts = []
    for a, b in zip(nodes[:-1], nodes[1:]):
        l = np.hypot(*(b[:2] - a[:2]))
        parts.append(_HERMITE @ np.array([a[:2], l * a[2:4], b[:2], l * b[2:4]]))
    return np.vstack(parts + [nodes[-1:, :2]])


def deformed_shapes(result, steps=None, ax=None):
    """The beams at the given path points (all when None; the reference dashed), drawn through
    their nodes and slopes."""
    fig, ax = _axes(ax, xlabel="x", ylabel="y", title="deformed shapes")
    count = len(result.load_factors)
    steps = range(count) if steps is None else steps
    beam_of_row = _beam_of_row(result.model)
    for k in steps:
        style = dict(ls="--", lw=0.8, color="0.5") if k == 0 else dict(lw=1.4)
        for b, nodes in enumerate(_split_beams(result.shape(k), beam_of_row)):
            line, = ax.plot(nodes[:, 0], nodes[:, 1], label=f"λ = {result.load_factors[k]:.3g}" if b == 0 else None,
                            **style)
            style["color"] = line.get_color()  # every beam of a step in one colour
    ax.legend(fontsize="small")
    ax.set_aspect("equal", adjustable="datalim")
    return fig


def _beam_of_row(model):
    rows = []
    for b in range(len(model.beam_names)):
        rows += [b] * (model.beam_elements(b) + 1)
    return rows


def load_displacement(load_factors, displacement, labels=("u_x", "u_y"), ax=None):
    """Load factor against each displacement component (a column each of `displacement`)."""
    fig, ax = _axes(ax, xlabel="displacement", ylabel="load factor λ", title="load-displacement")
    displacement = np.atleast_2d(np.asarray(displacement).T).T
    for k in range(displacement.shape[1]):
        ax.plot(displacement[:, k], load_factors, "o-", ms=3, label=labels[k] if k < len(labels) else None)
    ax.legend()
    return fig


def time_history(series, columns, ax=None):
    """The named columns of a time series (a DynamicResult or a dict of arrays) against t."""
    fig, ax = _axes(ax, xlabel="t", title="time history")
    for name in columns:
        ax.plot(series["t"], series[name], label=name)
    ax.legend()
    return fig


def energy_balance(series, ax=None):
    """Kinetic, strain, potential, dissipated and drive work, and their constant balance."""
    fig, ax = _axes(ax, xlabel="t", ylabel="energy", title="energy balance")
    for name in ("kinetic", "strain", "potential", "dissipated", "drive_work"):
        values = np.asarray(series[name])
        if np.any(values != 0):
            ax.plot(series["t"], values, label=name)
    ax.plot(series["t"], series["total"], "k", lw=2, label="total")
    ax.legend()
    return fig


def mode_shapes(reference, raw_shapes, omega, beam_of_row, count=4, ax=None):
    """The lowest `count` mode shapes (raw amplitudes, scaled to a tenth of the structure)."""
    fig, ax = _axes(ax, xlabel="x", ylabel="y", title="mode shapes")
    nodes = len(beam_of_row)
    base = np.asarray(reference[:4 * nodes]).reshape(nodes, 4)
    size = np.ptp(base[:, :2], axis=0).max() or 1.0
    for k in range(min(count, raw_shapes.shape[1])):
        amplitude = np.asarray(raw_shapes[:4 * nodes, k]).reshape(nodes, 4)
        scale = 0.1 * size / (np.abs(amplitude[:, :2]).max() or 1.0)
        for beam in _split_beams(base + scale * amplitude, beam_of_row):
            ax.plot(beam[:, 0], beam[:, 1], label=f"mode {k + 1}: ω = {omega[k]:.4g}")
    for beam in _split_beams(base, beam_of_row):
        ax.plot(beam[:, 0], beam[:, 1], "k--", lw=0.8)
    ax.legend(fontsize="small")
    return fig


def modes(result, count=4, ax=None):
    """mode_shapes of an ancf.ModesResult."""
    return mode_shapes(result.model.reference, result.raw_shapes, result.omega, _beam_of_row(result.model),
                       count, ax)


def error_against_time(curves, ax=None):
    """Log-log error against run time: `curves` maps a label to (times, errors)."""
    fig, ax = _axes(ax, xlabel="run time [s]", ylabel="error", title="error against run time")
    for label, (times, errors) in curves.items():
        ax.loglog(times, errors, "o-", ms=3, label=label)
    ax.legend(fontsize="small")
    ax.grid(True, which="both", lw=0.3)
    return fig


def _read_csv(path):
    with open(path, newline="") as f:
        text = f.read()
    # A killed run's time series may end in a row SIGKILL cut short (docs/results-folder.md).
    if text and not text.endswith("\n"):
        text = text[:text.rfind("\n") + 1]
    rows = list(csv.reader(text.splitlines(keepends=True)))
    return rows[0], rows[1:]


def _columns(path):
    header, rows = _read_csv(path)
    data = np.array([[float(v) for v in row] for row in rows]) if rows else np.zeros((0, len(header)))
    return {name: data[:, k] for k, name in enumerate(header)}


def _shape_polylines(path, node_columns=("x", "y")):
    header, rows = _read_csv(path)
    columns = [header.index(c) for c in node_columns]
    if all(c in header for c in ("slope_x", "slope_y")):
        columns += [header.index("slope_x"), header.index("slope_y")]
    ib = header.index("beam")
    beams = {}
    for row in rows:
        beams.setdefault(row[ib], []).append([float(row[c]) for c in columns])
    return {name: _hermite(np.array(points)) for name, points in beams.items()}


def plot_output_dir(directory):
    """Every plot the files in an output folder of `ancf run` allow, as PNGs in that folder;
    returns the files written."""
    directory = pathlib.Path(directory)
    if not directory.is_dir():
        raise FileNotFoundError(f"{directory}: not a directory")
    written = []

    def save(fig, name):
        path = directory / name
        fig.savefig(path, dpi=120, bbox_inches="tight")
        plt.close(fig)
        written.append(path)

    if (directory / "shape.csv").exists():
        fig, ax = _axes(None, xlabel="x", ylabel="y", title="final shape")
        for name, points in _shape_polylines(directory / "shape.csv").items():
            ax.plot(points[:, 0], points[:, 1], "o-", ms=2, markevery=len(_U), label=name)  # nodes marked
        ax.set_aspect("equal", adjustable="datalim")
        ax.legend()
        save(fig, "shape.png")
    if (directory / "load_path.csv").exists():
        path = _columns(directory / "load_path.csv")
        tracked = [c for c in path if c.endswith(("_ux", "_uy"))]
        if tracked:
            fig = load_displacement(path["load_factor"], np.column_stack([path[c] for c in tracked]), tracked)
            save(fig, "load_path.png")
    if (directory / "time_series.csv").exists():
        series = _columns(directory / "time_series.csv")
        save(energy_balance(series), "energy.png")
        tracked = [c for c in series if c.endswith(("_ux", "_uy", "_angle"))]
        if tracked:
            save(time_history(series, tracked), "time_series.png")
    if (directory / "mode_shapes.csv").exists():
        header, rows = _read_csv(directory / "mode_shapes.csv")
        omega = json.loads((directory / "modes.json").read_text())["omega"]
        fig, ax = _axes(None, xlabel="x", ylabel="y", title="mode shapes (amplitudes)")
        for k in range(min(4, len(omega))):
            mode = [r for r in rows if int(r[0]) == k + 1]
            amplitude = np.array([[float(r[3]), float(r[4])] for r in mode])
            ax.plot(np.arange(len(mode)), amplitude[:, 1], label=f"mode {k + 1}: ω = {omega[k]:.4g}")
        ax.set_xlabel("node")
        ax.legend(fontsize="small")
        save(fig, "modes.png")
    return written


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1 or argv[0] in ("-h", "--help"):
        print("usage: ancf plot OUTDIR   (PNGs of a run's output folder, written into it)")
        return 0 if argv and argv[0] in ("-h", "--help") else 2
    try:
        written = plot_output_dir(argv[0])
    except (FileNotFoundError, ValueError, KeyError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if not written:
        print(f"error: {argv[0]}: no result files to plot", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
