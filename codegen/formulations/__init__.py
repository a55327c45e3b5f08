"""The registered elastic formulations. Adding one: write a module like chord_frame.py
(NAME, TITLE, RULES, USES_REFERENCE_STRAIN, terms()) and list it here; the runtime picks it
up from the generated registry with no other change."""

from formulations import berzeri_shabana, chord_frame, gerstmayr_irschik

ALL = [chord_frame, gerstmayr_irschik, berzeri_shabana]
