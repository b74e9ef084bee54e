"""Quantities with units in configuration files: ``"18000 lbf"``, ``"60 in"`` -> SI floats.

A plain number is taken as SI. A string is parsed by pint and converted to
the field's SI unit; a wrong dimension or an unparsable string is a problem
naming the field. Conversion happens once, at the edge (loading a file).
"""

from __future__ import annotations

import functools
import math

import pint


@functools.cache
def registry() -> pint.UnitRegistry:
    """The one pint registry (created on first use)."""
    return pint.UnitRegistry()


def to_si(value: object, unit: str) -> float:
    """``value`` (number in SI, or a string with a unit) as a float in ``unit``.

    Raises:
        ValueError: with the reason, when it is neither.
    """
    if isinstance(value, bool):
        raise ValueError("a number or a quantity string, not a boolean")
    if isinstance(value, (int, float)):
        v = float(value)
    elif isinstance(value, str):
        ureg = registry()
        try:
            q = ureg.Quantity(value.strip())
        except Exception as exc:  # noqa: BLE001 - pint raises many unrelated types for bad text
            raise ValueError(f"a quantity such as '12.5 {unit}' (could not read {value!r}: {type(exc).__name__})") from None
        if not isinstance(q, pint.Quantity):
            q = ureg.Quantity(q)
        if q.dimensionless and not ureg.Quantity(1, unit).dimensionless:
            v = float(q.to("dimensionless").magnitude)  # a bare number in a string: SI
        else:
            try:
                v = float(q.to(unit).magnitude)
            except pint.DimensionalityError:
                raise ValueError(f"a quantity convertible to {unit} (got units of {q.units})") from None
    else:
        raise ValueError(f"a number in {unit} or a quantity string such as '12.5 {unit}'")
    if not math.isfinite(v):
        raise ValueError(f"a finite number in {unit}")
    return v
