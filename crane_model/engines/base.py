"""The solver seam: what an integration engine takes and gives back.

An engine integrates a compiled system from a state x0 over an evenly spaced
time grid, with the road given as a :class:`~crane_model.simulate.RoadTable`
(every tire's own knots), and returns the states and outputs on the grid with
its statistics. :mod:`crane_model.simulate` and :mod:`crane_model.run` call
engines only through this interface, so a second engine plugs in as one module
registered in :mod:`crane_model.engines` without touching them or the CLI.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

import numpy as np

if TYPE_CHECKING:
    from codegen.model import CompiledModel

    from ..simulate import RoadTable


@dataclass(frozen=True)
class Integration:
    """States and outputs of one integration on a time grid.

    Attributes:
        x: states, shape (nx, len(t)).
        y: outputs, shape (ny, len(t)); y at t_k uses the road velocity just after t_k.
        stats: solver statistics: "solver" (a description), "intervals", and counters
            such as "nsteps", "nfevals", "nlinsetups", "netfails", "nniters".
        wall_s: wall seconds spent integrating (without the outputs).
        engine: the engine's registered name.
    """

    x: np.ndarray
    y: np.ndarray
    stats: dict = field(default_factory=dict)
    wall_s: float = 0.0
    engine: str = ""


class Engine(Protocol):
    """An integration engine (see the module docstring)."""

    #: Registered name ("casadi", ...), as given to ``simulate(..., engine=NAME)``.
    name: str

    def integrate(
        self,
        model: CompiledModel,
        t: np.ndarray,
        x0: np.ndarray,
        p: np.ndarray,
        road: RoadTable,
        *,
        rtol: float,
        atol: float,
        max_step: float | None,
        formulation: str,
        progress: Callable[[float], None] | None,
    ) -> Integration:
        """Integrate from ``x0`` at ``t[0]`` over grid ``t`` (s) with parameters ``p`` on ``road``.

        ``formulation`` is "dae" (exact joints as algebraic unknowns, when the system has them)
        or "ode"; ``max_step`` (s) bounds the step (None: the engine's choice);
        ``progress(fraction)`` is called as the run advances.
        """
        ...

    def describe(self, model: CompiledModel, stats: dict) -> dict:
        """What ran, for a run summary's "engine" entry (kernels, integrator, solver, joints, ...); ``stats`` from an Integration."""
        ...
