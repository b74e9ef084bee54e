"""Static state of every gas spring of a vehicle: hydro-pneumatic accumulators and air bags.

One entry per gas-spring component (one accumulator of a hydro-pneumatic group,
or one air-ride axle), per side: static gauge pressure, gas volume and the
area the gas acts on (ram piston or equivalent bag area). Reported by
``crane-sim simulate --json`` as ``gas_springs`` (docs/suspensions_gas.md).
"""

from __future__ import annotations

import numpy as np

from ..suspensions.registry import templates


def _gas_kinds() -> dict[str, tuple[str, str]]:
    """Component kind -> (key of the area, the area's parameter) of every gas-spring suspension template."""
    return {t.name: t.gas_spring for t in templates() if t.gas_spring is not None}


def gas_spring_states(system, x: np.ndarray, p: np.ndarray) -> list[dict]:
    """Gas-spring states of ``system`` at state ``x`` with the full parameter vector ``p`` (derived charges solved).

    Returns, per gas-spring component in assembly order, ``{"name", "kind",
    "static_pressure_Pa" (gauge), "gas_volume_m3", "piston_area_m2"}`` for a
    hydro-pneumatic accumulator (all its rams share the pressure) or
    ``..., "bag_area_m2"}`` for an air bag. Values are per side (one
    accumulator or bag); at the static equilibrium ``x`` they are the static state.
    """
    kinds = _gas_kinds()
    springs = [c for c in system.components if c.kind in kinds]
    if not springs:
        return []
    y = np.asarray(system.output_function()(np.asarray(x, dtype=float), np.zeros(system.nu), np.asarray(p, dtype=float))).ravel()
    names = list(system.parameter_names)
    out = []
    for c in springs:
        area_key, area_param = kinds[c.kind]
        out.append({
            "name": c.name,
            "kind": c.kind,
            "static_pressure_Pa": float(y[system.output_index(f"{c.name}.p_gauge")]),
            "gas_volume_m3": float(y[system.output_index(f"{c.name}.V_gas")]),
            area_key: float(p[names.index(f"{c.name}.{area_param}")]),
        })
    return out


def static_gas_springs(vehicle, p: np.ndarray | None = None) -> list[dict]:
    """:func:`gas_spring_states` at the static equilibrium of ``vehicle`` (parameters ``p``, default the vehicle's)."""
    from ..equilibrium import solve_equilibrium

    eq = solve_equilibrium(vehicle.system, vehicle.parameter_vector() if p is None else np.asarray(p, dtype=float))
    return gas_spring_states(vehicle.system, eq.x, eq.p)
