"""Modal reduction of the boom (report 2.4.3) and its natural frequencies.

Free-free modes: the generalised eigenproblem ``K phi = omega^2 M phi`` of the
unsupported boom has two zero frequencies (heave and pitch). They are replaced by
the exact rigid-body shapes (``w = 1``; ``w = x - x0``, ``theta = 1``),
orthonormalised with respect to ``M``, so the rigid modes carry no numerical
noise. Bending modes up to a cut-off frequency follow. All modes are
mass-normalised (``phi.T M phi = I``), so the modal equations are::

    eta'' + 2 zeta omega eta' + omega^2 eta = phi.T (F_g + F_connections)

A vertical force ``F`` (N, up) at node ``n`` enters as ``node_rows(n) * F`` and
the node's displacement is ``node_rows(n) @ eta`` (m).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.linalg

from crane_model.core.errors import InputError, ModelError

from .defaults import BENDING_DAMPING_RATIO, MODAL_CUTOFF_HZ
from .fe_model import BoomFE, zero_energy_count
from .statics import support_dofs

_TWO_PI = 2.0 * np.pi


def rigid_body_modes(boom: BoomFE) -> np.ndarray:
    """Heave and pitch shapes (n_dof x 2), M-orthonormal (pitch about the mass centre)."""
    R = np.zeros((boom.n_dof, 2))
    for node, x in enumerate(boom.nodes_m):
        R[boom.dof(node, "w"), 0] = 1.0
        R[boom.dof(node, "w"), 1] = x
        R[boom.dof(node, "theta"), 1] = 1.0
    M = boom.M
    heave = R[:, 0] / np.sqrt(R[:, 0] @ M @ R[:, 0])
    pitch = R[:, 1] - (heave @ M @ R[:, 1]) * heave
    pitch /= np.sqrt(pitch @ M @ pitch)
    return np.column_stack([heave, pitch])


@lru_cache(maxsize=16)
def _bending(boom: BoomFE) -> tuple[np.ndarray, np.ndarray]:
    """Free-free bending eigenpairs (omega rad/s ascending, M-normalised shapes), read-only, cached."""
    n_zero = zero_energy_count(boom.K)
    if n_zero != 2:
        raise ModelError(
            f"the free boom has {n_zero} zero-frequency modes, expected 2 (heave, pitch): "
            "an unconnected part or a pin chain that forms a mechanism"
        )
    lam, vec = scipy.linalg.eigh(boom.K, boom.M)
    omega, shapes = np.sqrt(lam[2:]), vec[:, 2:]
    omega.flags.writeable = False
    shapes.flags.writeable = False
    return omega, shapes


def free_frequencies_hz(boom: BoomFE, n: int | None = None) -> np.ndarray:
    """Free-free bending natural frequencies (Hz, ascending), the first ``n`` (all if None)."""
    omega, _ = _bending(boom)
    return omega[:n] / _TWO_PI


@lru_cache(maxsize=16)
def _supported_omega(boom: BoomFE) -> np.ndarray:
    fixed = sorted({boom.dof(node, kind) for node, kind in support_dofs(boom)})
    free = np.setdiff1d(np.arange(boom.n_dof), fixed)
    Kff = boom.K[np.ix_(free, free)]
    if zero_energy_count(Kff) > 0:
        raise ModelError("the supported boom is a mechanism (zero supported frequency)")
    omega = np.sqrt(scipy.linalg.eigh(Kff, boom.M[np.ix_(free, free)], eigvals_only=True))
    omega.flags.writeable = False
    return omega


def supported_frequencies_hz(boom: BoomFE, n: int | None = None) -> np.ndarray:
    """Bending frequencies (Hz) with ``w = 0`` at the carrier node and the dolly node.

    Rotations stay free (pin and roller support); the load block and any lumped
    masses are included. Returns the first ``n`` (all if None).
    """
    return _supported_omega(boom)[:n] / _TWO_PI


@dataclass(frozen=True, eq=False)
class ModalBoom:
    """Mass-normalised modal model of a boom.

    Attributes:
        boom: the finite-element model it was reduced from.
        omega: natural frequency per kept mode, rad/s (0 for the two rigid modes).
        zeta: modal damping ratio per kept mode (0 for the rigid modes).
        phi: mode shapes (n_dof x n_modes), ``phi.T @ M @ phi = I``.
        modal_gravity: ``phi.T @ F_g`` (n_modes,), N (modal force of gravity).
        cutoff_hz: cut-off used, Hz (None for the rigid boom).
        rigid: True if only the rigid-body modes are kept.
    """

    boom: BoomFE
    omega: np.ndarray
    zeta: np.ndarray
    phi: np.ndarray
    modal_gravity: np.ndarray
    cutoff_hz: float | None
    rigid: bool

    @property
    def n_modes(self) -> int:
        """Number of kept modes (2 rigid + bending)."""
        return self.phi.shape[1]

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Natural frequency per kept mode, Hz (0, 0, then bending)."""
        return self.omega / _TWO_PI

    @property
    def bending_hz(self) -> np.ndarray:
        """Kept free-free bending frequencies, Hz."""
        return self.frequencies_hz[2:]

    def node_rows(self, node: int) -> np.ndarray:
        """Row of ``phi`` for the vertical displacement of ``node`` (n_modes,).

        Displacement at the node = ``row @ eta`` (m); a vertical force ``F`` (N, up)
        at the node adds ``row * F`` to the modal forces.
        """
        return self.phi[self.boom.dof(node, "w"), :].copy()

    def supported_hz(self, n: int | None = None) -> np.ndarray:
        """Supported bending frequencies (Hz) that the *reduced* model reproduces.

        Rayleigh-Ritz in the kept modes with ``w = 0`` at the carrier and dolly nodes:
        it shows how well the free-free basis below the cut-off represents the boom
        on its supports (compare :func:`supported_frequencies_hz` of the full model).
        Empty if the kept modes cannot bend (rigid boom, or no mode below the cut-off).
        """
        C = np.vstack([self.node_rows(self.boom.carrier_node), self.node_rows(self.boom.dolly_node)])
        basis = scipy.linalg.null_space(C)
        if basis.shape[1] == 0:
            return np.zeros(0)
        lam = scipy.linalg.eigh(basis.T @ np.diag(self.omega**2) @ basis, basis.T @ basis, eigvals_only=True)
        return np.sqrt(np.clip(lam[:n], 0.0, None)) / _TWO_PI

    def node_rotation_rows(self, node: int) -> np.ndarray:
        """Row of ``phi`` for the rotation of ``node`` (n_modes,), rad per modal unit."""
        return self.phi[self.boom.dof(node, "theta"), :].copy()


def modal_reduce(
    boom: BoomFE,
    cutoff_hz: float = MODAL_CUTOFF_HZ,
    zeta: float = BENDING_DAMPING_RATIO,
    rigid: bool = False,
    cover_supported: bool = True,
    coverage_tol: float = 0.01,
) -> ModalBoom:
    """Reduce the free-free boom to its rigid modes and bending modes below ``cutoff_hz``.

    On the vehicle the boom bends on its supports (carrier pin, dolly), far
    below its free-free frequencies: the lattice boom's first free-free bending
    mode is 28 Hz while it bends at 6.5 Hz on its supports. A free-free basis
    cut at 25 Hz would then hold no bending at all. With ``cover_supported``
    (default) further free-free modes are kept, in order, until every
    *supported* bending frequency below ``cutoff_hz`` is reproduced by the
    reduced model within ``coverage_tol`` (Rayleigh-Ritz, so from above).

    Args:
        boom: the finite-element model.
        cutoff_hz: keep bending modes with frequency <= this, Hz (>= 0).
        zeta: damping ratio given to every bending mode (rigid modes undamped), in [0, 1).
        rigid: keep only the two rigid-body modes (report's rigid-boom option).
        cover_supported: add free-free modes until the supported spectrum below
            the cut-off is reproduced (see above); False keeps exactly the
            free-free modes below the cut-off.
        coverage_tol: relative tolerance of that coverage.

    Returns:
        The :class:`ModalBoom`.
    """
    if not (isinstance(cutoff_hz, (int, float)) and np.isfinite(cutoff_hz) and cutoff_hz >= 0.0):
        raise InputError("cutoff_hz", cutoff_hz, "a finite frequency >= 0 Hz")
    if not (isinstance(zeta, (int, float)) and 0.0 <= zeta < 1.0):
        raise InputError("zeta", zeta, "a damping ratio in [0, 1)")
    rig = rigid_body_modes(boom)
    if rigid:
        omega_b = np.zeros(0)
        phi_b = np.zeros((boom.n_dof, 0))
    else:
        omega_all, phi_all = _bending(boom)
        n_keep = int(np.count_nonzero(omega_all <= _TWO_PI * cutoff_hz))
        if cover_supported:
            n_keep = _modes_covering_supported(boom, omega_all, phi_all, n_keep, cutoff_hz, coverage_tol)
        omega_b, phi_b = omega_all[:n_keep], phi_all[:, :n_keep].copy()
        # deterministic sign: largest |w| entry positive
        for k in range(phi_b.shape[1]):
            col = phi_b[:, k]
            if col[np.argmax(np.abs(col))] < 0.0:
                phi_b[:, k] = -col
    phi = np.column_stack([rig, phi_b])
    omega = np.concatenate([[0.0, 0.0], omega_b])
    zetas = np.concatenate([[0.0, 0.0], np.full(omega_b.size, float(zeta))])
    for arr in (phi, omega, zetas):
        arr.flags.writeable = False
    mg = phi.T @ boom.F_g
    mg.flags.writeable = False
    return ModalBoom(
        boom=boom,
        omega=omega,
        zeta=zetas,
        phi=phi,
        modal_gravity=mg,
        cutoff_hz=None if rigid else float(cutoff_hz),
        rigid=rigid,
    )


def _modes_covering_supported(
    boom: BoomFE, omega_all: np.ndarray, phi_all: np.ndarray, n_keep: int, cutoff_hz: float, tol: float
) -> int:
    """Smallest n >= n_keep free-free bending modes reproducing the supported frequencies below the cut-off."""
    target = supported_frequencies_hz(boom)
    target = target[target <= cutoff_hz]
    if target.size == 0:
        return n_keep
    rig = rigid_body_modes(boom)
    rows = [boom.dof(boom.carrier_node, "w"), boom.dof(boom.dolly_node, "w")]
    for n in range(n_keep, omega_all.size + 1):
        phi = np.column_stack([rig, phi_all[:, :n]])
        basis = scipy.linalg.null_space(phi[rows, :])
        if basis.shape[1] >= target.size:
            w2 = np.diag(np.concatenate([[0.0, 0.0], omega_all[:n] ** 2]))
            lam = scipy.linalg.eigh(basis.T @ w2 @ basis, basis.T @ basis, eigvals_only=True)
            got = np.sqrt(np.clip(lam[: target.size], 0.0, None)) / _TWO_PI
            if np.all(got <= target * (1.0 + tol)):
                return n
    return omega_all.size
