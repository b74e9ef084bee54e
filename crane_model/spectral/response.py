"""Frequency responses of selected outputs to the road under the front axle, with the exact axle delays.

With the linearisation of :mod:`crane_model.linear` (road states eliminated
analytically) and the eigen-decomposition ``A_vv = V diag(lam) V^-1``, the
response of output rows ``(C_out, D_out)`` to the road velocity under the
front axle is, at s = j 2 pi f,

    E_j(s) = exp(-s tau_j)                  (tire j's road, tau_j = x_j / V)
    r(s)   = R E(s) / s                     (road elevations under the tires)
    X(s)   = diag(1 / (s - lam)) V^-1 (B_v E + A_vr r)    (modal vehicle states)
    H(s)   = C_out,v V X + C_out,r r + D_out E

so all frequencies are a few matrix products (no solve per frequency). The
eigenbasis is checked against a direct solve at a few frequencies: a
defective or ill-conditioned basis is an error, not a silent inaccuracy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import SolverError
from ..linear import LinearModel

#: Largest mismatch of the eigenbasis response against a direct solve, relative to the output's peak response
#: (the variance is then good to ~2e-4; near f = 0 both suffer from the cancelling 1/s road terms).
EIGEN_CHECK_RTOL = 1e-4


@dataclass(frozen=True)
class ModalForm:
    """Eigen-decomposition of the vehicle block and the road maps of a :class:`LinearModel`.

    Attributes:
        lam: eigenvalues of A_vv (1/s).
        V, Vinv: eigenvectors and their inverse.
        VB: V^-1 B_v, road velocity -> modal states.
        VAR: V^-1 A_vr R, road elevation (per tire) -> modal states.
        R: road state -> tire input map (rows are unit vectors).
        taus: tire delays x_j / speed (s).
    """

    lin: LinearModel
    lam: np.ndarray
    V: np.ndarray
    Vinv: np.ndarray
    VB: np.ndarray
    VAR: np.ndarray
    R: np.ndarray
    taus: np.ndarray


def modal_form(lin: LinearModel, speed: float) -> ModalForm:
    """Eigen-decomposition of ``lin``'s vehicle block, tire delays for ``speed`` m/s."""
    v, r = lin.vehicle, lin.road
    A_vv = lin.A[np.ix_(v, v)]
    lam, V = np.linalg.eig(A_vv)
    try:
        Vinv = np.linalg.inv(V)
    except np.linalg.LinAlgError:
        raise SolverError(f"{lin.system.name}: the linearised vehicle has a defective eigenbasis") from None
    R = lin.B[r]
    taus = np.asarray(lin.system.tire_x, dtype=float) / float(speed)
    return ModalForm(lin, lam, V, Vinv, Vinv @ lin.B[v], Vinv @ (lin.A[np.ix_(v, r)] @ R), R, taus)


@dataclass(frozen=True)
class Responses:
    """Road responses at every frequency: modal states X (N, nv), road E (N, nu), elevations r (N, nu), H (N, n_out)."""

    freq_hz: np.ndarray
    d: np.ndarray  # 1 / (s - lam), (N, nv)
    E: np.ndarray
    r: np.ndarray
    X: np.ndarray
    H: np.ndarray


def output_rows(m: ModalForm, C_out: np.ndarray, D_out: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C_out,v V, C_out,r R, D_out) of output rows over the full state."""
    lin = m.lin
    return C_out[:, lin.vehicle] @ m.V, C_out[:, lin.road] @ m.R, D_out


def responses(m: ModalForm, C_out: np.ndarray, D_out: np.ndarray, freq_hz: np.ndarray, *, check: bool = True) -> Responses:
    """Responses of the output rows ``C_out`` (n_out, nx), ``D_out`` (n_out, nu) to the front-axle road velocity."""
    f = np.asarray(freq_hz, dtype=float)
    s = 2j * np.pi * f
    E = np.exp(-np.outer(s, m.taus))
    r = E / s[:, None]
    d = 1.0 / (s[:, None] - m.lam[None, :])
    X = d * (E @ m.VB.T + r @ m.VAR.T)
    CV, CR, D = output_rows(m, C_out, D_out)
    H = X @ CV.T + r @ CR.T + E @ D.T
    if check:
        _check_eigenbasis(m, C_out, D_out, f, H)
    return Responses(f, d, E, r, X, H)


def _check_eigenbasis(m: ModalForm, C_out: np.ndarray, D_out: np.ndarray, f: np.ndarray, H: np.ndarray) -> None:
    """Compare H at a few frequencies with a direct solve of (sI - A_vv) x = B_v E + A_vr r."""
    lin = m.lin
    v, rr = lin.vehicle, lin.road
    A_vv, A_vr, B_v = lin.A[np.ix_(v, v)], lin.A[np.ix_(v, rr)], lin.B[v]
    scale = np.max(np.abs(H), axis=0) + 1e-300
    for k in np.unique(np.linspace(0, f.size - 1, 7).round().astype(int)):
        s = 2j * np.pi * f[k]
        E = np.exp(-s * m.taus)
        r = m.R @ E / s
        x = np.linalg.solve(s * np.eye(v.size) - A_vv, B_v @ E + A_vr @ r)
        h = C_out[:, v] @ x + C_out[:, rr] @ r + D_out @ E
        err = float(np.max(np.abs(h - H[k]) / scale))
        if not err <= EIGEN_CHECK_RTOL:
            raise SolverError(
                f"{lin.system.name}: the eigenbasis response differs from a direct solve by {err:.2g} "
                f"(relative) at {f[k]:.4g} Hz: ill-conditioned eigenvectors"
            )
