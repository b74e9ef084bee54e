"""Stiffness scaling to a target fundamental bending frequency (report 7.2.2.1, 7.3.2.1).

The report sweeps the boom's fundamental vibration frequency (lattice 4-14 Hz,
telescoping 1-10 Hz) by scaling the section inertias. Scaling every element's
``E I`` by ``s`` scales ``K`` by ``s`` and every natural frequency by ``sqrt(s)``;
here ``E`` is scaled (identical effect, the section data stay as tabulated).

Reading of the report (docs/boom.md, "The report's boom frequency"): the boom
frequency is the first **free-free** bending frequency of the boom with its
load block, :func:`boom_frequency_hz`. The report solves the eigenproblem of
the free boom with "two rigid body modes" (Eq. 2.14), its Boom_Frequency
program "looks at the vibration frequencies of the boom independently of the
rest of the system", and its swept ranges lie below its 25 Hz free-free
cut-off. ``which="free"`` is therefore the default; ``which="supported"``
(``w = 0`` at carrier pin and dolly) is kept as the alternative reading.

The runtime parameter ``boom.stiffness_scale`` of a compiled vehicle scales the
modal stiffness the same way, so a boom frequency ``f`` maps exactly onto
``boom.stiffness_scale = (f / f0)^2`` with ``f0 = boom_frequency_hz(boom)`` of the
unscaled boom (:func:`stiffness_scale_for_frequency`); sweeps accept
``boom.frequency_hz`` (:data:`FREQUENCY_PARAMETER`) and use this mapping.
"""

from __future__ import annotations

import math
from typing import Literal

from crane_model.core.errors import InputError

from .fe_model import BoomFE
from .modal import free_frequencies_hz, supported_frequencies_hz

#: Sweep name of the boom frequency (Hz, free-free, the report's definition).
FREQUENCY_PARAMETER = "boom.frequency_hz"
#: The runtime parameter it maps onto (factor on E I of the whole boom).
SCALE_PARAMETER = "boom.stiffness_scale"

Which = Literal["free", "supported"]


def first_bending_hz(boom: BoomFE, which: Which = "free") -> float:
    """First bending frequency (Hz): free-free (default, the report's) or supported (carrier pin + dolly)."""
    if which == "supported":
        return float(supported_frequencies_hz(boom, 1)[0])
    if which == "free":
        return float(free_frequencies_hz(boom, 1)[0])
    raise InputError("which", which, "'free' or 'supported'")


def boom_frequency_hz(boom: BoomFE) -> float:
    """The report's boom frequency (Hz): first free-free bending frequency, load block and lumped masses included."""
    return first_bending_hz(boom, "free")


def _check_target(target_hz: float, field: str = "target_hz") -> float:
    if isinstance(target_hz, bool) or not (isinstance(target_hz, (int, float)) and math.isfinite(target_hz) and target_hz > 0.0):
        raise InputError(field, target_hz, "a finite frequency > 0 Hz")
    return float(target_hz)


def stiffness_factor(boom: BoomFE, target_hz: float, which: Which = "free") -> float:
    """Factor on ``E`` that moves the first ``which`` bending frequency to ``target_hz`` (Hz)."""
    return (_check_target(target_hz) / first_bending_hz(boom, which)) ** 2


def stiffness_scale_for_frequency(boom: BoomFE, frequency_hz: float) -> float:
    """``boom.stiffness_scale`` that gives ``boom`` (unscaled) the report's boom frequency ``frequency_hz`` (Hz).

    ``(f / f0)^2`` with ``f0`` :func:`boom_frequency_hz` of ``boom``: exact, since
    every frequency scales with ``sqrt(E I)``.
    """
    return (_check_target(frequency_hz, FREQUENCY_PARAMETER) / boom_frequency_hz(boom)) ** 2


def scale_to_frequency(boom: BoomFE, target_hz: float, which: Which = "free") -> BoomFE:
    """New boom with all elements' ``E`` scaled so the first ``which`` bending frequency is ``target_hz``.

    Args:
        boom: the model to scale.
        target_hz: wanted first bending frequency, Hz (> 0).
        which: ``"free"`` (free-free; the report's reading) or ``"supported"``
            (w = 0 at carrier pin and dolly).

    Returns:
        The scaled :class:`BoomFE` (masses unchanged).
    """
    return boom.with_stiffness_scale(stiffness_factor(boom, target_hz, which))
