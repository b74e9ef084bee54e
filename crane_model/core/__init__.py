"""Framework: variables with units, components, errors, shared constants."""

from .component import Component, Constraint, Point, Port, Tire
from .errors import CraneSimError, InputError, ModelError, SolverError
from .variables import Parameter, State, param, state

__all__ = [
    "Component",
    "Constraint",
    "CraneSimError",
    "InputError",
    "ModelError",
    "Parameter",
    "Point",
    "Port",
    "SolverError",
    "State",
    "Tire",
    "param",
    "state",
]
