"""Default values of the boom model, stated once (SI units).

The report gives no material data for the booms (Appendix F lists areas and
second moments only), so representative structural-steel values are used.
Every builder and loader takes them as overridable keyword arguments or TOML
fields; nothing else in :mod:`crane_model.boom` repeats these numbers.
"""

from __future__ import annotations

from crane_model.core.constants import GRAVITY

STEEL_E_PA: float = 2.0e11
"""Young's modulus of structural steel, Pa (representative; not in the report)."""

STEEL_RHO_KG_M3: float = 7850.0
"""Density of structural steel, kg/m^3 (representative; not in the report)."""

GRAVITY_M_S2: float = float(GRAVITY.default)
"""Gravitational acceleration, m/s^2 (the project-wide default of ``g``)."""

MODAL_CUTOFF_HZ: float = 25.0
"""Highest bending frequency kept in the modal reduction, Hz (report 5.4.1: 25 Hz)."""

BENDING_DAMPING_RATIO: float = 0.02
"""Modal damping ratio of bending modes (report 2.4.3 says "lightly damped" without a
value; 2 % is a common figure for welded steel structures). Rigid modes get 0."""

LOAD_BLOCK_KG: float = 2080.0
"""Load block mass, kg (report 7.2-7.4 and Tables F.1-F.3)."""
