"""Shared fixtures of the Python tests: the repository's scenes, and a small cantilever."""

import os
import pathlib

import pytest

import ancf

SOURCE = pathlib.Path(os.environ.get("ANCF_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


@pytest.fixture
def scenes():
    return SOURCE / "scenes"


def cantilever(elements=8, EA=1e7, EI=1.0, rhoA=0.0, tip=(0.0, -3.0)):
    """The S1 cantilever (docs/reference-problems.md): L = 1, clamped, a dead tip force."""
    b = ancf.ModelBuilder()
    c = b.add_beam("c", direction=(1, 0), length=1, elements=elements, EA=EA, EI=EI, rhoA=rhoA,
                   formulation="gerstmayr_irschik")
    b.add_support("clamp", b.start(c))
    if tip is not None:
        b.add_load("force", node=b.end(c), value=tip)
    return b.build(), b.end(c)
