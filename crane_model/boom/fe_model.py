"""Finite-element model of a boom: nodes, tapered elements, pins, lumped masses.

Coordinates: ``x`` (m) runs along the boom from the carrier pin (``x = 0`` in
the presets) towards the tip; every node has a vertical displacement ``w``
(m, up) and a rotation ``theta = dw/dx`` (rad).

Pins (telescoping rollers, report 2.2.2 and 2.4.2) are handled by DOF sharing:
the nodes of a pin share one ``w`` DOF and keep their own ``theta`` DOFs, so a
pin transmits shear but no moment. The load block is a point mass on the tip
node's ``w`` (no rotary inertia, report 2.2). One- and two-axle dollies rigidly
fixed to the boom add a point mass and a pitch inertia at their node
(report 2.3) via :meth:`BoomFE.with_lumped_mass`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Literal

import numpy as np

from crane_model.core.errors import InputError

from .defaults import GRAVITY_M_S2
from .element import element_gravity, element_mass, element_stiffness

Dof = Literal["w", "theta"]

_PIN_X_TOL_M = 1e-9


def zero_energy_count(K: np.ndarray, rtol: float = 1e-12) -> int:
    """Number of zero-energy (rigid or mechanism) modes of a stiffness matrix.

    The matrix is scaled symmetrically by its diagonal first, which makes the test
    independent of units and of the translation/rotation DOF mix.
    """
    diag = np.diag(K)
    d = 1.0 / np.sqrt(np.where(diag > 0.0, diag, 1.0))  # a zero row of a PSD matrix stays zero
    eig = np.linalg.eigvalsh(K * d[:, None] * d[None, :])
    return int(np.sum(eig < rtol * eig[-1]))


def _finite_positive(name: str, value: float, unit: str) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0.0):
        raise InputError(name, value, f"a finite number > 0 {unit}")


def _finite_nonnegative(name: str, value: float, unit: str) -> None:
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0.0):
        raise InputError(name, value, f"a finite number >= 0 {unit}")


@dataclass(frozen=True)
class BeamElement:
    """One tapered beam element between nodes ``i`` and ``j`` (0-based, ``x_j > x_i``).

    Attributes:
        i, j: node indices.
        A1: area at node ``i``, m^2; ``A2``: change of area from ``i`` to ``j``, m^2.
        I1: second moment at node ``i``, m^4; ``I2``: change from ``i`` to ``j``, m^4.
        E: Young's modulus, Pa. rho: density, kg/m^3.
    """

    i: int
    j: int
    A1: float
    A2: float
    I1: float
    I2: float
    E: float
    rho: float

    def validate(self, where: str) -> None:
        """Raise :class:`InputError` naming ``where`` for non-physical properties."""
        _finite_positive(f"{where}.A1", self.A1, "m^2")
        if not (math.isfinite(self.A2) and self.A1 + self.A2 > 0.0):
            raise InputError(f"{where}.A2", self.A2, f"a change keeping A1 + A2 > 0 m^2 (A1 = {self.A1:g})")
        _finite_positive(f"{where}.I1", self.I1, "m^4")
        if not (math.isfinite(self.I2) and self.I1 + self.I2 > 0.0):
            raise InputError(f"{where}.I2", self.I2, f"a change keeping I1 + I2 > 0 m^4 (I1 = {self.I1:g})")
        _finite_positive(f"{where}.E", self.E, "Pa")
        _finite_positive(f"{where}.rho", self.rho, "kg/m^3")


@dataclass(frozen=True)
class LumpedMass:
    """A point mass (kg) and pitch inertia (kg m^2) attached rigidly to ``node``."""

    node: int
    mass_kg: float
    inertia_kgm2: float = 0.0


@dataclass(frozen=True)
class BoomFE:
    """Finite-element boom: geometry, sections, connections; assembles M, K, F_g.

    Attributes:
        nodes_m: x position of every node, m (nodes of different telescoping
            sleeves may share an x).
        elements: the beam elements.
        tip_mass_kg: load block mass lumped on the tip node's ``w``, kg.
        tip_node, carrier_node, dolly_node: node indices (0-based).
        pins: node pairs sharing ``w`` only (independent rotations).
        lumped: extra lumped masses/inertias (rigidly fixed 1-/2-axle dollies).
        g: gravitational acceleration used for :attr:`F_g`, m/s^2.
        name: free text label.
    """

    nodes_m: tuple[float, ...]
    elements: tuple[BeamElement, ...]
    tip_mass_kg: float
    tip_node: int
    carrier_node: int
    dolly_node: int
    pins: tuple[tuple[int, int], ...] = ()
    lumped: tuple[LumpedMass, ...] = ()
    g: float = GRAVITY_M_S2
    name: str = ""
    _dof_w: tuple[int, ...] = field(init=False, repr=False, compare=False)
    _dof_theta: tuple[int, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes_m", tuple(float(x) for x in self.nodes_m))
        object.__setattr__(self, "elements", tuple(self.elements))
        object.__setattr__(self, "pins", tuple((int(a), int(b)) for a, b in self.pins))
        object.__setattr__(self, "lumped", tuple(self.lumped))
        self._validate()
        self._number_dofs()

    # ------------------------------------------------------------------ checks
    def _node(self, name: str, node: object) -> int:
        n = len(self.nodes_m)
        if not (isinstance(node, (int, np.integer)) and 0 <= int(node) < n):
            raise InputError(name, node, f"a node index in [0, {n - 1}]")
        return int(node)

    def _validate(self) -> None:
        n = len(self.nodes_m)
        if n < 2:
            raise InputError("nodes_m", self.nodes_m, "at least 2 node positions")
        for k, x in enumerate(self.nodes_m):
            if not math.isfinite(x):
                raise InputError(f"nodes_m[{k}]", x, "a finite position in m")
        if not self.elements:
            raise InputError("elements", self.elements, "at least one element (zero sections given)")
        used = set()
        for k, e in enumerate(self.elements):
            where = f"elements[{k}]"
            self._node(f"{where}.i", e.i)
            self._node(f"{where}.j", e.j)
            if not self.nodes_m[e.j] > self.nodes_m[e.i]:
                raise InputError(
                    f"{where}.j", e.j,
                    f"a node right of node {e.i} (x = {self.nodes_m[e.i]:g} m); got x = {self.nodes_m[e.j]:g} m",
                )
            e.validate(where)
            used.update((e.i, e.j))
        unused = sorted(set(range(n)) - used)
        if unused:
            raise InputError("nodes_m", unused, "every node on at least one element (these nodes are on none)")
        _finite_nonnegative("tip_mass_kg", self.tip_mass_kg, "kg")
        tip = self._node("tip_node", self.tip_node)
        car = self._node("carrier_node", self.carrier_node)
        dol = self._node("dolly_node", self.dolly_node)
        x = self.nodes_m
        if dol == car or x[dol] == x[car]:
            raise InputError("dolly_node", dol, "a node away from the carrier pin")
        if x[dol] > x[tip] or x[car] > x[tip]:
            raise InputError(
                "dolly_node", dol,
                f"a support node not beyond the tip (tip at x = {x[tip]:g} m, dolly at {x[dol]:g} m)",
            )
        for k, (a, b) in enumerate(self.pins):
            self._node(f"pins[{k}][0]", a)
            self._node(f"pins[{k}][1]", b)
            if a == b:
                raise InputError(f"pins[{k}]", (a, b), "two different nodes")
            if abs(x[a] - x[b]) > _PIN_X_TOL_M:
                raise InputError(f"pins[{k}]", (a, b), f"two nodes at the same x (got {x[a]:g} m and {x[b]:g} m)")
        for k, lm in enumerate(self.lumped):
            self._node(f"lumped[{k}].node", lm.node)
            _finite_nonnegative(f"lumped[{k}].mass_kg", lm.mass_kg, "kg")
            _finite_nonnegative(f"lumped[{k}].inertia_kgm2", lm.inertia_kgm2, "kg m^2")
        _finite_positive("g", self.g, "m/s^2")

    def _number_dofs(self) -> None:
        n = len(self.nodes_m)
        parent = list(range(n))

        def root(a: int) -> int:
            while parent[a] != a:
                parent[a] = parent[parent[a]]
                a = parent[a]
            return a

        for a, b in self.pins:
            ra, rb = root(a), root(b)
            if ra != rb:
                parent[max(ra, rb)] = min(ra, rb)
        w_of_root: dict[int, int] = {}
        dof_w, dof_theta = [], []
        count = 0
        for node in range(n):
            r = root(node)
            if r not in w_of_root:
                w_of_root[r] = count
                count += 1
            dof_w.append(w_of_root[r])
            dof_theta.append(count)
            count += 1
        object.__setattr__(self, "_dof_w", tuple(dof_w))
        object.__setattr__(self, "_dof_theta", tuple(dof_theta))

    # -------------------------------------------------------------- DOF mapping
    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return len(self.nodes_m)

    @property
    def n_dof(self) -> int:
        """Number of global DOFs (pinned nodes share one ``w``)."""
        return self._dof_theta[-1] + 1

    def dof(self, node: int, kind: Dof) -> int:
        """Global DOF index of ``kind`` (``"w"`` or ``"theta"``) at ``node``."""
        node = self._node("node", node)
        if kind == "w":
            return self._dof_w[node]
        if kind == "theta":
            return self._dof_theta[node]
        raise InputError("kind", kind, "'w' or 'theta'")

    def element_dofs(self, k: int) -> np.ndarray:
        """Global DOF indices ``[w_i, theta_i, w_j, theta_j]`` of element ``k``."""
        e = self.elements[k]
        return np.array([self._dof_w[e.i], self._dof_theta[e.i], self._dof_w[e.j], self._dof_theta[e.j]])

    def element_length(self, k: int) -> float:
        """Length of element ``k``, m."""
        e = self.elements[k]
        return self.nodes_m[e.j] - self.nodes_m[e.i]

    # ----------------------------------------------------------------- assembly
    def _assemble(self, element_matrix) -> np.ndarray:
        """Global matrix (n_dof x n_dof): the sum of ``element_matrix(length m, element)`` over the elements at their dofs."""
        G = np.zeros((self.n_dof, self.n_dof))
        for k, e in enumerate(self.elements):
            d = self.element_dofs(k)
            G[np.ix_(d, d)] += element_matrix(self.element_length(k), e)
        return G

    @cached_property
    def M(self) -> np.ndarray:
        """Global consistent mass matrix incl. tip and lumped masses (n_dof x n_dof)."""
        M = self._assemble(lambda length, e: element_mass(length, e.A1, e.A2, e.rho))
        M[self._dof_w[self.tip_node], self._dof_w[self.tip_node]] += self.tip_mass_kg
        for lm in self.lumped:
            M[self._dof_w[lm.node], self._dof_w[lm.node]] += lm.mass_kg
            M[self._dof_theta[lm.node], self._dof_theta[lm.node]] += lm.inertia_kgm2
        M.flags.writeable = False
        return M

    @cached_property
    def K(self) -> np.ndarray:
        """Global bending stiffness matrix (n_dof x n_dof), free-free (singular)."""
        K = self._assemble(lambda length, e: element_stiffness(length, e.I1, e.I2, e.E))
        K.flags.writeable = False
        return K

    @cached_property
    def F_g(self) -> np.ndarray:
        """Global gravity load vector (n_dof,), N and N m, positive up: weights are negative."""
        F = np.zeros(self.n_dof)
        for k, e in enumerate(self.elements):
            F[self.element_dofs(k)] += element_gravity(self.element_length(k), e.A1, e.A2, e.rho, self.g)
        F[self._dof_w[self.tip_node]] -= self.tip_mass_kg * self.g
        for lm in self.lumped:
            F[self._dof_w[lm.node]] -= lm.mass_kg * self.g
        F.flags.writeable = False
        return F

    # ------------------------------------------------------------ mass figures
    @property
    def mass_kg(self) -> float:
        """Structural boom mass, integral of rho A dx (no load block, no lumped masses), kg."""
        return float(sum(e.rho * self.element_length(k) * (e.A1 + 0.5 * e.A2) for k, e in enumerate(self.elements)))

    @property
    def total_mass_kg(self) -> float:
        """Boom + load block + lumped masses, kg."""
        return self.mass_kg + self.tip_mass_kg + sum(lm.mass_kg for lm in self.lumped)

    @property
    def connection_nodes(self) -> dict[str, int]:
        """``{"carrier": node, "dolly": node}``: where the carrier pin and the dolly connect (0-based node indices)."""
        return {"carrier": self.carrier_node, "dolly": self.dolly_node}

    @property
    def length_m(self) -> float:
        """Extent of the boom, max x - min x, m."""
        return max(self.nodes_m) - min(self.nodes_m)

    # ------------------------------------------------------------- variations
    def with_lumped_mass(self, node: int, mass_kg: float, inertia_kgm2: float = 0.0) -> BoomFE:
        """New model with a rigidly attached mass (kg) and pitch inertia (kg m^2) at ``node``.

        Used for one- and two-axle dollies (report 2.3): their mass and inertia lump
        into the dolly connection node and the dolly suspension acts on that node.
        """
        return dataclasses.replace(self, lumped=self.lumped + (LumpedMass(int(node), mass_kg, inertia_kgm2),))

    def with_tip_mass(self, tip_mass_kg: float) -> BoomFE:
        """New model with a different load block mass, kg."""
        return dataclasses.replace(self, tip_mass_kg=tip_mass_kg)

    def with_stiffness_scale(self, factor: float) -> BoomFE:
        """New model with every element's E multiplied by ``factor`` (> 0).

        Equivalent to the report's scaling of the section inertias (7.2.2.1, 7.3.2.1):
        the bending stiffness ``E I`` is what enters ``K``.
        """
        _finite_positive("stiffness_scale", factor, "(dimensionless)")
        elements = tuple(dataclasses.replace(e, E=e.E * factor) for e in self.elements)
        return dataclasses.replace(self, elements=elements)
