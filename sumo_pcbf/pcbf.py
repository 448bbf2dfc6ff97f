"""Parametric control barrier functions (P-CBF): the barrier math, free of SUMO.

A P-CBF is a weight vector ``alpha = [alpha_1, ..., alpha_q]`` (every entry >= 0, at least one > 0)
over the odd-power basis

    H(h) = [h, h^3, h^5, ..., h^(2q-1)],        kappa(h) = alpha . H(h) = sum_p alpha_p h^(2p-1),

which is a class-K function of the barrier ``h``. For a pair of vehicles (ego ``i``, neighbour ``j``)
with 2-D positions ``x`` [m] and velocities ``v`` [m/s]

    h_ij = ||x_i - x_j||^2 - R_safe^2                                [m^2]

and the P-CBF condition is ``hdot_ij + kappa_i(h_ij) >= 0``. Following the paper, ``hdot`` is evaluated
with the ego's velocity after one control step ``dt`` and the neighbour keeping its velocity:

    hdot_ij = 2 dx . (v_i + a_i e_i dt - v_j),      dx = x_i - x_j,

where the ego's control is a scalar acceleration ``a_i`` [m/s^2] along its unit heading ``e_i``. The
condition is linear in ``a_i`` and becomes one row ``c * a_i <= d`` per pair with

    c = -2 dt (dx . e_i)                                              [m s]
    d =  2 dx . (v_i - v_j) + kappa_i(h_ij)                           [m^2/s]

Units of ``alpha_p`` are ``1/s * (m^2)^(2 - 2p)``: ``alpha_1`` is in 1/s, ``alpha_2`` in 1/(s m^4), ...
Everything here is vectorised over leading array axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._numpy import row_dot

FloatArray = NDArray[np.float64]

__all__ = [
    "PairRows",
    "ParametricCBF",
    "barrier",
    "basis",
    "kappa",
    "pad_alphas",
    "pair_rows",
    "validate_alpha",
]


def validate_alpha(alpha: ArrayLike, name: str = "alpha") -> FloatArray:
    """Return ``alpha`` as a 1-D float array, or raise ``ValueError`` naming the bad entry.

    A valid P-CBF weight vector is non-empty, finite, has no negative entry and at least one
    positive entry (otherwise ``kappa`` is not class-K).
    """
    try:
        arr = np.asarray(alpha, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a list of numbers, got {alpha!r}") from exc
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be a 1-D list of weights, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} is empty: a P-CBF needs at least one weight")
    for p, value in enumerate(arr):
        if not np.isfinite(value):
            raise ValueError(f"{name}[{p}] = {value} is not finite: kappa would not be class-K")
        if value < 0:
            raise ValueError(f"{name}[{p}] = {value} is negative: kappa would not be class-K")
    if not np.any(arr > 0):
        raise ValueError(f"{name} = {arr.tolist()} is all zero: kappa would not be class-K")
    return arr


def basis(h: ArrayLike, q: int) -> FloatArray:
    """``H(h) = [h, h^3, ..., h^(2q-1)]`` with shape ``h.shape + (q,)`` [m^(2(2p-1))]."""
    h = np.asarray(h, dtype=np.float64)
    exponents = 2 * np.arange(q) + 1
    return h[..., None] ** exponents


def kappa(alpha: ArrayLike, h: ArrayLike) -> FloatArray:
    """``kappa(h) = sum_p alpha_p h^(2p-1)`` [m^2/s].

    ``alpha`` has shape ``(q,)`` (one style for all ``h``) or ``h.shape + (q,)`` (one per entry).
    Evaluated by Horner's rule in ``h^2``, which never forms powers larger than needed.
    """
    alpha = np.asarray(alpha, dtype=np.float64)
    h = np.asarray(h, dtype=np.float64)
    h2 = h * h
    acc = alpha[..., -1]  # the highest weight; the product with h below gives the result's shape
    for p in range(alpha.shape[-1] - 2, -1, -1):
        acc = acc * h2 + alpha[..., p]
    return acc * h


def barrier(x_i: ArrayLike, x_j: ArrayLike, r_safe: ArrayLike) -> FloatArray:
    """``h = ||x_i - x_j||^2 - R_safe^2`` [m^2] for positions of shape ``(..., 2)`` [m]."""
    dx = np.asarray(x_i, dtype=np.float64) - np.asarray(x_j, dtype=np.float64)
    return row_dot(dx, dx) - np.asarray(r_safe, dtype=np.float64) ** 2


def pad_alphas(alphas: Sequence[ArrayLike], q: int | None = None) -> FloatArray:
    """Stack styles of different lengths into one ``(n, q)`` array, zero-padded at the high end.

    Zero weights on higher powers leave ``kappa`` unchanged, so styles of any ``q`` share one array.
    """
    rows = [validate_alpha(a, f"alphas[{k}]") for k, a in enumerate(alphas)]
    width = max((r.size for r in rows), default=1) if q is None else q
    out = np.zeros((len(rows), width))
    for k, r in enumerate(rows):
        if r.size > width:
            raise ValueError(f"alphas[{k}] has {r.size} weights, more than q = {width}")
        out[k, : r.size] = r
    return out


class PairRows(NamedTuple):
    """One P-CBF row ``c * a <= d`` per conflict pair, with the quantities it was built from."""

    c: FloatArray  # [m s] coefficient of the ego's acceleration
    d: FloatArray  # [m^2/s] right-hand side
    h: FloatArray  # [m^2] barrier value now
    hdot_free: FloatArray  # [m^2/s] 2 dx.(v_i - v_j): hdot if the ego does not accelerate


def pair_rows(
    x_i: ArrayLike,
    v_i: ArrayLike,
    heading_i: ArrayLike,
    x_j: ArrayLike,
    v_j: ArrayLike,
    alpha_i: ArrayLike,
    r_safe: ArrayLike,
    dt: float,
) -> PairRows:
    """Build the P-CBF row of every conflict pair (see the module docstring for the derivation).

    Parameters
    ----------
    x_i, x_j : (m, 2) positions of ego and neighbour [m].
    v_i, v_j : (m, 2) velocities [m/s].
    heading_i : (m, 2) unit heading of the ego (direction of its acceleration).
    alpha_i : (m, q) or (q,) the ego's P-CBF weights for each pair.
    r_safe : scalar or (m,) safety radius [m].
    dt : control step [s].
    """
    dx = np.asarray(x_i, dtype=np.float64) - np.asarray(x_j, dtype=np.float64)
    dv = np.asarray(v_i, dtype=np.float64) - np.asarray(v_j, dtype=np.float64)
    e = np.asarray(heading_i, dtype=np.float64)
    h = row_dot(dx, dx) - np.asarray(r_safe, dtype=np.float64) ** 2
    hdot_free = 2.0 * row_dot(dx, dv)
    c = -2.0 * dt * row_dot(dx, e)
    d = hdot_free + kappa(alpha_i, h)
    return PairRows(c=c, d=d, h=h, hdot_free=hdot_free)


@dataclass(frozen=True)
class ParametricCBF:
    """A driving style: the P-CBF weights ``alpha`` (validated, read-only).

    >>> ParametricCBF.linear(0.5).kappa(2.0)
    1.0
    """

    alpha: FloatArray

    def __post_init__(self) -> None:
        arr = validate_alpha(self.alpha)
        arr.setflags(write=False)
        object.__setattr__(self, "alpha", arr)

    @classmethod
    def linear(cls, gamma: float) -> ParametricCBF:
        """The classic linear CBF, ``kappa(h) = gamma h`` (``gamma`` in 1/s)."""
        return cls(np.array([gamma], dtype=np.float64))

    @classmethod
    def cubic(cls, gamma: float) -> ParametricCBF:
        """The classic cubic CBF, ``kappa(h) = gamma h^3`` (``gamma`` in 1/(s m^4))."""
        return cls(np.array([0.0, gamma], dtype=np.float64))

    @property
    def q(self) -> int:
        """Number of basis terms."""
        return int(self.alpha.size)

    def basis(self, h: ArrayLike) -> FloatArray:
        """``H(h)``, shape ``h.shape + (q,)``."""
        return basis(h, self.q)

    def kappa(self, h: ArrayLike) -> FloatArray | float:
        """``kappa(h) = alpha . H(h)`` [m^2/s]."""
        out = kappa(self.alpha, h)
        return float(out) if out.ndim == 0 else out

    def __repr__(self) -> str:
        return f"ParametricCBF(alpha={self.alpha.tolist()})"
