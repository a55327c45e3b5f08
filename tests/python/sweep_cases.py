"""The sweep the sweep tests run everywhere: the S1 cantilever over element counts and tip
loads, plus one case whose EI is invalid (reported in its row, the others unharmed)."""

BASE = {
    "beams": [{"name": "c", "start": [0, 0], "direction": [1, 0], "length": 1, "elements": 4,
               "EA": 1e7, "EI": 1, "formulation": "gerstmayr_irschik"}],
    "supports": [{"type": "clamp", "beam": "c", "node": "start"}],
    "loads": [{"type": "force", "beam": "c", "node": "end", "value": [0, -1]}],
    "analysis": {"type": "static", "load_steps": 4},
    "output": {"nodes": [{"beam": "c", "node": "end"}]},
}
PARAMETERS = ([{"beams[0].elements": n, "loads[0].value[1]": -p} for n in (2, 4, 8) for p in (1, 3)]
              + [{"beams[0].elements": 4, "beams[0].EI": -1}])
