"""Stiffness scaling to a target fundamental bending frequency (report 7.2.2.1, 7.3.2.1).

The report sweeps the boom's fundamental vibration frequency (lattice 4-14 Hz,
telescoping 1-10 Hz) by scaling the section inertias. Scaling every element's
``E I`` by ``s`` scales ``K`` by ``s`` and every natural frequency by ``sqrt(s)``;
here ``E`` is scaled (identical effect, the section data stay as tabulated).

Reading of the report: the swept frequency is the first bending frequency of the
boom *supported* at the carrier pin and the dolly (the frequency range 4-14 Hz
and the dolly resonance it produces fit the supported mode; the free-free
frequency of the lattice boom is far above the swept range), so
``which="supported"`` is the default; ``which="free"`` scales the first
free-free bending frequency instead.
"""

from __future__ import annotations

import math
from typing import Literal

from crane_model.core.errors import InputError

from .fe_model import BoomFE
from .modal import free_frequencies_hz, supported_frequencies_hz


def first_bending_hz(boom: BoomFE, which: Literal["supported", "free"] = "supported") -> float:
    """First bending frequency (Hz), supported (carrier pin + dolly) or free-free."""
    if which == "supported":
        return float(supported_frequencies_hz(boom, 1)[0])
    if which == "free":
        return float(free_frequencies_hz(boom, 1)[0])
    raise InputError("which", which, "'supported' or 'free'")


def stiffness_factor(boom: BoomFE, target_hz: float, which: Literal["supported", "free"] = "supported") -> float:
    """Factor on ``E`` that moves the first ``which`` bending frequency to ``target_hz`` (Hz)."""
    if not (isinstance(target_hz, (int, float)) and math.isfinite(target_hz) and target_hz > 0.0):
        raise InputError("target_hz", target_hz, "a finite frequency > 0 Hz")
    return (target_hz / first_bending_hz(boom, which)) ** 2


def scale_to_frequency(
    boom: BoomFE, target_hz: float, which: Literal["supported", "free"] = "supported"
) -> BoomFE:
    """New boom with all elements' ``E`` scaled so the first ``which`` bending frequency is ``target_hz``.

    Args:
        boom: the model to scale.
        target_hz: wanted first bending frequency, Hz (> 0).
        which: ``"supported"`` (w = 0 at carrier pin and dolly; the report's reading)
            or ``"free"`` (free-free).

    Returns:
        The scaled :class:`BoomFE` (masses unchanged).
    """
    return boom.with_stiffness_scale(stiffness_factor(boom, target_hz, which))
