"""Mesh helpers: split a boom into elements so nodes fall on given points."""

from __future__ import annotations

import math
from collections.abc import Sequence

from crane_model.core.errors import InputError


def check_element_count(field_name: str, elements: object) -> int:
    """Return ``elements`` as int >= 1 or raise :class:`InputError`."""
    if isinstance(elements, bool) or not isinstance(elements, int) or elements < 1:
        raise InputError(field_name, elements, "an integer >= 1")
    return elements


def split_segments(breakpoints: Sequence[float], elements: int, total_length_m: float) -> list[list[float]]:
    """Subdivide consecutive breakpoints into elements of roughly equal length.

    Args:
        breakpoints: sorted, distinct x positions (m) that must be nodes.
        elements: target number of elements for ``total_length_m`` of beam.
        total_length_m: length the target count refers to, m (for telescoping booms
            the summed length of all sleeves, so the element size is uniform).

    Returns:
        For each segment, the node positions from its start to its end inclusive.
    """
    h = total_length_m / elements
    out = []
    for a, b in zip(breakpoints[:-1], breakpoints[1:]):
        n = max(1, int(math.ceil((b - a) / h - 1e-9)))
        out.append([a + (b - a) * k / n for k in range(n + 1)])
    return out


def unique_sorted(points: Sequence[float], tol: float = 1e-9) -> list[float]:
    """Sort positions (m) and merge those closer than ``tol``."""
    out: list[float] = []
    for p in sorted(points):
        if not out or p - out[-1] > tol:
            out.append(float(p))
    return out
