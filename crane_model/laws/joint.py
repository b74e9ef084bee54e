"""A joint between two points: the report's stiff spring, or an exact constraint.

The report models every pin (walking-beam pin, boom pins, fifth wheel) and
every hydro-pneumatic plunger as a stiff spring, ``F = kappa * gap`` with
kappa = 1e10 N/m (report 2.3, 3.5, Fig. 3.12). That is the faithful mode,
``joints = "stiff"``. It puts lightly damped modes at 0.3-3 kHz into the
model, far above anything the road excites, which the integrator must still
follow.

``joints = "exact"`` holds ``gap = 0`` exactly instead: the joint force is an
unknown that the assembly solves for (``crane_model.assembly``); it stores no
energy, and the stiff modes are gone. The two modes agree to O(1/kappa).
"""

from __future__ import annotations

import casadi as ca

from ..core.component import Constraint
from ..core.errors import InputError
from .spring_damper import spring_energy

#: Joint modes: the report's stiff spring (faithful, default) or an exact constraint.
JOINT_MODES = ("stiff", "exact")


def check_joints(joints: str, field: str = "joints") -> str:
    """Return ``joints`` if it is a joint mode, else raise an InputError naming ``field``."""
    if joints not in JOINT_MODES:
        raise InputError(field, joints, f"one of {', '.join(JOINT_MODES)}")
    return joints


def joint_force(
    name: str, gap: ca.SX, kappa: ca.SX | None, joints: str = "stiff"
) -> tuple[ca.SX, ca.SX, tuple[Constraint, ...]]:
    """Force (N) of a joint whose spring compression would be ``gap`` (m).

    Returns ``(force, stored energy (J), constraints)``: ``kappa * gap``, its
    spring energy and no constraint in the stiff mode; a force symbol, zero
    energy and one :class:`Constraint` holding ``gap = 0`` in the exact mode
    (where ``kappa`` is unused and may be None).
    """
    check_joints(joints)
    if joints == "stiff":
        return kappa * gap, spring_energy(gap, kappa), ()
    force = ca.SX.sym(f"{name}.joint_force")
    return force, ca.SX(0), (Constraint(name, force, gap),)
