"""Online estimation of a neighbour's driving style (its P-CBF ``alpha``) by ridge regression.

The observer watches a target ``j`` interacting with a vehicle ``k``. While ``j``'s P-CBF row for
``k`` is *active* (binding), ``j``'s acceleration satisfies it with equality,

    hdot_jk + alpha_j . H(h_jk) = 0,     hdot_jk = 2 dx . (v_j + a_j e_j dt - v_k),  dx = x_j - x_k,

computed as ``j`` computes it (``k`` keeps its velocity; ``a_j`` is ``j``'s observed change of speed over
the step). So with ``y = -hdot_jk`` every active sample gives one exact linear equation
``alpha_j . H(h) = y`` (see :func:`style_samples`).

Scaling
-------
Raw powers of ``h`` [m^2] span tens of decades, so each pair fits in its own units: with the pair's
reference ``h_ref`` (the ``h`` of its first informative sample) the features are
``z_p = (h / h_ref)^(2p-1)`` (computed as a power of the ratio, never as a ratio of powers), the target
``y / h_ref`` [1/s], and the normalised weights ``theta_p = alpha_p * h_ref^(2p-2)`` [1/s]. The ridge
penalty ``ridge * ||theta||^2`` is defined in these units; estimates are returned in the paper's units.

Information form
----------------
Each pair accumulates its information ``S = ridge I + sum z z^T`` and ``b = sum z y`` -- nothing that
can wind up the way a covariance with forgetting does -- kept in square-root form: an upper-triangular
``R`` with ``R^T R = S`` and ``r`` with ``R^T r = b``, updated by Givens rotations, one per basis term
and sample. The estimate solves ``R theta = r``. Forming ``S`` itself would square the condition
number (over a narrow range of ``h`` the columns of ``z`` are nearly collinear: ``cond(S)`` reaches
1e10 in ten samples), and lose six digits of an exact regression; the square-root form loses three.

Which samples are informative, from observations alone
------------------------------------------------------
A sample carries the equation above only if ``j``'s row for ``k`` was binding. The observer decides this
without knowing ``j``'s controller, in three gates:

1. *Possible*: finite, ``h > 0`` and ``y > 0`` (a binding row with ``h > 0`` has ``y = kappa(h) > 0``),
   and ``y`` not lost in rounding (``y >= significance * scale``, see :func:`style_samples`).
2. *Not saturated*: ``j``'s acceleration is not within ``saturation_tol`` of its acceleration limits
   (the limits of its vehicle type, which are known; its style is not). At a limit the row may be
   violated (braking) or slack (accelerating), so the equality does not hold.
3. *On the lower envelope*: while ``j`` obeys its rows, ``alpha_j . H(h) >= y`` holds for every sample,
   with equality exactly on the binding ones; free driving, or a row that is not ``j``'s binding one,
   lies strictly below. Samples that pass gates 1-2 go into a short ring buffer. A pair is
   *established* once its newest ``q + 1`` buffered samples fit one ``theta`` to a relative
   residual ``envelope_tol`` (a binding row persists over consecutive steps; ``q + 1`` samples of
   anything else fit ``q`` weights exactly only by accident); older buffered samples join the fit
   when they keep it exact. After that, each new sample is tested against the estimate: on the
   envelope -> accepted
   into ``S, b``; below -> rejected as not binding; above -> the estimate is contradicted (style
   change, or a non-binding sample slipped in), and the pair is re-established from its buffer.

Every sample enters the regression with weight ``1 / y`` (relative residuals): ``y`` spans decades as
``h`` does, and unweighted least squares would fit the far, large-``y`` samples and ignore the close
ones that matter. With exact data the accepted samples satisfy the linear model exactly, so the
regression is exact up to rounding and the (tiny) ridge, whatever the weights.

Convergence: a pair is *converged* once its estimate changed by less than ``converge_tol`` (relative,
in normalised units) over ``converge_updates`` consecutive accepted samples. A converged estimate is
frozen, as in the paper's Algorithm 1 (observe until converged, then act): later samples only monitor
it -- on the envelope they are counted as accepted, below it rejected, and one above it re-opens the
pair (re-established from the buffer), so a style change is still picked up.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._numpy import count_nonzero, full, in_sorted, row_dot, row_norm
from .braking import braking_rows, pair_inputs

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = [
    "EstimatorConfig",
    "SampleNoise",
    "StyleEstimator",
    "StyleSamples",
    "UpdateReport",
    "braking_style_samples",
    "style_samples",
    "unusable_samples",
]


class StyleSamples(NamedTuple):
    """Regression samples of target ``j`` against partner ``k``, as ``j`` computes them, with the
    moments of their observation noise (zero for exact observations)."""

    h: FloatArray  # [m^2] barrier h_jk
    y: FloatArray  # [m^2/s] -hdot_jk
    scale: FloatArray  # [m^2/s] size of the terms y is the difference of (its rounding scale)
    var_y: FloatArray | float = 0.0  # [m^4/s^2] variance of y from the noise of j's observed state
    var_h: FloatArray | float = 0.0  # [m^4] variance of h
    cov_yh: FloatArray | float = 0.0  # [m^4/s] their covariance (both move with j's position error)

    @property
    def noise(self) -> SampleNoise | None:
        """The noise moments for :meth:`StyleEstimator.update` (``None`` when exact)."""
        if not (_any(self.var_y) or _any(self.var_h)):
            return None
        return SampleNoise(self.var_y, self.var_h, self.cov_yh)


def _any(x: FloatArray | float) -> bool:
    """``np.any`` of an array or a number, without its wrapper."""
    return bool(x.any()) if isinstance(x, np.ndarray) else bool(x)


class SampleNoise(NamedTuple):
    """Variances of a sample's ``y`` and ``h`` and their covariance (see :func:`style_samples`)."""

    var_y: FloatArray | float
    var_h: FloatArray | float
    cov_yh: FloatArray | float


def style_samples(
    x_j: ArrayLike,
    v_j: ArrayLike,
    heading_j: ArrayLike,
    a_j: ArrayLike,
    x_k: ArrayLike,
    v_k: ArrayLike,
    r_safe: ArrayLike,
    dt: float,
    position_noise_m: float = 0.0,
    speed_noise_mps: float = 0.0,
) -> StyleSamples:
    """Regression samples ``(h_jk, y_jk = -hdot_jk)`` as target ``j`` computes them.

    ``x``, ``v``, ``heading`` have shape ``(s, 2)`` [m, m/s, unit]; ``a_j`` (s,) is ``j``'s realised
    acceleration over the step [m/s^2]; ``dt`` the control step [s]. ``scale = 2 |dx| (|v_j'| +
    |v_k|)`` bounds the terms whose difference is ``y``: where ``y`` is tiny next to it (steady
    following at the boundary), ``y`` is mostly rounding and the estimator does not use it.

    Noise. ``x_k, v_k`` are taken to be what ``j`` itself perceived of ``k`` (the same broadcast
    message the observer receives), so the observation error is ``j``'s alone: its position has
    independent Gaussian errors of ``position_noise_m`` [m] per axis and its speed after the step
    ``|v_j'|`` one of ``speed_noise_mps`` [m/s]. To first order, with ``g = v_j' - v_k``,

        dy = -2 (dx_err . g) - 2 (dx . e_j) dv_err,     dh = 2 (dx . dx_err),

    so ``var_y = 4 s_x^2 |g|^2 + 4 s_v^2 (dx . e_j)^2``, ``var_h = 4 s_x^2 |dx|^2`` and
    ``cov_yh = -4 s_x^2 (dx . g)``.
    """
    dx = np.asarray(x_j, dtype=np.float64) - np.asarray(x_k, dtype=np.float64)
    e_j = np.asarray(heading_j, dtype=np.float64)
    v_next = np.asarray(v_j, dtype=np.float64) + np.asarray(a_j, dtype=np.float64)[..., None] * dt * e_j
    v_k = np.asarray(v_k, dtype=np.float64)
    dist2 = row_dot(dx, dx)
    h = dist2 - np.asarray(r_safe, dtype=np.float64) ** 2
    y = -2.0 * row_dot(dx, v_next - v_k)
    dist = np.sqrt(dist2)
    scale = 2.0 * dist * (row_norm(v_next) + row_norm(v_k))
    if not (position_noise_m > 0 or speed_noise_mps > 0):
        return StyleSamples(h, y, scale)
    g = v_next - v_k
    sx2, sv2 = float(position_noise_m) ** 2, float(speed_noise_mps) ** 2
    along = row_dot(dx, e_j)
    var_y = 4.0 * sx2 * row_dot(g, g) + 4.0 * sv2 * along**2
    var_h = 4.0 * sx2 * dist**2
    cov_yh = -4.0 * sx2 * row_dot(dx, g)
    return StyleSamples(h, y, scale, var_y, var_h, cov_yh)


def braking_style_samples(
    x_j: ArrayLike,
    v_j: ArrayLike,
    heading_j: ArrayLike,
    a_j: ArrayLike,
    x_k: ArrayLike,
    v_k: ArrayLike,
    r: ArrayLike,
    decel_j: ArrayLike,
    decel_k: ArrayLike,
    a_max_j: ArrayLike,
    dt: float,
    ballistic: bool,
    position_noise_m: float = 0.0,
    speed_noise_mps: float = 0.0,
) -> StyleSamples:
    """Regression samples ``(h_jk, y_jk)`` of a target ``j`` that runs the braking barrier
    (:mod:`sumo_pcbf.braking`) against a partner ``k`` ahead of it: ``h`` [m] the barrier and

        y = (h - chord(a_j)) / dt                                                       [m/s]

    where ``chord`` is the left side of ``j``'s style row (the barrier after the step with ``k``
    keeping its speed, as the row's chord over ``[-min(b_j, b_k), a_max_j]``): where that row binds,
    ``chord(a_j) = h - dt kappa(h)`` and ``y = kappa(h)``; elsewhere ``y < kappa(h)``, as for the
    paper's barrier. ``x``, ``v`` have shape ``(s, 2)``; ``a_j`` (s,) is ``j``'s acceleration over the
    step [m/s^2]; ``decel_*`` the vehicles' hardest braking [m/s^2].

    Noise (``j``'s alone, as in :func:`style_samples`): its position has independent errors of
    ``position_noise_m`` per axis, its speed at the step and after it independent errors of
    ``speed_noise_mps``. The moments are propagated to first order by central differences.
    """
    x_j = np.asarray(x_j, dtype=np.float64)
    e_j = np.asarray(heading_j, dtype=np.float64)
    speed = np.sqrt(row_dot(np.asarray(v_j, dtype=np.float64), np.asarray(v_j, dtype=np.float64)))
    after = speed + np.asarray(a_j, dtype=np.float64) * dt
    b_k = np.asarray(decel_k, dtype=np.float64)
    a_lo = -np.minimum(np.asarray(decel_j, dtype=np.float64), b_k)
    a_hi = np.asarray(a_max_j, dtype=np.float64)

    def sample(x, v, v_next):
        p = pair_inputs(x, v[:, None] * e_j, x_k, v_k, r)
        rows = braking_rows(
            *p[:3], decel_j, b_k, *p[3:], np.zeros((x.shape[0], 1)), a_lo, a_hi, dt, ballistic
        )
        # With alpha = 0 the row's target is h itself: d = chord(a_lo) - m a_lo - h, so
        # chord(a) = d + h - c a and y = (c a - d) / dt.
        accel = (v_next - v) / dt
        return rows.h, (rows.c * accel - rows.d) / dt, p

    h, y, p = sample(x_j, speed, after)
    terms = np.abs(p.gap) + p.speed_e * p.speed_e / (2.0 * -a_lo) + p.speed_o * p.speed_o / (2.0 * b_k)
    scale = (terms + (p.speed_e + p.speed_o) * dt) / dt
    if not (position_noise_m > 0 or speed_noise_mps > 0):
        return StyleSamples(h, y, scale)
    var_y = np.zeros_like(y)
    var_h = np.zeros_like(h)
    cov = np.zeros_like(h)
    eps_x, eps_v = 1e-4, 1e-5
    for axis in range(2):
        step = np.zeros_like(x_j)
        step[:, axis] = eps_x
        hp, yp, _ = sample(x_j + step, speed, after)
        hm, ym, _ = sample(x_j - step, speed, after)
        gh, gy = (hp - hm) / (2 * eps_x), (yp - ym) / (2 * eps_x)
        var_h += gh * gh * position_noise_m**2
        var_y += gy * gy * position_noise_m**2
        cov += gh * gy * position_noise_m**2
    for which in range(2):
        dv = eps_v if which == 0 else 0.0
        dn = eps_v if which == 1 else 0.0
        hp, yp, _ = sample(x_j, speed + dv, after + dn)
        hm, ym, _ = sample(x_j, speed - dv, after - dn)
        gh, gy = (hp - hm) / (2 * eps_v), (yp - ym) / (2 * eps_v)
        var_h += gh * gh * speed_noise_mps**2
        var_y += gy * gy * speed_noise_mps**2
        cov += gh * gy * speed_noise_mps**2
    return StyleSamples(h, y, scale, var_y, var_h, cov)


NOISY_CONTRADICTIONS = 5
"""Noisy samples above an estimate in a row (no other usable sample of the pair in between) that
contradict it."""

NOISY_SATURATION_MARGIN = 1.0
"""[m/s^2] with noisy speeds, a sample whose short-window acceleration is within this of the
target's hardest braking counts as saturated (binding rows rarely brake that hard; measured on the
paper's prediction trials at 0.01 m noise: saturation onsets otherwise leaked into the fits)."""


def unusable_samples(
    a_step: ArrayLike,
    v_next: ArrayLike,
    h: ArrayLike,
    settle_band_m2: ArrayLike,
    a_lo: ArrayLike,
    a_hi: ArrayLike,
    saturation_tol: float,
    noise_sigmas: float = 3.0,
    a_smooth: ArrayLike | None = None,
    a_smooth_se: ArrayLike = 0.0,
    speed_noise_mps: float = 0.0,
) -> BoolArray:
    """Samples the estimator must not use, judged from the observations alone.

    ``a_step`` [m/s^2]: the target's speed change over the sampled step / dt; ``v_next`` [m/s] its
    speed after it; ``h`` [m^2] the sample's barrier and ``settle_band_m2`` the band above 0 in
    which a target settled on its boundary sits; ``a_lo, a_hi`` its vType's acceleration limits.

    Exact observations: a target at a limit (within ``saturation_tol``), coasting at exactly zero
    acceleration (cruising, not yielding: at 0.01 s steps a few such samples fit q weights to 1e-9
    by accident), stopped (it could not brake as hard as its rows asked: SUMO keeps ``v >= 0``),
    or settled on its boundary (``y`` is then the discrete-time residual of steady following).

    Noisy speeds (``a_smooth`` (s, 4): the target's acceleration estimated over a window around
    the step, over its half before the step, over a short window on the step and over its half
    after, with standard errors ``a_smooth_se`` (4,), :func:`sumo_pcbf.observation.gate_slopes`):
    only braking is told apart from free driving, so a sample is used only while the window's and
    its first half's accelerations are below ``-band`` (a binding row against a vehicle the target
    closes on slows it down) and neither the short window's nor the last half's is within
    ``max(band, NOISY_SATURATION_MARGIN)`` of ``a_lo``, with ``band =
    noise_sigmas * se + saturation_tol``; a target counts as stopped below ``noise_sigmas *
    speed_noise_mps``.
    """
    a_step = np.asarray(a_step, dtype=np.float64)
    v_next = np.asarray(v_next, dtype=np.float64)
    if a_smooth is None:
        out = StyleEstimator.saturated(a_step, a_lo, a_hi, saturation_tol)
        out |= np.abs(a_step) < 1e-9
    else:
        # Columns: the whole window, the half before the step, a short window on the step, the
        # half after it.
        a_s = np.asarray(a_smooth, dtype=np.float64).reshape(-1, 4)
        se = np.asarray(a_smooth_se, dtype=np.float64).reshape(-1)
        band = noise_sigmas * se + saturation_tol
        # Braking over the window and already before the step: a window that straddles the
        # onset of braking (cruising, then a row binds) would pass on the whole window alone.
        braking = (a_s[:, 0] < -band[0]) & (a_s[:, 1] < -band[1])
        # At the hardest braking on the step itself (a saturated target's row does not hold).
        # The short window still blurs the onset of saturation over its length, hence at least
        # NOISY_SATURATION_MARGIN from the limit.
        lo = np.asarray(a_lo, dtype=np.float64).reshape(-1)
        at_limit = a_s[:, 2] <= lo + max(band[2], NOISY_SATURATION_MARGIN)
        # About to brake at the limit: the onset of saturation, which the short window blurs.
        at_limit |= a_s[:, 3] <= lo + max(band[3], NOISY_SATURATION_MARGIN)
        out = ~braking | at_limit | ~np.all(np.isfinite(a_s), axis=1)
    out |= v_next <= max(1e-9, noise_sigmas * speed_noise_mps)
    out |= np.asarray(h) < np.asarray(settle_band_m2)
    return out


@dataclass(frozen=True)
class EstimatorConfig:
    """Settings of :class:`StyleEstimator` (units in brackets).

    q : number of basis terms fitted (``H = [h, ..., h^(2q-1)]``).
    ridge : ridge penalty in normalised units (added to the diagonal of ``S``).
    envelope_tol : relative residual under which a sample counts as on the envelope (binding).
    saturation_tol : [m/s^2] distance from an acceleration limit under which ``j`` is saturated.
    significance : smallest ``y / scale`` used; below it ``y`` has lost too many digits to rounding.
    window : ring-buffer length used to establish (and re-establish) a pair.
    max_wait : most new samples a pair without an estimate waits between two attempts to establish
        (the wait starts at ``q + 1`` and doubles after each failed attempt).
    max_partners : largest number of partners per target and step that establishing a pair
        untangles (its seeds take every 1st, 2nd, ... newest sample).
    converge_tol, converge_updates : the convergence criterion (see the module docstring).
    noise_sigmas : with noisy observations, how many standard deviations of a sample's
        noise-propagated residual still count as on the envelope.
    converge_rel_se : with noisy observations, the largest relative standard error of the
        estimated ``kappa`` at ``reference_h`` at which an estimate may count as converged.
    reference_h : [m^2] where the estimate's uncertainty is judged: the barrier value the
        estimate is used at (the adaptive rule's reference gap); ``None``: each pair's own
        ``h_ref`` (the middle of its data).
    """

    q: int = 3
    ridge: float = 1e-18
    envelope_tol: float = 1e-9
    saturation_tol: float = 1e-3
    significance: float = 1e-6
    window: int = 24
    max_wait: int = 4
    max_partners: int = 3
    converge_tol: float = 1e-6
    converge_updates: int = 3
    noise_sigmas: float = 3.0
    converge_rel_se: float = 0.02
    reference_h: float | None = None

    def __post_init__(self) -> None:
        if not (isinstance(self.q, int) and 1 <= self.q <= 6):
            raise ValueError(f"q must be an integer in [1, 6], got {self.q!r}")
        if not self.ridge > 0:
            raise ValueError(f"ridge must be > 0 (it keeps the information invertible), got {self.ridge!r}")
        if not 0 < self.envelope_tol < 1:
            raise ValueError(f"envelope_tol must be in (0, 1), got {self.envelope_tol!r}")
        if not self.saturation_tol >= 0:
            raise ValueError(f"saturation_tol must be >= 0, got {self.saturation_tol!r}")
        if not (isinstance(self.window, int) and self.window >= self.q + 1):
            raise ValueError(f"window must be an integer >= q + 1 = {self.q + 1}, got {self.window!r}")
        if not (isinstance(self.max_wait, int) and self.max_wait >= 1):
            raise ValueError(f"max_wait must be an integer >= 1, got {self.max_wait!r}")
        if not (isinstance(self.max_partners, int) and self.max_partners >= 1):
            raise ValueError(f"max_partners must be an integer >= 1, got {self.max_partners!r}")
        if not self.converge_tol > 0:
            raise ValueError(f"converge_tol must be > 0, got {self.converge_tol!r}")
        if not (isinstance(self.converge_updates, int) and self.converge_updates >= 1):
            raise ValueError(f"converge_updates must be an integer >= 1, got {self.converge_updates!r}")
        if not self.noise_sigmas > 0:
            raise ValueError(f"noise_sigmas must be > 0, got {self.noise_sigmas!r}")
        if not 0 < self.converge_rel_se < 1:
            raise ValueError(f"converge_rel_se must be in (0, 1), got {self.converge_rel_se!r}")
        if self.reference_h is not None and not self.reference_h > 0:
            raise ValueError(f"reference_h must be > 0 or None, got {self.reference_h!r}")


@dataclass(frozen=True)
class UpdateReport:
    """What one :meth:`StyleEstimator.update` did with each sample and pair."""

    accepted: BoolArray  # (s,) sample entered S, b (directly or by (re-)establishment)
    gated: BoolArray  # (s,) sample passed gates 1-2 (possible, not saturated)
    updated_slots: IntArray  # pairs whose estimate changed in this update


def _power_columns(ratio: FloatArray, q: int) -> FloatArray:
    """``[r, r^3, ..., r^(2q-1)]`` along a new first axis, shape ``(q, *ratio.shape)``."""
    r2 = ratio * ratio
    out = np.empty((q, *ratio.shape))
    out[0] = ratio
    for p in range(1, q):
        np.multiply(out[p - 1], r2, out=out[p])
    return out


def _powers(ratio: FloatArray, q: int) -> FloatArray:
    """``[r, r^3, ..., r^(2q-1)]`` along a new last axis (C-contiguous: einsum sums a contiguous
    and a strided operand in different orders, and its callers' results would move in the last
    bits)."""
    return np.ascontiguousarray(np.moveaxis(_power_columns(ratio, q), 0, -1))


# -- small systems, one vector operation per matrix entry -----------------------------------------
# Every pair holds a q x q system (q <= 6). Stacked as (n, q, q), numpy's batched routines and
# einsum cost several microseconds a call whatever n, and a column of a stack is a strided view;
# as contiguous columns (q, q, n) the substitutions and rotations below are a few dozen vector
# operations over all pairs. The products are the same; sums of three or more terms are taken in
# order, where einsum may pair them otherwise, so they can differ from it in the last bit.


def _columns(a: FloatArray) -> FloatArray:
    """A stack ``(n, ...)`` as contiguous columns ``(..., n)``."""
    return a.transpose(*range(1, a.ndim), 0).copy()


def _dot_columns(a: FloatArray, b: FloatArray) -> FloatArray:
    """``sum_p a[p] * b[p]`` over the first axis (``einsum("sq,sq->s")`` of the stacks)."""
    acc = a[0] * b[0]
    for p in range(1, a.shape[0]):
        acc += a[p] * b[p]
    return acc


def _back_substitute(Rc: FloatArray, rc: FloatArray) -> FloatArray:
    """``R theta = r`` for upper-triangular ``R``, in columns: ``Rc (q, q, n)``, ``rc (q, n)``."""
    q = rc.shape[0]
    theta = np.empty_like(rc)
    for p in range(q - 1, -1, -1):
        acc = rc[p]
        if p + 1 < q:
            acc = acc - _dot_columns(Rc[p, p + 1 :], theta[p + 1 :])
        np.divide(acc, Rc[p, p], out=theta[p])
    return theta


def _forward_substitute(Rc: FloatArray, wc: FloatArray) -> FloatArray:
    """``R^T u = w`` for upper-triangular ``R``, in columns: ``Rc (q, q, n)``, ``wc (q, n)``."""
    q = wc.shape[0]
    u = np.empty_like(wc)
    for p in range(q):
        acc = wc[p]
        if p:
            acc = acc - _dot_columns(Rc[:p, p], u[:p])
        np.divide(acc, Rc[p, p], out=u[p])
    return u


def _rotate_columns(Rc: FloatArray, rc: FloatArray, wc: FloatArray, target: FloatArray) -> None:
    """Add the rows ``(w, target)`` to ``(R, r)`` in place by one Givens rotation per term."""
    q = rc.shape[0]
    z = list(wc)
    y = target
    for p in range(q):
        # R's diagonal never vanishes (the ridge floor), so the rotation is defined.
        inv = 1.0 / np.hypot(Rc[p, p], z[p])
        cos = Rc[p, p] * inv
        sin = z[p] * inv
        Rc[p, p] = cos * Rc[p, p] + sin * z[p]  # the row's own term rotates to 0: not kept
        for k in range(p + 1, q):
            Rk = Rc[p, k]
            rotated = cos * Rk + sin * z[k]
            z[k] = cos * z[k] - sin * Rk
            Rk[...] = rotated
        rp = rc[p]
        rotated = cos * rp + sin * y
        if p + 1 < q:  # the row's last residual is not needed
            y = cos * y - sin * rp
        rp[...] = rotated


def _row_median(x: FloatArray, valid: BoolArray) -> FloatArray:
    """Median of each row's valid entries (1.0 for a row without any): ``np.nanmedian`` of the
    masked rows, without its per-call cost (a sort and two picks)."""
    count = valid.sum(axis=1)
    ordered = np.sort(np.where(valid, x, np.inf), axis=1)
    rows = np.arange(x.shape[0])
    low = ordered[rows, np.maximum(count - 1, 0) // 2]
    high = ordered[rows, count // 2 - (count == 0)]
    median = (low + high) / 2.0
    return np.where((count > 0) & np.isfinite(median), median, 1.0)


def _group_ranks(slots: IntArray) -> tuple[IntArray, IntArray, BoolArray]:
    """Stable sort order of ``slots``, each entry's rank within its slot, and group starts.

    ``rank[i]`` is how many earlier entries (in call order) share ``slots[i]``; ``first`` marks the
    first entry of each slot in sorted order.
    """
    order = np.argsort(slots, kind="stable")
    so = slots[order]
    first = np.empty(so.size, dtype=bool)
    first[:1] = True
    np.not_equal(so[1:], so[:-1], out=first[1:])
    idx = np.arange(so.size)
    rank_sorted = idx - np.maximum.accumulate(np.where(first, idx, 0))
    rank = np.empty_like(rank_sorted)
    rank[order] = rank_sorted
    return order, rank, first


def _nonneg_solve(R: FloatArray, r: FloatArray) -> FloatArray:
    """``argmin ||R theta - r||`` subject to ``theta >= 0`` for a stack of small systems.

    A P-CBF style has non-negative weights. Exact data meet that by themselves; noisy data over a
    narrow range of ``h`` do not (nearly collinear features: large weights of opposite signs that
    cancel where the data are and blow up elsewhere). Every support of the weights is tried (``2^q
    - 1`` of them, ``q <= 6``), each by its normal equations, and the best non-negative one kept.
    """
    m, q = r.shape
    best = np.zeros((m, q))
    best_cost = np.einsum("sk,sk->s", r, r)  # theta = 0
    for mask in range(1, 2**q):
        cols = [p for p in range(q) if mask >> p & 1]
        Rs = R[:, :, cols]
        G = np.einsum("skp,skq->spq", Rs, Rs)
        b = np.einsum("skp,sk->sp", Rs, r)
        with np.errstate(all="ignore"):
            try:
                th = np.linalg.solve(G, b[..., None])[..., 0]
            except np.linalg.LinAlgError:
                continue
        resid = np.einsum("skp,sp->sk", Rs, th) - r
        cost = np.einsum("sk,sk->s", resid, resid)
        better = np.all(th >= 0, axis=1) & np.isfinite(cost) & (cost < best_cost)
        if count_nonzero(better):
            padded = np.zeros((int(better.sum()), q))
            padded[:, cols] = th[better]
            best[better] = padded
            best_cost[better] = cost[better]
    return best


class StyleEstimator:
    """Style estimates for many (observer, target) pairs, updated in one vectorised call per step.

    Pairs are addressed by integer *slots* obtained from :meth:`slots` (``observer_uid``,
    ``target_uid`` -> slot); the state of all pairs lives in arrays.
    """

    def __init__(self, config: EstimatorConfig | None = None, capacity: int = 64) -> None:
        self.config = config or EstimatorConfig()
        self._keys = np.zeros(0, dtype=np.int64)  # sorted pair keys
        self._key_slot = np.zeros(0, dtype=np.intp)  # slot of each sorted key
        self._n = 0  # slots handed out so far (the high-water mark; freed ones are reused first)
        self._free = np.zeros(0, dtype=np.intp)  # released slots, reused before new ones
        self._pairs_seen = 0
        self._partners_seen = 1
        self._alloc(max(capacity, 1))

    # -- storage -----------------------------------------------------------------------------
    def _alloc(self, cap: int) -> None:
        q, w = self.config.q, self.config.window
        old = getattr(self, "_cap", 0)
        fields = {
            "R": (cap, q, q),
            "r": (cap, q),
            "theta": (cap, q),
            "h_ref": (cap,),
            "n_used": (cap,),
            "established": (cap,),
            "noisy": (cap,),
            "above_run": (cap,),
            "stable": (cap,),
            "buf_h": (cap, w),
            "buf_y": (cap, w),
            "buf_s": (cap, w),
            "buf_n": (cap,),
            "buf_pos": (cap,),
            "since": (cap,),
            "wait": (cap,),
            "observer": (cap,),
            "target": (cap,),
        }
        dtypes = {
            "n_used": np.int64,
            "stable": np.int64,
            "buf_n": np.int64,
            "buf_pos": np.int64,
            "since": np.int64,
            "wait": np.int64,
            "established": bool,
            "noisy": bool,
            "above_run": np.int64,
            "observer": np.int64,
            "target": np.int64,
        }
        for name, shape in fields.items():
            arr = np.zeros(shape, dtype=dtypes.get(name, np.float64))
            if name == "wait":
                arr[:] = q + 1
            if name == "R":
                arr[:] = np.sqrt(self.config.ridge) * np.eye(q)
            if old:
                arr[:old] = getattr(self, "_" + name)[:old]
            setattr(self, "_" + name, arr)
        # Flat views of the stacks (all C-contiguous from np.zeros), for one-index scatters: a
        # two-index or row scatter into a stack costs several times a flat one.
        self._R_rows = self._R.reshape(cap, q * q)
        self._buffers_flat = tuple(getattr(self, name).reshape(-1) for name in ("_buf_h", "_buf_y", "_buf_s"))
        self._cap = cap

    @property
    def n_pairs(self) -> int:
        """Number of (observer, target) pairs seen so far (released ones included)."""
        return self._pairs_seen

    @property
    def n_active(self) -> int:
        """Number of pairs holding a slot now (seen and not released)."""
        return int(self._keys.size)

    def slots(self, observer: ArrayLike, target: ArrayLike) -> IntArray:
        """Slots of the given (observer, target) integer-id pairs, creating new ones as needed.

        Ids must be in ``[0, 2^31)``. Vectorised: a sorted key array and ``searchsorted``.
        """
        obs = np.asarray(observer, dtype=np.int64).reshape(-1)
        tgt = np.asarray(target, dtype=np.int64).reshape(-1)
        keys = (obs << 31) | tgt
        pos = np.searchsorted(self._keys, keys)
        found = pos < self._keys.size
        found[found] = self._keys[pos[found]] == keys[found]
        if count_nonzero(found) < found.size:
            new_keys, first = np.unique(keys[~found], return_index=True)
            n_new = new_keys.size
            reused = self._free[:n_new]
            self._free = self._free[reused.size :]
            fresh = n_new - reused.size
            if self._n + fresh > self._cap:
                cap = self._cap
                while cap < self._n + fresh:
                    cap *= 2
                self._alloc(cap)
            new_slots = np.concatenate([reused, np.arange(self._n, self._n + fresh, dtype=np.intp)])
            self._observer[new_slots] = obs[~found][first]
            self._target[new_slots] = tgt[~found][first]
            self._n += fresh
            self._pairs_seen += n_new
            merged = np.concatenate([self._keys, new_keys])
            merged_slots = np.concatenate([self._key_slot, new_slots])
            order = np.argsort(merged, kind="stable")
            self._keys, self._key_slot = merged[order], merged_slots[order]
            pos = np.searchsorted(self._keys, keys)
        return self._key_slot[pos]

    def release(self, gone: ArrayLike) -> int:
        """Free the slots of every pair whose observer or target id is in ``gone`` (vehicles that
        left the network), for reuse by new pairs; returns how many were freed.

        Memory then follows the pairs alive at once, not every pair of a long run. A released
        pair that is seen again starts from scratch.
        """
        gone_ids = np.asarray(gone, dtype=np.int64).reshape(-1)
        if not gone_ids.size or not self._keys.size:
            return 0
        slot = self._key_slot
        drop = np.isin(self._observer[slot], gone_ids) | np.isin(self._target[slot], gone_ids)
        if not count_nonzero(drop):
            return 0
        freed = slot[drop]
        self.forget(freed)
        self._observer[freed] = -1
        self._target[freed] = -1
        self._keys, self._key_slot = self._keys[~drop], slot[~drop]
        self._free = np.concatenate([self._free, np.sort(freed)])
        return int(freed.size)

    def forget(self, slots: ArrayLike) -> None:
        """Reset the given pairs to no data (their slots stay assigned to the same pairs)."""
        s = np.asarray(slots, dtype=np.intp)
        names = ("R", "r", "theta", "h_ref", "n_used", "stable", "buf_n", "buf_pos", "since")
        for name in (*names, "above_run"):
            getattr(self, "_" + name)[s] = 0
        self._R[s] = np.sqrt(self.config.ridge) * np.eye(self.config.q)
        self._established[s] = False
        self._noisy[s] = False
        self._wait[s] = self.config.q + 1

    # -- update ------------------------------------------------------------------------------
    def update(
        self,
        slots: ArrayLike,
        h: ArrayLike,
        y: ArrayLike,
        saturated: ArrayLike | None = None,
        scale: ArrayLike | None = None,
        noise: SampleNoise | None = None,
    ) -> UpdateReport:
        """Feed one step's samples; several samples may belong to one slot.

        ``h`` [m^2], ``y = -hdot`` [m^2/s], ``scale`` and ``noise`` (the samples' noise moments,
        ``None`` for exact observations) from :func:`style_samples`; ``saturated`` (bool) marks
        samples where the target was at an acceleration limit (see :meth:`saturated`). Samples
        with ``y < significance * scale`` are dropped as rounding.
        """
        cfg = self.config
        q = cfg.q
        slots = np.asarray(slots, dtype=np.intp).reshape(-1)
        h = np.asarray(h, dtype=np.float64).reshape(-1)
        y = np.asarray(y, dtype=np.float64).reshape(-1)
        sat = (
            np.zeros(h.size, dtype=bool)
            if saturated is None
            else np.asarray(saturated, dtype=bool).reshape(-1)
        )
        gated = np.isfinite(h) & np.isfinite(y) & (h > 0) & (y > 0) & ~sat
        if scale is not None:
            gated &= y >= cfg.significance * np.asarray(scale, dtype=np.float64).reshape(-1)
        accepted = np.zeros(h.size, dtype=bool)
        if not count_nonzero(gated):
            return UpdateReport(accepted, gated, np.zeros(0, dtype=np.intp))

        if noise is not None:
            gated &= self._most_binding(slots, h, y, gated)
        gi = gated.nonzero()[0]
        gs, gh, gy = slots[gi], h[gi], y[gi]
        # A pair's reference h is its first informative sample's h.
        fresh = self._h_ref[gs] == 0
        if count_nonzero(fresh):
            first_slot, first_idx = np.unique(gs[fresh], return_index=True)
            self._h_ref[first_slot] = gh[fresh][first_idx]
        gt = self._tolerance_scale(gs, gh, gy, noise, gi, h.size)
        if noise is not None:
            self._noisy[gs] = True
        if self._distinct(gs):  # the usual case: one sample per pair
            rank = np.zeros(gs.size, dtype=np.intp)
            self._push(gs, gh, gy, gt)
        else:
            order, rank, first = _group_ranks(gs)
            # Targets met with several partners in one step need strided seeds (see _establish).
            self._partners_seen = max(self._partners_seen, int(rank.max()) + 1)
            self._push(gs, gh, gy, gt, order, rank, first)

        est = self._established[gs]
        frozen = est & (self._stable[gs] >= cfg.converge_updates)
        learning = est & ~frozen
        href = self._h_ref[gs]
        zc = _power_columns(gh / href, q)
        yn, tn = gy / href, gt / href
        rel = full(gi.size, np.inf)
        columns = None  # R and theta of the established samples' pairs, as columns
        if count_nonzero(est):
            # Standardised prediction error of the weighted row w = z / t against the pair's
            # fit: e / sqrt(1 + w^T S^-1 w). It is the rise in the fit's residual norm if the
            # sample joined, so a binding sample passes even where the estimate extrapolates
            # poorly (a direction the data have not pinned down yet), and any other fails. A
            # converged estimate is frozen (the paper's Algorithm 1 stops learning then) and
            # samples only monitor it, by the same measure: far below the h it was fitted at, an
            # exact binding sample misses it by more than the tolerance (measured: 1.5e-9 at
            # h = 43 m^2 from a fit at 11000-13000 m^2), which is no contradiction (the estimate
            # was lost and re-established from samples at one h).
            every = count_nonzero(est) == est.size
            se = gs if every else gs[est]
            tn_e = tn if every else tn[est]
            wz = (zc if every else zc[:, est]) / tn_e
            yz = (yn if every else yn[est]) / tn_e
            theta = _columns(self._theta.take(se, axis=0))
            e = yz - _dot_columns(wz, theta)
            Rc = _columns(self._R.take(se, axis=0))
            u = _forward_substitute(Rc, wz)
            std = e / np.sqrt(1.0 + _dot_columns(u, u))
            columns = (Rc, theta, wz, yz)
            noisy = gt[est] > gy[est] * (1.0 + 1e-9)
            # A noisy sample is judged by its plain residual where it lies above the estimate of
            # a learning pair (the binding samples are the envelope, so a fit below one of them
            # was made of rows that did not bind, however poorly the fit knows that h), and
            # always against a frozen one.
            plain = noisy & (frozen[est] | (e > cfg.envelope_tol))
            rel[est] = np.where(plain, e, std)
        on_env = learning & (np.abs(rel) <= cfg.envelope_tol)
        monitored = frozen & (np.abs(rel) <= cfg.envelope_tol)
        accepted[gi[monitored]] = True
        above = est & (rel > cfg.envelope_tol)
        noisy_sample = gt > gy * (1.0 + 1e-9)
        if count_nonzero(noisy_sample):
            # A noisy sample above the estimate contradicts it only as part of a run: a single
            # one is more likely a saturated step the gates let through (the onset of braking at
            # the limit) than a change of style, which persists.
            self._above_run[gs[~above]] = 0  # a gated sample on or below the estimate ends a run
            np.add.at(self._above_run, gs[above & noisy_sample], 1)
            above &= ~noisy_sample | (self._above_run[gs] >= NOISY_CONTRADICTIONS)

        touched = []
        rotated = None
        if count_nonzero(on_env):
            s_on = gs[on_env]
            # Keep features near 1: move a pair's units when h drifted a decade from h_ref.
            ratio = gh[on_env] / href[on_env]
            drift = (ratio > 10.0) | (ratio < 0.1)
            if count_nonzero(drift):
                moved, first = np.unique(s_on[drift], return_index=True)
                self._rescale(moved, gh[on_env][drift][first])
                href = self._h_ref[gs]
                zc = _power_columns(gh / href, q)
                yn, tn = gy / href, gt / href
                columns = None
            # Every established sample on the envelope, one per pair (the usual learning step):
            # the pairs' R and weighted rows formed for the test above are the ones to rotate in.
            reuse = columns is not None and s_on.size == se.size and not count_nonzero(rank)
            if reuse:
                Rc, _, w_on, y_on = columns
            else:
                Rc, w_on, y_on = None, zc[:, on_env] / tn[on_env], yn[on_env] / tn[on_env]
            rotated = self._rotate_in(s_on, w_on, y_on, rank[on_env], Rc)
            if not reuse:
                columns = None
            np.add.at(self._n_used, s_on, 1)
            accepted[gi[on_env]] = True
            touched.append(s_on if rank.max(initial=0) == 0 else np.unique(s_on))

        # Pairs to (re-)establish from their buffers: contradicted ones, and pairs without an
        # estimate that gathered enough new samples since their last attempt. The wait doubles
        # after each failed attempt (up to the window), so pairs that never interact bindingly
        # (free driving behind a slower car, say) cost little.
        contra = np.unique(gs[above]) if count_nonzero(above) else gs[:0]
        pending = gs[~est & (rank == 0)]  # one sample per slot
        pending = pending[(self._buf_n[pending] >= q + 1) & (self._since[pending] >= self._wait[pending])]
        candidates = np.union1d(contra, pending) if contra.size else np.sort(pending)
        if candidates.size:
            ok = self._establish(candidates)
            self._since[candidates] = 0
            self._wait[candidates] = np.where(ok, q + 1, np.minimum(2 * self._wait[candidates], cfg.max_wait))
            if count_nonzero(ok):
                touched.append(candidates[ok])
                # Samples of this step that ended up in a fresh fit count as accepted.
                refit = in_sorted(gs, candidates[ok])
                accepted[gi[refit]] = True
            # A contradicted pair that cannot be re-established loses its estimate.
            lost = in_sorted(candidates, contra) & ~ok
            self._established[candidates[lost]] = False

        if len(touched) > 1:
            updated = np.unique(np.concatenate(touched))
        else:
            updated = touched[0] if touched else np.zeros(0, np.intp)
        if updated.size:
            if rotated is not None and updated is s_on:  # nothing else changed: solve what was rotated
                self._solve(updated, *rotated, None if columns is None else columns[1])
            else:
                self._solve(updated)
        return UpdateReport(accepted, gated, updated)

    def _most_binding(self, slots: IntArray, h: FloatArray, y: FloatArray, gated: BoolArray) -> BoolArray:
        """With noisy samples, one sample per pair and step: the partner whose row is nearest to
        binding, ``(y - kappa(h)) / y`` largest (``y / h`` before the pair has an estimate). A target has
        one row binding at a time; its other partners' samples lie below the envelope by less
        than the noise can tell apart when they are near, and would bias the fit."""
        score = full(h.size, -np.inf)
        g = gated.nonzero()[0]
        gs = slots[g]
        with np.errstate(divide="ignore", invalid="ignore"):
            sc = y[g] / h[g]
            est = self._established[gs]
            if count_nonzero(est):
                se = gs[est]
                z = _powers(h[g][est] / self._h_ref[se], self.config.q)
                kap = np.einsum("sq,sq->s", z, self._theta[se]) * self._h_ref[se]
                sc[est] = (y[g][est] - kap) / np.maximum(y[g][est], 1e-300)
        score[g] = sc
        best = full(self._cap, -np.inf)
        np.maximum.at(best, gs, score[g])
        keep = np.zeros(h.size, dtype=bool)
        keep[g] = score[g] >= best[gs]
        return keep

    def _tolerance_scale(
        self, gs: IntArray, gh: FloatArray, gy: FloatArray, noise: SampleNoise | None, gi: IntArray, n: int
    ) -> FloatArray:
        """Each sample's tolerance scale ``t`` [m^2/s]: a residual counts as on the envelope while
        ``|y - kappa(h)| <= envelope_tol * t``, and rows enter the fit with weight ``1 / t``.

        Exact observations: ``t = y`` (relative residuals; only rounding separates a binding
        sample from the envelope). Noisy ones: ``t^2 = y^2 + (k / envelope_tol)^2 var(e)`` with
        ``k = noise_sigmas`` and ``var(e) = var_y - 2 kappa' cov_yh + kappa'^2 var_h`` the
        variance of the residual ``e = y - kappa(h)`` propagated from the observation noise
        (``kappa'`` from the pair's estimate, ``y / h`` before it has one): a sample is accepted
        within ``k`` of its own standard deviations, and a noisier sample weighs less.
        """
        if noise is None:
            return gy
        var_y, var_h, cov = (np.broadcast_to(np.asarray(v, dtype=np.float64), (n,))[gi] for v in noise)
        slope = gy / gh
        est = self._established[gs]
        if count_nonzero(est):
            se = gs[est]
            ratio = gh[est] / self._h_ref[se]
            powers = _powers(ratio, self.config.q) / ratio[:, None]  # (h / h_ref)^(2p-2)
            odd = 2.0 * np.arange(self.config.q) + 1.0
            slope[est] = np.einsum("sq,sq->s", powers * odd, self._theta[se])
        var_e = np.maximum(var_y - 2.0 * slope * cov + slope**2 * var_h, 0.0)
        k = self.config.noise_sigmas / self.config.envelope_tol
        return np.sqrt(gy * gy + k * k * var_e)

    def _rescale(self, slots: IntArray, new_href: FloatArray) -> None:
        """Express pairs in new units ``h_ref -> new_href`` without losing their information.

        With ``rho = new/old`` and ``D = diag(rho^(2p-1))`` (``p = 1..q``) the old features are
        ``z_old = D z_new`` and ``theta_new = D theta_old / rho``. A row enters the fit as
        ``(z h_ref / t, y / t)``, so an old row in the new units is ``rho D^-1`` times its old
        weights with the same target:
        ``R_new = rho R_old D^-1`` and ``r_new = r_old``. Old and new samples then keep their
        relative weights and ``R`` its scale, which the standard errors (:meth:`_kappa_se`) and the
        envelope test's leverage read. (Scaling ``r`` by ``1 / rho`` instead gives the same
        ``theta`` but an ``R`` off by ``rho``: after a move from 5518 to 55 m^2 the standard
        error of a noisy fit came out 100 times too small.)
        """
        old = self._h_ref[slots]
        ratio = new_href / old
        exps = 2 * np.arange(self.config.q) + 1
        D = ratio[:, None] ** exps
        self._R[slots] = self._R[slots] * (ratio[:, None] / D)[:, None, :]
        self._theta[slots] = self._theta[slots] * D / ratio[:, None]
        self._h_ref[slots] = new_href

    def _rotate_in(
        self, slots: IntArray, w: FloatArray, target: FloatArray, rank: IntArray, Rc: FloatArray | None = None
    ) -> tuple[FloatArray, FloatArray] | None:
        """Add weighted rows ``(w, target)`` (``w`` as columns, ``(q, m)``) to the square-root
        information ``(R, r)`` by Givens rotations (``target`` is 1 for exact samples, whose rows
        are weighted by ``1 / y``).

        Samples of one slot are applied in turn, grouped by their ``rank`` within the slot. With
        one sample per slot, ``Rc`` may hand in the slots' ``R`` already gathered as columns (it is
        rotated in place), and the rotated ``(R, r)`` columns are returned; else ``None``.
        """
        q = self.config.q
        groups = int(rank.max(initial=0)) + 1
        for k in range(groups):
            sel = (rank == k).nonzero()[0] if groups > 1 else slice(None)
            sl = slots[sel]
            if Rc is None or groups > 1:
                Rc = _columns(self._R.take(sl, axis=0))
            rc = _columns(self._r.take(sl, axis=0))
            _rotate_columns(Rc, rc, w[:, sel], target[sel])
            self._R_rows[sl] = Rc.reshape(q * q, -1).T
            self._r[sl] = rc.T
        return (Rc, rc) if groups == 1 else None

    def _distinct(self, slots: IntArray) -> bool:
        """Whether no slot occurs twice in ``slots`` (a scatter of positions, then a gather: the
        last write of a repeated slot wins, so an earlier one reads back another position)."""
        at = np.arange(slots.size)
        mark = np.empty(self._cap, dtype=np.intp)
        mark[slots] = at
        return bool((mark[slots] == at).all())

    def _push(
        self,
        gs: IntArray,
        gh: FloatArray,
        gy: FloatArray,
        gt: FloatArray,
        order: IntArray | None = None,
        rank: IntArray | None = None,
        first: BoolArray | None = None,
    ) -> None:
        """Append samples to the pairs' ring buffers (several per slot kept in call order, by the
        ``order, rank, first`` of :func:`_group_ranks`; ``None``: every slot occurs once)."""
        w = self.config.window
        pos = self._buf_pos[gs]
        flat = gs * w + (pos if rank is None else (pos + rank) % w)
        for buffer, values in zip(self._buffers_flat, (gh, gy, gt), strict=True):
            buffer[flat] = values
        if rank is None:
            u, count = gs, 1
        else:
            so = gs[order]
            starts = first.nonzero()[0]
            u = so[starts]
            count = np.diff(starts, append=so.size)
            pos = self._buf_pos[u]
        self._buf_pos[u] = (pos + count) % w
        self._buf_n[u] = np.minimum(self._buf_n[u] + count, w)
        self._since[u] += count

    def _establish(self, cand: IntArray) -> BoolArray:
        """Find each candidate's binding samples in its buffer, all candidates at once.

        A binding row persists over consecutive steps, so the search starts from the newest
        ``q + 1`` samples (or every 2nd, 3rd, ... newest, up to ``max_partners``, when the target
        has several partners a step): if one ``theta`` fits them (relative residual within
        ``envelope_tol``) and no buffered sample lies above it, every other buffered sample whose
        standardised prediction error is within tolerance joins, and the joint fit is kept when it
        stays exact; samples that break it (free driving, another row binding) stay out. Fits are
        weighted ridge least squares by QR of the stacked ``[z / y; sqrt(ridge) I]`` (a skipped
        sample is a zero row). On success the pair's ``R, r`` are replaced by the fit's, in units
        of the geometric mean of its ``h``.
        """
        cfg = self.config
        q, w = cfg.q, cfg.window
        n_buf = self._buf_n[cand]
        # Every ring in time order, newest first; column j is the j-th newest sample.
        newest = (self._buf_pos[cand] - 1) % w
        cols = (newest[:, None] - np.arange(w)[None, :]) % w
        hb = np.take_along_axis(self._buf_h[cand], cols, axis=1)
        yb = np.take_along_axis(self._buf_y[cand], cols, axis=1)
        tb = np.take_along_axis(self._buf_s[cand], cols, axis=1)
        valid = np.arange(w)[None, :] < n_buf[:, None]
        hb = np.where(valid, hb, 1.0)
        yb = np.where(valid, yb, 1.0)
        tb = np.where(valid, tb, 1.0)
        # Units of each fit: the geometric mean of the buffered h keeps every z_p near 1.
        href = np.exp(np.sum(np.where(valid, np.log(hb), 0.0), axis=1) / np.maximum(n_buf, 1))
        z = _powers(hb / href[:, None], q)  # (C, W, q)
        yn = yb / href[:, None]
        tn = tb / href[:, None]
        # The ridge acts in the units of the data's rows: y / t is 1 for exact samples, about
        # envelope_tol * y / (k sigma) for noisy ones (whose rows carry that much less weight).
        noisy = np.any(valid & (tb > yb * (1.0 + 1e-9)), axis=1)
        row_scale = np.ones(cand.size)  # exact samples: y / t = y / y = 1
        inexact = np.any(valid & (tb != yb), axis=1)
        if count_nonzero(inexact):
            row_scale[inexact] = _row_median(yb[inexact] / tb[inexact], valid[inexact])
        ridge_rows = np.sqrt(cfg.ridge) * np.eye(q) * row_scale[:, None, None]

        def fit(idx: IntArray, keep: BoolArray):
            # Rows weighted by 1/t (1/y for exact samples): relative residuals, as y spans
            # decades along with h.
            zk = np.where(keep[:, :, None], z[idx] / tn[idx, :, None], 0.0)
            Q, R = np.linalg.qr(np.concatenate([zk, ridge_rows[idx]], axis=1))
            target = np.where(keep, yn[idx] / tn[idx], 0.0)
            r = np.einsum("cwq,cw->cq", Q[:, :w, :], target)
            theta = np.linalg.solve(R, r[..., None])[..., 0]
            if count_nonzero(noisy[idx]):
                theta[noisy[idx]] = _nonneg_solve(R[noisy[idx]], r[noisy[idx]])
            rel = (yn[idx] - np.einsum("cwq,cq->cw", z[idx], theta)) / np.abs(tn[idx])
            # No sign test on theta: over a narrow range of h its components are barely
            # identifiable and rounding makes zero weights slightly negative.
            exact = np.all(~keep | (np.abs(rel) <= cfg.envelope_tol), axis=1)
            # The binding samples are the upper envelope of the data (kappa(h) >= y for all): a
            # fit with a buffered sample above it came from rows that did not bind.
            exact &= ~np.any(valid[idx] & (rel > cfg.envelope_tol), axis=1)
            return exact, R, r, rel

        ok = np.zeros(cand.size, dtype=bool)
        keep = np.zeros((cand.size, w), dtype=bool)
        fit_R = np.zeros((cand.size, q, q))
        fit_r = np.zeros((cand.size, q))
        # Seeds: q + 1 newest samples taken every `stride`-th (from each offset), for a target that
        # meets several partners a step (one sample each, in a fixed order) of which one binds.
        seeds = [
            offset + np.arange(q + 1) * stride
            for stride in range(1, min(cfg.max_partners, self._partners_seen) + 1)
            for offset in range(stride)
        ]
        # Noisy samples (a tolerance scale above y): q + 1 of them fit any smooth curve, and a fit
        # that few pin down extrapolates wildly. Fit every buffered sample instead and drop, in
        # turn, those significantly below the fit (rows that did not bind); the fit stands if at
        # least 2 q samples remain, all within tolerance and none of the buffer above it.
        nz = noisy.nonzero()[0]
        if nz.size:
            trial = valid[nz].copy()
            for _ in range(8):
                exact, R, r, rel = fit(nz, trial)
                trial &= rel >= -cfg.envelope_tol
            exact, R, r, _ = fit(nz, trial)
            exact &= trial.sum(axis=1) >= 2 * q
            won = nz[exact]
            ok[won] = True
            keep[won] = trial[exact]
            fit_R[won], fit_r[won] = R[exact], r[exact]
        for pos in seeds:
            idx = (~ok & ~noisy & (n_buf > pos[-1])).nonzero()[0]
            if not idx.size:
                continue
            seed = np.zeros((idx.size, w), dtype=bool)
            seed[:, pos] = True
            exact, R, r, _ = fit(idx, seed)
            won = idx[exact]
            ok[won] = True
            keep[won] = seed[exact]
            fit_R[won], fit_r[won] = R[exact], r[exact]
        idx = (ok & ~noisy).nonzero()[0]
        if idx.size:
            # Grow each seed fit in one step: every buffered sample whose standardised prediction
            # error against the seed fit is within tolerance joins, and the joint fit is kept if
            # it is still exact (else the seed fit stays).
            R = fit_R[idx]
            theta = np.linalg.solve(R, fit_r[idx][..., None])[..., 0]
            wz = z[idx] / tn[idx, :, None]
            e = yn[idx] / tn[idx] - np.einsum("cwq,cq->cw", wz, theta)
            u = np.linalg.solve(np.swapaxes(R, 1, 2), np.swapaxes(wz, 1, 2))
            std = e / np.sqrt(1.0 + np.einsum("cqw,cqw->cw", u, u))
            trial = keep[idx] | (valid[idx] & (np.abs(std) <= cfg.envelope_tol))
            grown = np.any(trial & ~keep[idx], axis=1)
            if count_nonzero(grown):
                g = idx[grown]
                exact, R2, r2, _ = fit(g, trial[grown])
                keep[g[exact]] = trial[grown][exact]
                fit_R[g[exact]], fit_r[g[exact]] = R2[exact], r2[exact]
        s = cand[ok]
        if s.size:
            self._R[s] = fit_R[ok]
            self._r[s] = fit_r[ok]
            self._h_ref[s] = href[ok]
            self._n_used[s] = keep[ok].sum(axis=1)
            self._established[s] = True
            self._stable[s] = 0
            self._above_run[s] = 0  # a fresh fit starts without contradictions
        return ok

    def _solve(
        self,
        s: IntArray,
        Rc: FloatArray | None = None,
        rc: FloatArray | None = None,
        old: FloatArray | None = None,
    ) -> None:
        """Re-solve ``R theta = r`` for the given pairs; update their uncertainty and convergence.

        ``Rc``, ``rc`` and ``old`` (the pairs' ``R``, ``r`` and ``theta`` as columns) may be handed
        in where the caller gathered them already.

        An update leaves an estimate *unchanged* when ``theta`` moved by at most ``converge_tol``
        (relative), or -- for a pair fed noisy samples, whose ``theta`` never stops moving -- when
        ``kappa(h_ref)`` moved by less than its own standard error and that error is at most
        ``converge_rel_se`` (exact pairs keep the first rule alone).
        """
        cfg = self.config
        if Rc is None or rc is None:
            Rc, rc = _columns(self._R.take(s, axis=0)), _columns(self._r.take(s, axis=0))
        theta = _back_substitute(Rc, rc)
        noisy = self._noisy[s]
        if count_nonzero(noisy):
            theta[:, noisy] = _nonneg_solve(self._R[s[noisy]], self._r[s[noisy]]).T
        if old is None:
            old = _columns(self._theta.take(s, axis=0))
        step = theta - old
        change = np.sqrt(_dot_columns(step, step)) / np.maximum(np.sqrt(_dot_columns(theta, theta)), 1e-300)
        unchanged = change <= cfg.converge_tol
        if count_nonzero(noisy):
            n = noisy.nonzero()[0]
            z_ref, strength, rel_se = self._kappa_at_reference(s[n], Rc[:, :, n], theta[:, n])
            moved = np.abs(strength - _dot_columns(z_ref, old[:, n])) / np.maximum(np.abs(strength), 1e-300)
            unchanged[n] |= (moved <= rel_se) & (rel_se <= cfg.converge_rel_se)
        self._stable[s] = np.where(unchanged, self._stable[s] + 1, 0)
        self._theta[s] = theta.T

    def _kappa_at_reference(
        self, s: IntArray, Rc: FloatArray, theta: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The reference features ``z_ref``, ``kappa(reference) / h_ref = z_ref . theta`` and its
        relative standard error, for pairs ``s`` with ``R`` and ``theta`` given as columns."""
        z_ref = self._reference_features(s)
        strength = _dot_columns(z_ref, theta)
        return z_ref, strength, self._kappa_se(Rc, z_ref) / np.maximum(np.abs(strength), 1e-300)

    def _reference_features(self, s: IntArray) -> FloatArray:
        """Features ``z`` at ``reference_h`` in each pair's units (ones: the pair's own ``h_ref``),
        as columns ``(q, s)``."""
        if self.config.reference_h is None:
            return np.ones((self.config.q, s.size))
        return _power_columns(self.config.reference_h / self._h_ref[s], self.config.q)

    def _kappa_se(self, Rc: FloatArray, z_ref: FloatArray) -> FloatArray:
        """Standard error of ``kappa(reference) / h_ref = z_ref . theta`` for square-root
        informations ``R`` (``Rc``, ``z_ref`` as columns).

        Every row of the fit is weighted so that its noise is at most ``envelope_tol /
        noise_sigmas`` (exact samples: rounding, below ``envelope_tol``), hence ``Cov(theta) <=
        (envelope_tol / noise_sigmas)^2 (R^T R)^-1`` and ``se = envelope_tol / noise_sigmas *
        ||R^-T z_ref||``.
        """
        u = _forward_substitute(Rc, z_ref)
        return self.config.envelope_tol / self.config.noise_sigmas * np.sqrt(_dot_columns(u, u))

    # -- read-out ----------------------------------------------------------------------------
    def alpha(self, slots: ArrayLike) -> FloatArray:
        """Estimated ``alpha`` in the paper's units, shape ``(s, q)``; NaN rows where not established."""
        s = np.asarray(slots, dtype=np.intp)
        exps = 2.0 * np.arange(self.config.q)
        href = self._h_ref[s][..., None]
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha = self._theta[s] / href**exps
        return np.where(self._established[s][..., None], alpha, np.nan)

    def theta(self, slots: ArrayLike) -> FloatArray:
        """Estimates in normalised units ``theta_p = alpha_p h_ref^(2p-2)`` [1/s]."""
        s = np.asarray(slots, dtype=np.intp)
        return np.where(self._established[s][..., None], self._theta[s], np.nan)

    def h_ref(self, slots: ArrayLike) -> FloatArray:
        """Each pair's reference barrier value [m^2]."""
        return self._h_ref[np.asarray(slots, dtype=np.intp)].copy()

    def kappa_rel_se(self, slots: ArrayLike) -> FloatArray:
        """Relative standard error of each pair's estimated ``kappa`` at ``reference_h`` (its own
        ``h_ref`` if unset; NaN where not established), as of its last update."""
        slots = np.asarray(slots, dtype=np.intp)
        s = slots.reshape(-1)
        # R and theta change only in an update, so this is the figure as of the last one. A slot
        # without data (h_ref 0) has none; its NaN is masked below.
        with np.errstate(divide="ignore", invalid="ignore"):
            _, _, rel_se = self._kappa_at_reference(s, _columns(self._R[s]), _columns(self._theta[s]))
        return np.where(self._established[s], rel_se, np.nan).reshape(slots.shape)

    def covariance(self, slots: ArrayLike) -> FloatArray:
        """Bound on the covariance of each pair's ``theta`` (normalised units, ``(s, q, q)``):
        ``(envelope_tol / noise_sigmas)^2 (R^T R)^-1`` (see :meth:`_kappa_se`)."""
        s = np.asarray(slots, dtype=np.intp).reshape(-1)
        R_inv = np.linalg.inv(self._R[s])
        c = (self.config.envelope_tol / self.config.noise_sigmas) ** 2
        cov = c * np.einsum("sij,skj->sik", R_inv, R_inv)
        return np.where(self._established[s][:, None, None], cov, np.nan)

    def samples_used(self, slots: ArrayLike) -> NDArray[np.int64]:
        """Number of samples in each pair's current fit."""
        return self._n_used[np.asarray(slots, dtype=np.intp)].copy()

    def established(self, slots: ArrayLike) -> BoolArray:
        """Whether each pair has an estimate."""
        return self._established[np.asarray(slots, dtype=np.intp)].copy()

    def converged(self, slots: ArrayLike) -> BoolArray:
        """Whether each pair's estimate met the convergence criterion."""
        s = np.asarray(slots, dtype=np.intp)
        return self._established[s] & (self._stable[s] >= self.config.converge_updates)

    def condition(self, slots: ArrayLike) -> FloatArray:
        """Condition number of ``R`` (the square root of ``S``) in the pair's units: an excitation
        figure; relative errors in the data are amplified by up to this factor in the estimate."""
        s = np.asarray(slots, dtype=np.intp).reshape(-1)
        sv = np.linalg.svd(self._R[s], compute_uv=False)
        cond = sv[:, 0] / np.maximum(sv[:, -1], 1e-300)
        return np.where(self._established[s], cond, np.inf)

    def pairs(self) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
        """Observer and target ids of every slot, in slot order (-1 for a released slot)."""
        return self._observer[: self._n].copy(), self._target[: self._n].copy()

    @staticmethod
    def saturated(a_j: ArrayLike, a_min_j: ArrayLike, a_max_j: ArrayLike, tol: float = 1e-3) -> BoolArray:
        """Whether the target's acceleration is within ``tol`` [m/s^2] of one of its limits."""
        a = np.asarray(a_j, dtype=np.float64)
        return (a <= np.asarray(a_min_j) + tol) | (a >= np.asarray(a_max_j) - tol)
