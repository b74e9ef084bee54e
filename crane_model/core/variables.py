"""Typed, unit-carrying declarations of parameters, states and signals.

Everything inside crane-sim is SI. A :class:`Parameter` carries its unit, its
default, an admissible range and a description; a :class:`State` carries its
unit, a nominal magnitude (used for solver scaling and error norms) and a
description. Components create these through :func:`param` and :func:`state`
so the CasADi symbol and its metadata never drift apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca

from .errors import InputError


@dataclass(frozen=True)
class Parameter:
    """A runtime parameter of a model (stays an input of the generated code).

    Attributes:
        name: local name inside its component (``"k"``); the assembly prefixes
            the component name (``"front.k"``).
        unit: SI unit string understood by pint (``"N/m"``, ``"kg"``, ``"1"``).
        default: default value in ``unit``.
        description: one line saying what it is.
        lower, upper: admissible range; ``lower_open``/``upper_open`` make the
            bound strict.
        derived: True when the value is not set by the user but solved at static
            equilibrium (e.g. an accumulator's gas charge).
        sym: the CasADi symbol standing for it in equations.
    """

    name: str
    unit: str
    default: float
    description: str
    lower: float = -math.inf
    upper: float = math.inf
    lower_open: bool = False
    upper_open: bool = False
    derived: bool = False
    sym: ca.SX = field(default=None, compare=False, repr=False)

    def allowed(self) -> str:
        lo = "(" if self.lower_open else "["
        hi = ")" if self.upper_open else "]"
        return f"a finite number in {lo}{self.lower:g}, {self.upper:g}{hi} {self.unit}"

    def check(self, value: float, field_name: str | None = None) -> float:
        """Return ``value`` as float or raise :class:`InputError` naming the field."""
        name = field_name or self.name
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise InputError(name, value, self.allowed()) from None
        bad = (
            not math.isfinite(v)
            or v < self.lower
            or v > self.upper
            or (self.lower_open and v == self.lower)
            or (self.upper_open and v == self.upper)
        )
        if bad:
            raise InputError(name, value, self.allowed())
        return v


@dataclass(frozen=True)
class State:
    """A state variable of a component.

    Attributes:
        name: local name (``"z"``, ``"v"``).
        unit: SI unit.
        nominal: typical magnitude, for scaling and error norms.
        description: one line.
        kind: ``"position"``, ``"velocity"``, ``"road"`` (integrated road
            elevation under a tire, not a vehicle mode) or ``"other"``.
        sym: the CasADi symbol.
    """

    name: str
    unit: str
    nominal: float
    description: str
    kind: str = "other"
    sym: ca.SX = field(default=None, compare=False, repr=False)


def param(
    name: str,
    unit: str,
    default: float,
    description: str,
    *,
    lower: float = -math.inf,
    upper: float = math.inf,
    positive: bool = False,
    nonnegative: bool = False,
    derived: bool = False,
) -> Parameter:
    """Declare a parameter and create its symbol. ``positive`` means > 0."""
    if positive:
        lower, lower_open = 0.0, True
    elif nonnegative:
        lower, lower_open = 0.0, False
    else:
        lower_open = False
    return Parameter(
        name=name,
        unit=unit,
        default=float(default),
        description=description,
        lower=lower,
        upper=upper,
        lower_open=lower_open,
        derived=derived,
        sym=ca.SX.sym(name),
    )


def state(name: str, unit: str, nominal: float, description: str, kind: str = "other") -> State:
    """Declare a state variable and create its symbol."""
    return State(name=name, unit=unit, nominal=nominal, description=description, kind=kind, sym=ca.SX.sym(name))
