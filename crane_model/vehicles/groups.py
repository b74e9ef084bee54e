"""Suspension groups: build the sub-model of one group and say where it mounts.

A group is one sub-model carrying one or more axles of a carrier or dolly
(catalogue :class:`~crane_model.vehicles.catalogue.Group`). Mount points,
longitudinal positions (m) measured behind the part's first axle:

* leaf spring: port ``top`` over its axle;
* walking beam (plain or spring mounted): port ``top`` at the beam centre,
  midway between its two axles; the beam span ``L`` defaults to the axle spacing;
* hydro-pneumatic: port ``top_i`` over axle i (N rams on one accumulator);
* air ride: port ``pin`` ``la`` ahead of the axle, port ``bag`` ``ls`` behind
  the pin (trailing arm, report 3.8).

Extra group keys (not sub-model parameters): ``pressure`` (Pa, hydro-pneumatic:
size the piston area so the static gauge pressure is this value, report
6.3.4 / 6.4.3) and ``gas_charge`` (``"level"`` or ``"fixed"``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from ..core.component import Component
from ..core.errors import InputError
from ..suspensions import (
    air_ride,
    hydro_pneumatic,
    leaf_spring,
    spring_mounted_walking_beam,
    walking_beam,
)

#: Keys of a group table that are not parameters of the sub-model.
EXTRA_KEYS = {"pressure": "Pa", "gas_charge": None}


def parameter_units(kind: str) -> dict[str, str | None]:
    """{key: SI unit} a group of ``kind`` accepts (None: a string option)."""
    specs: Mapping[str, dict]
    if kind == "leaf":
        specs = leaf_spring.PARAMETERS
    elif kind == "walking-beam":
        specs = {**walking_beam.BEAM_PARAMETERS, **walking_beam.PIN_PARAMETERS}
    elif kind == "spring-mounted-walking-beam":
        specs = {**walking_beam.BEAM_PARAMETERS, **spring_mounted_walking_beam.MOUNT_PARAMETERS}
    elif kind == "hydro-pneumatic":
        specs = {**hydro_pneumatic.PARAMETERS, **hydro_pneumatic.CHARGE_PARAMETERS["fixed"]}
    elif kind == "air-ride":
        specs = {**air_ride.PARAMETERS, **air_ride.CHARGE_PARAMETERS["fixed"]}
    else:
        raise InputError("group kind", kind, "leaf, walking-beam, spring-mounted-walking-beam, hydro-pneumatic or air-ride")
    units: dict[str, str | None] = {k: v["unit"] for k, v in specs.items()}
    if kind in ("hydro-pneumatic", "air-ride"):
        units["gas_charge"] = None
    if kind == "hydro-pneumatic":
        units["pressure"] = "Pa"
    return units


@dataclass(frozen=True)
class BuiltGroup:
    """A built group.

    Attributes:
        component: the sub-model.
        kind: group kind.
        mounts: ``(port, x)`` per port, x behind the part's first axle (m).
        axle_x: per tire (component order), x behind the part's first axle (m).
        sizing_pressure: hydro-pneumatic static gauge pressure to size A_p for (Pa) or None.
        mass_terms: ``(parameter local name, multiplier)`` whose sum times g is the group's weight.
    """

    component: Component
    kind: str
    mounts: tuple[tuple[str, float], ...]
    axle_x: tuple[float, ...]
    sizing_pressure: float | None
    mass_terms: tuple[tuple[str, float], ...]


def build_group(
    name: str, kind: str, axle_x: Sequence[float], params: Mapping[str, object], x_offset: float, *, joints: str = "stiff"
) -> BuiltGroup:
    """Build group ``name`` of ``kind`` over axles at ``axle_x`` (m behind the part's first axle).

    ``params`` are SI values (sub-model parameters plus :data:`EXTRA_KEYS`);
    ``x_offset`` is the part's first axle behind the vehicle's front axle (m),
    used for the tires' road delays. ``joints`` (``"stiff"`` or ``"exact"``)
    is how walking-beam pins and hydro-pneumatic plungers are modelled.
    """
    p = dict(params)
    gas = p.pop("gas_charge", "level")
    pressure = p.pop("pressure", None)
    xs = [float(x) for x in axle_x]
    tx = [x_offset + x for x in xs]
    if kind == "leaf":
        comp = leaf_spring.build_leaf_spring(name, p, tire_x=tx[0])
        return BuiltGroup(comp, kind, (("top", xs[0]),), (xs[0],), None, (("m_a", 1.0),))
    if kind in ("walking-beam", "spring-mounted-walking-beam"):
        if len(xs) != 2:
            raise InputError(f"{name}.axles", len(xs), "2 axles for a walking beam")
        p.setdefault("L", xs[1] - xs[0])
        comp = (walking_beam.build_walking_beam(name, p, tire_x=(tx[0], tx[1]), joints=joints) if kind == "walking-beam"
                else spring_mounted_walking_beam.build_spring_mounted_walking_beam(name, p, tire_x=(tx[0], tx[1])))
        centre = 0.5 * (xs[0] + xs[1])
        half = 0.5 * float(p["L"])
        return BuiltGroup(comp, kind, (("top", centre),), (centre - half, centre + half), None, (("M_b", 1.0),))
    if kind == "hydro-pneumatic":
        comp = hydro_pneumatic.build_hydro_pneumatic(name, p, n_rams=len(xs), tire_x=tx, gas_charge=str(gas), sides=2, joints=joints)
        mounts = tuple((f"top_{i + 1}", x) for i, x in enumerate(xs))
        sizing = None if pressure is None else float(pressure)
        return BuiltGroup(comp, kind, mounts, tuple(xs), sizing, (("m_a", 2.0 * len(xs)),))
    if kind == "air-ride":
        comp = air_ride.build_air_ride(name, p, tire_x=tx[0], gas_charge=str(gas), sides=2)
        la = float(p.get("la", air_ride.PARAMETERS["la"]["default"]))
        ls = float(p.get("ls", air_ride.PARAMETERS["ls"]["default"]))
        return BuiltGroup(comp, kind, (("pin", xs[0] - la), ("bag", xs[0] - la + ls)), (xs[0],), None, (("m_a", 2.0),))
    raise InputError(f"{name}.kind", kind, "leaf, walking-beam, spring-mounted-walking-beam, hydro-pneumatic or air-ride")
