"""Build a component's parameters from declarations plus user overrides."""

from __future__ import annotations

from collections.abc import Mapping

from .errors import InputError
from .variables import Parameter, param


def make_parameters(component: str, specs: Mapping[str, dict], overrides: Mapping[str, float] | None) -> dict[str, Parameter]:
    """Create the parameters declared in ``specs`` with defaults replaced by ``overrides``.

    ``specs`` maps a local name to keyword arguments of :func:`param` (unit,
    default, description, positive, ...). Unknown override names and
    out-of-range values raise :class:`InputError` naming ``component.name``.
    """
    overrides = dict(overrides or {})
    unknown = sorted(set(overrides) - set(specs))
    if unknown:
        raise InputError(f"{component}.{unknown[0]}", overrides[unknown[0]], f"one of {sorted(specs)}")
    out: dict[str, Parameter] = {}
    for name, spec in specs.items():
        p = param(name, **spec)
        if name in overrides:
            value = p.check(overrides[name], f"{component}.{name}")
            p = param(name, **{**spec, "default": value})
        else:
            p.check(p.default, f"{component}.{name}")
        out[name] = p
    return out
