"""The per-step path's faster spellings of numpy calls give exactly what the calls they replace give.

A trajectory that changes in its last bit fails the golden runs, so each spelling is checked for
bit-equality against the numpy call it stands for, on random inputs (hypothesis).
"""

from __future__ import annotations

import warnings

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sumo_pcbf._numpy import clip, count_nonzero, full, in_sorted, row_dot, row_norm
from sumo_pcbf.adaptive import StyleTable
from sumo_pcbf.estimator import _row_median
from sumo_pcbf.pcbf import kappa

finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)
positive = st.floats(1e-12, 1e12, allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None)
@given(
    x=hnp.arrays(np.float64, st.tuples(st.integers(1, 6), st.integers(1, 30)), elements=positive),
    data=st.data(),
)
def test_row_median_is_nanmedian_of_the_valid_entries(x, data):
    valid = data.draw(hnp.arrays(np.bool_, x.shape))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN rows
        ref = np.nanmedian(np.where(valid, x, np.nan), axis=1)
    ref = np.where(np.isfinite(ref), ref, 1.0)
    assert np.array_equal(_row_median(x, valid), ref)


@settings(max_examples=200, deadline=None)
@given(
    x=hnp.arrays(np.intp, st.integers(0, 40), elements=st.integers(-5, 50)),
    values=st.lists(st.integers(-5, 50), max_size=20),
)
def test_in_sorted_is_isin_for_a_sorted_array(x, values):
    sorted_values = np.array(sorted(values), dtype=np.intp)  # repeats included
    assert np.array_equal(in_sorted(x, sorted_values), np.isin(x, sorted_values))


@settings(max_examples=200, deadline=None)
@given(
    x=hnp.arrays(np.float64, st.integers(0, 30), elements=st.floats(allow_nan=True)),
    lo=finite,
    width=st.floats(0, 1e6),
    data=st.data(),
)
def test_clip_is_np_clip(x, lo, width, data):
    assert np.array_equal(clip(x, lo, lo + width), np.clip(x, lo, lo + width), equal_nan=True)
    lows = data.draw(hnp.arrays(np.float64, x.shape, elements=finite))
    assert np.array_equal(clip(x, lows, np.inf), np.clip(x, lows, np.inf), equal_nan=True)
    # Signed zeros come out as np.clip gives them (np.maximum would keep -0.0 against 0.0).
    assert np.signbit(clip(np.array([-0.0]), 0.0, 1.0)) == np.signbit(np.clip(np.array([-0.0]), 0.0, 1.0))


@settings(max_examples=200, deadline=None)
@given(x=hnp.arrays(np.float64, st.tuples(st.integers(0, 30), st.integers(1, 3)), elements=finite))
def test_row_norm_is_linalg_norm(x):
    assert np.array_equal(row_norm(x), np.linalg.norm(x, axis=-1))


@settings(max_examples=100, deadline=None)
@given(
    alpha=hnp.arrays(
        np.float64,
        st.tuples(st.integers(0, 12), st.just(2)),
        elements=st.one_of(st.just(np.nan), st.floats(-1.0, 2.0)),
    ),
    data=st.data(),
)
def test_respond_classifies_only_converged_estimates(alpha, data):
    table = StyleTable({"timid": [0.1, 0.0], "plain": [0.3, 1e-4], "bold": [0.8, 0.0]}, r_safe_m=7.5)
    converged = data.draw(hnp.arrays(np.bool_, alpha.shape[0]))
    cls = table.classify(alpha)
    ok = (cls >= 0) & converged
    expected = np.where(ok, table._answer[np.maximum(cls, 0)], table.default_index)
    got = table.respond(alpha, converged)
    assert np.array_equal(got, expected) and got.dtype == expected.dtype
    assert np.array_equal(
        table.respond(alpha), np.where(cls >= 0, table._answer[np.maximum(cls, 0)], table.default_index)
    )


@settings(max_examples=100, deadline=None)
@given(
    n=st.integers(0, 20),
    value=st.one_of(st.floats(allow_nan=True), st.integers(-(2**31), 2**31), st.booleans()),
    dtype=st.sampled_from([None, np.float64, np.int8, np.intp, np.int64, bool]),
)
def test_full_is_np_full(n, value, dtype):
    if dtype is not None and not isinstance(value, bool) and np.dtype(dtype).kind in "ib":
        value = int(np.clip(np.nan_to_num(value), -100, 100))  # representable in every int dtype
    ours, theirs = full(n, value, dtype), np.full(n, value, dtype)
    assert ours.dtype == theirs.dtype and ours.shape == theirs.shape
    assert np.array_equal(ours, theirs, equal_nan=ours.dtype.kind == "f")
    assert full((n, 2), value, dtype).shape == (n, 2)


@settings(max_examples=200, deadline=None)
@given(
    shape=st.sampled_from([(0, 2), (1, 2), (7, 2), (40, 2), (3, 5, 2), (6, 1)]),
    data=st.data(),
)
def test_row_dot_is_the_einsum_of_rows(shape, data):
    a = data.draw(hnp.arrays(np.float64, shape, elements=finite))
    b = data.draw(hnp.arrays(np.float64, shape, elements=finite))
    assert np.array_equal(row_dot(a, b), np.einsum("...k,...k->...", a, b))
    assert np.array_equal(row_dot(a[::2], b[::2]), np.einsum("...k,...k->...", a[::2], b[::2]))


@settings(max_examples=200, deadline=None)
@given(mask=hnp.arrays(np.bool_, hnp.array_shapes(min_dims=0, max_dims=3, min_side=0, max_side=6)))
def test_count_nonzero_is_np_count_nonzero(mask):
    assert count_nonzero(mask) == np.count_nonzero(mask)
    assert count_nonzero(mask.astype(np.float64)) == np.count_nonzero(mask)


@settings(max_examples=200, deadline=None)
@given(q=st.integers(1, 4), m=st.integers(0, 12), data=st.data())
def test_kappa_starts_horner_at_the_highest_weight(q, m, data):
    """``kappa`` starts Horner's rule at ``alpha_q`` instead of ``0 * h^2 + alpha_q``: the same
    value for every finite ``h``, bit for bit, with one style or one per row."""
    h = data.draw(hnp.arrays(np.float64, m, elements=finite))
    for alpha in (
        data.draw(hnp.arrays(np.float64, q, elements=finite)),
        data.draw(hnp.arrays(np.float64, (m, q), elements=finite)),
    ):
        h2, acc = h * h, np.zeros(np.broadcast_shapes(h.shape, alpha.shape[:-1]))
        for p in range(q - 1, -1, -1):
            acc = acc * h2 + alpha[..., p]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)  # overflow to inf alike in both
            assert np.array_equal(kappa(alpha, h), acc * h, equal_nan=True)
