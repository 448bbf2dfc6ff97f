"""The P-CBF math: validity, basis, kappa, pair rows."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sumo_pcbf.pcbf import (
    ParametricCBF,
    barrier,
    basis,
    kappa,
    pad_alphas,
    pair_rows,
    validate_alpha,
)


@pytest.mark.parametrize(
    ("alpha", "message"),
    [
        ([], "empty"),
        ([0.0, 0.0], "all zero"),
        ([1.0, -0.1], r"alpha\[1\] = -0.1 is negative"),
        ([np.nan], r"alpha\[0\] = nan is not finite"),
        ([1.0, np.inf], r"alpha\[1\] = inf is not finite"),
        ([[1.0]], "1-D"),
        ("abc", "list of numbers"),
    ],
)
def test_non_class_k_alpha_is_refused_naming_the_entry(alpha, message):
    with pytest.raises(ValueError, match=message):
        validate_alpha(alpha)
    with pytest.raises(ValueError):
        ParametricCBF(alpha)


def test_classic_constructors():
    assert ParametricCBF.linear(0.5).kappa(4.0) == pytest.approx(2.0)
    assert ParametricCBF.cubic(2.0).kappa(3.0) == pytest.approx(54.0)
    assert ParametricCBF.cubic(2.0).q == 2


def test_basis_is_odd_powers():
    h = np.array([2.0, -3.0])
    np.testing.assert_allclose(basis(h, 3), [[2, 8, 32], [-3, -27, -243]])


@given(
    st.lists(st.floats(0, 10), min_size=1, max_size=4).filter(lambda a: any(x > 0 for x in a)),
    st.floats(-50, 50),
)
def test_kappa_matches_basis_dot_alpha_and_is_class_k(alpha, h):
    a = np.array(alpha)
    expected = basis(h, a.size) @ a
    assert kappa(a, h) == pytest.approx(expected, rel=1e-12, abs=1e-12)
    # class K on the whole line (odd, increasing): sign follows h, kappa(0) = 0.
    assert kappa(a, 0.0) == 0.0
    assert np.sign(kappa(a, h)) == np.sign(h) or kappa(a, h) == 0.0
    assert kappa(a, h + 1.0) >= kappa(a, h)


def test_kappa_per_row_alphas():
    alphas = pad_alphas([[1.0], [0.0, 1.0]])
    np.testing.assert_allclose(kappa(alphas, np.array([2.0, 2.0])), [2.0, 8.0])


def test_pair_row_is_the_cbf_condition():
    """Row c a <= d holds exactly when hdot(a) + kappa(h) >= 0, hdot with the ego's next velocity."""
    rng = np.random.default_rng(3)
    m, dt = 50, 0.1
    x_i, x_j = rng.normal(0, 20, (m, 2)), rng.normal(0, 20, (m, 2))
    v_i, v_j = rng.normal(0, 10, (m, 2)), rng.normal(0, 10, (m, 2))
    theta = rng.uniform(0, 2 * np.pi, m)
    e = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    alpha = np.abs(rng.normal(0, 1, (m, 2))) * [1.0, 1e-4]
    rows = pair_rows(x_i, v_i, e, x_j, v_j, alpha, 5.0, dt)
    a = rng.normal(0, 3, m)
    dx = x_i - x_j
    hdot = 2 * np.einsum("mk,mk->m", dx, v_i + a[:, None] * e * dt - v_j)
    h = barrier(x_i, x_j, 5.0)
    np.testing.assert_allclose(rows.h, h)
    lhs = hdot + kappa(alpha, h)
    np.testing.assert_allclose(rows.d - rows.c * a, lhs, rtol=1e-10, atol=1e-8)


def test_pad_alphas_refuses_too_long():
    with pytest.raises(ValueError, match="more than q"):
        pad_alphas([[1.0, 1.0, 1.0]], q=2)
