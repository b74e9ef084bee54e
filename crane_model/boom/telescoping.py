"""Telescoping boom of N nested sleeves (report 2.2.2, Fig. 2.5, Tables F.2-F.3).

Geometry reading (documented in docs/boom.md), ``x`` from the carrier pin:

* sleeve 1 (the base or outer shell) runs from its heel at the carrier pin
  (``x = 0``) to its mouth at ``span + cantilever``; the dolly connects at
  ``x = span`` (report sections 1 and 2: pin-to-dolly and dolly-to-mouth);
* sleeve ``k >= 2`` sits inside sleeve ``k - 1`` and sticks out of its mouth by
  ``extension`` (the table's "length of section extending out of previous"), so
  its mouth is at ``span + cantilever + (k - 1) * extension``; its heel lies at
  ``mouth_k - length_k`` (default length: the base sleeve's length, i.e. equal
  sleeves, each heel staggered by one extension);
* each inner sleeve rests on two rollers of the sleeve outside it, modelled as
  pins (shared vertical displacement, independent rotation): one at the outer
  sleeve's mouth and one at the inner sleeve's heel (report 2.2.2, 2.4.2);
* the load block is a point mass at the mouth of the last sleeve (the tip).

Each sleeve has a constant cross section (area, second moment).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from crane_model.core.errors import InputError

from .defaults import LOAD_BLOCK_KG, STEEL_E_PA, STEEL_RHO_KG_M3
from .fe_model import BeamElement, BoomFE
from .mesh import check_element_count, split_segments, unique_sorted

_TOL_M = 1e-9


@dataclass(frozen=True)
class Sleeve:
    """One telescoping sleeve.

    Attributes:
        area_m2: cross-section area, m^2.
        inertia_m4: second moment of area, m^4.
        length_m: sleeve length, m; None: the base sleeve's length (``span + cantilever``).
    """

    area_m2: float
    inertia_m4: float
    length_m: float | None = None


def _number(name: str, value: object, lower: float, strict: bool, unit: str) -> float:
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    ok = ok and (value > lower if strict else value >= lower)
    if not ok:
        raise InputError(name, value, f"a finite number {'>' if strict else '>='} {lower:g} {unit}")
    return float(value)


def sleeve_layout(span_m: float, cantilever_m: float, extension_m: float, sleeves: Sequence[Sleeve]) -> list[tuple[float, float]]:
    """Heel and mouth x (m) of every sleeve, validated.

    Raises:
        InputError: naming ``geometry.*`` or ``sleeves[k].*`` when a sleeve would not
        overlap the one outside it, leave it through its heel, or the dolly is off the base sleeve.
    """
    span = _number("geometry.span_m", span_m, 0.0, True, "m")
    cant = _number("geometry.cantilever_m", cantilever_m, 0.0, False, "m (the dolly cannot be beyond the base sleeve)")
    ext = _number("geometry.extension_m", extension_m, 0.0, True, "m")
    if len(sleeves) < 2:
        raise InputError("sleeves", len(sleeves), "at least 2 sleeves (a telescoping boom; zero or one given)")
    base_length = span + cant
    layout = []
    for k, s in enumerate(sleeves):
        where = f"sleeves[{k}]"
        _number(f"{where}.area_m2", s.area_m2, 0.0, True, "m^2")
        _number(f"{where}.inertia_m4", s.inertia_m4, 0.0, True, "m^4")
        length = base_length if s.length_m is None else _number(f"{where}.length_m", s.length_m, 0.0, True, "m")
        mouth = base_length + k * ext
        heel = mouth - length
        if k == 0:
            if abs(length - base_length) > _TOL_M:
                raise InputError(f"{where}.length_m", s.length_m, f"span + cantilever = {base_length:g} m for the base sleeve")
        else:
            outer_heel, outer_mouth = layout[-1]
            if heel < outer_heel - _TOL_M:
                raise InputError(
                    f"{where}.length_m", length,
                    f"<= {mouth - outer_heel:g} m (the sleeve would stick out of the heel of sleeve {k - 1})",
                )
            if heel >= outer_mouth - _TOL_M:
                raise InputError(
                    f"{where}.length_m", length,
                    f"> {mouth - outer_mouth:g} m (the sleeve must overlap sleeve {k - 1}; the sleeves do not overlap)",
                )
        layout.append((heel, mouth))
    return layout


def telescoping_boom(
    *,
    span_m: float,
    cantilever_m: float,
    extension_m: float,
    sleeves: Sequence[Sleeve],
    tip_mass_kg: float = LOAD_BLOCK_KG,
    E: float = STEEL_E_PA,
    rho: float = STEEL_RHO_KG_M3,
    elements: int = 60,
    name: str = "telescoping",
) -> BoomFE:
    """Build a telescoping boom finite-element model.

    Args:
        span_m: carrier pin to dolly connection ``D_span``, m.
        cantilever_m: base sleeve beyond the dolly ``D_cant``, m (>= 0).
        extension_m: length each sleeve extends out of the previous one ``D_extension``, m.
        sleeves: the sleeves from the outer (base) one inwards.
        tip_mass_kg: load block mass at the tip, kg.
        E: Young's modulus, Pa. rho: density, kg/m^3 (may be an effective density).
        elements: target number of elements over the summed sleeve lengths; every
            support, pin and sleeve end gets a node.
        name: label stored in the model.

    Returns:
        The :class:`BoomFE`; node 0 is the carrier pin (base sleeve heel), the tip is the
        last sleeve's mouth, the dolly node lies on the base sleeve.
    """
    layout = sleeve_layout(span_m, cantilever_m, extension_m, sleeves)
    elements = check_element_count("mesh.elements", elements)
    total = sum(m - h for h, m in layout)
    # points every sleeve must have a node at
    points: list[list[float]] = [[h, m] for h, m in layout]
    points[0].append(float(span_m))
    for k in range(1, len(layout)):
        heel_k = layout[k][0]
        mouth_outer = layout[k - 1][1]
        points[k - 1].append(heel_k)  # heel roller of sleeve k on sleeve k-1
        points[k].append(mouth_outer)  # mouth roller of sleeve k-1 on sleeve k
    nodes: list[float] = []
    elems: list[BeamElement] = []
    node_at: list[dict[float, int]] = []
    for k, s in enumerate(sleeves):
        lookup: dict[float, int] = {}
        first = True
        for seg in split_segments(unique_sorted(points[k]), elements, total):
            for n, x in enumerate(seg):
                if n == 0 and not first:
                    continue
                nodes.append(x)
                lookup[x] = len(nodes) - 1
                if not (n == 0 and first):
                    elems.append(BeamElement(len(nodes) - 2, len(nodes) - 1, s.area_m2, 0.0, s.inertia_m4, 0.0, E, rho))
            first = False
        node_at.append(lookup)

    def find(k: int, x: float) -> int:
        return min(node_at[k].items(), key=lambda item: abs(item[0] - x))[1]

    pins = []
    for k in range(1, len(layout)):
        pins.append((find(k - 1, layout[k][0]), find(k, layout[k][0])))
        pins.append((find(k - 1, layout[k - 1][1]), find(k, layout[k - 1][1])))
    return BoomFE(
        nodes_m=tuple(nodes),
        elements=tuple(elems),
        tip_mass_kg=tip_mass_kg,
        tip_node=find(len(layout) - 1, layout[-1][1]),
        carrier_node=find(0, 0.0),
        dolly_node=find(0, float(span_m)),
        pins=tuple(pins),
        name=name,
    )
