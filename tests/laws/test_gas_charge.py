"""The gas charge of a gas spring: the accepted modes, and C = p V^gamma in each mode."""

from __future__ import annotations

import casadi as ca
import pytest

from crane_model.core.errors import InputError
from crane_model.core.params import make_parameters
from crane_model.laws.gas import (
    GAS_CHARGES,
    charge_constant,
    charge_parameters,
    check_gas_charge,
    gas_pressure,
)

P_ATM = 101325.0


@pytest.mark.parametrize("mode", GAS_CHARGES)
def test_accepted_modes_come_back(mode):
    assert check_gas_charge(mode, "g.gas_charge") == mode


@pytest.mark.parametrize("mode", ["levelled", "", None, 1])
def test_other_modes_name_the_field_and_the_modes(mode):
    with pytest.raises(InputError) as info:
        check_gas_charge(mode, "dolly_1.gas_charge")
    assert info.value.field == "dolly_1.gas_charge" and info.value.allowed == "one of ['fixed', 'level']"


def test_charge_parameters_declare_one_mode_each_of_the_accepted_ones():
    assert set(charge_parameters(6.9e5, 2e-2, "air bag")) == set(GAS_CHARGES)


def test_fixed_charge_gives_the_gauge_pressure_back_at_the_static_volume():
    """(p_s + p_atm) V_s^gamma, evaluated at V_s, is p_s again above the atmosphere."""
    p_s, V_s, gamma = 6.9e5, 2.08e-2, 1.4
    P = make_parameters("g", charge_parameters(p_s, V_s, "air bag")["fixed"], None)
    C = charge_constant("fixed", P, ca.DM(V_s), ca.DM(gamma), ca.DM(P_ATM))
    f = ca.Function("f", [P["p_s"].sym], [gas_pressure(ca.DM(V_s), C, ca.DM(gamma)) - P_ATM])
    assert float(f(p_s)) == pytest.approx(p_s, rel=1e-12)
    assert float(f(2 * p_s)) == pytest.approx(2 * p_s, rel=1e-12)


def test_level_charge_is_the_derived_parameter():
    P = make_parameters("g", charge_parameters(6.9e5, 2.08e-2, "air bag")["level"], None)
    C = charge_constant("level", P, ca.DM(2.08e-2), ca.DM(1.4), ca.DM(P_ATM))
    assert P["C"].derived and ca.is_equal(C, P["C"].sym)
