"""What a controlled vehicle perceives of the others: noise, latency and lost messages.

The model is that of a V2V broadcast (a CAM / BSM message per vehicle and step). Every vehicle
sends its state once per step, stamped with the step; every receiver gets the same message, so a
vehicle's errors are shared by all who see it:

* position: independent Gaussian errors of ``position_noise_m`` [m] on each axis of the centre;
* speed: a Gaussian error of ``speed_noise_mps`` [m/s] (heading, length, lane and vType class are
  exact: a message carries them, a misread lane is not modelled);
* latency: a message stamped at step ``t`` arrives at step ``t + L`` (``L = latency_s / dt``);
* dropout: each message is lost with probability ``dropout`` (for every receiver).

A receiver knows the newest message of each vehicle and *dead-reckons* it to the present at its
speed along its heading (``age`` steps old: ``x + v e age dt``). A vehicle whose first message has
not arrived yet is seen at its newest sent message (a sensor's view, ``age`` 0). A controlled
vehicle's own state is exact; the truth is kept for the audit only. All draws come from one
generator seeded from the run's seed, in a fixed order (the vehicles of each step), so a run is
reproducible.

Margin. Where a P-CBF row uses a perceived neighbour, the radius grows by what the perception may
be wrong by, at ``margin_sigmas`` standard deviations (a chance constraint per pair and step):

    m(age) = z sqrt(s_x^2 + (s_v (age + 1) dt)^2) + 0.5 a_w ((age + 1) dt)^2        [m]

with ``z = margin_sigmas``: the position error of the neighbour along the line between the two
(one axis of an isotropic error), its speed error carried over the message's age and the step, and
what an acceleration of up to ``a_w`` (the neighbour's emergency deceleration) moves it while the
message ages (dead reckoning assumes constant speed; for a fresh message, ``age = 0``, that term is
the rows' own one-step margin and is left out here). With exact, fresh messages ``m = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = [
    "ObservationModel",
    "Perceived",
    "Perception",
    "gate_offsets",
    "gate_slope_se",
    "gate_slopes",
    "slope_se",
    "window_slope",
]


GATE_RESOLUTION_MPS2 = 0.3
"""[m/s^2] the braking the estimator's gate window should resolve (see
:meth:`ObservationModel.smoothing_steps`)."""


@dataclass(frozen=True)
class ObservationModel:
    """``[observation]``: how others are perceived (see the module docstring; units in names)."""

    position_noise_m: float = 0.0
    speed_noise_mps: float = 0.0
    latency_s: float = 0.0
    dropout: float = 0.0
    margin_sigmas: float = 3.0
    smoothing_s: float = 0.3

    @property
    def exact(self) -> bool:
        """Whether perception is the truth (no noise, no latency, no loss)."""
        return not self.noisy and self.latency_s == 0 and self.dropout == 0

    @property
    def noisy(self) -> bool:
        """Whether positions or speeds carry noise."""
        return self.position_noise_m > 0 or self.speed_noise_mps > 0

    def latency_steps(self, dt: float) -> int:
        """The latency in whole steps (the scenario checks that it is a multiple of the step)."""
        return round(self.latency_s / dt)

    def smoothing_steps(self, dt: float) -> int:
        """Half-width ``D`` [steps] of the window a target's acceleration is estimated over for
        the estimator's gates (:func:`gate_offsets`; 0 without speed noise: the raw speed change
        is exact then).

        The shortest window whose half resolves :data:`GATE_RESOLUTION_MPS2` at
        ``margin_sigmas`` standard errors (a half of ``N`` speeds has ``se = s_v sqrt(12) / (dt
        N^1.5)``), at least 2 and at most ``smoothing_s``: short windows blur the start and end
        of braking less, so low noise gets sharp gates.
        """
        if not self.speed_noise_mps > 0:
            return 0
        n = (self.margin_sigmas * self.speed_noise_mps * math.sqrt(12.0) / (GATE_RESOLUTION_MPS2 * dt)) ** (
            2.0 / 3.0
        )
        return int(min(max(2, math.ceil(n)), max(2, round(self.smoothing_s / dt))))

    def margin_m(self, age_steps: ArrayLike, dt: float, worst_accel: ArrayLike) -> FloatArray:
        """The radius margin [m] for a neighbour seen ``age_steps`` ago (see the module docstring)."""
        held = (np.asarray(age_steps, dtype=np.float64) + 1.0) * dt
        spread = np.hypot(self.position_noise_m, self.speed_noise_mps * held)
        moved = 0.5 * np.asarray(worst_accel, dtype=np.float64) * held**2
        margin = self.margin_sigmas * spread + np.where(held > dt, moved, 0.0)
        return np.where(self.exact, 0.0, margin)


def gate_offsets(half_width: int) -> IntArray:
    """Step offsets (relative to a sampled step ``t``) of the speeds a sample's acceleration gate
    is estimated from: ``t - D .. t + D + 1`` without ``t`` and ``t + 1``, the two speeds the
    sample itself is made of -- a gate on the sample's own noise would select its errors."""
    k = np.arange(-half_width, half_width + 2)
    return k[(k != 0) & (k != 1)]


def window_slope(speeds: FloatArray, offsets: IntArray, dt: float) -> FloatArray:
    """Least-squares slope [m/s^2] of speeds at step ``offsets`` (last axis; NaN if one is missing)."""
    k = offsets - offsets.mean()
    return np.einsum("...n,n->...", speeds, k) / (dt * float(np.sum(k * k)))


def _short(offsets: IntArray) -> IntArray:
    """The inner fifth of the gate window (at least two steps a side): a short window on the step."""
    half = max(2, (offsets.size // 2) // 5)
    return offsets[(offsets >= -half) & (offsets <= half + 1)]


def gate_slopes(speeds: FloatArray, offsets: IntArray, dt: float) -> FloatArray:
    """``(..., 4)`` slopes [m/s^2] over the whole gate window, its half before the sampled step, a
    short window on the step (its inner fifth; see :func:`gate_offsets`) and the half after the
    step: the long windows tell braking from cruising, the short one whether the step itself was
    at a limit, the half after whether the target is about to brake at its limit."""
    before, after, short = offsets < 0, offsets > 1, np.isin(offsets, _short(offsets))
    return np.stack(
        [
            window_slope(speeds, offsets, dt),
            window_slope(speeds[..., before], offsets[before], dt),
            window_slope(speeds[..., short], offsets[short], dt),
            window_slope(speeds[..., after], offsets[after], dt),
        ],
        axis=-1,
    )


def gate_slope_se(speed_noise_mps: float, offsets: IntArray, dt: float) -> FloatArray:
    """Standard errors [m/s^2] of the four :func:`gate_slopes` for speeds with white noise."""
    parts = (offsets, offsets[offsets < 0], _short(offsets), offsets[offsets > 1])
    return np.array([slope_se(speed_noise_mps, o, dt) for o in parts])


def slope_se(speed_noise_mps: float, offsets: IntArray, dt: float) -> float:
    """Standard error [m/s^2] of :func:`window_slope` for speeds with white noise."""
    if offsets.size < 2:
        return 0.0
    k = offsets - offsets.mean()
    return speed_noise_mps / (dt * math.sqrt(float(np.sum(k * k))))


@dataclass
class Perceived:
    """Every vehicle of a step as the others see it (rows in the step's vehicle order)."""

    centre: FloatArray  # (n, 2) [m] dead-reckoned centre
    velocity: FloatArray  # (n, 2) [m/s]
    age: IntArray  # (n,) [steps] age of the message it comes from
    sent_centre: FloatArray  # (n, 2) [m] this step's message (noisy; what arrives L steps later)
    sent_speed: FloatArray  # (n,) [m/s]
    sent_ok: BoolArray  # (n,) the message is not lost


class Perception:
    """The newest arrived message of every vehicle (arrays indexed by integer vehicle id)."""

    def __init__(self, model: ObservationModel, dt: float, seed: int) -> None:
        self.model = model
        self.dt = float(dt)
        self.latency = model.latency_steps(dt)
        self.rng = np.random.default_rng([int(seed), 0x0B5E])
        self._cap = 0
        self._alloc(64)
        self._queue: list[tuple[int, IntArray, FloatArray, FloatArray, FloatArray, BoolArray]] = []

    def _alloc(self, cap: int) -> None:
        old = self._cap
        fields = {"centre": (cap, 2), "speed": (cap,), "heading": (cap, 2), "stamp": (cap,)}
        for name, shape in fields.items():
            arr = np.zeros(shape, dtype=np.int64 if name == "stamp" else np.float64)
            if name == "stamp":
                arr[:] = -1
            if old:
                arr[:old] = getattr(self, "_" + name)[:old]
            setattr(self, "_" + name, arr)
        self._cap = cap

    def perceive(
        self, step: int, uid: IntArray, centre: FloatArray, heading: FloatArray, speed: FloatArray
    ) -> Perceived:
        """Send this step's messages, deliver those stamped ``step - L``, and return what the
        receivers see of every vehicle now."""
        m = self.model
        n = uid.size
        if uid.size and int(uid.max()) >= self._cap:
            self._alloc(max(2 * self._cap, int(uid.max()) + 1))
        # One draw per vehicle and quantity, always in the same order (reproducible).
        pos_err = self.rng.normal(0.0, 1.0, (n, 2)) * m.position_noise_m if m.position_noise_m else 0.0
        spd_err = self.rng.normal(0.0, 1.0, n) * m.speed_noise_mps if m.speed_noise_mps else 0.0
        sent_ok = self.rng.random(n) >= m.dropout if m.dropout else np.ones(n, dtype=bool)
        sent_centre = centre + pos_err
        sent_speed = speed + spd_err
        self._queue.append((step, uid, sent_centre, sent_speed, heading, sent_ok))
        while self._queue and self._queue[0][0] <= step - self.latency:
            stamp, u, c, v, e, ok = self._queue.pop(0)
            u = u[ok]
            self._centre[u], self._speed[u], self._heading[u], self._stamp[u] = c[ok], v[ok], e[ok], stamp
        stamp = self._stamp[uid]
        never = stamp < 0
        age = np.where(never, 0, step - stamp)
        c0 = np.where(never[:, None], sent_centre, self._centre[uid])
        v0 = np.where(never, sent_speed, self._speed[uid])
        e0 = np.where(never[:, None], heading, self._heading[uid])
        velocity = v0[:, None] * e0
        seen = c0 + velocity * (age * self.dt)[:, None]
        return Perceived(seen, velocity, age.astype(np.intp), sent_centre, sent_speed, sent_ok)
