"""The pint-free reading of "<number> <own unit>" gives exactly pint's value; anything else still goes to pint."""

import tomllib
from pathlib import Path

import pytest

from crane_model.vehicles import units
from crane_model.vehicles.units import in_own_unit, to_si

DATA = Path(units.__file__).resolve().parents[1] / "data" / "vehicles"


def _pint_value(text: str, unit: str) -> float:
    return float(units.registry().Quantity(text).to(unit).magnitude)


def _preset_strings() -> list[str]:
    out: list[str] = []

    def walk(node: object) -> None:
        if isinstance(node, dict):
            for v in node.values():
                walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)
        elif isinstance(node, str) and node[:1].isdigit():
            out.append(node)

    for path in sorted(DATA.glob("*.toml")):
        walk(tomllib.loads(path.read_text()))
    return out


def test_every_preset_quantity_reads_as_pint_reads_it():
    strings = [s for s in _preset_strings() if " " in s]
    assert len(strings) > 100
    taken = 0
    for text in strings:
        unit = text.split(" ", 1)[1]
        own = in_own_unit(text, unit)
        if own is not None:
            taken += 1
            assert own == _pint_value(text, unit), text
    assert taken == len(strings)  # every preset is written in its fields' own units


@pytest.mark.parametrize("text,unit", [
    ("4.35e4 kg", "kg"), ("-0.5 m", "m"), (".25 s", "s"), ("7 N*s/m", "N*s/m"), ("1E-3 kg*m^2", "kg*m^2"), ("+12. Hz", "Hz"),
])
def test_own_unit_equals_pint(text, unit):
    assert in_own_unit(text, unit) == _pint_value(text, unit)


@pytest.mark.parametrize("text,unit,expected", [
    ("60 in", "m", 1.524), ("18000 lb", "kg", 8164.6627), ("600 kN/m", "N/m", 6.0e5), ("2 m", "N/m", None),
    ("1 m s", "m", None), ("3*2 m", "m", 6.0),
])
def test_other_units_go_to_pint(text, unit, expected):
    assert in_own_unit(text, unit) is None
    if expected is None:
        with pytest.raises(ValueError):
            to_si(text, unit)
    else:
        assert to_si(text, unit) == pytest.approx(expected, rel=1e-6)
