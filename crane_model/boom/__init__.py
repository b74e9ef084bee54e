"""Flexible boom: tapered Euler-Bernoulli finite elements, modal reduction (report 2.2-2.4).

Pure numpy/scipy data (element matrices in closed form); the CasADi
component that couples the boom to carrier and dolly wraps :class:`ModalBoom`.

Public API:
    element_mass, element_stiffness, element_gravity   -- element matrices
    BoomFE, BeamElement, LumpedMass                    -- finite-element model
    lattice_boom, Section, telescoping_boom, Sleeve    -- builders
    load_boom, boom_preset_names, BoomDataError        -- TOML presets
    modal_reduce, ModalBoom, free_frequencies_hz, supported_frequencies_hz
    support_forces, solve_static                       -- statics
    scale_to_frequency, first_bending_hz               -- stiffness scaling

The ``crane-sim boom`` command (summary, mode plot) is :mod:`crane_model.commands.boom`.
"""

from .defaults import (
    BENDING_DAMPING_RATIO,
    LOAD_BLOCK_KG,
    MODAL_CUTOFF_HZ,
    STEEL_E_PA,
    STEEL_RHO_KG_M3,
)
from .element import element_gravity, element_mass, element_stiffness
from .fe_model import BeamElement, BoomFE, LumpedMass
from .lattice import Section, lattice_boom
from .modal import (
    ModalBoom,
    free_frequencies_hz,
    modal_reduce,
    rigid_body_modes,
    supported_frequencies_hz,
)
from .presets import BoomDataError, boom_preset_names, load_boom
from .scaling import first_bending_hz, scale_to_frequency
from .statics import solve_static, support_forces
from .telescoping import Sleeve, telescoping_boom

__all__ = [
    "BENDING_DAMPING_RATIO",
    "LOAD_BLOCK_KG",
    "MODAL_CUTOFF_HZ",
    "STEEL_E_PA",
    "STEEL_RHO_KG_M3",
    "BeamElement",
    "BoomDataError",
    "BoomFE",
    "LumpedMass",
    "ModalBoom",
    "Section",
    "Sleeve",
    "boom_preset_names",
    "element_gravity",
    "element_mass",
    "element_stiffness",
    "first_bending_hz",
    "free_frequencies_hz",
    "lattice_boom",
    "load_boom",
    "modal_reduce",
    "rigid_body_modes",
    "scale_to_frequency",
    "solve_static",
    "support_forces",
    "supported_frequencies_hz",
    "telescoping_boom",
]
