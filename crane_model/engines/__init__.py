"""Integration engines behind the solver seam (:mod:`crane_model.engines.base`).

Each engine is one module with a class implementing :class:`~crane_model.engines.base.Engine`,
registered here by name. ``simulate(..., engine=NAME)`` and ``run(..., engine=NAME)`` pick one;
"casadi" (SUNDIALS CVODES/IDAS through CasADi) is the default and the cross-check.
"""

from __future__ import annotations

from collections.abc import Callable

from ..core.errors import InputError
from .base import Engine, Integration

#: name -> factory of the engine (imported on first use).
_FACTORIES: dict[str, Callable[[], Engine]] = {}
_INSTANCES: dict[str, Engine] = {}


def register(name: str, factory: Callable[[], Engine]) -> None:
    """Make an engine available as ``engine=name`` (``factory()`` builds it on first use)."""
    _FACTORIES[name] = factory


def engine_names() -> list[str]:
    """The registered engines' names."""
    return sorted(_FACTORIES)


def get_engine(engine: str | Engine) -> Engine:
    """The engine named ``engine`` (an Engine object is returned as it is)."""
    if not isinstance(engine, str):
        return engine
    if engine not in _FACTORIES:
        raise InputError("engine", engine, "one of " + ", ".join(engine_names()))
    if engine not in _INSTANCES:
        _INSTANCES[engine] = _FACTORIES[engine]()
    return _INSTANCES[engine]


def _casadi() -> Engine:
    from .casadi_sundials import CasadiEngine

    return CasadiEngine()


register("casadi", _casadi)

__all__ = ["Engine", "Integration", "engine_names", "get_engine", "register"]
