"""Pin joint between two body points as a stiff spring (report 1.3, 2.3, Fig. 2.6).

The report replaces every pin (carrier-boom, three-axle dolly-boom, fifth
wheel) by a linear spring of stiffness kappa = 1e10 N/m between the two
points (Karnopp-Margolis); this is the faithful mode. Port ``a`` attaches to
one body point, port ``b`` to the other:

    F_a = kappa (z_b - z_a)     force on the body at a (N, up)
    F_b = -F_a                  force on the body at b

The output ``force`` is F_b = kappa (z_a - z_b): the upward force the pin
exerts on body b. With a = carrier (or dolly) and b = the boom node it is
the boom connection force, positive when the carrier holds the boom up (the
sign of :func:`crane_model.boom.statics.support_forces`).
"""

from __future__ import annotations

import casadi as ca

from ..core.component import Component, Port
from ..core.params import make_parameters
from ..laws.joint import check_joints, joint_force

#: Stiffness of the pin spring, report 1.3 / E.3: kappa = 1e10 N/m.
PIN_KAPPA = 1e10


def build_pin(name: str, kappa: float = PIN_KAPPA, joints: str = "stiff") -> Component:
    """Pin between ports ``a`` and ``b``: stiff spring ``kappa`` (N/m, runtime parameter), or exact.

    ``joints = "exact"`` holds z_a = z_b exactly (``laws.joint``) and has no kappa.
    """
    check_joints(joints, f"{name}.joints")
    specs = {"kappa": dict(unit="N/m", default=kappa, description=f"{name} pin stiffness (stiff spring for the pin, report 2.3)", positive=True)}
    P = make_parameters(name, specs if joints == "stiff" else {}, None)
    k = P["kappa"].sym if joints == "stiff" else None
    az, av = ca.SX.sym(f"{name}.a.z"), ca.SX.sym(f"{name}.a.v")
    bz, bv = ca.SX.sym(f"{name}.b.z"), ca.SX.sym(f"{name}.b.v")
    f_b, energy, constraints = joint_force("pin", az - bz, k, joints)
    return Component(
        name=name,
        kind="pin",
        states=(),
        derivatives=(),
        parameters=tuple(P.values()),
        ports=(Port("a", az, av, -f_b), Port("b", bz, bv, f_b)),
        outputs=(("force", "N", f_b),),
        constraints=constraints,
        energy=energy,
        description="pin joint as a stiff spring (report 2.3)",
    )
