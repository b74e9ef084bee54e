"""Uniform beams against Euler-Bernoulli closed forms; convergence under refinement."""

import math

import numpy as np
import pytest

from crane_model.boom.modal import free_frequencies_hz, supported_frequencies_hz

FREE_FREE_BETA_L = [4.7300, 7.8532, 10.9956]
E, RHO, A, I, LENGTH = 2.0e11, 7850.0, 0.02, 3.0e-3, 12.0


def closed_form_hz(beta_l):
    return np.array(beta_l) ** 2 * math.sqrt(E * I / (RHO * A * LENGTH**4)) / (2 * math.pi)


def test_free_free_matches_closed_form(uniform_beam):
    f = free_frequencies_hz(uniform_beam(48), 3)
    np.testing.assert_allclose(f, closed_form_hz(FREE_FREE_BETA_L), rtol=1e-3)


def test_pinned_pinned_matches_closed_form(uniform_beam):
    f = supported_frequencies_hz(uniform_beam(48), 3)
    np.testing.assert_allclose(f, closed_form_hz([math.pi, 2 * math.pi, 3 * math.pi]), rtol=1e-3)


@pytest.mark.parametrize("which", ["free", "pinned"])
def test_error_decreases_under_refinement(which, uniform_beam):
    errors = []
    for n in (3, 6, 12, 24):
        beam = uniform_beam(n)
        if which == "free":
            f, ref = free_frequencies_hz(beam, 3), closed_form_hz(FREE_FREE_BETA_L)
        else:
            f, ref = supported_frequencies_hz(beam, 3), closed_form_hz([math.pi, 2 * math.pi, 3 * math.pi])
        errors.append(np.abs(f / ref - 1.0).max())
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    # consistent-mass Hermite elements converge like h^4 and from above
    assert errors[-2] / errors[-1] > 10.0


def test_consistent_mass_frequencies_converge_from_above(uniform_beam):
    ref = closed_form_hz(FREE_FREE_BETA_L)
    assert np.all(free_frequencies_hz(uniform_beam(6), 3) > ref)


def test_tip_mass_lowers_supported_frequency_as_rayleigh_predicts(uniform_beam):
    """Simply supported beam with dolly mid-span and a tip mass on the overhang: lower, not higher."""
    light = supported_frequencies_hz(uniform_beam(24, dolly_at_end=False), 1)[0]
    heavy = supported_frequencies_hz(uniform_beam(24, dolly_at_end=False, tip_mass_kg=2000.0), 1)[0]
    assert heavy < light
