"""The one place the screens reach the run functions of the public API (crane_model.api when it lands).

The screens run exactly what ``crane-sim simulate CONFIG`` runs: load the configuration file,
apply its settings, simulate, summarise, write the run directory.
"""

from __future__ import annotations

from ..commands.simulate import (
    effective_config,
    load_vehicle,
    simulate_vehicle,
    vehicle_summary,
    write_outputs,
)

__all__ = ["effective_config", "load_vehicle", "simulate_vehicle", "vehicle_summary", "write_outputs"]
