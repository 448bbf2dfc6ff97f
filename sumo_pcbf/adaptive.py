"""Choosing the ego's style from estimates of its neighbours' (the paper's adaptive merging rule).

The paper's Algorithm 1: observe the neighbour ``j`` until its estimated ``alpha_j`` converges, then
pick the ego's ``alpha_i`` so that the two styles do not clash -- an aggressive ``j`` gets a
conservative ego (so they do not both push), a conservative ``j`` an aggressive ego (so they do not
both yield and deadlock).

Aggressiveness is compared on one yardstick: ``kappa(h_ref)``, the rate [m^2/s] at which a style lets
``h`` shrink when the gap is ``reference_gap_m`` (``h_ref = gap^2 - R_safe^2``). A :class:`StyleTable`
holds named styles; the neighbour is classified as the style nearest to it in ``log kappa(h_ref)``, and
the ego answers with the response configured for that class (by default the mirror image in the
table's aggressiveness order: the most aggressive neighbour gets the most conservative answer).

Pairwise safety (the paper's theorem): if ``j`` runs a P-CBF and assumes the ego keeps its velocity,
the pair stays safe when

    2 dx^T u_i dt + (alpha_i - alpha_j) . H(h_ij) >= 0,      dx = x_i - x_j,

which for ``u_i = a_i e_i`` is one more row ``c a_i <= d`` with ``c = -2 dt (dx . e_i)`` and
``d = kappa_i(h) - kappa_j(h)`` (:func:`pairwise_rows`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._numpy import full, row_dot
from .pcbf import kappa, pad_alphas, validate_alpha

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

__all__ = ["StyleTable", "pairwise_rows"]


def pairwise_rows(
    x_i: ArrayLike,
    heading_i: ArrayLike,
    x_j: ArrayLike,
    alpha_i: ArrayLike,
    alpha_j: ArrayLike,
    r_safe: ArrayLike,
    dt: float,
) -> tuple[FloatArray, FloatArray]:
    """The pairwise condition as rows ``c * a_i <= d`` (shapes ``(m, 2)`` in, ``(m,)`` out).

    ``alpha_i`` and ``alpha_j`` are ``(m, q)`` (or ``(q,)``) in the paper's units; ``d`` is
    ``kappa_i(h) - kappa_j(h)`` [m^2/s] and ``c = -2 dt (dx . e_i)`` [m s].
    """
    dx = np.asarray(x_i, dtype=np.float64) - np.asarray(x_j, dtype=np.float64)
    e = np.asarray(heading_i, dtype=np.float64)
    h = row_dot(dx, dx) - np.asarray(r_safe, dtype=np.float64) ** 2
    c = -2.0 * dt * row_dot(dx, e)
    d = kappa(alpha_i, h) - kappa(alpha_j, h)
    return c, d


@dataclass(frozen=True)
class StyleTable:
    """Named styles and the rule that picks the ego's answer to a neighbour's estimated style.

    Parameters
    ----------
    styles : name -> alpha (paper units), any order.
    r_safe_m : safety radius [m] used for the yardstick ``h_ref``.
    reference_gap_m : gap [m] at which aggressiveness ``kappa(h_ref)`` is compared.
    response : neighbour class -> ego style name; missing classes get the mirror rule.
    default : the ego's style while it has no converged estimate (default: the most
        conservative style, as in the paper's "no prediction" case).
    """

    styles: Mapping[str, ArrayLike]
    r_safe_m: float
    reference_gap_m: float = 15.0
    response: Mapping[str, str] = field(default_factory=dict)
    default: str | None = None

    def __post_init__(self) -> None:
        if not self.styles:
            raise ValueError("styles is empty: the table needs at least one named style")
        names = list(self.styles)
        alphas = [validate_alpha(self.styles[n], f"styles.{n}.alpha") for n in names]
        if not self.reference_gap_m > self.r_safe_m > 0:
            raise ValueError(
                f"reference_gap_m ({self.reference_gap_m}) must exceed r_safe_m ({self.r_safe_m}) > 0"
            )
        h_ref = self.reference_gap_m**2 - self.r_safe_m**2
        strength = np.array([kappa(a, h_ref) for a in alphas], dtype=np.float64)
        order = np.argsort(strength, kind="stable")  # conservative -> aggressive
        rank = np.empty(len(names), dtype=np.intp)
        rank[order] = np.arange(len(names))
        mirror = {names[k]: names[order[len(names) - 1 - rank[k]]] for k in range(len(names))}
        for cls, answer in self.response.items():
            for key, value in (("response key", cls), ("response value", answer)):
                if value not in self.styles:
                    raise ValueError(f"{key} {value!r} is not a style; styles are {names}")
        resolved = {**mirror, **dict(self.response)}
        default = self.default if self.default is not None else names[order[0]]
        if default not in self.styles:
            raise ValueError(f"default style {default!r} is not a style; styles are {names}")
        object.__setattr__(self, "_names", names)
        object.__setattr__(self, "_alphas", pad_alphas(alphas))
        object.__setattr__(self, "_log_strength", np.log(strength))
        object.__setattr__(self, "_h_ref", h_ref)
        object.__setattr__(self, "_answer", np.array([names.index(resolved[n]) for n in names]))
        object.__setattr__(self, "_default", names.index(default))

    @property
    def names(self) -> list[str]:
        """Style names, in the table's order (indices refer to this list)."""
        return list(self._names)

    @property
    def alphas(self) -> FloatArray:
        """``(n_styles, q)`` zero-padded alpha of every style."""
        return self._alphas.copy()

    @property
    def default_index(self) -> int:
        """Index of the style used before an estimate converges."""
        return int(self._default)

    def aggressiveness(self, alpha: ArrayLike) -> FloatArray:
        """``kappa(h_ref)`` [m^2/s] of each row of ``alpha`` (negative weights clipped to 0)."""
        a = np.clip(np.atleast_2d(np.asarray(alpha, dtype=np.float64)), 0.0, None)
        return kappa(a, full(a.shape[0], self._h_ref))

    def classify(self, alpha: ArrayLike) -> IntArray:
        """Index of the table style nearest to each estimated ``alpha`` (rows; NaN rows -> -1)."""
        strength = self.aggressiveness(np.nan_to_num(alpha, nan=0.0))
        bad = ~np.all(np.isfinite(np.atleast_2d(alpha)), axis=1) | ~(strength > 0)
        logs = np.log(np.where(bad, 1.0, strength))
        idx = np.argmin(np.abs(logs[:, None] - self._log_strength[None, :]), axis=1)
        return np.where(bad, -1, idx)

    def respond(self, alpha: ArrayLike, converged: ArrayLike | None = None) -> IntArray:
        """The ego's style index for each neighbour estimate (default where none or unconverged)."""
        alpha = np.atleast_2d(np.asarray(alpha, dtype=np.float64))
        choice = full(alpha.shape[0], self._default, dtype=self._answer.dtype)
        # Only converged estimates are classified: the others get the default whatever they say.
        sel = slice(None) if converged is None else np.asarray(converged, dtype=bool).nonzero()[0]
        cls = self.classify(alpha[sel])
        choice[sel] = np.where(cls >= 0, self._answer[np.maximum(cls, 0)], self._default)
        return choice
