"""Lattice boom (report 2.2.1, Fig. 2.3, Table F.1).

Geometry reading (documented in docs/boom.md): the boom runs from the carrier
pin (the boom foot, ``x = 0``, first node of section 1) towards the load block
at the tip (last node of section 3). Table F.1 lists three cross sections:

* section 1: the end of the front taper at the carrier pin,
* section 2: the deepest cross section, reached at the end of the front taper
  (``D_B1`` from the pin) and held constant over the optional middle section,
* section 3: the end of the rear taper at the tip (``D_B2`` long).

Area and second moment vary linearly between them. The dolly is connected at
``D_span`` from the carrier pin; elements are spaced so that a node lies on it.
The load block is a point mass at the tip node.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from crane_model.core.errors import InputError

from .defaults import LOAD_BLOCK_KG, STEEL_E_PA, STEEL_RHO_KG_M3
from .fe_model import BeamElement, BoomFE
from .mesh import check_element_count, split_segments, unique_sorted


@dataclass(frozen=True)
class Section:
    """Cross-section properties: area (m^2) and second moment of area (m^4)."""

    area_m2: float
    inertia_m4: float

    def validate(self, where: str) -> None:
        """Raise :class:`InputError` naming ``where`` unless area and inertia are > 0."""
        for name, value, unit in (("area_m2", self.area_m2, "m^2"), ("inertia_m4", self.inertia_m4, "m^4")):
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
                raise InputError(f"{where}.{name}", value, f"a finite number > 0 {unit}")


def _positive(name: str, value: float, allow_zero: bool = False) -> float:
    ok = isinstance(value, (int, float)) and math.isfinite(value) and (value >= 0.0 if allow_zero else value > 0.0)
    if not ok:
        raise InputError(name, value, f"a finite number {'>=' if allow_zero else '>'} 0 m")
    return float(value)


def lattice_boom(
    *,
    front_taper_m: float,
    rear_taper_m: float,
    dolly_m: float,
    front: Section,
    middle: Section,
    rear: Section,
    middle_m: float = 0.0,
    tip_mass_kg: float = LOAD_BLOCK_KG,
    E: float = STEEL_E_PA,
    rho: float = STEEL_RHO_KG_M3,
    elements: int = 40,
    name: str = "lattice",
) -> BoomFE:
    """Build a lattice boom finite-element model.

    Args:
        front_taper_m: front taper length ``D_B1`` from the carrier pin, m.
        rear_taper_m: rear taper length ``D_B2`` ending at the tip, m.
        dolly_m: carrier pin to dolly connection ``D_span``, m (0 < dolly_m <= length).
        front, middle, rear: sections 1, 2, 3 of Table F.1 (see module docstring).
        middle_m: length of the optional constant middle section, m (0: none).
        tip_mass_kg: load block mass at the tip node, kg.
        E: Young's modulus, Pa. rho: density, kg/m^3.
        elements: target number of elements over the whole length (mesh refinement);
            segment ends (taper joints, dolly) always get a node, so the count
            can be slightly larger.
        name: label stored in the model.

    Returns:
        The :class:`BoomFE` with the carrier pin at node 0 (x = 0) and the tip as last node.

    Raises:
        InputError: naming the field (``geometry.*``, ``sections.*``, ``mesh.elements``).
    """
    d1 = _positive("geometry.front_taper_m", front_taper_m)
    d2 = _positive("geometry.rear_taper_m", rear_taper_m)
    dm = _positive("geometry.middle_m", middle_m, allow_zero=True)
    front.validate("sections.front")
    middle.validate("sections.middle")
    rear.validate("sections.rear")
    elements = check_element_count("mesh.elements", elements)
    length = d1 + dm + d2
    if not (isinstance(dolly_m, (int, float)) and math.isfinite(dolly_m) and 0.0 < dolly_m <= length):
        raise InputError(
            "geometry.dolly_m", dolly_m, f"a position in (0, {length:g}] m (the dolly cannot be beyond the tip)"
        )
    # Section properties at the section joints; linear in between. Every joint is
    # a node, so each element lies inside one interval (found from its midpoint).
    stations = [(0.0, front), (d1, middle), (d1 + dm, middle), (length, rear)]
    intervals = [(xa, sa, xb, sb) for (xa, sa), (xb, sb) in zip(stations[:-1], stations[1:]) if xb > xa]

    def props(x: float, x_mid: float) -> tuple[float, float]:
        xa, sa, xb, sb = next(iv for iv in intervals if iv[0] <= x_mid <= iv[2])
        t = (x - xa) / (xb - xa)
        return (sa.area_m2 + t * (sb.area_m2 - sa.area_m2), sa.inertia_m4 + t * (sb.inertia_m4 - sa.inertia_m4))

    breaks = unique_sorted([0.0, d1, d1 + dm, length, float(dolly_m)])
    xs: list[float] = [0.0]
    for seg in split_segments(breaks, elements, length):
        xs.extend(seg[1:])
    elems = []
    for k in range(len(xs) - 1):
        xa, xb = xs[k], xs[k + 1]
        A1, I1 = props(xa, 0.5 * (xa + xb))
        A_end, I_end = props(xb, 0.5 * (xa + xb))
        elems.append(BeamElement(k, k + 1, A1, A_end - A1, I1, I_end - I1, E, rho))
    dolly_node = min(range(len(xs)), key=lambda n: abs(xs[n] - dolly_m))
    return BoomFE(
        nodes_m=tuple(xs),
        elements=tuple(elems),
        tip_mass_kg=tip_mass_kg,
        tip_node=len(xs) - 1,
        carrier_node=0,
        dolly_node=dolly_node,
        name=name,
    )

