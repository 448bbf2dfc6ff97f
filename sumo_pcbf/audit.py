"""The safety audit: every pair of vehicles, from SUMO's own geometry, independent of the controller.

The controller constrains the conflict pairs it chose (:mod:`sumo_pcbf.pairs`); the audit checks
what actually happened, over *all* vehicle pairs, with the vehicles' centres computed from SUMO's
own front-bumper position, heading angle and length (``c = front - L/2 e``).

Which pairs count
-----------------
Two vehicles ``i, j`` are *in conflict* when they drive the same way (their headings within
:data:`SAME_WAY_COS` of each other, i.e. at most 60 degrees apart) and their bodies overlap
laterally, measured across their mean heading ``e = (e_i + e_j) / |e_i + e_j|``::

    |e x (c_j - c_i)| < (W_i + W_j) / 2 + LATERAL_MARGIN_M                                  [m]

So two cars side by side on parallel lanes are not in conflict (3.2 m lanes leave ~1.4 m between
1.8 m wide bodies), a follower and its leader on one lane are, and two vehicles converging on a
merge become so once their paths overlap. Crossing traffic at a junction is a matter of right of way
(counted by ``collisions`` and ``red_light_violations``), not of the merge barrier.

For a pair in conflict the barrier is the paper's ``h = |c_i - c_j|^2 - r_ij^2`` with
``r_ij = R_safe + max(0, (L_i + L_j)/2 - 5 m)`` (``R_safe`` is meant for two 5 m cars).

Forward invariance, not only distance
-------------------------------------
A pair-step with ``h < -H_TOL`` is classified by where the pair was one step earlier:

- it was in conflict with ``h >= 0`` (in the safe set), or a *controlled* vehicle of the pair changed
  lane into the gap: a **violation** (``safe_set_violations`` when both are controlled,
  ``safe_set_violations_mixed`` when one is SUMO-driven);
- it was not a pair before (SUMO inserted a vehicle there, or a SUMO driver changed lanes into the
  gap): an **unsafe entry**, counted in ``unsafe_entry_pair_steps`` with the time the pair needed to
  get back to ``h >= 0`` (``max_unsafe_entry_recovery_s``).

A pair keeps its class until it is safe again. "Controlled" here means *designated* (drawn to be
automated): a run with the ``sumo`` controller reports the same figures for the same vehicles, which
is what makes the two comparable.

Other figures: ``max_standing_s`` (``max_standing_s_sumo``) is the longest time a controlled
(SUMO-driven) vehicle stood below 0.1 m/s on one lane; ``emergency_stops`` counts controlled
vehicle-steps whose realised deceleration ``(v(t) - v(t - dt)) / dt`` exceeds the vType's emergency
deceleration; red-light crossings are detected in the observe stage (:mod:`sumo_pcbf.sumo.observe`)
and counted here.

Finding the pairs is a sweep along the axis the vehicles spread most on (:func:`near_pairs`):
O(n log n) plus the pairs within ``max r_ij`` along that axis; nothing loops over vehicles in
Python except over the (rare) unsafe pairs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from ._numpy import count_nonzero, row_dot, row_norm

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = [
    "H_TOL",
    "LATERAL_MARGIN_M",
    "REFERENCE_LENGTH_M",
    "SAME_WAY_COS",
    "AuditFigures",
    "AuditInput",
    "PairFrame",
    "SafetyAudit",
    "conflict_mask",
    "near_pairs",
    "pair_frame",
    "pair_radius",
]

H_TOL = 1e-9  # [m^2] h below -H_TOL is outside the safe set (rounding of d^2 - r^2 is ~1e-12)
LATERAL_MARGIN_M = 0.5  # [m] bodies closer than this laterally share a path
SAME_WAY_COS = 0.5  # headings within 60 degrees drive the same way
REFERENCE_LENGTH_M = 5.0  # [m] R_safe is meant for two vehicles of this length
STANDING_MPS = 0.1  # [m/s] slower than this counts as standing (SUMO's halting threshold)


def pair_radius(r_safe: float, length_i: FloatArray, length_j: FloatArray) -> FloatArray:
    """``r_ij = R_safe + max(0, (L_i + L_j)/2 - 5 m)`` [m]: longer vehicles add their extra half-lengths."""
    return r_safe + np.maximum(0.0, 0.5 * (length_i + length_j) - REFERENCE_LENGTH_M)


def near_pairs(centre: FloatArray, reach: float) -> tuple[IntArray, IntArray]:
    """Every pair ``i < j`` whose centres may be closer than ``reach`` [m], as two index arrays.

    A sweep along the axis on which the vehicles spread most (roads are long and thin): after one
    sort, the vehicles within ``reach`` ahead of each one along that axis are a contiguous range;
    of those, the pairs also within ``reach`` on the other axis are kept. Each pair appears once.
    """
    n = centre.shape[0]
    if n < 2 or not reach > 0:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    spread = np.maximum.reduce(centre, axis=0) - np.minimum.reduce(centre, axis=0)
    axis = 1 if spread[1] > spread[0] else 0
    along_axis = centre[:, axis]
    order = along_axis.argsort(kind="stable")
    along = along_axis[order]
    rank = np.arange(n)
    count = along.searchsorted(along + reach, side="right") - rank - 1
    total = int(np.add.reduce(count))
    if total == 0:
        return np.zeros(0, np.intp), np.zeros(0, np.intp)
    first = rank.repeat(count)
    # The k-th pair (k = 0, 1, ...) of the vehicle of rank r is with the vehicle of rank r + 1 + k.
    second = np.arange(total) + (rank + 1 - (np.cumsum(count) - count)).repeat(count)
    i, j = order[first], order[second]
    across = centre[:, 1 - axis]
    keep = np.abs(across[i] - across[j]) < reach
    i, j = i[keep], j[keep]
    return np.minimum(i, j), np.maximum(i, j)


class PairFrame(NamedTuple):
    """Pairs ``(i, j)`` in their common frame: whether they drive the same way, their unit mean
    heading (p, 2), the centre offset ``dx = x_j - x_i`` (p, 2) [m] and its signed part across the
    mean heading [m]. Computed once per step and shared by the checks on the same candidates."""

    same_way: BoolArray
    mean: FloatArray
    dx: FloatArray
    signed: FloatArray


def pair_frame(centre: FloatArray, heading: FloatArray, i: IntArray, j: IntArray) -> PairFrame:
    """The :class:`PairFrame` of pairs ``(i, j)`` from centres (n, 2) [m] and unit headings (n, 2)."""
    e_i, e_j = heading[i], heading[j]
    same_way = row_dot(e_i, e_j) > SAME_WAY_COS
    mean = e_i + e_j
    mean /= np.maximum(row_norm(mean), 1e-12)[:, None]
    dx = centre[j] - centre[i]
    return PairFrame(same_way, mean, dx, mean[:, 0] * dx[:, 1] - mean[:, 1] * dx[:, 0])


def conflict_mask(
    centre: FloatArray,
    heading: FloatArray,
    width: FloatArray,
    i: IntArray,
    j: IntArray,
    velocity: FloatArray | None = None,
    lookahead_s: float = 0.0,
    both: bool = False,
    frame: PairFrame | None = None,
) -> BoolArray | tuple[BoolArray, BoolArray]:
    """Whether pairs ``(i, j)`` drive the same way with laterally overlapping bodies (module docstring).

    With ``velocity`` (n, 2) [m/s] and ``lookahead_s`` > 0, also the pairs whose lateral offset,
    closing at its current rate, would overlap within ``lookahead_s`` [s]: two roads that converge
    (a ramp drawn alongside a motorway) become a pair before their vehicles are side by side.
    ``both``: return ``(now, with_lookahead)`` from one pass. ``frame``: the pairs'
    :func:`pair_frame`, when the caller has it already.
    """
    same_way, mean, _, signed = pair_frame(centre, heading, i, j) if frame is None else frame
    lateral = np.abs(signed)
    limit = 0.5 * (width[i] + width[j]) + LATERAL_MARGIN_M
    now = same_way & (lateral < limit)
    if velocity is None or lookahead_s <= 0:
        return (now, now) if both else now
    dv = velocity[j] - velocity[i]
    rate = mean[:, 0] * dv[:, 1] - mean[:, 1] * dv[:, 0]  # d(signed)/dt [m/s]
    closing = np.minimum(0.0, np.sign(signed) * rate)  # < 0 while the offset shrinks
    ahead = same_way & (lateral + closing * lookahead_s < limit)
    return (now, ahead) if both else ahead


@dataclass
class AuditInput:
    """One step as the audit sees it: SUMO's geometry of every vehicle (arrays of length n)."""

    time_s: float
    uid: IntArray  # stable integer id of each vehicle
    centre: FloatArray  # (n, 2) [m], from SUMO's position, angle and length
    heading: FloatArray  # (n, 2) unit vectors from SUMO's angle
    length: FloatArray  # [m]
    width: FloatArray  # [m]
    speed: FloatArray  # [m/s]
    controlled: BoolArray  # designated (automated) vehicles
    lane_key: IntArray  # (edge index << 8 | lane index), -1 off the network: lane-change detection
    emergency_decel: FloatArray  # [m/s^2] > 0, the vType's
    red_crossings: int = 0  # controlled vehicles that crossed a stop line on red in the last step


@dataclass
class AuditFigures:
    """Running totals of a run (names as in ``summary.json``)."""

    safe_set_violations: int = 0
    safe_set_violations_mixed: int = 0
    unsafe_entry_pair_steps: int = 0
    max_unsafe_entry_recovery_s: float = 0.0
    controlled_pair_steps: int = 0
    red_light_violations: int = 0
    emergency_stops: int = 0
    max_standing_s: float = 0.0
    max_standing_s_sumo: float = 0.0
    min_pair_distance_m: float = float("inf")
    min_pair_h_m2: float = float("inf")


@dataclass
class _Unsafe:
    violation: bool  # else an unsafe entry
    since_s: float
    both_controlled: bool


@dataclass
class SafetyAudit:
    """Audits every step; keeps what it needs of the previous step (by uid) to classify new pairs.

    ``r_safe`` [m]; ``dt`` [s] the step. :meth:`step` returns this step's unsafe pairs
    ``(i, j, h, is_violation)`` as arrays over the step's vehicles (tests compare them with a
    brute-force check).
    """

    r_safe: float
    dt: float
    figures: AuditFigures = field(default_factory=AuditFigures)
    _unsafe: dict[int, _Unsafe] = field(default_factory=dict)
    _cap: int = 0
    _seen: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    _centre: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    _heading: FloatArray = field(default_factory=lambda: np.zeros((0, 2)))
    _speed: FloatArray = field(default_factory=lambda: np.zeros(0))
    _lane_key: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))
    _stand_since: FloatArray = field(default_factory=lambda: np.zeros(0))
    _step: int = 0

    def _ensure(self, n: int) -> None:
        if n <= self._cap:
            return
        cap = max(64, self._cap)
        while cap < n:
            cap *= 2
        for name, fill, shape in (
            ("_seen", -1, ()),
            ("_centre", 0.0, (2,)),
            ("_heading", 0.0, (2,)),
            ("_speed", 0.0, ()),
            ("_lane_key", -1, ()),
            ("_stand_since", np.nan, ()),
        ):
            old = getattr(self, name)
            new = np.full((cap, *shape), fill, dtype=old.dtype)
            new[: self._cap] = old
            setattr(self, name, new)
        self._cap = cap

    def reach(self, length: FloatArray) -> float:
        """Twice the largest ``r_ij`` of this step's vehicles [m]: candidate pairs must cover it.

        Unsafe pairs lie within ``r_ij``; the distance figures (``min_pair_distance_m``) and
        ``controlled_pair_steps`` are taken over the pairs in conflict within this reach.
        """
        if not length.size:
            return 0.0
        return 2.0 * (self.r_safe + max(0.0, float(np.maximum.reduce(length)) - REFERENCE_LENGTH_M))

    def step(
        self,
        s: AuditInput,
        candidates: tuple[IntArray, IntArray] | None = None,
        conflict: BoolArray | None = None,
    ) -> tuple[IntArray, IntArray, FloatArray, BoolArray]:
        """Audit one step (module docstring) and update the figures.

        ``candidates``: pairs ``i < j`` from :func:`near_pairs` with a reach of at least
        :meth:`reach` (found here when not given); ``conflict``: their :func:`conflict_mask`
        (computed here when not given).
        """
        f = self.figures
        uid = s.uid
        self._ensure(int(np.maximum.reduce(uid)) + 1 if uid.size else 0)
        here_before = self._seen[uid] == self._step - 1
        f.red_light_violations += int(s.red_crossings)
        # Realised deceleration over the last step, from SUMO's speeds.
        if count_nonzero(here_before & s.controlled):
            k = (here_before & s.controlled).nonzero()[0]
            accel = (s.speed[k] - self._speed[uid[k]]) / self.dt
            f.emergency_stops += int(count_nonzero(accel < -s.emergency_decel[k] - 1e-6))

        self._standing(s, here_before)
        i, j = near_pairs(s.centre, self.reach(s.length)) if candidates is None else candidates
        if conflict is None:
            conflict = conflict_mask(s.centre, s.heading, s.width, i, j)
        keep = conflict & (s.controlled[i] | s.controlled[j])
        i, j = i[keep], j[keep]
        dx = s.centre[i] - s.centre[j]
        dist = np.sqrt(row_dot(dx, dx))
        r = pair_radius(self.r_safe, s.length[i], s.length[j])
        h = dist * dist - r * r
        # Figures over pairs within the audit's own reach, whatever reach the candidates had.
        both = s.controlled[i] & s.controlled[j] & (dist < self.reach(s.length))
        if count_nonzero(both):
            f.min_pair_distance_m = min(f.min_pair_distance_m, float(np.minimum.reduce(dist[both])))
            f.min_pair_h_m2 = min(f.min_pair_h_m2, float(np.minimum.reduce(h[both])))
        unsafe = (h < -H_TOL).nonzero()[0]
        violation = np.zeros(unsafe.size, dtype=bool)
        now_unsafe: dict[int, _Unsafe] = {}
        if unsafe.size:
            prev_conflict = self._previous_conflict(s, i[unsafe], j[unsafe], here_before)
            moved = self._own_lane_change(s, i[unsafe], j[unsafe], here_before)
            for n_, p in enumerate(unsafe.tolist()):
                a, b = int(uid[i[p]]), int(uid[j[p]])
                key = min(a, b) << 32 | max(a, b)
                state = self._unsafe.get(key)
                if state is None:
                    state = _Unsafe(bool(prev_conflict[n_] or moved[n_]), s.time_s, bool(both[p]))
                now_unsafe[key] = state
                violation[n_] = state.violation
                if state.violation:
                    if state.both_controlled:
                        f.safe_set_violations += 1
                    else:
                        f.safe_set_violations_mixed += 1
                else:
                    f.unsafe_entry_pair_steps += 1
        for key, state in self._unsafe.items():  # pairs that recovered (or left) since the last step
            if key not in now_unsafe and not state.violation:
                f.max_unsafe_entry_recovery_s = max(f.max_unsafe_entry_recovery_s, s.time_s - state.since_s)
        self._unsafe = now_unsafe
        f.controlled_pair_steps += int(count_nonzero(both))

        self._seen[uid] = self._step
        self._centre[uid] = s.centre
        self._heading[uid] = s.heading
        self._speed[uid] = s.speed
        self._lane_key[uid] = s.lane_key
        self._step += 1
        return i[unsafe], j[unsafe], h[unsafe], violation

    def _standing(self, s: AuditInput, here_before: BoolArray) -> None:
        """How long each vehicle has stood (speed < STANDING_MPS) on the same lane; the longest."""
        uid = s.uid
        since = self._stand_since[uid]
        standing = s.speed < STANDING_MPS
        same_lane = here_before & (self._lane_key[uid] == s.lane_key)
        since = np.where(
            standing & same_lane & np.isfinite(since), since, np.where(standing, s.time_s, np.nan)
        )
        self._stand_since[uid] = since
        waited = np.where(np.isfinite(since), s.time_s - since, 0.0)
        f = self.figures
        if count_nonzero(s.controlled):
            f.max_standing_s = max(f.max_standing_s, float(np.maximum.reduce(waited[s.controlled])))
        if count_nonzero(~s.controlled):
            sumo_driven = float(np.maximum.reduce(waited[~s.controlled]))
            f.max_standing_s_sumo = max(f.max_standing_s_sumo, sumo_driven)

    def finish(self, time_s: float) -> AuditFigures:
        """Close the open unsafe entries at the end of the run and return the figures."""
        for state in self._unsafe.values():
            if not state.violation:
                self.figures.max_unsafe_entry_recovery_s = max(
                    self.figures.max_unsafe_entry_recovery_s, time_s - state.since_s
                )
        return self.figures

    def _previous_conflict(
        self, s: AuditInput, i: IntArray, j: IntArray, here_before: BoolArray
    ) -> BoolArray:
        """Whether each pair existed one step ago, in conflict (it was then in the safe set)."""
        both_here = here_before[i] & here_before[j]
        out = np.zeros(i.size, dtype=bool)
        if count_nonzero(both_here):
            ui, uj = s.uid[i[both_here]], s.uid[j[both_here]]
            centre = np.concatenate([self._centre[ui], self._centre[uj]])
            heading = np.concatenate([self._heading[ui], self._heading[uj]])
            width = np.concatenate([s.width[i[both_here]], s.width[j[both_here]]])
            m = ui.size
            out[both_here] = conflict_mask(centre, heading, width, np.arange(m), np.arange(m, 2 * m))
        return out

    def _own_lane_change(self, s: AuditInput, i: IntArray, j: IntArray, here_before: BoolArray) -> BoolArray:
        """Whether a controlled vehicle of each pair changed lane (same edge, other lane) in the last step."""

        def changed(k: IntArray) -> BoolArray:
            before = self._lane_key[s.uid[k]]
            now = s.lane_key[k]
            same_edge = (before >> 8) == (now >> 8)
            return here_before[k] & s.controlled[k] & (before >= 0) & (now >= 0) & same_edge & (before != now)

        return changed(i) | changed(j)
