"""The boom of a vehicle: finite-element model from a boom preset or file, then modal reduction.

Boom parameters (SI; all optional):

* ``preset``: boom preset name (``crane_model/data/booms``) or a boom TOML
  path; default per boom code (lattice: ``lattice-8470``, telescoping:
  ``telescoping-tm9120``).
* ``dolly_position`` (m): carrier pin to dolly connection along the boom. The
  lattice boom's ``geometry.dolly_m``; for a telescoping boom the base sleeve
  keeps its length (``span + cantilever``) and the dolly moves along it. It
  places a finite-element node, so it is structural (a new model), not a
  runtime parameter.
* ``load_block`` (kg), ``elements`` (mesh), ``stiffness_target`` (Hz: scale E
  to this first free-free bending frequency, the report's boom frequency), ``cutoff`` (Hz, default 25),
  ``zeta`` (bending damping ratio, default 0.02), ``rigid`` (bool).
* trailer: ``mass`` (kg), ``length`` (m, hitch to rear end),
  ``suspension_position`` (m, hitch to the tandem centre).

A 1- or 2-axle dolly fixed to the boom adds its mass and pitch inertia to the
dolly node (``BoomFE.with_lumped_mass``, report 2.3).
"""

from __future__ import annotations

import copy
from collections.abc import Mapping

from ..boom import BoomFE, ModalBoom, modal_reduce
from ..boom.defaults import (
    BENDING_DAMPING_RATIO,
    MODAL_CUTOFF_HZ,
    STEEL_E_PA,
    STEEL_RHO_KG_M3,
)
from ..boom.fe_model import BeamElement
from ..boom.presets import boom_from_dict, read_boom_file, resolve_boom_path
from ..core.errors import InputError
from .catalogue import BOOMS

#: Keys of the boom table and their SI units (None: not a quantity).
BOOM_KEYS: dict[str, str | None] = {
    "preset": None, "dolly_position": "m", "load_block": "kg", "elements": None, "stiffness_target": "Hz",
    "cutoff": "Hz", "zeta": None, "rigid": None, "mass": "kg", "length": "m", "suspension_position": "m",
}
TRAILER_KEYS = {"mass", "length", "suspension_position", "zeta", "rigid", "cutoff"}
CRANE_KEYS = set(BOOM_KEYS) - {"mass", "length", "suspension_position"}

#: Trailer beam section: only the rigid modes are used, so the bending data are placeholders
#: that keep the finite-element model valid (representative steel, I = 0.05 m^4).
TRAILER_INERTIA_M4 = 0.05


def crane_boom_fe(code: str, params: Mapping[str, object]) -> BoomFE:
    """Finite-element model of a lattice or telescoping boom from ``params`` (module docstring)."""
    unknown = sorted(set(params) - CRANE_KEYS)
    if unknown:
        raise InputError(f"boom.{unknown[0]}", params[unknown[0]], f"one of {sorted(CRANE_KEYS)}")
    preset = str(params.get("preset", BOOMS[code].defaults["preset"]))
    path = resolve_boom_path(preset)
    doc = read_boom_file(path)
    if doc.get("type") != code:
        raise InputError("boom.preset", preset, f"a {code} boom file (this one is type {doc.get('type')!r})")
    doc = copy.deepcopy(doc)
    if "dolly_position" in params:
        pos = float(params["dolly_position"])
        geo = doc.setdefault("geometry", {})
        if code == "lattice":
            geo["dolly_m"] = pos
        else:
            base = float(geo.get("span_m", 0.0)) + float(geo.get("cantilever_m", 0.0))
            if not (0.0 < pos <= base):
                raise InputError("boom.dolly_position", pos, f"a position on the base sleeve, in (0, {base:g}] m")
            geo["span_m"], geo["cantilever_m"] = pos, base - pos
    if "load_block" in params:
        doc.setdefault("load_block", {})["mass_kg"] = float(params["load_block"])
    if "elements" in params:
        doc.setdefault("mesh", {})["elements"] = params["elements"]
    if "stiffness_target" in params:
        doc["stiffness"] = {"target_hz": float(params["stiffness_target"]), "which": "free"}
    return boom_from_dict(doc, source=str(path))


def trailer_fe(params: Mapping[str, object]) -> BoomFE:
    """Semi-trailer body as a uniform beam: hitch node 0, tandem node, rear end (report 7.5)."""
    unknown = sorted(set(params) - TRAILER_KEYS)
    if unknown:
        raise InputError(f"boom.{unknown[0]}", params[unknown[0]], f"one of {sorted(TRAILER_KEYS)}")
    d = {**BOOMS["trailer"].defaults, **params}
    mass, length, susp = float(d["mass"]), float(d["length"]), float(d["suspension_position"])
    if not mass > 0:
        raise InputError("boom.mass", mass, "a trailer mass > 0 kg")
    if not length > 0:
        raise InputError("boom.length", length, "a trailer length > 0 m")
    if not 0 < susp <= length:
        raise InputError("boom.suspension_position", susp, f"a position on the trailer, in (0, {length:g}] m")
    area = mass / (STEEL_RHO_KG_M3 * length)
    nodes = [0.0, susp] if susp == length else [0.0, susp, length]
    elements = [BeamElement(i, i + 1, area, 0.0, TRAILER_INERTIA_M4, 0.0, STEEL_E_PA, STEEL_RHO_KG_M3) for i in range(len(nodes) - 1)]
    return BoomFE(tuple(nodes), tuple(elements), 0.0, len(nodes) - 1, 0, 1, name="trailer")


def reduce(fe: BoomFE, params: Mapping[str, object], rigid: bool) -> ModalBoom:
    """Modal reduction with the ``cutoff``, ``zeta``, ``rigid`` keys of ``params``."""
    rig = bool(rigid or params.get("rigid", False))
    return modal_reduce(
        fe,
        cutoff_hz=float(params.get("cutoff", MODAL_CUTOFF_HZ)),
        zeta=float(params.get("zeta", BENDING_DAMPING_RATIO)),
        rigid=rig,
    )
