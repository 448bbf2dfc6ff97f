"""Faster spellings of a few numpy calls on the per-step path, with bit-identical results.

A step works on arrays of tens of vehicles, where numpy's Python-level wrappers cost more than
the arithmetic: ``np.clip`` is about 2.6 us against 0.7 us for the ufunc beneath it, and
``np.linalg.norm(x, axis=-1)`` 3.5 us against 1.5 us for the sum it computes, ``np.full`` about
twice what an empty array and its ``fill`` cost, ``np.einsum("pk,pk->p", a, b)`` about 1.6 times
the product and sum it does. For the same reason the step tests ``if np.count_nonzero(mask)``
rather than ``if mask.any()`` (2 us, through numpy's Python-level reduction wrapper), and calls
the compiled ``count_nonzero`` beneath ``np.count_nonzero`` (0.07 us against 0.34 us).
"""

from __future__ import annotations

import numpy as np

try:  # the functions np.clip and np.count_nonzero end in (numpy >= 2: numpy._core; 1.x: numpy.core)
    from numpy._core.multiarray import count_nonzero as _count_nonzero
    from numpy._core.umath import clip as _clip_ufunc
except ImportError:  # pragma: no cover - numpy 1.x
    from numpy.core.multiarray import count_nonzero as _count_nonzero
    from numpy.core.umath import clip as _clip_ufunc

__all__ = ["clip", "count_nonzero", "full", "in_sorted", "row_dot", "row_norm"]


def clip(x, lo, hi):
    """``np.clip(x, lo, hi)`` for float arrays and finite or infinite bounds (both given)."""
    return _clip_ufunc(x, lo, hi)


#: ``np.count_nonzero(x)`` of a whole array (no ``axis``): the compiled function, no wrapper.
count_nonzero = _count_nonzero


def row_norm(x: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(x, axis=-1)`` of a real array: the same sum, without the wrapper."""
    return np.sqrt(np.add.reduce(x * x, axis=-1))


def row_dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``np.einsum("...k,...k->...", a, b)`` of real arrays: the same products and sums (bit for
    bit), without einsum's parsing."""
    return np.add.reduce(a * b, axis=-1)


_PYTHON_SCALAR_DTYPES = {float: np.dtype(np.float64), bool: np.dtype(np.bool_)}


def full(shape, fill_value, dtype=None) -> np.ndarray:
    """``np.full(shape, fill_value, dtype)`` for a scalar ``fill_value`` (the dtype, when not
    given, is the value's own, as numpy infers it)."""
    if dtype is None:
        dtype = _PYTHON_SCALAR_DTYPES.get(type(fill_value))  # a dtype is falsy: no ``or`` here
    if dtype is None:
        dtype = np.asarray(fill_value).dtype
    out = np.empty(shape, dtype=dtype)
    out.fill(fill_value)
    return out


def in_sorted(x: np.ndarray, sorted_values: np.ndarray) -> np.ndarray:
    """``np.isin(x, sorted_values)`` for a sorted array (repeats allowed), by one binary search."""
    if not sorted_values.size:
        return np.zeros(x.shape, dtype=bool)
    at = np.minimum(np.searchsorted(sorted_values, x), sorted_values.size - 1)
    return sorted_values[at] == x
