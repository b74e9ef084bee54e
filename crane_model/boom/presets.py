"""Boom definitions as TOML data: shipped presets and user files.

A boom file (``kind = "boom"``, ``schema_version = 1``) has ``type = "lattice"``
or ``"telescoping"`` and the tables ``[material]``, ``[geometry]``,
``[load_block]``, ``[mesh]``, optional ``[stiffness]``, plus
``[sections.front|middle|rear]`` (lattice) or ``[[sleeves]]`` (telescoping).
See the shipped files in ``crane_model/data/booms/`` and docs/boom.md.

Loading checks everything and reports every problem found, each with its
field path (``geometry.dolly_m``, ``sleeves[2].area_m2``), in one
:class:`BoomDataError`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from crane_model.core.errors import InputError
from crane_model.core.toml_file import read_toml

from .defaults import LOAD_BLOCK_KG, STEEL_E_PA, STEEL_RHO_KG_M3
from .fe_model import BoomFE
from .lattice import Section, lattice_boom
from .scaling import scale_to_frequency
from .telescoping import Sleeve, telescoping_boom

PRESET_DIR = Path(__file__).resolve().parents[1] / "data" / "booms"
SCHEMA_VERSION = 1

_COMMON = {"kind", "schema_version", "type", "name", "description", "material", "geometry", "load_block", "mesh", "stiffness"}
_GEOMETRY = {
    "lattice": {"front_taper_m": True, "middle_m": False, "rear_taper_m": True, "dolly_m": True},
    "telescoping": {"span_m": True, "cantilever_m": True, "extension_m": True},
}
_EXTRA_TOP = {"lattice": {"sections"}, "telescoping": {"sleeves"}}


class BoomDataError(InputError):
    """Boom data with one or more problems; ``problems`` holds ``(field, value, allowed)``."""

    def __init__(self, source: str, problems: list[tuple[str, object, str]]):
        self.problems = list(problems)
        self.source = source
        field, value, allowed = self.problems[0]
        self.field, self.value, self.allowed = field, value, allowed
        text = "; ".join(f"{f} = {_shown(v)} is invalid: allowed {a}" for f, v, a in self.problems)
        n = len(self.problems)
        Exception.__init__(self, f"{source}: {n} problem{'s' if n > 1 else ''}: {text}")


def _shown(value: object) -> str:
    """A problem's value as printed: ``(missing)`` for an absent key, else its repr."""
    return "(missing)" if value is None else repr(value)


def boom_preset_names() -> list[str]:
    """Names of the shipped boom presets (file stems in ``crane_model/data/booms``)."""
    return sorted(p.stem for p in PRESET_DIR.glob("*.toml"))


def resolve_boom_path(name_or_path: str | Path) -> Path:
    """Path of a preset name or an existing TOML file; :class:`InputError` otherwise."""
    text = str(name_or_path)
    if text in boom_preset_names():
        return PRESET_DIR / f"{text}.toml"
    path = Path(text)
    if path.is_file():
        return path
    raise InputError("boom", text, f"a preset name ({', '.join(boom_preset_names())}) or an existing .toml file")


class _Checker:
    """Collects problems while reading a parsed TOML document."""

    def __init__(self) -> None:
        self.problems: list[tuple[str, object, str]] = []

    def add(self, field: str, value: object, allowed: str) -> None:
        self.problems.append((field, value, allowed))

    def table(self, doc: dict, key: str, path: str, required: bool = True) -> dict:
        value = doc.get(key)
        if value is None:
            if required:
                self.add(path, None, "a table (missing)")
            return {}
        if not isinstance(value, dict):
            self.add(path, value, "a table")
            return {}
        return value

    def unknown(self, table: dict, allowed: set[str], path: str) -> None:
        for key in table:
            if key not in allowed:
                self.add(f"{path}{key}", table[key], f"one of the known keys {sorted(allowed)} (unknown key)")

    def number(
        self, table: dict, key: str, path: str, *, default: float | None = None, lower: float = 0.0,
        strict: bool = True, unit: str = "",
    ) -> float | None:
        if key not in table:
            if default is None:
                self.add(path, None, f"a number {'>' if strict else '>='} {lower:g} {unit} (missing)")
            return default
        value = table[key]
        ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if not ok or not (value > lower if strict else value >= lower):
            self.add(path, value, f"a finite number {'>' if strict else '>='} {lower:g} {unit}".rstrip())
            return None
        return float(value)

    def integer(self, table: dict, key: str, path: str, default: int) -> int | None:
        value = table.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            self.add(path, value, "an integer >= 1")
            return None
        return value


def read_boom_file(path: Path) -> dict[str, Any]:
    """The TOML document of a boom file; a file that is not valid TOML or not readable is bad input."""
    return read_toml(path, "boom", lambda why: BoomDataError(str(path), [("(file)", path.name, f"valid TOML ({why})")]))


def _section(chk: _Checker, table: dict, path: str) -> Section | None:
    chk.unknown(table, {"area_m2", "inertia_m4"}, f"{path}.")
    a = chk.number(table, "area_m2", f"{path}.area_m2", unit="m^2")
    i = chk.number(table, "inertia_m4", f"{path}.inertia_m4", unit="m^4")
    return None if a is None or i is None else Section(a, i)


def boom_from_dict(doc: dict[str, Any], source: str = "boom data", elements: int | None = None) -> BoomFE:
    """Build a :class:`BoomFE` from a parsed boom document (see module docstring).

    Args:
        doc: the parsed TOML mapping.
        source: name used in error messages (file path).
        elements: overrides ``mesh.elements`` when given.

    Raises:
        BoomDataError: listing every problem with its field path.
    """
    chk = _Checker()
    if doc.get("kind") != "boom":
        chk.add("kind", doc.get("kind"), "'boom'")
    if doc.get("schema_version") != SCHEMA_VERSION:
        chk.add("schema_version", doc.get("schema_version"), f"{SCHEMA_VERSION}")
    btype = doc.get("type")
    if btype not in _GEOMETRY:
        chk.add("type", btype, "'lattice' or 'telescoping' (the boom file's type key)")
        raise BoomDataError(source, chk.problems)
    chk.unknown(doc, _COMMON | _EXTRA_TOP[btype], "")
    material = chk.table(doc, "material", "material", required=False)
    chk.unknown(material, {"E_Pa", "rho_kg_m3"}, "material.")
    E = chk.number(material, "E_Pa", "material.E_Pa", default=STEEL_E_PA, unit="Pa")
    rho = chk.number(material, "rho_kg_m3", "material.rho_kg_m3", default=STEEL_RHO_KG_M3, unit="kg/m^3")
    geometry = chk.table(doc, "geometry", "geometry")
    chk.unknown(geometry, set(_GEOMETRY[btype]), "geometry.")
    geo: dict[str, float | None] = {}
    for key, required in _GEOMETRY[btype].items():
        strict = key not in ("middle_m", "cantilever_m")
        geo[key] = chk.number(
            geometry, key, f"geometry.{key}", default=None if required else 0.0, strict=strict, unit="m"
        )
    load_block = chk.table(doc, "load_block", "load_block", required=False)
    chk.unknown(load_block, {"mass_kg"}, "load_block.")
    tip = chk.number(load_block, "mass_kg", "load_block.mass_kg", default=LOAD_BLOCK_KG, strict=False, unit="kg")
    mesh = chk.table(doc, "mesh", "mesh", required=False)
    chk.unknown(mesh, {"elements"}, "mesh.")
    n_el = chk.integer(mesh, "elements", "mesh.elements", 40 if btype == "lattice" else 60)
    if elements is not None:
        n_el = chk.integer({"elements": elements}, "elements", "mesh.elements (override)", 1)
    stiffness = chk.table(doc, "stiffness", "stiffness", required=False)
    chk.unknown(stiffness, {"target_hz", "which"}, "stiffness.")
    target = chk.number(stiffness, "target_hz", "stiffness.target_hz", unit="Hz") if stiffness else None
    which = stiffness.get("which", "free")
    if which not in ("free", "supported"):
        chk.add("stiffness.which", which, "'free' (first free-free bending, the report's boom frequency) or 'supported'")

    build_kwargs: dict[str, Any] = {}
    if btype == "lattice":
        sections = chk.table(doc, "sections", "sections")
        chk.unknown(sections, {"front", "middle", "rear"}, "sections.")
        secs = {k: _section(chk, chk.table(sections, k, f"sections.{k}"), f"sections.{k}") for k in ("front", "middle", "rear")}
        build_kwargs.update(secs)
    else:
        sleeves = doc.get("sleeves")
        parsed: list[Sleeve | None] = []
        if not isinstance(sleeves, list) or len(sleeves) < 2:
            chk.add("sleeves", None if sleeves is None else len(sleeves) if isinstance(sleeves, list) else sleeves,
                    "at least 2 [[sleeves]] tables (zero sections given)" if not sleeves else "at least 2 [[sleeves]] tables")
        else:
            for k, s in enumerate(sleeves):
                path = f"sleeves[{k}]"
                if not isinstance(s, dict):
                    chk.add(path, s, "a table")
                    parsed.append(None)
                    continue
                chk.unknown(s, {"area_m2", "inertia_m4", "length_m"}, f"{path}.")
                a = chk.number(s, "area_m2", f"{path}.area_m2", unit="m^2")
                i = chk.number(s, "inertia_m4", f"{path}.inertia_m4", unit="m^4")
                length = chk.number(s, "length_m", f"{path}.length_m", unit="m") if "length_m" in s else None
                ok = a is not None and i is not None and ("length_m" not in s or length is not None)
                parsed.append(Sleeve(a, i, length) if ok else None)
        build_kwargs["sleeves"] = parsed
    if chk.problems:
        raise BoomDataError(source, chk.problems)

    name = str(doc.get("name", btype))
    try:
        if btype == "lattice":
            boom = lattice_boom(
                front_taper_m=geo["front_taper_m"], rear_taper_m=geo["rear_taper_m"], dolly_m=geo["dolly_m"],
                middle_m=geo["middle_m"], tip_mass_kg=tip, E=E, rho=rho, elements=n_el, name=name, **build_kwargs,
            )
        else:
            boom = telescoping_boom(
                span_m=geo["span_m"], cantilever_m=geo["cantilever_m"], extension_m=geo["extension_m"],
                tip_mass_kg=tip, E=E, rho=rho, elements=n_el, name=name, **build_kwargs,
            )
        if target is not None:
            boom = scale_to_frequency(boom, target, which)
    except BoomDataError:
        raise
    except InputError as exc:
        raise BoomDataError(source, [(exc.field, exc.value, exc.allowed)]) from None
    return boom


def load_boom(name_or_path: str | Path, elements: int | None = None) -> BoomFE:
    """Load a boom preset by name (see :func:`boom_preset_names`) or from a TOML file.

    Args:
        name_or_path: preset name such as ``"lattice-8470"`` or a path to a boom TOML file.
        elements: overrides the file's ``mesh.elements`` (mesh refinement).

    Returns:
        The finite-element model.

    Raises:
        InputError: unknown name or unreadable file.
        BoomDataError: bad data, listing every problem with its field path.
    """
    path = resolve_boom_path(name_or_path)
    return boom_from_dict(read_boom_file(path), source=str(path), elements=elements)
