"""``crane-sim modes``: eigenmodes of the linearised whole vehicle (report 7.2.1, Fig. 7.2).

Mode shapes are shown in physical coordinates: the carrier and the dolly as
rigid lines through their connection points (heave and pitch), the boom as
its deflected shape from the modal coordinates (phi eta at every node), all
against the distance behind the front axle. Each shape is the real part of
the eigenvector, rotated so its largest vertical displacement is real and
scaled to 1.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..linear import Mode, linearize, modes
from ..results.files import atomic_savefig, atomic_write_text

SPRUNG_LIMIT_HZ = 5.0


@dataclass(frozen=True)
class ShapeLine:
    """One body's displacement in a mode: x (m behind the front axle), w (normalised)."""

    body: str
    x_m: np.ndarray
    w: np.ndarray


def _point_jacobians(vehicle, lin) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Per rigid body: (name, x of its points behind the front axle, d position / d state)."""
    system = lin.system
    cg_x = vehicle.body_cg_x
    bodies = [c for c in system.components if c.points and c.kind in ("rigid_body", "sprung_mass") and c.name in cg_x]
    if not bodies:
        return []
    rows = [ca.jacobian(pt.position, system.x) for c in bodies for pt in c.points]
    J = np.asarray(ca.Function("point_jac", [system.x, system.p], [ca.vertcat(*rows)])(lin.equilibrium.x, lin.equilibrium.p))
    out, k = [], 0
    for c in bodies:
        n = len(c.points)
        out.append((c.name, np.array([cg_x[c.name] + pt.x_m for pt in c.points]), J[k : k + n]))
        k += n
    return out


def _body_lines(vehicle, lin, vec: np.ndarray, jacobians) -> list[ShapeLine]:
    """Displacements of every body point (and boom node) for state-space eigenvector ``vec``."""
    system = lin.system
    full = np.zeros(system.nx, dtype=complex)
    full[lin.vehicle] = vec
    lines = []
    for body, xs, J in jacobians:
        order = np.argsort(xs)
        lines.append(ShapeLine(body, xs[order], (J @ full)[order]))
    if vehicle.modal is not None:
        fe = vehicle.modal.boom
        lines.append(ShapeLine("boom", vehicle.boom_x0_m + np.asarray(fe.nodes_m), vehicle.boom_node_displacements(full)))
    peak = max((np.max(np.abs(l.w)) for l in lines if l.w.size), default=0.0)
    if peak > 0:
        ref = max((l.w[np.argmax(np.abs(l.w))] for l in lines if l.w.size), key=abs)
        rot = np.conj(ref) / abs(ref)
        lines = [ShapeLine(l.body, l.x_m, np.real(l.w * rot) / peak) for l in lines]
    return lines


def vehicle_modes(vehicle) -> tuple[list[Mode], list[list[ShapeLine]], object]:
    """All modes of the linearised vehicle and the physical shapes of the sprung ones (< 5 Hz)."""
    lin = linearize(vehicle.system, p=vehicle.parameter_vector())
    ms = [m for m in modes(lin) if m.freq_hz > 1e-6]
    jac = _point_jacobians(vehicle, lin)
    shapes = [_body_lines(vehicle, lin, m.shape, jac) if m.freq_hz < SPRUNG_LIMIT_HZ else [] for m in ms]
    return ms, shapes, lin


def frequency_file(ms: list[Mode], shapes: list[list[ShapeLine]]) -> str:
    """Tab-separated frequency file: one row per mode, shape values at every body point."""
    header = ["mode", "freq_hz", "damping_ratio"]
    cols: list[str] = []
    for lines in shapes:
        for l in lines:
            cols += [f"{l.body}@{x:.2f}m" for x in l.x_m if f"{l.body}@{x:.2f}m" not in cols]
    rows = ["\t".join(header + cols)]
    for i, (m, lines) in enumerate(zip(ms, shapes)):
        vals = {f"{l.body}@{x:.2f}m": w for l in lines for x, w in zip(l.x_m, l.w)}
        rows.append("\t".join([str(i + 1), f"{m.freq_hz:.6g}", f"{m.damping_ratio:.6g}"] + [f"{vals[c]:.6g}" if c in vals else "" for c in cols]))
    return "\n".join(rows) + "\n"


def plot_shapes(vehicle, ms: list[Mode], shapes: list[list[ShapeLine]], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sprung = [(m, s) for m, s in zip(ms, shapes) if s]
    n = max(1, len(sprung))
    fig, axes = plt.subplots(n, 1, figsize=(9, 2.3 * n + 0.6), sharex=True, squeeze=False)
    for ax, (m, lines) in zip(axes[:, 0], sprung):
        for l in lines:
            ax.plot(l.x_m, l.w, "o-" if l.body != "boom" else "-", label=l.body, ms=4)
        ax.axhline(0, color="0.7", lw=0.8)
        ax.set_ylabel("w (norm.)")
        ax.set_title(f"{m.freq_hz:.2f} Hz, damping ratio {m.damping_ratio:.3f}", fontsize=10)
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("distance behind the front axle (m)")
    fig.suptitle(f"{vehicle.name}: sprung-mass modes below {SPRUNG_LIMIT_HZ:g} Hz")
    fig.tight_layout()
    atomic_savefig(fig, path)
    plt.close(fig)


def command(args: argparse.Namespace) -> int:
    from .simulate import load_vehicle

    _, vehicle = load_vehicle(args.target, args.joints)
    ms, shapes, _ = vehicle_modes(vehicle)
    if args.freq_file:
        atomic_write_text(args.freq_file, frequency_file(ms, shapes))
    if args.plot:
        plot_shapes(vehicle, ms, shapes, args.plot)
    if args.json:
        out = {
            "name": vehicle.name,
            "modes": [{"freq_hz": m.freq_hz, "damping_ratio": m.damping_ratio, "sprung": bool(s)} for m, s in zip(ms, shapes)],
            "sprung_shapes": [
                {"freq_hz": m.freq_hz, "lines": [{"body": l.body, "x_m": l.x_m.tolist(), "w": l.w.tolist()} for l in s]}
                for m, s in zip(ms, shapes) if s
            ],
        }
        print(json.dumps(out, indent=2))
        return 0
    print(f"{vehicle.name}: {len(ms)} modes of the linearised vehicle ({vehicle.system.nx} states)")
    for m, s in zip(ms, shapes):
        tag = "  sprung" if s else ""
        print(f"  {m.freq_hz:9.3f} Hz   damping ratio {m.damping_ratio:7.4f}{tag}")
    return 0
