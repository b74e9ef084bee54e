"""Shared fixtures for the boom tests."""

import functools

import pytest

from crane_model.boom.lattice import Section, lattice_boom
from crane_model.boom.presets import load_boom


def uniform_beam(elements: int, length: float = 12.0, dolly_at_end: bool = True, tip_mass_kg: float = 0.0):
    """A uniform beam built with the lattice builder (all three sections equal)."""
    s = Section(0.02, 3.0e-3)
    return lattice_boom(
        front_taper_m=length / 3, middle_m=length / 3, rear_taper_m=length / 3,
        dolly_m=length if dolly_at_end else length / 2,
        front=s, middle=s, rear=s, tip_mass_kg=tip_mass_kg, elements=elements,
    )


@pytest.fixture(name="uniform_beam")
def uniform_beam_fixture():
    """The :func:`uniform_beam` builder."""
    return uniform_beam


@functools.cache
def cached_preset(name: str):
    """Shipped preset, loaded once per test session (models are immutable)."""
    return load_boom(name)


@pytest.fixture(name="preset")
def preset_fixture():
    """The :func:`cached_preset` loader."""
    return cached_preset
