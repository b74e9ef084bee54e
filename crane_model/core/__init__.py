"""Framework: variables with units, components, errors, shared constants."""

from .component import Component, Point, Port, Tire
from .errors import CraneSimError, InputError, ModelError, SolverError
from .variables import Parameter, State, param, state

__all__ = [
    "Component", "Point", "Port", "Tire", "CraneSimError", "InputError", "ModelError", "SolverError",
    "Parameter", "State", "param", "state",
]
