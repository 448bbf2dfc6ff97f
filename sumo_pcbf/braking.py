"""A braking-aware barrier: the P-CBF on a gap that counts both vehicles' braking distances.

The paper's barrier ``h = d^2 - R^2`` ignores speed: it holds a vehicle ``R`` away from its leader
whatever the speeds, so a leader that brakes hard can take the pair out of the safe set faster than
the follower can answer, and the nominal must keep long time gaps to stay clear of that. This module
is the alternative ``control.barrier = "braking"``: free of SUMO, vectorised over pairs.

Assumption pair
---------------
Ego ``e`` (the follower, the vehicle the row controls) and neighbour ``o`` (ahead of it):

- the neighbour may brake at any rate up to ``b_o`` [m/s^2], its vType's ``emergencyDecel``, from
  now on (not, as the paper assumes, keep its speed);
- the ego can brake at ``b_e`` [m/s^2]: its own ``emergencyDecel`` (``control.braking_ego =
  "emergency"``, the filter's lower bound widens to it only when the barrier requires it) or its
  comfortable limit (``"comfortable"``, the stricter assumption: the ego never needs more than its
  usual braking). The barrier uses ``min(b_e, b_o)``: braking harder than the leader can would let
  the gap dip below its end value in mid-manoeuvre, which the stopping distances do not see.

Barrier
-------
Along the line from the ego's centre to the neighbour's (unit vector ``u``, ``d = |x_o - x_e|``),
with ``s = d - r`` [m] the distance beyond the pair's radius ``r``, speeds ``v`` [m/s] along each
vehicle's heading and ``c = heading . u`` (how much of each vehicle's travel closes or opens the gap),

    h = s - max(0, D(v_e; b_e) - c_o D(v_o; b_o))                                          [m]

where ``D(v; b)`` is the distance SUMO's update covers braking at ``b`` from ``v`` to a stop; the
ego's counts in full, the neighbour's by its share ``c_o`` along the line (both conservative; on a
bend ``c_e`` grows towards 1 as the gap closes, so a projected ``D_e`` could fall faster than the
rows predict), and ``c_e`` enters only the ego's advance in one step. The caller may take ``c_o``
from the neighbour's path rather than its heading (:func:`path_cosine`: where its lane takes it
while it stops), which keeps ``h`` under joint braking when the neighbour brakes into a bend. ``h >= 0``
says: the gap is at least ``r`` now, and stays at least ``r`` when both brake to a stop. On a straight
lane (``c = 1``) and with ``b_e <= b_o`` the gap under joint braking is concave in time (the ego slows
less quickly), so its least value is at the start (``s``) or at the end (``s - D_e + D_o``): ``h`` is
that least value, and it is *unchanged* by one step of joint braking, which is what makes the set
invariant below.

SUMO's update, exactly (step ``dt`` [s], acceleration ``a`` over the step, ``v' = max(0, v + a dt)``)

    Euler (default):   advance = v' dt,               D(v) = dt sum_{k>=1} max(0, v - k b dt)
    ballistic:         advance = (v + v') dt / 2,     D(v) = v^2 / (2 b)
                       (and v^2 / (2 |a|) when the vehicle stops within the step)

The Euler ``D`` is a sum of hinges: piecewise linear and convex, with ``D(v) = advance + D(v')`` for
one step at ``-b`` (the same recursion holds for the ballistic form), so the stopping distances of
the update rule itself enter ``h``, not ``v^2 / 2b``.

Two one-step conditions
-----------------------
The barrier is kept by a *safety* condition that holds for every neighbour action (the neighbour
braking at ``b_o`` is the worst: ``h'`` grows with its speed and its travel), and the driving style
lives in a P-CBF condition under the paper's model of the neighbour (it keeps its speed), with
``kappa(h) = sum_p alpha_p h^(2p-1)`` (``alpha_1`` in 1/s):

    safety:  h'_worst(a) >= min(h, 0)                  (neighbour at -b_o)
    style:   h'_keep(a)  >= target(h)                  (neighbour keeps its speed)
             target = max(h - dt kappa(h), 0) for h >= 0,   min(h - dt kappa(h), 0) else

``h >= 0`` now and the safety row give ``h >= 0`` after the step, exactly, whatever the neighbour
does within its limits: the set is forward invariant (a pair outside it, born unsafe, gets no
worse, and the style row drives it back). (Asking the P-CBF rate of the worst case
instead would make every step the ego does not brake cost ``v dt`` of barrier against a leader that
might brake: it would keep ``h >= v / alpha_1``, 60 m at 12 m/s for ``alpha_1 = 0.2``.) The safety row
is a one-step response time: the ego may keep its command for one step and still stop behind a
leader that brakes at ``b_o`` from now on.

Both ``h'(a)`` are concave in ``a`` (the ego's advance and stopping distance are convex in ``a``), so the
chord over ``[a_0, a_hi]`` is below them there: each condition becomes the row

    (-m) a <= h'(a_0) - m a_0 - target,      m = (h'(a_hi) - h'(a_0)) / (a_hi - a_0) < 0

linear in ``a``, met by braking (``c = -m > 0``), conservative within ``[a_0, a_hi]`` and exact at its
ends, with ``a_0 = max(a_lo, -v_e / dt)``: below ``-v_e / dt`` the ego stops within the step, and
``h'(a)`` no longer falls as it brakes harder (it is flat under Euler, and grows under the ballistic
update), so a row whose bound is at least ``a_0`` holds for every admitted ``a``; where the chord's
bound would fall below ``a_0`` under the ballistic update, the chord over ``[a_lo, a_0]`` is used
instead (the vehicle must stop within the step, and how hard it brakes sets where). With ``a_lo = -b_e``
both rows are feasible whenever ``h >= 0`` (joint braking leaves ``h`` unchanged, and a neighbour
that keeps its speed only adds room). Units of ``alpha_p``: ``1/s * m^(2 - 2p)``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._numpy import row_dot
from .pcbf import kappa

FloatArray = NDArray[np.float64]

__all__ = [
    "BrakingRows",
    "PairInputs",
    "braking_barrier",
    "braking_rows",
    "next_barrier",
    "pair_inputs",
    "path_cosine",
    "rate_target",
    "step_advance",
    "stopping_distance",
]


def stopping_distance(speed: ArrayLike, decel: ArrayLike, dt: float, ballistic: bool) -> FloatArray:
    """Distance [m] SUMO's update covers from ``speed`` [m/s] braking at ``decel`` [m/s^2] to a stop."""
    v = np.maximum(np.asarray(speed, dtype=np.float64), 0.0)
    b = np.asarray(decel, dtype=np.float64)
    if ballistic:
        return v * v / (2.0 * b)
    n = np.floor(v / (b * dt))
    return dt * (n * v - b * dt * n * (n + 1.0) / 2.0)


def step_advance(speed: ArrayLike, accel: ArrayLike, dt: float, ballistic: bool) -> FloatArray:
    """Distance [m] SUMO's update moves a vehicle in one step of ``accel`` [m/s^2] from ``speed``."""
    v = np.maximum(np.asarray(speed, dtype=np.float64), 0.0)
    a = np.asarray(accel, dtype=np.float64)
    after = v + a * dt
    if not ballistic:
        return np.maximum(after, 0.0) * dt
    with np.errstate(divide="ignore", invalid="ignore"):
        within = np.where(a < 0, v * v / (2.0 * np.abs(a)), 0.0)  # stops inside the step
    return np.where(after < 0, within, 0.5 * (v + after) * dt)


def braking_barrier(gap, speed_e, speed_o, decel_e, decel_o, cos_e, cos_o, dt, ballistic) -> FloatArray:
    """``h = s - max(0, D(v_e; b_e) - c_o D(v_o; b_o))`` [m] (module docstring); ``gap`` is ``s``;
    ``cos_e`` only enters the ego's advance (:func:`next_barrier`).

    ``decel_e`` is used as given: pass ``min(b_e, b_o)`` (what :func:`braking_rows` does).
    """
    # The ego's stopping distance counts in full (its share along the line of centres grows as
    # the gap closes on a bend, cos_e -> 1: projecting it would let h fall by more than the rows
    # predict); the neighbour's only by its share along the line (never more than its room).
    del cos_e
    d_e = stopping_distance(speed_e, decel_e, dt, ballistic)
    d_o = np.asarray(cos_o) * stopping_distance(speed_o, decel_o, dt, ballistic)
    return np.asarray(gap, dtype=np.float64) - np.maximum(0.0, d_e - d_o)


def next_barrier(
    accel, gap, speed_e, speed_o, decel_e, decel_o, cos_e, cos_o, dt, ballistic, accel_o=None
) -> FloatArray:
    """``h'(a)`` [m]: the barrier after one step of ``accel`` by the ego while the neighbour
    accelerates at ``accel_o`` (default ``-b_o``, its hardest braking)."""
    speed_o = np.maximum(np.asarray(speed_o, dtype=np.float64), 0.0)
    speed_e = np.maximum(np.asarray(speed_e, dtype=np.float64), 0.0)
    decel_o = np.asarray(decel_o, dtype=np.float64)
    a_o = -decel_o if accel_o is None else np.asarray(accel_o, dtype=np.float64)
    adv_o = step_advance(speed_o, a_o, dt, ballistic)
    adv_e = step_advance(speed_e, accel, dt, ballistic)
    gap_next = np.asarray(gap, dtype=np.float64) + np.asarray(cos_o) * adv_o - np.asarray(cos_e) * adv_e
    v_o = np.maximum(speed_o + a_o * dt, 0.0)
    v_e = np.maximum(speed_e + np.asarray(accel, dtype=np.float64) * dt, 0.0)
    return braking_barrier(gap_next, v_e, v_o, decel_e, decel_o, cos_e, cos_o, dt, ballistic)


class PairInputs(NamedTuple):
    """The 1-D quantities of pairs (ego ``e``, neighbour ``o`` ahead) the barrier is made of."""

    gap: FloatArray  # [m] s = d - r
    speed_e: FloatArray  # [m/s]
    speed_o: FloatArray  # [m/s]
    cos_e: FloatArray  # share of the ego's travel along the line of centres, in [0, 1]
    cos_o: FloatArray  # the same for the neighbour (one moving towards the ego: 0, as standing)


def pair_inputs(centre_e, velocity_e, centre_o, velocity_o, r) -> PairInputs:
    """:class:`PairInputs` from 2-D centres [m], velocities [m/s] (shape ``(p, 2)``) and radii [m].

    Projecting each vehicle's travel on the line of centres ``u`` is conservative for the
    distance: ``|x_o' - x_e'| >= (x_o' - x_e') . u``.
    """
    dx = np.asarray(centre_o, dtype=np.float64) - np.asarray(centre_e, dtype=np.float64)
    dist = np.sqrt(row_dot(dx, dx))
    unit = dx / np.maximum(dist, 1e-9)[:, None]
    cosines, speeds = [], []
    for velocity in (velocity_e, velocity_o):
        v = np.asarray(velocity, dtype=np.float64)
        speed = np.sqrt(row_dot(v, v))
        along = row_dot(v, unit)
        cosines.append(np.clip(np.where(speed > 0, along / np.maximum(speed, 1e-12), 1.0), 0.0, 1.0))
        speeds.append(speed)
    return PairInputs(dist - np.asarray(r, dtype=np.float64), speeds[0], speeds[1], cosines[0], cosines[1])


def path_cosine(cos_o, displacement, line, stop) -> FloatArray:
    """The neighbour's share of its stopping distance along the line of centres, from its path.

    ``displacement`` (p, 2) [m] is where its lane takes it while it stops (from here to the point
    ``stop`` [m] further along the lane), ``line`` (p, 2) the line of centres from the ego to it:
    ``min(cos_o, displacement . u / stop)``, clipped to ``[0, 1]``. The heading's cosine is the
    share of the first metre only; a neighbour braking into a bend turns away from the line while
    it stops. Its stopping point does not move while it brakes at ``b_o``, and the ego's (straight
    on, counted in full) neither, so under joint full braking ``h = (x_stop,o - x_stop,e) . u -
    D_e (1 - e_e . u) - r`` moves only with the turn of ``u`` (tested over random bends: by at most
    a few mm per step, where the heading's cosine loses metres).
    """
    cos_o = np.asarray(cos_o, dtype=np.float64)
    line = np.asarray(line, dtype=np.float64)
    stop = np.asarray(stop, dtype=np.float64)
    unit = line / np.maximum(np.sqrt(row_dot(line, line)), 1e-9)[:, None]
    along = row_dot(np.asarray(displacement, dtype=np.float64), unit)
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(stop > 1e-6, along / stop, cos_o)
    return np.minimum(cos_o, np.clip(share, 0.0, 1.0))


def rate_target(h: ArrayLike, alpha: ArrayLike, dt: float) -> FloatArray:
    """The least ``h'`` the one-step P-CBF condition admits [m]: ``h - dt kappa(h)``, kept on the
    same side of 0 as ``h`` (a pair in the set stays in it; one outside is driven back, not past)."""
    h = np.asarray(h, dtype=np.float64)
    t = h - dt * kappa(alpha, h)
    return np.where(h >= 0, np.maximum(t, 0.0), np.minimum(t, 0.0))


class BrakingRows(NamedTuple):
    """The two rows ``c a <= d`` of every pair (module docstring)."""

    c: FloatArray  # [m per m/s^2] style row: the chord's slope, negated (> 0: met by braking)
    d: FloatArray  # [m]
    c_safe: FloatArray  # [m per m/s^2] safety row (neighbour at its hardest braking)
    d_safe: FloatArray  # [m]
    h: FloatArray  # [m] barrier now
    target: FloatArray  # [m] least admitted barrier after the step (style row)


def braking_rows(
    gap,
    speed_e,
    speed_o,
    decel_e,
    decel_o,
    cos_e,
    cos_o,
    alpha,
    a_lo,
    a_hi,
    dt: float,
    ballistic: bool,
    *,
    margin: float = 0.0,
    recovery: float = 0.0,
) -> BrakingRows:
    """The style and safety rows of every pair (module docstring): chords of ``h'(a)`` over
    ``[max(a_lo, -v_e/dt), a_hi]`` (over ``[a_lo, -v_e/dt]`` where the ego must stop within the
    step and the update is ballistic).

    ``decel_e`` is the ego's own braking assumption; the barrier uses ``min(decel_e, decel_o)``.
    ``a_lo`` should be ``-min(decel_e, decel_o)`` for the row to be exact at full braking.

    ``margin`` [m] is the part of ``gap`` the caller keeps in reserve for the prediction's error
    (the radius grown by it), and ``recovery`` [m] what the safety row asks back per step inside that
    reserve: a pair with ``-margin <= h < 0`` must end the step at ``min(h + recovery, 0)``, not
    merely no worse. A pair in the reserve is still in the true safe set; asking only "no worse"
    there let a prediction error of a few mm per step (on a bend) accumulate through the reserve
    over many binding steps. With ``recovery`` above the per-step error the true barrier rises while
    the pair is in the reserve, so it never leaves the true set. A pair deeper inside (born
    unsafe) keeps "no worse".
    """
    b_e = np.minimum(np.asarray(decel_e, dtype=np.float64), np.asarray(decel_o, dtype=np.float64))
    args = (gap, speed_e, speed_o, b_e, decel_o, cos_e, cos_o, dt, ballistic)
    h = braking_barrier(gap, speed_e, speed_o, b_e, decel_o, cos_e, cos_o, dt, ballistic)
    a_hi = np.asarray(a_hi, dtype=np.float64)
    # Below -v/dt the ego stops within the step whatever it commands (SUMO keeps v' >= 0): the
    # chord is split there (from a standstill one chord over [-b, a_hi] would ask a standing
    # vehicle to brake before it may start, a deadlock measured on I-24's on-ramp at 0.4 s steps).
    a_lo = np.asarray(a_lo, dtype=np.float64)
    a_0 = np.maximum(a_lo, -np.maximum(np.asarray(speed_e, dtype=np.float64), 0.0) / dt)
    target = rate_target(h, alpha, dt)
    keep = np.zeros_like(h)
    c, d = _chord_row(lambda a: next_barrier(a, *args, accel_o=keep), a_lo, a_0, a_hi, target)
    # In the set: stay in it against the worst case; outside (a pair born unsafe): get no worse
    # (joint braking leaves h unchanged, so this too is feasible at full braking), while the
    # style row drives h back up at the rate kappa.
    safe_target = np.where(h >= -margin, np.minimum(h + recovery, 0.0), h)
    c_safe, d_safe = _chord_row(lambda a: next_barrier(a, *args), a_lo, a_0, a_hi, safe_target)
    return BrakingRows(c=c, d=d, c_safe=c_safe, d_safe=d_safe, h=h, target=target)


def _chord_row(next_h, a_lo, a_0, a_hi, target) -> tuple[FloatArray, FloatArray]:
    """The row ``c a <= d`` of ``next_h(a) >= target`` from the chord of the concave, decreasing
    ``next_h`` over ``[a_0, a_hi]``, or, where that chord's bound falls below ``a_0`` (the ego must
    stop within the step), over ``[a_lo, a_0]``: either chord is below ``next_h`` on its interval,
    and the bound lies in the interval of the chord used."""
    h_lo, h_0, h_hi = next_h(a_lo), next_h(a_0), next_h(a_hi)
    slope_right = (h_hi - h_0) / (a_hi - a_0)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope_left = np.where(a_0 > a_lo, (h_0 - h_lo) / (a_0 - a_lo), 0.0)
    # The right chord where it admits a_0 (its bound is then at least a_0), or where the left one
    # says nothing (no interval, or flat: under Euler braking below -v/dt changes nothing, and the
    # right chord's bound, below a_0, makes the vehicle stop).
    right = (h_0 >= target) | ~(slope_left < -1e-12)
    slope = np.where(right, slope_right, slope_left)
    anchor = np.where(right, h_0, h_lo)
    at = np.where(right, a_0, a_lo)
    return -slope, anchor - slope * at - target
