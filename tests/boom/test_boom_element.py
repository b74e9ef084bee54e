"""Element matrices: the closed form against its sympy derivation, textbook uniform limit, report Appendix A,
gravity, rigid-body nullity."""

import functools

import numpy as np
import pytest
import sympy as sp

from crane_model.boom import element
from crane_model.boom.element import (
    element_gravity,
    element_mass,
    element_stiffness,
)


@functools.cache
def symbolic_element() -> dict[str, sp.Matrix]:
    """The derivation of crane_model/boom/element.py's closed form: Hermite cubics integrated against the
    linearly varying A(x) = A1 + dA x/L and I(x) = I1 + dI x/L over 0 <= x <= L (report Eq. 2.5)."""
    x, L, A1, dA, I1, dI, rho, E = sp.symbols("x L A1 dA I1 dI rho E", real=True)
    N = sp.Matrix([[
        1 - 3 * x**2 / L**2 + 2 * x**3 / L**3,
        x - 2 * x**2 / L + x**3 / L**2,
        3 * x**2 / L**2 - 2 * x**3 / L**3,
        -(x**2) / L + x**3 / L**2,
    ]])
    area = A1 + dA * x / L
    inertia = I1 + dI * x / L
    d2N = N.diff(x, 2)

    def integral(expr: sp.Expr) -> sp.Expr:
        return sp.expand(sp.integrate(sp.expand(expr), (x, 0, L)))

    M = sp.Matrix(4, 4, lambda i, j: integral(rho * area * N[i] * N[j]))
    K = sp.Matrix(4, 4, lambda i, j: integral(E * inertia * d2N[i] * d2N[j]))
    f = sp.Matrix(4, 1, lambda i, _: integral(rho * area * N[i]))
    return {"M": M, "K": K, "f": f, "symbols": (L, A1, dA, I1, dI, rho, E)}


CLOSED_FORM = {"M": (element.mass_entries, (0, 1, 2, 5)), "K": (element.stiffness_entries, (0, 3, 4, 6)),
               "f": (element.gravity_entries, (0, 1, 2, 5))}  # the symbols each takes, from (L, A1, dA, I1, dI, rho, E)


@pytest.mark.parametrize("matrix", ["M", "K", "f"])
def test_closed_form_is_the_symbolic_derivation(matrix):
    """Called with symbols, each written-out entry is the derived integral: every coefficient the correctly
    rounded float of the derived rational, and no term missing or extra."""
    entries, which = CLOSED_FORM[matrix]
    symbols = symbolic_element()["symbols"]
    closed = sp.Matrix(entries(*(symbols[k] for k in which)))
    derived = symbolic_element()[matrix]
    assert closed.shape == derived.shape
    for c, d in zip(closed, derived):
        c, d = sp.expand(c), sp.expand(d)
        c_terms, d_terms = c.as_coefficients_dict(), d.as_coefficients_dict()
        assert set(c_terms) == set(d_terms), (matrix, c, d)
        for monomial, coefficient in d_terms.items():
            assert coefficient.is_Rational
            assert float(c_terms[monomial]) == float(coefficient), (matrix, monomial, c_terms[monomial], coefficient)


@pytest.mark.parametrize("matrix", ["M", "K", "f"])
def test_closed_form_has_the_bits_of_the_lambdified_derivation(matrix):
    """The numbers are those of the derivation turned into NumPy by sympy.lambdify (what the model used before),
    bit for bit, so no result of the model moves."""
    entries, which = CLOSED_FORM[matrix]
    symbols = symbolic_element()["symbols"]
    args = tuple(symbols[k] for k in which)
    lambdified = sp.lambdify(args, symbolic_element()[matrix], "numpy")
    rng = np.random.default_rng(7)
    for _ in range(200):
        L, a, da = rng.uniform(0.05, 8.0), rng.uniform(1e-4, 0.05), rng.uniform(-0.02, 0.02)
        scale = 7850.0 if matrix != "K" else 2.1e11
        values = (L, a, da, scale)
        expected = np.asarray(lambdified(*values), dtype=float).reshape(np.shape(entries(*values)))
        np.testing.assert_array_equal(np.array(entries(*values), dtype=float), expected)


@pytest.mark.parametrize("L", [0.7, 2.0, 5.3])
def test_uniform_mass_is_textbook(L):
    A, rho = 0.013, 7850.0
    ref = rho * A * L / 420.0 * np.array([
        [156, 22 * L, 54, -13 * L],
        [22 * L, 4 * L**2, 13 * L, -3 * L**2],
        [54, 13 * L, 156, -22 * L],
        [-13 * L, -3 * L**2, -22 * L, 4 * L**2],
    ])
    np.testing.assert_allclose(element_mass(L, A, 0.0, rho), ref, rtol=1e-13)


@pytest.mark.parametrize("L", [0.7, 2.0, 5.3])
def test_uniform_stiffness_is_textbook(L):
    I, E = 4.1e-3, 2.0e11
    ref = E * I / L**3 * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, 4 * L**2, -6 * L, 2 * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, 2 * L**2, -6 * L, 4 * L**2],
    ])
    np.testing.assert_allclose(element_stiffness(L, I, 0.0, E), ref, rtol=1e-13)


# Report Appendix A final matrices, typed from the report (A2, I2 = changes across the element).
def appendix_a_mass(L, A1, A2, rho):
    return rho * L * np.array([
        [3 / 35 * A2 + 13 / 35 * A1, (1 / 60 * A2 + 11 / 210 * A1) * L, 9 / 140 * A2 + 9 / 70 * A1, (-1 / 70 * A2 - 13 / 420 * A1) * L],
        [(1 / 60 * A2 + 11 / 210 * A1) * L, (1 / 280 * A2 + 1 / 105 * A1) * L**2, (1 / 60 * A2 + 13 / 420 * A1) * L, (-1 / 280 * A2 - 1 / 140 * A1) * L**2],
        [9 / 140 * A2 + 9 / 70 * A1, (1 / 60 * A2 + 13 / 420 * A1) * L, 2 / 7 * A2 + 13 / 35 * A1, (-1 / 28 * A2 - 11 / 210 * A1) * L],
        [(-1 / 70 * A2 - 13 / 420 * A1) * L, (-1 / 280 * A2 - 1 / 140 * A1) * L**2, (-1 / 28 * A2 - 11 / 210 * A1) * L, (1 / 168 * A2 + 1 / 105 * A1) * L**2],
    ])


def appendix_a_stiffness(L, I1, I2, E):
    return E / L**3 * np.array([
        [6 * (I2 + 2 * I1), 2 * L * (I2 + 3 * I1), -6 * (I2 + 2 * I1), 2 * L * (2 * I2 + 3 * I1)],
        [2 * L * (I2 + 3 * I1), L**2 * (I2 + 4 * I1), -2 * L * (I2 + 3 * I1), L**2 * (I2 + 2 * I1)],
        [-6 * (I2 + 2 * I1), -2 * L * (I2 + 3 * I1), 6 * (I2 + 2 * I1), -2 * L * (2 * I2 + 3 * I1)],
        [2 * L * (2 * I2 + 3 * I1), L**2 * (I2 + 2 * I1), -2 * L * (2 * I2 + 3 * I1), L**2 * (3 * I2 + 4 * I1)],
    ])


def appendix_a_gravity_integral(L, A1, A2, rho):
    return rho * L * np.array([3 / 20 * A2 + 1 / 2 * A1, (1 / 30 * A2 + 1 / 12 * A1) * L, 7 / 20 * A2 + 1 / 2 * A1, (-1 / 20 * A2 - 1 / 12 * A1) * L])


TAPERED = [(1.7, 0.0273, 0.0150, 3.28e-4, 0.0106), (3.0, 0.030, -0.012, 8e-3, -5e-3)]


@pytest.mark.parametrize("L,A1,A2,I1,I2", TAPERED)
def test_tapered_matches_appendix_a_final_matrices(L, A1, A2, I1, I2):
    np.testing.assert_allclose(element_mass(L, A1, A2, 7850.0), appendix_a_mass(L, A1, A2, 7850.0), rtol=1e-12)
    np.testing.assert_allclose(element_stiffness(L, I1, I2, 2e11), appendix_a_stiffness(L, I1, I2, 2e11), rtol=1e-12)
    np.testing.assert_allclose(element_gravity(L, A1, A2, 7850.0, 9.81), -9.81 * appendix_a_gravity_integral(L, A1, A2, 7850.0), rtol=1e-12)


def test_appendix_a_worked_examples_are_the_typos():
    """Erratum 6: the worked K11 = E/L (3A2+4A1) y^2 and F_g1 = rho L^2 (-A2/20 - A1/12) disagree with the derivation."""
    L, I1, I2, A1, A2 = 2.0, 1.0, 0.5, 1.0, 0.5
    K11 = element_stiffness(L, I1, I2, 1.0)[0, 0]
    assert K11 == pytest.approx(6 * (I2 + 2 * I1) / L**3)
    assert K11 != pytest.approx((3 * I2 + 4 * I1) / L)
    f1 = -element_gravity(L, A1, A2, 1.0, 1.0)[0]
    assert f1 != pytest.approx(L**2 * (-A2 / 20 - A1 / 12))


@pytest.mark.parametrize("L,A1,A2,I1,I2", TAPERED)
def test_gravity_sums_to_element_weight(L, A1, A2, I1, I2):
    rho, g = 7850.0, 9.81
    f = element_gravity(L, A1, A2, rho, g)
    weight = rho * g * L * (A1 + A2 / 2)
    assert f[0] + f[2] == pytest.approx(-weight, rel=1e-13)
    # and the moment about node 1 equals the weight times the centroid distance
    centroid = L * (A1 / 2 + A2 / 3) / (A1 + A2 / 2)
    assert f[1] + f[3] + L * f[2] == pytest.approx(-weight * centroid, rel=1e-12)


@pytest.mark.parametrize("L,A1,A2,I1,I2", TAPERED)
def test_rigid_motions_are_strain_free_and_mass_is_exact(L, A1, A2, I1, I2):
    K = element_stiffness(L, I1, I2, 2e11)
    heave = np.array([1.0, 0.0, 1.0, 0.0])
    pitch = np.array([0.0, 1.0, L, 1.0])
    assert np.abs(K @ heave).max() < 1e-6 * np.abs(K).max()
    assert np.abs(K @ pitch).max() < 1e-6 * np.abs(K).max()
    M = element_mass(L, A1, A2, 7850.0)
    mass = 7850.0 * L * (A1 + A2 / 2)
    second_moment = 7850.0 * (A1 * L**3 / 3 + A2 * L**3 / 4)  # int rho A x^2 dx
    assert heave @ M @ heave == pytest.approx(mass, rel=1e-13)
    assert pitch @ M @ pitch == pytest.approx(second_moment, rel=1e-13)
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12 * np.abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0.0


def test_nonpositive_length_rejected():
    with pytest.raises(ValueError):
        element_mass(0.0, 1.0)
