"""Input screens generated from the parameter metadata, and the configuration they edit.

The screens edit a *draft*: the configuration document as a TOML file holds it (the
dict ``tomllib`` reads). Main-screen choices set ``carrier``, ``dolly``, ``boom`` (and
drop that part's own tables, so the catalogue defaults apply); input-screen fields set
runtime parameters in ``[parameters]`` exactly as typed (``"600 kN/m"``); the road
screen sets ``road`` and the run keys. Every check is the CLI's own:
:func:`crane_model.vehicles.config_from_dict` for the file, the vehicle build, and
:func:`crane_model.vehicles.overrides.parameter_values` for a runtime parameter
(``where = "parameters"``, as loading the file does), so a field shows the message
``crane-sim simulate`` prints for the same file.

One screen per subsystem (carrier, dolly, boom, truck, trailer, general), listing every
settable runtime parameter of the built vehicle with its description, SI unit, the
configuration's value and range; the gas and fluid parameters of hydro-pneumatic and
air-ride groups go on their own gas screens (report 5.2: h_gas_i, h_gas_id).
"""

from __future__ import annotations

import dataclasses
import json
import threading
import tomllib
from collections import OrderedDict

from ..core.errors import CraneSimError, InputError
from ..roads.spec import make_road
from ..suspensions import air_ride, hydro_pneumatic
from ..vehicles import (
    CARRIERS,
    DOLLIES,
    VehicleConfig,
    build_vehicle,
    config_from_dict,
    config_to_toml,
)
from ..vehicles.config import PRESET_DIR
from ..vehicles.overrides import parameter_values

#: group kinds with a gas screen
GAS_KINDS = ("hydro-pneumatic", "air-ride")
#: local parameter names of those groups shown on the gas screen (gas spring, hydraulic line), from the sub-models' declarations
GAS_LOCALS = frozenset(
    {"A_p", "V_s", "gamma", "L", "D", "rho", "mu", "R_f_override", "I_f_min", "A"}
    & (set(hydro_pneumatic.PARAMETERS) | set(air_ride.PARAMETERS))
    | {k for mode in hydro_pneumatic.CHARGE_PARAMETERS.values() for k in mode}
    | {k for mode in air_ride.CHARGE_PARAMETERS.values() for k in mode}
)
SUBSYSTEMS = ("carrier", "dolly", "boom", "truck", "trailer")
#: keys of the configuration dropped when a part is chosen anew (its own tables no longer fit)
PART_TABLES = {"carrier": "carrier_params", "dolly": "dolly_params", "boom": "boom_params"}


def preset_document(name: str) -> dict:
    """The TOML document of the shipped preset ``name`` (InputError for any other name)."""
    from ..vehicles import preset_names

    if name not in preset_names():
        raise InputError("preset", name, f"one of {', '.join(preset_names())}")
    with (PRESET_DIR / f"{name}.toml").open("rb") as fh:
        return tomllib.load(fh)


def parse_document(text: str, source: str = "uploaded configuration") -> dict:
    """A TOML text as a document, checked as a vehicle configuration (ConfigError with every problem)."""
    from ..vehicles import ConfigError

    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(source, [("(file)", source, f"valid TOML ({exc})")]) from None
    config_from_dict(doc, source=source)
    return doc


def choose_part(doc: dict, role: str, code: str) -> dict:
    """``doc`` with ``role`` (carrier / dolly / boom) set to ``code``: that part's table and runtime overrides dropped."""
    if role not in PART_TABLES:
        raise InputError("part", role, "carrier, dolly or boom")
    out = {k: v for k, v in doc.items() if k != PART_TABLES[role]}
    out[role] = code
    prefix = {"carrier": ("carrier", "truck"), "dolly": ("dolly", "trailer"), "boom": ("boom",)}[role]
    params = {k: v for k, v in (doc.get("parameters") or {}).items() if k.split(".")[0].split("_")[0] not in prefix}
    out["parameters"] = params
    return out


def document_config(doc: dict) -> VehicleConfig:
    """The configuration of ``doc`` (ConfigError listing every problem, as loading the file would)."""
    return config_from_dict(doc, source="configuration")


def document_toml(doc: dict) -> str:
    """The TOML file of ``doc`` as ``crane-sim`` writes configurations (SI numbers; ``[parameters]`` as typed)."""
    return config_to_toml(document_config(doc))


class VehicleCache:
    """Built vehicles by structure (the configuration without its runtime overrides and run settings)."""

    def __init__(self, size: int = 8):
        self.size = size
        self._items: OrderedDict[str, object] = OrderedDict()
        self._lock = threading.Lock()

    def base_vehicle(self, config: VehicleConfig):
        """The vehicle of ``config`` before its ``[parameters]`` (built once per structure)."""
        key = json.dumps([config.carrier, config.dolly, config.boom, config.joints, config.carrier_params,
                          config.dolly_params, config.boom_params], sort_keys=True, default=str)
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                return self._items[key]
            vehicle = build_vehicle(dataclasses.replace(config, parameters={}))
            self._items[key] = vehicle
            while len(self._items) > self.size:
                self._items.popitem(last=False)
            return vehicle


def _subsystem(name: str) -> str:
    head = name.split(".")[0].split("_")[0]
    return head if head in SUBSYSTEMS else "general"


def _group_kind(vehicle, component: str) -> str | None:
    """Suspension group kind of a group component (``carrier_2`` -> the carrier's second group)."""
    role, _, idx = component.partition("_")
    if not idx.isdigit():
        return None
    code = {"carrier": vehicle.carrier, "truck": vehicle.carrier, "dolly": vehicle.dolly, "trailer": vehicle.dolly}.get(role)
    entry = CARRIERS.get(code) or DOLLIES.get(code)
    if entry is None or not 1 <= int(idx) <= len(entry.groups):
        return None
    return entry.groups[int(idx) - 1].kind


def screens(vehicle, typed: dict | None = None) -> list[dict]:
    """The input screens of ``vehicle``: ``[{"id", "title", "fields": [{name, description, unit, value, typed, allowed}]}]``.

    ``value`` is the vehicle's SI value (the default the field shows), ``typed`` what the
    configuration's ``[parameters]`` holds for it (a number or a quantity string).
    """
    typed = typed or {}
    out: dict[str, dict] = {}
    system = vehicle.system
    values = vehicle.parameter_vector()  # the configuration's values (SI)
    for name, par, value in zip(system.parameter_names, system.parameters, values):
        if par.derived:
            continue
        sub = _subsystem(name)
        component, _, local = name.rpartition(".")
        kind = _group_kind(vehicle, component) if component else None
        gas = kind in GAS_KINDS and local in GAS_LOCALS
        sid = f"{sub}-gas" if gas else sub
        title = f"{sub} gas ({kind})" if gas else sub
        screen = out.setdefault(sid, {"id": sid, "title": title, "fields": []})
        screen["fields"].append({
            "name": name, "description": par.description, "unit": par.unit,
            "value": float(value), "typed": typed.get(name),
            "allowed": par.allowed(), "group": kind or "",
        })
    order = [*SUBSYSTEMS, "general"]
    return sorted(out.values(), key=lambda s: (order.index(s["id"].removesuffix("-gas")), s["id"].endswith("-gas")))


def check_parameter(vehicle, name: str, value: object) -> float:
    """``value`` of runtime parameter ``name`` in SI, or the InputError ``crane-sim simulate`` gives for it in the file."""
    return parameter_values(vehicle.system, {name: value}, "parameters")[name]


def check_road(config: VehicleConfig) -> str:
    """Build the configuration's road as a run does (the CLI's road checks); returns its name."""
    road = make_road(config.road, speed=config.speed_m_s, duration=config.duration_s, seed=config.seed, start_time=config.start_time_s)
    return road.name


def field_problems(doc: dict, cache: VehicleCache) -> tuple[VehicleConfig | None, object | None, dict[str, str]]:
    """Check a whole draft: ``(config, base vehicle, {field: message})``, messages as the CLI's (``field = value is invalid: ...``)."""
    from ..vehicles import ConfigError

    try:
        config = document_config(doc)
    except ConfigError as exc:
        return None, None, {f: f"{f} = {v!r} is invalid: allowed {a}" for f, v, a in exc.problems}
    try:
        vehicle = cache.base_vehicle(config)
    except CraneSimError as exc:
        return config, None, {getattr(exc, "field", "vehicle"): str(exc)}
    problems: dict[str, str] = {}
    for name, value in config.parameters.items():
        try:
            check_parameter(vehicle, name, value)
        except InputError as exc:
            problems[name] = str(exc)
    try:
        check_road(config)
    except InputError as exc:
        problems[exc.field if exc.field.startswith("road") else "road"] = str(exc)
    return config, vehicle, problems
