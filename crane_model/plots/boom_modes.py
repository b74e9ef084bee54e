"""Mode shapes of the free-free boom (``crane-sim boom --plot``): one curve per mode.

A telescoping boom is modelled as overlapping sleeves, each its own chain of
elements (report Appendix A). Drawing every element of every sleeve gives
one curve per sleeve on top of each other. Here each mode is one curve along
the boom: where sleeves overlap, the outer sleeve (the earlier chain) is
drawn, and each further sleeve continues from where the previous ones end.
"""

from __future__ import annotations

import numpy as np

from .common import pyplot


def sleeve_chains(boom) -> list[list[int]]:
    """Element indices grouped into chains (sleeves): a chain breaks where an element does not start at the last one's end node."""
    chains: list[list[int]] = []
    for k, e in enumerate(boom.elements):
        if chains and boom.elements[chains[-1][-1]].j == e.i:
            chains[-1].append(k)
        else:
            chains.append([k])
    return chains


def _element_curve(boom, k: int, shape: np.ndarray, points: int = 9) -> tuple[np.ndarray, np.ndarray]:
    """Hermite-interpolated deflection along element ``k`` for a global shape vector."""
    e = boom.elements[k]
    L = boom.element_length(k)
    d = shape[boom.element_dofs(k)]
    s = np.linspace(0.0, 1.0, points)
    N = np.column_stack([1 - 3 * s**2 + 2 * s**3, L * (s - 2 * s**2 + s**3), 3 * s**2 - 2 * s**3, L * (-(s**2) + s**3)])
    return boom.nodes_m[e.i] + s * L, N @ d


def mode_curve(boom, shape: np.ndarray, points: int = 9) -> tuple[np.ndarray, np.ndarray]:
    """One deflection curve (x m from the carrier pin, w) along the boom for a global shape vector, x non-decreasing."""
    xs: list[np.ndarray] = []
    ws: list[np.ndarray] = []
    reach = -np.inf  # how far along the boom the sleeves drawn so far reach
    for chain in sleeve_chains(boom):
        for k in chain:
            x, w = _element_curve(boom, k, shape, points)
            keep = x > reach + 1e-12
            if not keep.any():
                continue
            if keep[0]:
                xs.append(x)
                ws.append(w)
            else:  # the element crosses the end of the outer sleeves: continue from exactly there
                xs.append(np.r_[reach, x[keep]])
                ws.append(np.r_[np.interp(reach, x, w), w[keep]])
        reach = max(reach, max(float(boom.nodes_m[boom.elements[k].j]) for k in chain))
    return np.concatenate(xs), np.concatenate(ws)


def boom_mode_figure(boom, modal, max_modes: int = 6):
    """Figure of the kept mode shapes, one panel and one curve per mode (bending modes; heave and pitch for a rigid boom).

    Each mode is normalised to a peak |w| of 1 with its frequency in the legend;
    carrier pin, dolly and tip are marked.
    """
    plt = pyplot()
    cols = list(range(2, modal.n_modes)) or [0, 1]
    cols = cols[:max_modes]
    fig, axes = plt.subplots(len(cols), 1, figsize=(8, 1.9 * len(cols) + 0.8), sharex=True, squeeze=False)
    w_dofs = [boom.dof(n, "w") for n in range(boom.n_nodes)]
    for ax, c in zip(axes[:, 0], cols):
        shape = modal.phi[:, c] / np.max(np.abs(modal.phi[w_dofs, c]))
        kind = "bending" if c >= 2 else ("heave" if c == 0 else "pitch")
        x, w = mode_curve(boom, shape)
        ax.plot(x, w, color="C0", lw=1.5, label=f"mode {c + 1} ({kind}): {modal.frequencies_hz[c]:.2f} Hz")
        for node, label, marker in ((boom.carrier_node, "carrier pin", "^"), (boom.dolly_node, "dolly", "s"), (boom.tip_node, "tip (load block)", "o")):
            ax.plot(boom.nodes_m[node], shape[boom.dof(node, "w")], marker, color="C3" if marker != "o" else "k", ls="none", label=label)
        ax.axhline(0.0, color="0.7", lw=0.8)
        ax.set_ylabel("w (normalised)")
        ax.legend(loc="best", fontsize=7)
    axes[-1, 0].set_xlabel("x from carrier pin (m)")
    fig.suptitle(f"Free-free boom modes: {boom.name or 'boom'}")
    fig.tight_layout()
    return fig


__all__ = ["boom_mode_figure", "mode_curve", "sleeve_chains"]
