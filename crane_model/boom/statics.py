"""Static solutions of the boom: support forces under gravity (report 2.4.4).

The report (Eq. 2.22-2.25) pins the free-free finite-element model at the
carrier node and the dolly node (``w = 0`` there), solves ``K d = F_g + R`` for
the free DOFs and reads the reactions ``R`` at the two supports. Here the same
is done by partitioning ``K`` into free and fixed DOFs instead of the report's
column swap (the result is identical; the problem is statically determinate,
so it equals rigid-body statics of the boom).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from crane_model.core.errors import ModelError

from .element import element_stiffness
from .fe_model import BoomFE, Dof, zero_energy_count


def solve_static(
    boom: BoomFE,
    fixed: Iterable[tuple[int, Dof]],
    load: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Solve ``K d = F + R`` with ``d = 0`` on the ``fixed`` DOFs.

    Args:
        boom: the finite-element model.
        fixed: ``(node, "w"|"theta")`` pairs held at zero.
        load: generalised nodal loads (n_dof,), N and N m, positive up; default
            the gravity vector :attr:`BoomFE.F_g`.

    Returns:
        ``(d, R)``: displacements (m, rad) and reactions (N, N m) on the boom, both
        (n_dof,); ``R`` is zero except on the fixed DOFs.

    Raises:
        ModelError: if the supports leave a mechanism (singular free stiffness).
    """
    F = np.asarray(boom.F_g if load is None else load, dtype=float)
    fixed_dofs = sorted({boom.dof(n, k) for n, k in fixed})
    free = np.setdiff1d(np.arange(boom.n_dof), fixed_dofs)
    K = boom.K
    Kff = K[np.ix_(free, free)]
    if zero_energy_count(Kff) > 0:
        raise ModelError("the supports leave the boom a mechanism (free stiffness matrix is singular)")
    d = np.zeros(boom.n_dof)
    d[free] = np.linalg.solve(Kff, F[free])
    R = K @ d - F
    R[free] = 0.0
    return d, R


def element_end_forces(boom: BoomFE, d: np.ndarray, k: int) -> np.ndarray:
    """Forces the rest of the structure exerts on element ``k`` through its nodes.

    ``K_e d_e`` for a displacement solution ``d`` of a load case without distributed
    load on the element: ``[V_i (N, up), M_i (N m), V_j (N, up), M_j (N m)]``; the
    bending moment in the beam at node ``i`` is ``-M_i`` and at node ``j`` is ``M_j``
    (sagging positive).
    """
    e = boom.elements[k]
    Ke = element_stiffness(boom.element_length(k), e.I1, e.I2, e.E)
    return Ke @ np.asarray(d)[boom.element_dofs(k)]


def support_dofs(boom: BoomFE) -> Sequence[tuple[int, Dof]]:
    """The report's support condition: ``w = 0`` at the carrier node and the dolly node."""
    return ((boom.carrier_node, "w"), (boom.dolly_node, "w"))


def support_forces(boom: BoomFE) -> dict[str, float]:
    """Static support forces under gravity (report Eq. 2.22-2.25).

    The boom (with load block and lumped masses) is pinned at the carrier node and
    supported at the dolly node.

    Returns:
        ``{"carrier_pin": F, "dolly": F}``: the upward force (N) each support exerts
        on the boom; negative where the support holds the boom down (e.g. the
        lattice crane's carrier pin with a heavy load block on the cantilever).
        The forces on the carrier and dolly are the negatives (report Eq. 2.25).
    """
    _, R = solve_static(boom, support_dofs(boom))
    return {
        "carrier_pin": float(R[boom.dof(boom.carrier_node, "w")]),
        "dolly": float(R[boom.dof(boom.dolly_node, "w")]),
    }
