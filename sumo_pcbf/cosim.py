"""One step of the co-simulation, as a pipeline of stages over arrays of all vehicles.

    observe   SUMO -> Snapshot          ids, lanes, SUMO's own positions/headings, speeds, route needs
    perceive  Snapshot -> what others see of each vehicle (:mod:`sumo_pcbf.observation`: noisy,
              late, lost messages, dead-reckoned; the truth when ``[observation]`` is exact)
    pairs     Snapshot -> ConflictPairs leaders along each route, merge partners, lane-change targets
    estimate  last step's samples -> the style estimator
    styles    estimates -> alpha of every controlled vehicle (assigned, or the adaptive rule)
    rows      P-CBF rows of the pairs, stop rows (red lights, closed links, ends of lanes to leave)
    nominal   cruise + time gap to the vehicle (or stop point) ahead
    filter    one batched call for every controlled vehicle
    actuate   accelerations and lane-change modes -> SUMO
    audit     every vehicle pair from SUMO's geometry (:mod:`sumo_pcbf.audit`)

Only observe and actuate touch SUMO (:mod:`sumo_pcbf.sumo.observe`); the controller is handed the
API module (``libsumo`` or ``traci``), so the same code runs in :func:`sumo_pcbf.runner.run`, in a
user's TraCI loop (:class:`sumo_pcbf.sumo.listener.PcbfStepListener`) and in sumo-gui.

Geometry. Barriers use vehicle *centres* ``front - L/2 e`` from SUMO's position and angle, and
``h = ||x_i - x_j||^2 - r^2`` with ``r = R_safe + max(0, (L_i + L_j)/2 - 5 m)`` (``R_safe`` is meant
for two 5 m cars); the filter's rows add a margin to ``r`` (:func:`row_margin`: what a neighbour's
braking takes off the distance in one step). Pairs on parallel lanes (lane-change targets) use the
longitudinal part of ``dx`` only: the neighbour is projected onto the ego's heading.

Perception. The rows, the lane-change gate and the estimator see the *other* vehicles where they
are perceived (``_seen_centre``, ``_seen_velocity``), with the radius grown by the perception margin
(``ObservationModel.margin_m``); a vehicle's own state, the stop points and the audit are exact.

Rules of the road. A stop point (a red signal, a yellow one the vehicle can still stop for, the end
of a lane its route must leave) is an upper-bound row that keeps the vehicle able to stop before it
(:mod:`sumo_pcbf.stops`), and a standing leader for the nominal controller. Speed mode 32 leaves
every SUMO clamp off, so the commanded acceleration is realised exactly. Measured with SUMO 1.28:
the red-light bit (16) stops a vehicle in one step (up to 20 m/s^2), so signals are the
controller's (the stop row); the right-of-way bit (8) has no effect without the safe-speed bit (1),
so in a *yield zone* (lanes at and before a junction with a yield link and no signal:
:class:`~sumo_pcbf.sumo.roadrules.RoadRules`) controlled vehicles run with speed mode 9 (safe speed
and right of way): SUMO may slow the P-CBF command down there, never speed it up, and crossing
traffic is resolved by SUMO's junction model as for its own drivers. ``StepRecord.yielding`` says
which vehicles were in a yield zone.

Lane changes stay with SUMO (lane-change mode 597: strategic, cooperative, speed-gain and keep-right
changes, respecting others' gaps, as for SUMO's drivers; 513, strategic only, with
``control.lane_changes = "route"`` and while a change would land inside a neighbour's radius,
:func:`beside_too_close`). A controlled vehicle whose route needs a lane change (``getBestLanes``)
may change only while both target-lane neighbours are at ``h >= 0`` (longitudinally) and their rows
admit a comfortable acceleration, with the ego placed where the change puts it
(:meth:`PcbfController._landed_h`); while the change is pending, the target lane's leader is a
leader of the nominal (the vehicle falls in behind it instead of waiting at the lane end), and the
point where the lane stops serving the route is a stop point. Once the change is *due*
(:data:`LOOK_AHEAD_S` per change before the lane's end) a vehicle blocked by the target lane's
follower falls back behind it, and a controlled follower lets in a vehicle near its lane's end or
one that must cross several lanes. SUMO's ``lcStrategic`` is :data:`LC_STRATEGIC` for controlled
vehicles.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from itertools import repeat
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ._numpy import clip, count_nonzero, full, in_sorted, row_dot, row_norm
from .adaptive import StyleTable, pairwise_rows
from .audit import (
    LATERAL_MARGIN_M,
    AuditInput,
    PairFrame,
    SafetyAudit,
    conflict_mask,
    near_pairs,
    pair_frame,
    pair_radius,
)
from .braking import braking_barrier, braking_rows, pair_inputs, path_cosine, stopping_distance
from .disturbance import BrakeEvents
from .estimator import (
    EstimatorConfig,
    StyleEstimator,
    braking_style_samples,
    style_samples,
    unusable_samples,
)
from .observation import Perception, gate_offsets, gate_slope_se, gate_slopes
from .pairs import (
    KIND_LANE_CHANGE,
    KIND_LEADER,
    KIND_MERGE,
    ConflictPairs,
    LaneTable,
    conflict_pairs,
)
from .pcbf import pad_alphas, pair_rows
from .safety_filter import C_EPS, FilterProblem, FilterResult, FilterStatus, make_filter
from .scenario import SUMO_CONTROLLERS, baseline_type_id
from .stops import can_stop, stop_accel_bound, uniform_stop_decel
from .sumo import observe as sumo_io

_RELAXED, _FALLBACK = int(FilterStatus.RELAXED), int(FilterStatus.FALLBACK)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = ["PcbfController", "StepRecord", "assignment"]

LC_MODE_STRATEGIC = 513  # strategic changes only, respecting the speed/brake gaps of others
LC_MODE_ALL = 597
"""Strategic, cooperative, speed-gain and keep-right changes (SUMO's own drivers make all four),
respecting the speed/brake gaps of others: ``control.lane_changes = "all"``, the default. The
route's changes still pass the gate; the others are shut (:data:`LC_MODE_STRATEGIC`) while a
change would land inside a neighbour's radius (:func:`beside_too_close`). With strategic changes
only, controlled vehicles stay in the lane their route needs: on the on-ramp the right lane takes
the whole ramp flow, on I-24 they queue in one lane of a two-lane cross street."""
LC_MODE_BLOCKED = 0
SPEED_MODE_TAKEOVER = 32  # no SUMO clamps: the commanded acceleration is realised exactly
SPEED_MODE_YIELD = 9  # safe speed + right of way: SUMO may slow the command down, never speed it up
LANE_END_MARGIN_M = 1.0  # [m] stop this far before the end of a lane that must be left
STOP_LINE_MARGIN_M = 0.5  # [m] stop this far before a red signal
CLEAR_M = 3.0  # [m] room beyond a junction, besides its own length, a vehicle needs to enter it
CRAWL_MPS = 2.0  # [m/s] a leader slower than this beyond a junction may not clear it in time
COURTESY_M = 100.0  # [m] a route's change this close to its lane's end is due whatever the speed
NEAR_REACH_R_SAFE = 3.0
FALL_BACK_MIN_MPS = 2.0  # [m/s] a vehicle falls back behind a blocking follower only this fast
LANE_CHANGE_ROOM_M = 1.0  # [m] extra room the nominal plans where a lane change is to happen
NEXT_LANE_M = 3.5  # [m] how far sideways a lane change moves a vehicle, at most (SUMO's lanes: 3.2 m)
VOLUNTARY_MARGIN_M = 1.0  # [m] room beyond the radius a change SUMO's drivers would make must leave
HANDOVER_MPS = 1.0  # [m/s] a vehicle this slow ...
HANDOVER_LANE_END_M = 5.0  # [m] ... this close to the end of a lane it must leave, whose change is
# kept back only by SUMO-driven followers' braking, leaves the change to SUMO's own gap acceptance:
# SUMO asks its drivers to open a gap only for a vehicle that signals the change. On I-24 at
# penetration 0.5 (seed 2) a vehicle stood 82.4 s at the end of a 94 m acceleration lane with the
# change held back (SUMO alone: 5.6 s); with the hand-over, 28.8 s (docs/real).
LC_STRATEGIC = 3.0
"""SUMO's ``lcStrategic`` for controlled vehicles (SUMO's default 1): SUMO's strategic lane changer
looks ``10 s x lcStrategic`` of driving ahead per lane change a route needs. SUMO's own drivers
also drift right (keep-right) and are let in by cooperative followers; controlled vehicles do
neither (lane-change mode 513), so they start three times as early. Measured on I-24 at
penetration 1.0: with SUMO's default the off-ramp traffic reached its lane end and stood there."""
LC_STRATEGIC_PARAM = str(LC_STRATEGIC)
LOOK_AHEAD_S = 10.0 * LC_STRATEGIC
"""[s] of driving per lane change: once a route's change is this close to its lane's end it is
*due*: the vehicle falls back behind a target-lane follower that blocks it, and a controlled
follower lets it in."""
RELEASE_EVERY_S = 10.0  # [s] how often the estimator frees the pairs of vehicles that left
NEVER = np.iinfo(np.int64).min  # the step tag of a ring entry never written
"""Vehicles ahead whose bodies overlap the ego's path within this many ``R_safe`` are conflict pairs
even where the lane graph does not relate them (two branches of a diverge that still overlap)."""
ROW_MARGIN_M = 1e-3
"""[m] the least margin the filter's rows add to ``r``: a vehicle that settles on its boundary in
steady following (h -> 0) stays just inside the safe set measured with ``r``, instead of dithering
around h = 0 by the discrete-time residual of the one-step prediction (seen: h down to
-2.6e-6 m^2, 0.2 um)."""


BRAKING_MARGIN_M = 0.05
"""[m] the margin the braking barrier's rows add to ``r``: its one-step prediction is exact along a
straight line, but on a bend the vehicles' travel leaves the line of centres (measured in the brake
test on the default on-ramp's ramp, both vehicles at their hardest braking at 10 m/s: the true
barrier fell 3 mm and 16 mm below the predicted value in one step). The margin absorbs single
steps of that; inside it the safety row asks :data:`BRAKING_RECOVERY_S` worth of it back each step,
so that errors of many binding steps do not add up. (The brake test's one pair that left the set,
forward invariance 1 - 5e-6 in its worst run, was a leader braking into the junction's bend: its
share of the stopping distance now comes from its lane's path, :meth:`PcbfController._path_cosine`.)"""
BRAKING_RECOVERY_S = 0.25
"""[s] a pair inside the braking margin must win it back within this time: the safety row asks
``BRAKING_MARGIN_M * min(1, dt / BRAKING_RECOVERY_S)`` per step (2 cm at 0.1 s steps, above the
16 mm error measured; the error shrinks with dt^2, the recovery only with dt)."""


def row_margin(a_min: float, dt: float, ballistic: bool) -> float:
    """The margin [m] the filter's rows add to ``r``: what a neighbour braking at ``|a_min|`` during
    the step takes off the distance the constant-velocity prediction of ``hdot`` expects
    (``|a_min| dt^2`` under SUMO's Euler update, half that under the ballistic one), at least
    :data:`ROW_MARGIN_M`. The P-CBF row assumes the neighbour keeps its velocity (the paper's
    model); with this margin a leader that brakes as hard as the ego can does not take the pair
    out of the safe set measured with ``r`` within a step."""
    return max(ROW_MARGIN_M, abs(a_min) * dt * dt * (0.5 if ballistic else 1.0))


def assignment(seed: int, vehicle_id: str) -> tuple[float, float]:
    """Two reproducible uniforms in [0, 1) for a vehicle: (controlled?, which style?).

    A hash of the seed and the SUMO id, so the draw does not depend on insertion order or on the
    other vehicles: a vehicle keeps its role when penetration or demand elsewhere changes.
    """
    digest = hashlib.blake2b(f"{seed}:{vehicle_id}".encode(), digest_size=16).digest()
    a = int.from_bytes(digest[:8], "little") / 2.0**64
    b = int.from_bytes(digest[8:], "little") / 2.0**64
    return a, b


@dataclass
class StepRecord:
    """What one control step saw and did (arrays over the vehicles present at that step).

    The ``pair_*`` arrays (the controller's conflict pairs with a controlled ego, in the geometry the
    rows use) are filled only when the controller has an ``on_step`` callback. The ``audit_*`` arrays
    are this step's unsafe pairs found by the audit (indices into this step's vehicles).
    """

    time_s: float
    ids: list[str]
    uid: IntArray
    controlled: BoolArray
    lane: IntArray
    lanepos: FloatArray
    front: FloatArray  # (n, 2) [m] SUMO's front-bumper position
    speed: FloatArray  # [m/s]
    heading: FloatArray  # (n, 2)
    length: FloatArray  # [m]
    a_nominal: FloatArray  # NaN for background vehicles
    a_command: FloatArray  # NaN for background vehicles
    status: NDArray[np.int8]  # FilterStatus, -1 for background vehicles
    a_min: FloatArray  # (n,) lower bound each controlled vehicle's filter used (NaN otherwise)
    a_max: FloatArray  # (n,)
    pair_h: FloatArray  # (p,) h of every safety-relevant pair with a controlled ego [m^2]
    pair_distance: FloatArray  # (p,) distance used in h [m]
    pair_r: FloatArray  # (p,) radius used in h [m]
    pair_ego: IntArray  # (p,) index into this step's vehicles
    pair_other: IntArray
    pair_both_controlled: BoolArray
    pair_kind: NDArray[np.int8]
    alpha: FloatArray  # (n, q) style each controlled vehicle used this step (NaN rows otherwise)
    filter_result: FilterResult | None
    yielding: BoolArray = field(default_factory=lambda: np.zeros(0, bool))
    designated: BoolArray = field(default_factory=lambda: np.zeros(0, bool))  # drawn to be automated
    audit_i: IntArray = field(default_factory=lambda: np.zeros(0, np.intp))
    audit_j: IntArray = field(default_factory=lambda: np.zeros(0, np.intp))
    audit_h: FloatArray = field(default_factory=lambda: np.zeros(0))
    audit_violation: BoolArray = field(default_factory=lambda: np.zeros(0, bool))
    left_safe_set: int = 0  # controlled row pairs in the barrier's safe set last step, not now


@dataclass
class _Registry:
    """Per-vehicle facts, indexed by an integer uid given at first sight (kept across steps)."""

    uid_of: dict[str, int] = field(default_factory=dict)
    names: list[str] = field(default_factory=list)
    cap: int = 0

    FIELDS = (
        ("designated", bool, False),
        ("controlled", bool, False),
        ("adapts", bool, True),  # pcbf-adaptive: whether its style follows the adaptive rule
        ("style", np.intp, -1),
        ("length", np.float64, 5.0),
        ("width", np.float64, 1.8),
        ("min_gap", np.float64, 2.5),
        ("speed_factor", np.float64, 1.0),
        ("accel", np.float64, 2.6),
        ("decel", np.float64, 4.5),
        ("emergency_decel", np.float64, 9.0),
        ("a_min", np.float64, -4.5),
        ("a_max", np.float64, 2.5),
        ("lc_mode", np.int64, -1),
        ("speed_mode", np.int64, -1),
        ("speed_now", np.float64, np.nan),
        ("seen_speed", np.float64, np.nan),  # the speed the controlled vehicles perceived last step
        ("seen_step", np.int64, -1),
        ("prev_pos", np.intp, -1),
        ("prev_pos_step", np.int64, -1),
        ("lane_now", np.intp, -1),
        ("best_lane", np.intp, -1),
        ("best_offset", np.int64, 0),
        ("best_length", np.float64, np.inf),
        ("best_target", np.intp, -1),
        ("best_sequence_end", np.float64, np.inf),
        ("best_sequence_lane", np.intp, -1),
    )

    def ensure(self, n: int) -> None:
        if n <= self.cap:
            return
        cap = max(64, self.cap)
        while cap < n:
            cap *= 2
        for name, dtype, fill in self.FIELDS:
            arr = full(cap, fill, dtype=dtype)
            if self.cap:
                arr[: self.cap] = getattr(self, name)
            setattr(self, name, arr)
        self.cap = cap

    def assign(self, ids: list[str]) -> tuple[IntArray, IntArray]:
        """uids of ``ids`` (new ones appended) and the indices of the new vehicles."""
        uid = np.fromiter(map(self.uid_of.get, ids, repeat(-1)), dtype=np.intp, count=len(ids))
        new = (uid < 0).nonzero()[0]
        for k in new.tolist():
            u = len(self.names)
            self.uid_of[ids[k]] = u
            self.names.append(ids[k])
            uid[k] = u
        if new.size:
            self.ensure(len(self.names))
        return uid, new


@dataclass
class _Previous:
    """One past step as the observers received it, for the estimator (which needs the speed change
    over the step, and with noise the speeds around it)."""

    step: int
    uid: IntArray
    centre: FloatArray  # (n, 2) [m] each vehicle's own message (its centre, with its noise)
    velocity: FloatArray  # (n, 2) [m/s] from the message's speed
    heading: FloatArray
    speed: FloatArray  # (n,) [m/s] the message's speed
    length: FloatArray
    sent: BoolArray  # (n,) the message was not lost
    seen_centre: FloatArray  # (n, 2) [m] where the vehicles were perceived at this step
    seen_velocity: FloatArray  # (n, 2) [m/s]
    seen_margin: FloatArray  # (n,) [m] the rows' perception margin against each vehicle
    pairs: ConflictPairs  # the step's conflict pairs (the observers' own)
    pair_active: BoolArray  # (p,) each pair's row bound its ego's answer (the observers know theirs)
    partners: ConflictPairs  # pairs from lanes and positions alone (what an observer can derive)
    alpha: FloatArray  # (n, q) style each vehicle used (NaN rows for background vehicles)


@dataclass
class PairGeometry:
    """The positions used in ``h`` for each conflict pair (neighbour projected for lane changes)."""

    x_i: FloatArray  # (p, 2) [m]
    x_j: FloatArray  # (p, 2) [m]
    r: FloatArray  # (p,) [m]
    distance: FloatArray  # (p,) [m]
    h: FloatArray  # (p,) [m^2]


def braking_gap(v_follower, v_leader, b_follower, b_leader):
    """How much farther the follower runs than its leader when both brake to a stop [m]:

        max(0, v_f^2 / (2 b_f) - v_l^2 / (2 b_l))        (v [m/s], b > 0 [m/s^2])

    A follower this far behind (bumper to bumper, plus its standstill gap) stops behind a leader
    that brakes at ``b_l`` when it brakes at ``b_f`` itself, without reaction time.
    """
    return np.maximum(0.0, v_follower**2 / (2.0 * b_follower) - v_leader**2 / (2.0 * b_leader))


def courtesy_passed_on(pairs: ConflictPairs, courtesy: BoolArray, controlled, length, r_safe: float):
    """Courtesy one vehicle further back, as (vehicle, merger, front-to-front gap [m]) arrays.

    ``courtesy`` marks lane-change pairs (merger ahead, target lane's follower behind) whose
    follower is to let the merger in. That follower is the nearest vehicle behind the merger; at
    speed it is often too close to stop behind it (a car 4 m behind a standing truck's rear at
    9 m/s), and once it has passed, the next one is as close. So a controlled vehicle right behind
    such a follower (its ``FOLLOWER`` pairs) lets the merger in as well, while its centre is still
    ``r`` behind the merger's: behind a follower that stops it stops anyway, behind one that passes
    it is the gap.
    """
    empty = (np.zeros(0, np.intp), np.zeros(0, np.intp), np.zeros(0))
    first = courtesy.nonzero()[0]
    if first.size == 0:
        return empty
    fol = (pairs.is_follower & (pairs.gap_m <= 0) & controlled[pairs.other]).nonzero()[0]
    owner = pairs.ego[fol]  # ascending: pairs are ordered by ego
    follower = pairs.other[first]
    lo, hi = np.searchsorted(owner, follower, "left"), np.searchsorted(owner, follower, "right")
    count = hi - lo
    if not count_nonzero(count):
        return empty
    at = fol[np.repeat(lo, count) + np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)]
    merger = np.repeat(pairs.ego[first], count)
    back = pairs.other[at]
    gap = np.repeat(-pairs.gap_m[first], count) - pairs.gap_m[at]
    centre_gap = gap - 0.5 * (length[merger] - length[back])
    keep = centre_gap >= pair_radius(r_safe, length[merger], length[back])
    return back[keep], merger[keep], gap[keep]


def landed_pose(front, lane_heading, lanepos, length, centre, heading) -> tuple[FloatArray, FloatArray]:
    """Centre and unit heading (n, 2) [m] SUMO reports for a vehicle just after an instantaneous
    lane change, as the audit reads them (front bumper, angle and length).

    ``front`` / ``lane_heading`` are the front bumper and the lane's direction on the target lane
    at the vehicle's lane position ``lanepos`` [m] (SUMO keeps it through the change); ``centre``
    / ``heading`` its pose now, ``length`` [m]. SUMO reports the body along the line from the back
    to the front (``MSVehicle::computeAngle``). With ``lanepos >= length`` the back is on the
    target lane too:

        centre = front - L/2 * lane_heading

    Otherwise the back is still on the lane before the one the vehicle left, where it is now
    (``back = centre - L/2 * heading``), and the body is slanted across both lanes:

        u = (front - back) / |front - back|,    centre = front - L/2 * u

    On I-24's acceleration lane that centre lies 0.4 m nearer the target lane's leader than the
    straight one: a change allowed at 7.66 m from it came out at 7.34 m, inside ``R_safe`` = 7.5 m.
    """
    half = 0.5 * np.asarray(length, dtype=np.float64)[:, None]
    back = front - 2.0 * half * lane_heading
    on_previous = np.asarray(lanepos) < np.asarray(length)
    back[on_previous] = (centre - half * heading)[on_previous]
    body = front - back
    body = body / row_norm(body)[:, None]
    return front - half * body, body


def landing_conflicts(
    pending, i, j, conflict_now, centre, landed_centre, landed_heading, width, length, r_safe: float
) -> BoolArray:
    """Pending lane changes that would put the ego inside the radius of a vehicle in conflict with it
    by the audit's measure (:func:`sumo_pcbf.audit.conflict_mask`), whichever lane that vehicle is on.

    ``(i, j)`` are the audit's candidate pairs and ``conflict_now`` their conflict mask now;
    ``landed_centre`` / ``landed_heading`` (n, 2) hold every vehicle where it will be, a pending ego
    on its target lane. The target lane's leader and follower are not the only ones a change can
    reach: a 15 m truck still angled off a junction's curve reaches into the next lane. A pair that
    is already unsafe and in conflict is not the change's doing and does not block it.
    """
    out = np.zeros(pending.size, dtype=bool)
    mine = pending[i] | pending[j]
    if not count_nonzero(mine):
        return out
    a, b = i[mine], j[mine]
    r2 = pair_radius(r_safe, length[a], length[b]) ** 2
    d = landed_centre[a] - landed_centre[b]
    landed = conflict_mask(landed_centre, landed_heading, width, a, b)
    landed &= row_dot(d, d) < r2
    d = centre[a] - centre[b]
    hit = landed & ~(conflict_now[mine] & (row_dot(d, d) < r2))
    out[a[hit & pending[a]]] = True
    out[b[hit & pending[b]]] = True
    return out


def beside_too_close(
    i, j, conflict_now, frame: PairFrame, velocity, width, length, r_safe: float, dt: float
) -> BoolArray:
    """Vehicles that a lane change toward a vehicle on the next lane over would put inside the
    pair's radius ``r_ij`` (:func:`~sumo_pcbf.audit.pair_radius`) within the step.

    ``(i, j)`` are the audit's candidate pairs, ``conflict_now`` their conflict mask now and
    ``frame`` their :func:`~sumo_pcbf.audit.pair_frame` (from the centres the egos see); a pair
    not in conflict, driving the same way, laterally at most one lane (:data:`NEXT_LANE_M`) beyond
    the conflict limit, is beside. A change puts the two on one line, ``|s|`` apart, where ``s`` is
    their offset along the mean heading: too close when ``|s|``, now or after the step at the
    current velocities (n, 2) [m/s] (zero if it changes sign), is below ``r_ij`` plus
    :data:`VOLUNTARY_MARGIN_M`. SUMO's own gap check for the changes its drivers make (cooperative,
    speed gain, keep right) asks for the follower's ``minGap``: on I-24 and I-210, with
    ``lane_changes = "all"``, its changes landed 7.48-7.50 m from a controlled vehicle, against
    ``R_safe = 7.5`` m. Both vehicles of such a pair are marked (either may be the one to change).
    """
    out = np.zeros(len(width), dtype=bool)
    free = (~conflict_now).nonzero()[0]
    a, b = i[free], j[free]
    e, dx = frame.mean[free], frame.dx[free]
    lateral = np.abs(frame.signed[free])
    beside = frame.same_way[free] & (lateral < 0.5 * (width[a] + width[b]) + LATERAL_MARGIN_M + NEXT_LANE_M)
    along = row_dot(dx, e)
    after = along + row_dot(velocity[b] - velocity[a], e) * dt
    gap = np.where(along * after <= 0.0, 0.0, np.minimum(np.abs(along), np.abs(after)))
    close = beside & (gap < pair_radius(r_safe, length[a], length[b]) + VOLUNTARY_MARGIN_M)
    out[a[close]] = True
    out[b[close]] = True
    return out


def pair_geometry(
    centre: FloatArray,
    heading: FloatArray,
    length: FloatArray,
    r_safe: float,
    ego,
    other,
    projected,
    centre_other: FloatArray | None = None,
    margin: FloatArray | None = None,
) -> PairGeometry:
    """Positions, radius and ``h`` of pairs (ego, other); ``projected`` pairs use ``dx . e_ego`` only.

    ``centre_other`` (default ``centre``): where the ego perceives the others; ``margin`` [m] per
    pair is added to the radius (what that perception may be wrong by).
    """
    x_i = centre[ego]
    x_j = (centre if centre_other is None else centre_other)[other]  # index arrays: a copy
    if count_nonzero(projected):
        k = projected.nonzero()[0]
        e, x_ik = heading[ego[k]], x_i[k]
        along = row_dot(x_ik - x_j[k], e)
        x_j[k] = x_ik - along[:, None] * e
    r = pair_radius(r_safe, length[ego], length[other])
    if margin is not None:
        r = r + margin
    dx = x_i - x_j
    dist = np.sqrt(row_dot(dx, dx))
    return PairGeometry(x_i, x_j, r, dist, dist * dist - r * r)


def _braking_bound(rows) -> FloatArray:
    """The largest acceleration [m/s^2] both braking-barrier rows of each pair admit."""
    with np.errstate(divide="ignore", invalid="ignore"):
        style = np.where(rows.c > 0, rows.d / rows.c, np.where(rows.d >= 0, np.inf, -np.inf))
        safe = np.where(
            rows.c_safe > 0, rows.d_safe / rows.c_safe, np.where(rows.d_safe >= 0, np.inf, -np.inf)
        )
    return np.minimum(style, safe)


def _sorted_pairs(ego, other, kind, gap) -> ConflictPairs:
    order = np.lexsort((other, kind, ego))
    return ConflictPairs(ego=ego[order], other=other[order], kind=kind[order], gap_m=gap[order])


def with_near_leaders(pairs: ConflictPairs, snap: Any, i: IntArray, j: IntArray) -> ConflictPairs:
    """Add a LEADER pair for every vehicle ahead of a controlled ego, among the pairs ``(i, j)``
    whose bodies overlap laterally (:func:`sumo_pcbf.audit.conflict_mask`) or whose lanes do
    somewhere (:class:`~sumo_pcbf.sumo.roadrules.RoadRules`), and that is not yet a LEADER of that
    ego: what the lane graph cannot relate (the two branches just after a diverge, a ramp drawn
    alongside a motorway) the filter still sees. ``gap_m`` is the front-to-front distance along
    the ego's heading [m]."""
    if i.size == 0:
        return pairs
    ego = np.concatenate([i, j])
    other = np.concatenate([j, i])
    along = row_dot(snap.front[other] - snap.front[ego], snap.heading[ego])
    # Who is ahead is decided along the pair's mean heading, so that of two vehicles side by side
    # on converging lanes exactly one yields (each one's own heading could call the other ahead).
    mean = snap.heading[ego] + snap.heading[other]
    ahead_mean = row_dot(snap.centre[other] - snap.centre[ego], mean)
    ahead_mean = np.where(ahead_mean == 0, (other > ego).astype(float), ahead_mean)
    new = snap.controlled[ego] & (ahead_mean > 0) & (along > 0)
    if not count_nonzero(new):
        return pairs
    ego, other, along = ego[new], other[new], along[new]
    n = len(snap.ids)
    # Only a LEADER pair makes one redundant: a MERGE pair's row may be off (yield zones).
    lead = pairs.kind == KIND_LEADER
    known = np.unique(pairs.ego[lead].astype(np.int64) * n + pairs.other[lead])
    fresh = ~np.isin(ego.astype(np.int64) * n + other, known)
    if not count_nonzero(fresh):
        return pairs
    ego, other, along = ego[fresh], other[fresh], along[fresh]
    return _sorted_pairs(
        np.concatenate([pairs.ego, ego]),
        np.concatenate([pairs.other, other]),
        np.concatenate([pairs.kind, full(ego.size, KIND_LEADER, np.int8)]),
        np.concatenate([pairs.gap_m, along]),
    )


def with_route_leaders(pairs: ConflictPairs, route: Any) -> ConflictPairs:
    """Replace the table's LEADER pairs of the vehicles whose route leader SUMO was asked for.

    The lane table cannot follow a route past a diverge (or past more than one short line); SUMO's
    ``getLeader`` can. Pairs stay ordered by (ego, kind, other).
    """
    if route is None or not count_nonzero(route.asked_leader):
        return pairs
    drop = (pairs.kind == KIND_LEADER) & route.asked_leader[pairs.ego]
    ego = (route.leader >= 0).nonzero()[0]
    keep = ~drop
    egos = np.concatenate([pairs.ego[keep], ego])
    other = np.concatenate([pairs.other[keep], route.leader[ego]])
    kind = np.concatenate([pairs.kind[keep], full(ego.size, KIND_LEADER, np.int8)])
    gap = np.concatenate([pairs.gap_m[keep], route.leader_gap[ego]])
    return _sorted_pairs(egos, other, kind, gap)


class PcbfController:
    """The P-CBF controller for every controlled vehicle of a running SUMO simulation.

    Parameters
    ----------
    scenario : a loaded :class:`sumo_pcbf.scenario.Scenario`.
    table : the network's :class:`~sumo_pcbf.pairs.LaneTable`.
    geometry : the network's :class:`~sumo_pcbf.sumo.geometry.LaneGeometry` (same lane order).
    seed : the run's seed (vehicle roles are drawn from it).
    on_step : optional callback receiving every :class:`StepRecord` (tests assert invariants there).
    rules : the network's :class:`~sumo_pcbf.sumo.roadrules.RoadRules` (built from the scenario's
        network when not given).
    ballistic : whether SUMO runs ``--step-method.ballistic`` (the stop rows follow the update rule).
    """

    def __init__(
        self,
        scenario: Any,
        table: LaneTable,
        geometry: Any,
        seed: int,
        on_step=None,
        rules: Any = None,
        ballistic: bool = False,
        baseline_types: frozenset[str] = frozenset(),
    ) -> None:
        self.scenario = scenario
        self.table = table
        # Lanes inside junctions: the route view does not ask for changes there, so the gate
        # cannot check one, and SUMO's strategic changer may not make it either.
        self._internal_lane = np.array([lane_id.startswith(":") for lane_id in table.lane_ids], dtype=bool)
        self.geometry = geometry
        self.seed = int(seed)
        self.on_step = on_step
        ctrl = scenario.control
        self.dt = float(scenario.simulation.step_length_s)
        self.ballistic = bool(ballistic)
        self.row_margin = row_margin(float(ctrl.a_min_mps2), self.dt, self.ballistic)
        self.braking = ctrl.barrier == "braking"
        self.braking_ego = ctrl.braking_ego
        self.lc_mode = LC_MODE_ALL if ctrl.lane_changes == "all" else LC_MODE_STRATEGIC
        self.takeover = ctrl.controller not in SUMO_CONTROLLERS
        self.baseline_types = frozenset(baseline_types)  # vType copies SUMO's ACC / CACC drives
        self.adaptive = ctrl.controller == "pcbf-adaptive"
        self.a_min = float(ctrl.a_min_mps2)
        self.a_max = float(ctrl.a_max_mps2)
        self.r_safe = float(ctrl.r_safe_m)
        self.horizon = float(ctrl.horizon_m)
        self.controllable_vtypes = frozenset(getattr(ctrl, "vtypes", ()) or ())
        if ctrl.controller == "cbf":
            names, alphas, probs = ["cbf"], [[ctrl.cbf_gamma]], [1.0]
        else:
            names = [s.name for s in ctrl.styles] or ["default"]
            alphas = [list(s.alpha) for s in ctrl.styles] or [[0.5]]
            probs = [s.probability for s in ctrl.styles] or [1.0]
        q_est = scenario.estimator.q
        self.q = max(max(len(a) for a in alphas), q_est)
        self.style_names = names
        # Vehicles pinned to a style (scripted experiments); the classic CBF has one style only.
        self.vehicle_styles = {
            vid: (names.index(style) if style in names else 0) for vid, style in ctrl.vehicle_styles.items()
        }
        self.style_alpha = pad_alphas(alphas, q=self.q)
        self.style_cdf = np.cumsum(probs) / np.sum(probs)
        self.table_rule = None
        # adaptive.vehicles: only these adapt; the others keep their style (empty: all adapt).
        self.adaptive_ids = frozenset(scenario.adaptive.vehicles)
        if self.adaptive:
            ad = scenario.adaptive
            self.table_rule = StyleTable(
                styles=dict(zip(names, alphas, strict=True)),
                r_safe_m=self.r_safe,
                reference_gap_m=ad.reference_gap_m,
                response=dict(ad.response),
                default=ad.default or None,
            )
            # The table's styles at the controller's q (zero-padded or cut), indexed by answer.
            table_alpha = self.table_rule.alphas
            width = min(table_alpha.shape[1], self.q)
            self._table_alpha = np.zeros((table_alpha.shape[0], self.q))
            self._table_alpha[:, :width] = table_alpha[:, :width]
        est = scenario.estimator
        self.estimate = est.enabled and ctrl.controller in ("pcbf", "pcbf-adaptive")
        self.estimator = StyleEstimator(
            EstimatorConfig(
                q=q_est,
                ridge=est.ridge,
                envelope_tol=est.envelope_tol,
                window=max(est.window, q_est + 1),
                converge_tol=est.converge_tol,
                converge_updates=est.converge_updates,
                noise_sigmas=est.noise_sigmas,
                converge_rel_se=est.converge_rel_se,
                # Uncertainty judged where the data are (each pair's h_ref): judged at the adaptive
                # rule's reference gap, 17 of 30 noisy prediction trials never converged (their
                # rows bind at smaller h, and the extrapolation's error is large).
                reference_h=None,
            )
        )
        self.filter = make_filter(ctrl.backend)
        nom = scenario.nominal
        self.nominal_fixed = None if nom.desired_speed == "lane" else float(nom.desired_speed)
        self.nominal_gain = float(nom.gain_per_s)
        self.nominal_accel = float(nom.accel_mps2)
        self.nominal_decel = float(nom.decel_mps2)
        self.time_gap = float(nom.time_gap_s)
        self.standstill_gap = float(nom.standstill_gap_m)
        self.follow_gap_gain = float(nom.gap_gain_per_s2)
        self.follow_speed_gain = float(nom.speed_gain_per_s)
        self.keep_headway = bool(nom.keep_headway)
        if rules is None:
            from .sumo.roadrules import RoadRules

            rules = RoadRules.from_net(scenario.network.net_file, table, self.horizon)
        self.rules = rules
        feeds_out = np.zeros(table.n_lines, dtype=bool)
        feeds_out[table.feeds[:, 0].astype(np.intp)] = True
        # Per lane: distance from its start to the end of its line where the line feeds others.
        self.lane_line_end = np.where(
            feeds_out[table.line], table.line_length[table.line] - table.s0, -np.inf
        )
        self.registry = _Registry()
        self.registry.ensure(64)
        self._last_count = 0
        self._signals: dict[str, str] = {}
        self.history: list[_Previous] = []  # the steps the estimator may still sample
        self.observation = scenario.observation
        self.perception = None if self.observation.exact else Perception(self.observation, self.dt, self.seed)
        self.latency_steps = self.observation.latency_steps(self.dt)
        self.smoothing_steps = self.observation.smoothing_steps(self.dt)
        # The estimator samples the step whose speeds around it have all arrived.
        self.sample_lag = self.latency_steps + self.smoothing_steps + 1
        self.gate_offsets = gate_offsets(self.smoothing_steps)
        self._gate_se = gate_slope_se(self.observation.speed_noise_mps, self.gate_offsets, self.dt)
        self._speed_window = np.concatenate([[1], self.gate_offsets])  # the next speed, then the gate's
        self._speed_ring = np.zeros((64, self.sample_lag + self.smoothing_steps + 2))
        # Step tags of the ring's entries; "never written" must not match any step (-1 included).
        self._speed_ring_step = full(self._speed_ring.shape, NEVER, dtype=np.int64)
        self.step_index = 0
        self._release_every = max(1, round(RELEASE_EVERY_S / self.dt))
        self._released_to = 0  # vehicles last seen before this step have been released
        self.estimate_log: list[tuple[np.ndarray, ...]] = []
        lane_edge = []
        for lane_id in table.lane_ids:
            lane_edge.append(lane_id.rsplit("_", 1)[0] if "_" in lane_id else lane_id)
        self.lane_edge = np.asarray(lane_edge, dtype=object)
        self.audit = SafetyAudit(self.r_safe, self.dt)
        # Counters every run reports (the audit keeps the safety figures).
        self.counters = {
            "vehicle_steps": 0,
            "estimator_pairs_released": 0,
            "cav_steps": 0,
            "interventions": 0,
            "relaxed_steps": 0,
            "fallback_steps": 0,
            "lane_changes_blocked_steps": 0,
            "lane_change_handover_steps": 0,  # vehicle-steps whose due change was left to SUMO
            "stop_row_steps": 0,
            "estimator_samples": 0,
            "estimator_accepted": 0,
            "pairwise_row_steps": 0,  # rows of the paper's pairwise condition applied
            "emergency_brakings": 0,  # vehicle-steps whose filter bound widened to emergencyDecel
            "invariance_pair_steps": 0,  # controlled row pairs in the safe set the step before
            "invariance_kept": 0,  # ... that are still in it
            "disturbance_events": 0,  # hard-braking events started (the brake test)
        }
        self._safe_keys = np.zeros(0, np.int64)
        self._left_safe_set = 0
        dist = getattr(scenario, "disturbance", None)
        self.brake_events = (
            BrakeEvents(dist, self.dt, self.seed) if dist is not None and dist.active else None
        )
        self._overridden: set[str] = set()  # SUMO-driven vehicles braking in an event
        self.cavs_inserted = 0
        self.designated_inserted = 0

    # -- observe -----------------------------------------------------------------------------
    def _observe(self, sim: ModuleType):
        """SUMO -> :class:`~sumo_pcbf.sumo.observe.Snapshot` (new vehicles registered and taken over)."""
        ids, lane = sumo_io.vehicles_by_lane(sim, self.table, self._last_count)
        self._last_count = len(ids)
        reg = self.registry
        uid, new = reg.assign(ids)
        if new.size:
            vtypes = sumo_io.read_new_vehicles(sim, ids, new, reg, uid)
            self._designate(sim, [ids[k] for k in new.tolist()], uid[new], vtypes)
        speed, lanepos, front, heading = sumo_io.read_motion(sim, ids)
        length = reg.length[uid]
        known = lane >= 0
        snap = sumo_io.Snapshot(
            time_s=float(sim.simulation.getTime()),
            ids=ids,
            uid=uid,
            lane=lane,
            lanepos=lanepos,
            speed=speed,
            front=front,
            heading=heading,
            centre=front - 0.5 * length[:, None] * heading,
            velocity=speed[:, None] * heading,
            length=length,
            width=reg.width[uid],
            controlled=reg.controlled[uid] & known,
            designated=reg.designated[uid] & known,
            new=new,
        )
        if self.takeover:
            snap.route = sumo_io.route_view(
                sim, snap, self.table, self.rules, reg, self.horizon, self.lane_line_end
            )
        if self.rules.tls_ids:
            prev_lane = np.where(reg.seen_step[uid] == self.step_index - 1, reg.lane_now[uid], -1)
            # SUMO switches its signals before it moves the vehicles: the state now is the one
            # the last step's moves were made under.
            self._signals = sumo_io.signal_states(sim, self.rules)
            snap.red_crossings = sumo_io.red_light_crossings(
                sim, self.rules, prev_lane, lane, snap.designated, self._signals
            )
        self._here_before = reg.seen_step[uid] == self.step_index - 1
        reg.lane_now[uid] = lane
        reg.speed_now[uid] = speed
        reg.seen_step[uid] = self.step_index
        return snap

    def _designate(self, sim: ModuleType, names: list[str], uids: IntArray, vtypes: list[str]) -> None:
        """Draw who of the new vehicles is automated, with which style, and take them over."""
        reg = self.registry
        pen = self.scenario.control.penetration
        V = sim.vehicle
        for vid, u, vtype in zip(names, uids.tolist(), vtypes, strict=True):
            a, b = assignment(self.seed, vid)
            pinned = self.vehicle_styles.get(vid)
            # Vehicles with stops in their plan (bus stops, parking) stay SUMO's: dwelling at a stop
            # is SUMO's logic, which overrides any commanded acceleration.
            eligible = (not self.controllable_vtypes or vtype in self.controllable_vtypes) and not (
                V.getStops(vid)
            )
            reg.designated[u] = (eligible and a < pen) or pinned is not None
            reg.controlled[u] = reg.designated[u] and self.takeover
            reg.adapts[u] = not self.adaptive_ids or vid in self.adaptive_ids
            if pinned is not None:
                reg.style[u] = pinned
            else:
                drawn = np.searchsorted(self.style_cdf, b, side="right")
                reg.style[u] = int(min(drawn, len(self.style_cdf) - 1))
            # The vehicle's own vType limits, clipped by the scenario's (trucks brake less).
            reg.a_min[u] = max(self.a_min, -reg.decel[u])
            reg.a_max[u] = min(self.a_max, reg.accel[u])
            self.designated_inserted += int(reg.designated[u])
            if reg.designated[u] and self.baseline_types:
                baseline = baseline_type_id(vtype, self.scenario.control.controller)
                if baseline in self.baseline_types:
                    V.setType(vid, baseline)
            if reg.controlled[u]:
                self.cavs_inserted += 1
                # SUMO's junction model announces a vehicle's arrival at the links ahead as if it
                # sped up at its vType's accel (MSVehicle::planMoveInternal); a minor-link vehicle
                # merging into the same lane enters ahead of an announced foe only if the foe,
                # braking at impatience x decel, could not arrive faster than the ego leaves
                # (MSLink::blockedByFoe). The P-CBF speeds up at most at the nominal accel: with the
                # vType's (2.6 m/s^2 for a car) controlled foes are announced early and fast and
                # the minor stream waits for gaps they do not close (I-24 at penetration 1.0,
                # seed 8: off-ramp foes announced up to 13 s early, the cross street standing
                # 62.4 s; with this the longest standing beyond SUMO's is 56.8 s over ten seeds).
                V.setAccel(vid, min(float(reg.accel[u]), self.nominal_accel))
                V.setSpeedMode(vid, SPEED_MODE_TAKEOVER)
                reg.speed_mode[u] = SPEED_MODE_TAKEOVER
                V.setLaneChangeMode(vid, self.lc_mode)
                reg.lc_mode[u] = self.lc_mode
                V.setParameter(vid, "laneChangeModel.lcStrategic", LC_STRATEGIC_PARAM)
                V.setColor(vid, (0, 160, 255, 255))

    # -- pairs -------------------------------------------------------------------------------
    def _pairs(self, snap) -> ConflictPairs:
        """Conflict pairs of the lane table, with the route's leaders and lane-change targets, and
        the vehicles close ahead whose bodies overlap the ego's path (:func:`with_near_leaders`)."""
        known = snap.lane >= 0
        targets = snap.route.change_target if snap.route is not None else None
        pairs = conflict_pairs(
            self.table, np.where(known, snap.lane, -1), snap.lanepos, None, self.horizon, targets
        )
        self._graph_pairs = pairs  # what an observer can derive from lanes and positions
        pairs = with_route_leaders(pairs, snap.route)
        reach = max(NEAR_REACH_R_SAFE * self.r_safe, self.audit.reach(snap.length))
        i, j = near_pairs(snap.centre, reach)
        self._near_frame = pair_frame(snap.centre, snap.heading, i, j)
        now = conflict_mask(snap.centre, snap.heading, snap.width, i, j, frame=self._near_frame)
        self._near = (i, j, now)  # the audit's candidates
        # Vehicles on lanes that overlap somewhere (a ramp drawn alongside a motorway, the
        # branches of a diverge) are pairs before their bodies overlap. Two vehicles on one line
        # are related by the lane table already (the nearest ahead is the leader).
        line_i = np.where(snap.lane[i] >= 0, self.table.line[snap.lane[i]], -1)
        line_j = np.where(snap.lane[j] >= 0, self.table.line[snap.lane[j]], -2)
        now = now & (line_i != line_j)
        i, j = i[now], j[now]
        overlap = self.rules.overlapping
        if overlap.size:
            # Overlapping lanes are searched as far as the horizon, like the lane table's pairs:
            # a vehicle must see the one it will touch early enough to slow down.
            on = ((snap.lane >= 0) & self.rules.has_overlap[np.maximum(snap.lane, 0)]).nonzero()[0]
            a, b = near_pairs(snap.centre[on], self.horizon)
            a, b = on[a], on[b]
            key = snap.lane[a].astype(np.int64) * self.table.n_lanes + snap.lane[b]
            hit = in_sorted(key, overlap)
            i, j = np.concatenate([i, a[hit]]), np.concatenate([j, b[hit]])
        if not i.size:
            return pairs
        return with_near_leaders(pairs, snap, i, j)

    # -- styles ------------------------------------------------------------------------------
    def _styles(self, snap, pairs: ConflictPairs):
        """Each controlled vehicle's alpha: assigned, or the adaptive rule's answer to a converged
        estimate of its negotiation partner. Also returns (egos, partners, partner alphas) with a
        converged estimate, for the pairwise row."""
        n = len(snap.ids)
        reg, uid, controlled = self.registry, snap.uid, snap.controlled
        alpha = full((n, self.q), np.nan)
        alpha[controlled] = self.style_alpha[reg.style[uid[controlled]]]
        primary = self._primary_partner(pairs, n)
        partner_alpha = None
        adapting = controlled & (primary >= 0) & reg.adapts[uid]
        if self.adaptive and self.estimate and count_nonzero(adapting):
            egos = adapting.nonzero()[0]
            slots = self.estimator.slots(uid[egos], uid[primary[egos]])
            conv = self.estimator.converged(slots)
            # Negotiating without a converged estimate: the table's default (the most
            # conservative style unless configured), as the paper's ego without prediction.
            choice = full(egos.size, self.table_rule.default_index, dtype=np.intp)
            est_alpha = self.estimator.alpha(slots[conv])
            if est_alpha.shape[0]:
                choice[conv] = self.table_rule.respond(est_alpha)
            alpha[egos] = self._table_alpha[choice]
            partner_alpha = (egos[conv], primary[egos[conv]], est_alpha)
        return alpha, partner_alpha

    # -- rows --------------------------------------------------------------------------------
    def _pair_rows(self, snap, pairs: ConflictPairs, geo: PairGeometry, alpha: FloatArray, sel: IntArray):
        """P-CBF rows of the pairs ``sel`` (their egos' styles, positions as used in h).

        The paper's row takes the neighbour's velocity as constant over the step; the rows' margin
        (:func:`row_margin`) covers one step of its braking. A pair already inside the rows' radius
        ``r + margin`` (recovering) whose neighbour braked over the last step gets the neighbour's
        velocity after one more such step instead, ``|v_j| + dv_j``: that is how far it moves under
        SUMO's Euler update. Without it, a car that changed lanes 8.3 m behind a leader braking at
        1.9 m/s^2 in an I-210 ramp queue followed the constant-velocity row 18 cm into ``R_safe``
        over three steps, each step's misprediction eating what the row had recovered.
        """
        e_idx, o_idx = pairs.ego[sel], pairs.other[sel]
        r = geo.r[sel] + self.row_margin
        velocity_o = self._seen_velocity[o_idx]
        change = self._seen_speed_change[o_idx]
        recovering = (geo.distance[sel] < r) & (change < 0.0)
        if count_nonzero(recovering):
            velocity_o = velocity_o.copy()
            speed = row_norm(velocity_o[recovering])
            after = np.maximum(speed + change[recovering], 0.0)
            velocity_o[recovering] *= (after / np.maximum(speed, 1e-12))[:, None]
        return pair_rows(
            geo.x_i[sel],
            snap.velocity[e_idx],
            snap.heading[e_idx],
            geo.x_j[sel],
            velocity_o,
            alpha[e_idx],
            r,
            self.dt,
        )

    def _braking_inputs(self, snap, e_idx, o_idx, centre_e, centre_o, velocity_o, r, velocity_e=None):
        """Gap beyond the radius, speeds, decelerations and direction cosines of pairs (ego ``e``,
        other ``o`` ahead) for :mod:`sumo_pcbf.braking`, from the given positions and velocities
        (the ego's own velocity by default): the arguments of :func:`~sumo_pcbf.braking.braking_rows`
        up to the style."""
        reg, uid = self.registry, snap.uid
        p = pair_inputs(
            centre_e, snap.velocity[e_idx] if velocity_e is None else velocity_e, centre_o, velocity_o, r
        )
        decel_e = reg.emergency_decel[uid[e_idx]]
        if self.braking_ego == "comfortable":
            decel_e = np.where(snap.controlled[e_idx], -reg.a_min[uid[e_idx]], decel_e)
        decel_o = reg.emergency_decel[uid[o_idx]]
        cos_o = self._path_cosine(snap, o_idx, centre_o - centre_e, p, decel_o)
        return p.gap, p.speed_e, p.speed_o, decel_e, decel_o, p.cos_e, cos_o

    def _path_cosine(self, snap, o_idx, line, p, decel_o) -> FloatArray:
        """The others' shares of their stopping distances along the lines of centres ``line``
        (:func:`~sumo_pcbf.braking.path_cosine`), from the point ``D_o`` further along each one's
        lane shape (straight on past the lane's end). With the heading's cosine, two vehicles
        braking at 9 m/s^2 behind the ramp's junction in the brake test lost 35 cm of barrier to
        the leader's turn in five steps, and the pair left the safe set."""
        if self.geometry is None:
            return p.cos_o
        lane = snap.lane[o_idx]
        # Lanes whose drawn shape is far shorter than the lane (a junction's 0.1 m internal lane
        # with a one-point shape) say nothing of the path: the heading stands for it there.
        on_lane = lane >= 0
        on_lane[on_lane] = self.geometry.shape_scale[lane[on_lane]] > 0.5
        if not count_nonzero(on_lane):
            return p.cos_o
        k = on_lane.nonzero()[0]
        o = o_idx[k]
        stop = stopping_distance(p.speed_o[k], decel_o[k], self.dt, self.ballistic)
        here, _ = self.geometry.locate(snap.lane[o], snap.lanepos[o])
        there, _ = self.geometry.locate(snap.lane[o], snap.lanepos[o] + stop)
        cos_o = p.cos_o.copy()
        cos_o[k] = path_cosine(cos_o[k], there - here, line[k], stop)
        return cos_o

    def _merge_along(self, snap, pairs: ConflictPairs, sel, centre_o, radius, inputs):
        """Merge partners through their distance to the merge point: the pair as the two vehicles
        will be on the merged line (a 1-D gap ``gap_m + (L_e - L_o) / 2 - r`` between the centres'
        distances to the merge point, speeds along their lanes), in place of the line of centres.
        ``centre_o`` is where the ego sees the other: its error along the other's heading moves
        the other's distance to the merge point."""
        merge = pairs.kind[sel] == KIND_MERGE
        if not count_nonzero(merge):
            return inputs
        gap, v_e, v_o, b_e, b_o, cos_e, cos_o = (np.array(x, dtype=np.float64, copy=True) for x in inputs)
        k, m = sel[merge], merge.nonzero()[0]
        e_idx, o_idx = pairs.ego[k], pairs.other[k]
        seen_shift = row_dot(centre_o[m] - snap.centre[o_idx], snap.heading[o_idx])
        along = pairs.gap_m[k] + seen_shift + 0.5 * (snap.length[e_idx] - snap.length[o_idx])
        gap[m] = along - radius[m]
        cos_e[m], cos_o[m] = 1.0, 1.0
        return gap, v_e, v_o, b_e, b_o, cos_e, cos_o

    def _braking_pair_rows(self, snap, pairs: ConflictPairs, geo: PairGeometry, alpha: FloatArray, sel):
        """Braking-barrier rows (:func:`sumo_pcbf.braking.braking_rows`) of the pairs ``sel``, with
        the others where the ego perceives them and the radius grown by the perception margin
        (merge partners through their distance to the merge point, :meth:`_merge_along`)."""
        e_idx, o_idx = pairs.ego[sel], pairs.other[sel]
        radius = geo.r[sel] + BRAKING_MARGIN_M
        inputs = self._braking_inputs(
            snap, e_idx, o_idx, geo.x_i[sel], geo.x_j[sel], self._seen_velocity[o_idx], radius
        )
        gap, v_e, v_o, b_e, b_o, cos_e, cos_o = self._merge_along(
            snap, pairs, sel, geo.x_j[sel], radius, inputs
        )
        a_lo = -np.minimum(b_e, b_o)
        a_hi = self.registry.a_max[snap.uid[e_idx]]
        return braking_rows(
            gap,
            v_e,
            v_o,
            b_e,
            b_o,
            cos_e,
            cos_o,
            alpha[e_idx],
            a_lo,
            a_hi,
            self.dt,
            self.ballistic,
            margin=BRAKING_MARGIN_M,
            recovery=BRAKING_MARGIN_M * min(1.0, self.dt / BRAKING_RECOVERY_S),
        )

    def _braking_ahead(self, pairs: ConflictPairs, sel, c: FloatArray) -> BoolArray:
        """Pairs ``sel`` whose other is ahead of the ego: closer to the merge point for merge
        partners, ahead along the ego's heading (``c > 0`` of the paper's row) for the others."""
        merge = pairs.kind[sel] == KIND_MERGE
        return np.where(merge, pairs.gap_m[sel] > 0, c > 0)

    def _true_barrier(self, snap, pairs: ConflictPairs, true_geo: PairGeometry, sel) -> FloatArray:
        """The barrier in use of the pairs ``sel`` on SUMO's true states (for the invariance rate)."""
        if not self.braking:
            return true_geo.h[sel]
        e_idx, o_idx = pairs.ego[sel], pairs.other[sel]
        radius = true_geo.r[sel]
        inputs = self._braking_inputs(
            snap, e_idx, o_idx, true_geo.x_i[sel], true_geo.x_j[sel], snap.velocity[o_idx], radius
        )
        gap, v_e, v_o, b_e, b_o, cos_e, cos_o = self._merge_along(
            snap, pairs, sel, true_geo.x_j[sel], radius, inputs
        )
        c = row_dot(true_geo.x_j[sel] - true_geo.x_i[sel], snap.heading[e_idx])
        ahead = self._braking_ahead(pairs, sel, c)
        h = braking_barrier(gap, v_e, v_o, np.minimum(b_e, b_o), b_o, cos_e, cos_o, self.dt, self.ballistic)
        # Pairs behind keep the paper's barrier (its sign is what the set is).
        return np.where(ahead, h, true_geo.h[sel])

    def _forward_invariance(self, snap, pairs: ConflictPairs, true_geo: PairGeometry) -> None:
        """Count the controlled row pairs that were in the safe set last step (true states) and
        whether they still are: ``forward_invariance_rate`` = stayed / started safe."""
        ri = self._row_pairs
        uid = snap.uid
        keys = uid[pairs.ego[ri]].astype(np.int64) * (1 << 32) + uid[pairs.other[ri]]
        h = self._true_barrier(snap, pairs, true_geo, ri) if ri.size else np.zeros(0)
        prev = self._safe_keys
        self._left_safe_set = 0
        if prev.size and keys.size:
            was_safe = in_sorted(keys, prev)
            kept = int(count_nonzero(was_safe & (h >= 0)))
            self._left_safe_set = int(count_nonzero(was_safe)) - kept
            self.counters["invariance_pair_steps"] += int(count_nonzero(was_safe))
            self.counters["invariance_kept"] += kept
        self._safe_keys = np.sort(keys[h >= 0])  # searched with searchsorted: sorted is enough

    def _stop_points(self, snap, pairs: ConflictPairs) -> FloatArray:
        """Distance [m] to the nearest point each vehicle must stop before (inf: none).

        A red signal always; a yellow one when the vehicle can still stop at its hardest braking
        ``a_min``, or when it could not reach the line before the signal turns red at its speed
        but can still stop at its vType's emergency deceleration (:meth:`_goes_at_yellow`); a
        green one when the vehicle could not clear the junction behind it (its leader stands, or
        crawls, less than its own length plus :data:`CLEAR_M` beyond the stop line); the end of a
        lane the route must leave while the change is not done.
        """
        route = snap.route
        self._lane_end_stop = np.zeros(len(snap.ids), dtype=bool)
        self._signal_stop_m = full(len(snap.ids), np.inf)
        if route is None:
            return full(len(snap.ids), np.inf)
        stop = route.stop_m.copy()
        blocked = self._junction_blocked(snap, pairs, route.signal_m)
        stop[blocked] = np.minimum(stop[blocked], route.signal_m[blocked])
        stop -= STOP_LINE_MARGIN_M
        yellow = route.stop_yellow & np.isfinite(stop)
        if count_nonzero(yellow):
            k = yellow.nonzero()[0]
            stop[k[self._goes_at_yellow(snap, k, stop[k], route.yellow_left_s[k])]] = np.inf
        self._signal_stop_m = stop
        lane_end = route.lane_end_m - LANE_END_MARGIN_M
        self._lane_end_stop = np.isfinite(lane_end) & (lane_end < stop)
        return np.where(self._lane_end_stop, lane_end, stop)

    def _stop_decel(self, snap, stopping: IntArray, stop_m: FloatArray) -> FloatArray:
        """Braking [m/s^2] > 0 the stop rows of vehicles ``stopping`` assume from the next step on.

        ``-a_min``; before a signal that binds, the constant braking that stops exactly at the
        line where ``-a_min`` is too late (a red seen late, a yellow :meth:`_goes_at_yellow` stops
        for), up to the vType's emergency deceleration: a red is not to be crossed while the
        vehicle can still stop (:meth:`_filter` lowers its bound to match).
        """
        uid = snap.uid[stopping]
        decel = -self.registry.a_min[uid]
        at_signal = self._signal_stop_m[stopping] <= stop_m[stopping]
        if count_nonzero(at_signal):
            k = stopping[at_signal]
            need = uniform_stop_decel(snap.speed[k], stop_m[k], self.dt, self.ballistic)
            decel[at_signal] = np.clip(need, decel[at_signal], self.registry.emergency_decel[uid[at_signal]])
        return decel

    def _goes_at_yellow(self, snap, k: IntArray, stop: FloatArray, left_s: FloatArray) -> BoolArray:
        """Whether vehicles ``k`` before a yellow signal go on (else they stop, ``stop`` [m] ahead).

        A vehicle goes when it cannot stop at ``a_min`` and either reaches the stop line at its
        speed before the signal switches (``left_s`` [s] from now) or could not stop even at its
        vType's emergency deceleration. Going whenever braking at ``a_min`` is too late was not
        enough on I-24: a car about 80 m from the line at 33 m/s, 1.4 s before the switch, went on,
        SUMO's right of way slowed it on the way, and it crossed 2.2 s into red.
        """
        uid, speed = snap.uid[k], snap.speed[k]
        go = ~can_stop(speed, stop, -self.registry.a_min[uid], self.dt, self.ballistic)
        late = stop + STOP_LINE_MARGIN_M > speed * left_s
        hard = can_stop(speed, stop, self.registry.emergency_decel[uid], self.dt, self.ballistic)
        return go & ~(late & hard)

    def _junction_blocked(self, snap, pairs: ConflictPairs, signal_m: FloatArray) -> BoolArray:
        """Vehicles before a signal whose leader stands (below :data:`CRAWL_MPS`) less than their
        own length plus :data:`CLEAR_M` beyond the stop line: entering would block the junction."""
        n = len(snap.ids)
        near = np.isfinite(signal_m)
        if not count_nonzero(near):
            return np.zeros(n, dtype=bool)
        lead = (pairs.is_leader & pairs.is_ahead & near[pairs.ego]).nonzero()[0]
        e, o = pairs.ego[lead], pairs.other[lead]
        room = pairs.gap_m[lead] - snap.length[o] - signal_m[e]  # free road beyond the line [m]
        jam = (room >= 0) & (room < snap.length[e] + CLEAR_M) & (snap.speed[o] < CRAWL_MPS)
        blocked = np.zeros(n, dtype=bool)
        blocked[e[jam]] = True
        return blocked

    def _rows(self, snap, pairs, geo, alpha, lc_open, partner_alpha, stop_m, yielding):
        """Every row ``c a <= d`` of the controlled vehicles, as (vehicle, c, d) arrays."""
        controlled = snap.controlled
        n = len(snap.ids)
        is_lc = pairs.is_lane_change
        ego_ctrl = controlled[pairs.ego]
        # The rear vehicle is responsible: a controlled vehicle does not speed up to escape a
        # same-line follower (that row would push it into a stopped queue ahead). Follower pairs
        # stay in the audit and the estimator; merge partners behind keep their rows (that is the
        # P-CBF negotiation of who merges first). The same holds for the target lane's follower
        # during a lane change: it is checked by the lane-change gate, not enforced as a row.
        rows_mask = ego_ctrl & ~pairs.is_follower & (~is_lc | (lc_open[pairs.ego] & pairs.is_ahead))
        # In a yield zone the merge order is SUMO's right of way, not the P-CBF negotiation (the
        # two could disagree and each side wait for the other).
        rows_mask &= ~(pairs.is_merge & yielding[pairs.ego])
        ri = rows_mask.nonzero()[0]
        local = full(n, -1, dtype=np.intp)
        ci = controlled.nonzero()[0]
        local[ci] = np.arange(ci.size)
        row_veh, row_c, row_d = [], [], []
        self._row_pairs = ri  # the pairs whose rows come first, in this order
        self._braking_rows = np.zeros(0, np.intp)
        safety = None
        if ri.size:
            rows = self._pair_rows(snap, pairs, geo, alpha, ri)
            c, d = rows.c, rows.d
            if self.braking:
                # Pairs with the other ahead along the ego's heading get the braking barrier (the
                # ego is the follower, responsible for the gap): its style row in place of the
                # paper's, and its safety row after all others. Merge partners behind keep the
                # paper's row (the one ahead may still speed up to stay clear of them).
                ahead = self._braking_ahead(pairs, ri, c)
                if count_nonzero(ahead):
                    brk = self._braking_pair_rows(snap, pairs, geo, alpha, ri[ahead])
                    c, d = c.copy(), d.copy()
                    c[ahead], d[ahead] = brk.c, brk.d
                    safety = (local[pairs.ego[ri[ahead]]], brk.c_safe, brk.d_safe, ahead.nonzero()[0])
            row_veh.append(local[pairs.ego[ri]])
            row_c.append(c)
            row_d.append(d)
        # Stop points: keep the vehicle able to stop before them at its hardest braking; also
        # before the end of the lanes it can follow without a change (a ramp into an acceleration
        # lane), which is no point to plan a stop at until the change is due on the lane itself.
        if snap.route is not None:
            stop_m = np.minimum(stop_m, snap.route.sequence_end_m - LANE_END_MARGIN_M)
        stopping = (controlled & np.isfinite(stop_m)).nonzero()[0]
        self._stop_braking = full(n, 0.0)
        if stopping.size:
            decel = self._stop_decel(snap, stopping, stop_m)
            self._stop_braking[stopping] = decel
            bound = stop_accel_bound(snap.speed[stopping], stop_m[stopping], decel, self.dt, self.ballistic)
            row_veh.append(local[stopping])
            row_c.append(full(stopping.size, 1.0))
            row_d.append(bound)
            self.counters["stop_row_steps"] += int(stopping.size)
        # The paper's pairwise condition with partners whose style has converged.
        if partner_alpha is not None and self.scenario.adaptive.pairwise_row and partner_alpha[0].size:
            e_idx, o_idx, a_j = partner_alpha
            a_j_full = np.zeros((a_j.shape[0], self.q))
            a_j_full[:, : a_j.shape[1]] = np.clip(a_j, 0.0, None)
            g = pair_geometry(
                snap.centre,
                snap.heading,
                snap.length,
                self.r_safe,
                e_idx,
                o_idx,
                np.zeros(e_idx.size, bool),
                self._seen_centre,
                self._seen_margin[o_idx],
            )
            c, d = pairwise_rows(
                g.x_i, snap.heading[e_idx], g.x_j, alpha[e_idx], a_j_full, g.r + self.row_margin, self.dt
            )
            row_veh.append(local[e_idx])
            row_c.append(c)
            row_d.append(d)
            self.counters["pairwise_row_steps"] += int(e_idx.size)
        if safety is not None:
            first = sum(v.size for v in row_veh)
            row_veh.append(safety[0])
            row_c.append(safety[1])
            row_d.append(safety[2])
            self._braking_rows = np.concatenate([safety[3], first + np.arange(safety[0].size)])
        if not row_veh:
            return np.zeros(0, np.intp), np.zeros(0), np.zeros(0)
        return np.concatenate(row_veh), np.concatenate(row_c), np.concatenate(row_d)

    # -- nominal -----------------------------------------------------------------------------
    def _nominal(
        self, snap, pairs: ConflictPairs, pending: BoolArray, stop_m: FloatArray, yielding
    ) -> FloatArray:
        """Cruise to ``v_des``, and keep a time gap to the vehicle or stop point ahead (ACC-style):

            a_cruise = clip(k (v_des - v), -b_comf, a_comf)
            a_follow = k_s (s - s0 - H) + k_v (v_lead - v),    s = bumper gap [m]
            s0 >= max(s_0, minGap_i, r_ij + margin - (L_i + L_j) / 2)
            s0 += B  where b_i < b_lead (a truck),  B = max(0, v^2 / (2 b_i) - v_lead^2 / (2 b_lead))
            H  = max(T v, B) behind a route leader or stop point (b_lead: its vType's decel; a stop
                 point has v_lead = 0), T v otherwise (b_i: the vehicle's hardest braking)
            a_nom    = min(a_cruise, clip(a_follow, a_min, a_comf))

        The vehicle ahead is the leader along the route, a merge partner ahead in
        distance-to-merge, and (while a lane change is pending) the target lane's leader, so the
        vehicle falls in behind it and takes the gap instead of waiting at the lane end; a stop
        point is a standing leader, except the end of a lane to leave, before which the vehicle
        keeps its speed until braking at ``b_comf`` (or more) just stops it there. The barrier is
        the safety layer; this headway policy is what
        keeps traffic at realistic gaps (the barrier alone would let a vehicle follow at ``R_safe``
        at any speed).
        """
        reg, uid = self.registry, snap.uid
        ci = snap.controlled.nonzero()[0]
        speed, length = snap.speed, snap.length
        v_des = (
            self.geometry.speed_limit[snap.lane[ci]] * reg.speed_factor[uid[ci]]
            if self.nominal_fixed is None
            else full(ci.size, self.nominal_fixed)
        )
        a_cruise = clip(self.nominal_gain * (v_des - speed[ci]), -self.nominal_decel, self.nominal_accel)
        if not self.keep_headway:
            return a_cruise
        merge = pairs.is_merge & ~yielding[pairs.ego]  # yield zones: SUMO's order
        ahead = (pairs.is_ahead & (pairs.is_leader | merge) & snap.controlled[pairs.ego]).nonzero()[0]
        # (ego, leader, front-to-front gap, least acceleration, extra standstill room) of every
        # vehicle the nominal keeps a time gap to: leaders and merge partners ahead, and the
        # vehicles a pending lane change is negotiated with (:meth:`_lane_change_leaders`).
        e, o, gap_ff = pairs.ego[ahead], pairs.other[ahead], pairs.gap_m[ahead]
        floor, extra = full(ahead.size, -np.inf), np.zeros(ahead.size)
        changing = pairs.is_lane_change & pending[pairs.ego]
        if count_nonzero(changing):
            more = self._lane_change_leaders(snap, pairs, changing)
            e, o, gap_ff, floor, extra = (
                np.concatenate(x) for x in zip((e, o, gap_ff, floor, extra), more, strict=True)
            )
        a_follow = full(speed.size, np.inf)
        if e.size:
            gap = gap_ff - length[o]  # bumper to bumper (negative for a follower to fall behind)
            # Standing still, the barrier wants the centres r + margin apart: never plan closer; nor
            # closer than the vehicle's own minGap, which SUMO's lane-change model asks of it when a
            # vehicle it lets in changes in front of it (a truck 2.6 m behind a car with a 3 m minGap
            # blocks that change for good).
            r = pair_radius(self.r_safe, length[e], length[o])
            s0 = np.maximum(self.standstill_gap, reg.min_gap[uid[e]])
            s0 = np.maximum(s0, r + self.row_margin - 0.5 * (length[e] + length[o])) + extra
            # Braking distances: a vehicle that brakes less than its leader (a truck behind a car)
            # keeps their difference on top, so it can stop behind a leader braking at its
            # vType's decel. Behind a route leader, the time gap is at least that difference: the
            # linear law alone weighs a large gap against a large closing speed and brakes too
            # late for a slow queue ahead.
            b_e, b_o = -reg.a_min[uid[e]], reg.decel[uid[o]]
            braking = braking_gap(speed[e], speed[o], b_e, b_o)
            weaker = b_e < b_o
            s0 = s0 + np.where(weaker, braking, 0.0)
            route_leader = np.zeros(e.size, dtype=bool)
            route_leader[: ahead.size] = pairs.kind[ahead] == KIND_LEADER
            headway = self.time_gap * speed[e]
            headway = np.where(route_leader & ~weaker, np.maximum(headway, braking), headway)
            acc = self.follow_gap_gain * (gap - s0 - headway) + (
                self.follow_speed_gain * (speed[o] - speed[e])
            )
            np.minimum.at(a_follow, e, np.maximum(acc, floor))
        stopping = np.isfinite(stop_m)
        if count_nonzero(stopping):
            k = stopping.nonzero()[0]
            gap = stop_m[k]
            # A stop point is a standing leader (as above, the time gap covers its braking distance).
            stopping_distance = braking_gap(speed[k], 0.0, -reg.a_min[uid[k]], 1.0)
            headway = np.maximum(self.time_gap * speed[k], stopping_distance)
            acc = self.follow_gap_gain * (gap - self.standstill_gap - headway) - (
                self.follow_speed_gain * speed[k]
            )
            # The end of a lane to leave: keep the speed the merge needs, and brake only when a
            # comfortable constant deceleration would just stop the vehicle there.
            end = self._lane_end_stop[k]
            need = speed[k] ** 2 / (2.0 * np.maximum(gap - self.standstill_gap, 0.1))
            soft = np.where(need >= self.nominal_decel, -need, np.inf)
            a_follow[k] = np.minimum(a_follow[k], np.where(end, soft, acc))
        a_follow = clip(a_follow[ci], reg.a_min[uid[ci]], self.nominal_accel)
        return np.minimum(a_cruise, a_follow)

    def _lane_change_leaders(self, snap, pairs: ConflictPairs, changing: BoolArray):
        """The vehicles the nominal follows for pending lane changes, as arrays (ego, leader,
        front-to-front gap [m], least acceleration [m/s^2], extra standstill room [m]):

        - the target lane's leader, fallen in behind gently (braking hard beside the target lane
          would only lose the speed the merge needs);
        - courtesy: a controlled target-lane follower lets in a vehicle whose change into its lane
          is *due* (:data:`LOOK_AHEAD_S` per change before the lane's end), within
          :data:`COURTESY_M` of its lane's end or with several lanes still to cross (a single
          change off an acceleration lane further back is the merge the P-CBF rows negotiate),
          and only while the follower's centre is still ``r`` behind the merger's: a car 16.5 m
          behind a 15 m truck's front is 11.5 m from its centre, inside r = 12.5 m, and waiting
          there would block both; nor once it is closer to the merger's rear than its own minGap,
          where SUMO's lane changer will not put the merger (a truck 2.6 m behind a car's rear
          with a 3 m minGap held both for 470 s on I-24); the controlled vehicle behind the
          follower is asked too (:func:`courtesy_passed_on`);
        - taking a gap: otherwise a due vehicle blocked by the target lane's follower (beside it,
          or closing in) falls back behind it instead of driving beside it to the lane's end, as
          SUMO's drivers do, never below :data:`FALL_BACK_MIN_MPS` (stopping beside a crawling
          follower, at the start of an acceleration lane or in a queue, blocks the lane behind).

        Room for a change is planned with :data:`LANE_CHANGE_ROOM_M` on top: the gap is measured
        along the line, the gate's ``h`` between centres, and two vehicles that stop just short of
        the room a change needs can block each other for good.
        """
        speed, length = snap.speed, snap.length
        n = speed.size
        lane_end = snap.route.lane_end_m if snap.route is not None else full(n, np.inf)
        changes = snap.route.changes_left if snap.route is not None else np.zeros(n, np.intp)
        due = lane_end < np.maximum(COURTESY_M, LOOK_AHEAD_S * np.maximum(speed, 10.0) * changes)
        target_leader = (changing & pairs.is_ahead).nonzero()[0]
        behind = changing & (pairs.gap_m <= 0) & due[pairs.ego]
        courtesy = behind & snap.controlled[pairs.other]
        courtesy &= (lane_end[pairs.ego] < COURTESY_M) | (changes[pairs.ego] >= 2)
        passed_on = courtesy_passed_on(pairs, courtesy, snap.controlled, length, self.r_safe)
        centre_gap = -pairs.gap_m - 0.5 * (length[pairs.ego] - length[pairs.other])
        courtesy &= centre_gap >= pair_radius(self.r_safe, length[pairs.ego], length[pairs.other])
        # Nor once the follower is closer to the merger's rear than its own minGap: SUMO's lane
        # changer will not put the merger there, and a follower waiting for it blocks both.
        courtesy &= -pairs.gap_m - length[pairs.ego] >= self.registry.min_gap[snap.uid[pairs.other]]
        fall_back = behind & self._lc_blocking & ~courtesy
        fall_back &= (speed[pairs.other] >= FALL_BACK_MIN_MPS) & (speed[pairs.ego] > FALL_BACK_MIN_MPS)
        courtesy, fall_back = courtesy.nonzero()[0], fall_back.nonzero()[0]
        fb_floor = np.maximum(
            -self.nominal_decel, (FALL_BACK_MIN_MPS - speed[pairs.ego[fall_back]]) / self.dt
        )
        ego = np.concatenate(
            [pairs.ego[target_leader], pairs.other[courtesy], passed_on[0], pairs.ego[fall_back]]
        )
        other = np.concatenate(
            [pairs.other[target_leader], pairs.ego[courtesy], passed_on[1], pairs.other[fall_back]]
        )
        gap = np.concatenate(
            [pairs.gap_m[target_leader], -pairs.gap_m[courtesy], passed_on[2], pairs.gap_m[fall_back]]
        )
        floor = np.concatenate(
            [
                full(target_leader.size, -self.nominal_decel),
                full(courtesy.size + passed_on[0].size, 0.5 * self.a_min),
                fb_floor,
            ]
        )
        return ego, other, gap, floor, full(ego.size, LANE_CHANGE_ROOM_M)

    def _primary_partner(self, pairs: ConflictPairs, n: int) -> IntArray:
        """Each vehicle's merge or lane-change partner nearest in gap (-1 if none): its negotiator."""
        primary = full(n, -1, dtype=np.intp)
        sel = (pairs.is_merge | pairs.is_lane_change).nonzero()[0]
        if sel.size:
            order = sel[np.lexsort((np.abs(pairs.gap_m[sel]), pairs.ego[sel]))]
            ego = pairs.ego[order]
            first = full(ego.size, True)
            first[1:] = ego[1:] != ego[:-1]
            primary[ego[first]] = pairs.other[order[first]]
        return primary

    def _landed(self, snap, pending: BoolArray) -> tuple[FloatArray, FloatArray]:
        """Every vehicle's centre and heading (n, 2) where the controlled vehicles perceive them,
        a pending ego where its change puts it (:func:`landed_pose`): SUMO keeps the lane
        position, so its front on the target lane, from that lane's shape. The projection onto the
        ego's heading is not enough on a curved link: on I-24 a change it allowed came out 0.7 m
        inside ``R_safe``."""
        centre, heading = self._seen_centre.copy(), snap.heading.copy()
        egos = pending.nonzero()[0]
        if egos.size:
            front, head = self.geometry.locate(snap.route.change_target[egos], snap.lanepos[egos])
            centre[egos], heading[egos] = landed_pose(
                front, head, snap.lanepos[egos], snap.length[egos], snap.centre[egos],
                snap.heading[egos],
            )  # fmt: skip
        return centre, heading

    def _landed_h(self, pairs, geo, lc: IntArray, landed_centre: FloatArray) -> FloatArray:
        """``h`` of lane-change pairs with the ego where the change puts it (:meth:`_landed`)."""
        d = landed_centre[pairs.ego[lc]] - self._seen_centre[pairs.other[lc]]
        return row_dot(d, d) - geo.r[lc] ** 2

    def _landing_blocked(self, snap, pending: BoolArray, landed) -> BoolArray:
        """Pending changes that :func:`landing_conflicts` finds unsafe, with the ego where SUMO puts
        it and the others where the ego perceives them (``landed``: :meth:`_landed`)."""
        i, j, conflict_now = self._near
        if not count_nonzero(pending[i] | pending[j]):
            return np.zeros(len(snap.ids), dtype=bool)
        return landing_conflicts(
            pending, i, j, conflict_now, snap.centre, landed[0], landed[1], snap.width,
            snap.length, self.r_safe,
        )  # fmt: skip

    def _lane_change_gate(self, snap, pairs, geo, alpha) -> tuple[BoolArray, BoolArray]:
        """Which controlled vehicles need a lane change (pending) and may make it now (open).

        Open when both target-lane neighbours are at ``h >= 0``, longitudinally and where the
        change puts the ego (:meth:`_landed_h`), the ego's rows against the target lane's leader
        admit an acceleration of at least ``a_min / 2`` (no hard braking needed), and the target
        lane's follower can keep its own barrier against the ego braking at most ``a_min / 2`` of
        its own: the rear vehicle is responsible, but the change must leave it a comfortable
        answer. Within
        :data:`COURTESY_M` of the lane's end both may be asked for their full ``a_min`` (a gap
        SUMO's drivers would take). The follower's row is its P-CBF row with the ego as its
        leader (projected onto the follower's heading), with the follower's style if it is
        controlled and, for a SUMO driver, the ego's own style as the assumption. The pairs that
        keep a gate closed are kept (``_lc_blocking``) for the nominal: a vehicle whose change is
        due falls back behind a blocking follower.
        """
        n = len(snap.ids)
        route = snap.route
        pending = np.zeros(n, dtype=bool)
        if route is not None:
            pending = snap.controlled & (route.change_target >= 0)
        open_ = np.zeros(n, dtype=bool)
        self._lc_blocking = np.zeros(pairs.ego.size, dtype=bool)
        self._lc_handover = np.zeros(n, dtype=bool)
        if self.lc_mode == LC_MODE_ALL:
            i, j, conflict_now = self._near
            frame = self._near_frame
            if self._seen_centre is not snap.centre:  # the egos see others elsewhere
                frame = pair_frame(self._seen_centre, snap.heading, i, j)
            self._voluntary_shut = beside_too_close(
                i, j, conflict_now, frame, self._seen_velocity, snap.width, snap.length, self.r_safe,
                self.dt,
            )  # fmt: skip
        if not count_nonzero(pending):
            return pending, open_
        reg, uid = self.registry, snap.uid
        # Share of the hardest braking a change may ask of the ego and of the follower: half, and
        # all of it once the lane is running out (as SUMO's drivers accept a gap there).
        share = np.where(route.lane_end_m < COURTESY_M, 1.0, 0.5)
        lc = (pairs.is_lane_change & snap.controlled[pairs.ego]).nonzero()[0]
        blocking = self._lc_blocking  # the target-lane neighbours that keep each gate closed
        soft = np.zeros(pairs.ego.size, dtype=bool)  # ... only by a SUMO driver's braking
        landed = self._landed(snap, pending)  # computed once for both checks
        blocking[lc[(geo.h[lc] < 0) | (self._landed_h(pairs, geo, lc, landed[0]) < 0)]] = True
        landing_blocked = self._landing_blocked(snap, pending, landed)
        ahead, behind = lc[pairs.gap_m[lc] > 0], lc[pairs.gap_m[lc] <= 0]
        if ahead.size:
            if self.braking:
                brk = self._braking_pair_rows(snap, pairs, geo, alpha, ahead)
                brake = full(ahead.size, True)
                needed = _braking_bound(brk)
            else:
                rows = self._pair_rows(snap, pairs, geo, alpha, ahead)
                brake = rows.c > 0
                with np.errstate(divide="ignore", invalid="ignore"):
                    needed = rows.d / rows.c
            ego = pairs.ego[ahead]
            blocking[ahead[brake & (needed < share[ego] * reg.a_min[uid[ego]])]] = True
        if behind.size:
            ego, fol = pairs.ego[behind], pairs.other[behind]
            g = pair_geometry(
                self._seen_centre,
                snap.heading,
                snap.length,
                self.r_safe,
                fol,
                ego,
                full(fol.size, True),
                snap.centre,
                self._seen_margin[fol],
            )
            style = np.where(np.isnan(alpha[fol]), alpha[ego], alpha[fol])
            a_min_f = np.where(snap.controlled[fol], reg.a_min[uid[fol]], -reg.decel[uid[fol]])
            if self.braking:
                # The follower's braking-barrier rows with the ego as its leader.
                inputs = self._braking_inputs(
                    snap,
                    fol,
                    ego,
                    g.x_i,
                    g.x_j,
                    snap.velocity[ego],
                    g.r + BRAKING_MARGIN_M,
                    self._seen_velocity[fol],
                )
                b_lo = -np.minimum(inputs[3], inputs[4])
                brk = braking_rows(*inputs, style, b_lo, reg.accel[uid[fol]], self.dt, self.ballistic)
                slow = _braking_bound(brk) < share[ego] * a_min_f
            else:
                rows = pair_rows(
                    g.x_i,
                    self._seen_velocity[fol],
                    snap.heading[fol],
                    g.x_j,
                    snap.velocity[ego],
                    style,
                    g.r + self.row_margin,
                    self.dt,
                )
                with np.errstate(divide="ignore", invalid="ignore"):
                    needed = rows.d / rows.c
                slow = (rows.c > 0) & (needed < share[ego] * a_min_f)
            # Only a SUMO-driven follower's braking (the pair is in the safe set, where it is and
            # where the change puts the ego): a standing vehicle at the lane's end may leave the
            # change to SUMO (:data:`HANDOVER_MPS`); every other reason stays hard.
            soft[behind[slow & ~snap.controlled[fol] & ~blocking[behind]]] = True
            blocking[behind[slow]] = True
        blocked = landing_blocked.copy()
        blocked[pairs.ego[blocking]] = True
        open_ = pending & ~blocked
        hard = landing_blocked.copy()
        hard[pairs.ego[blocking & ~soft]] = True
        self._lc_handover = (
            blocked & ~hard & (snap.speed < HANDOVER_MPS) & (route.lane_end_m < HANDOVER_LANE_END_M)
        )
        self.counters["lane_changes_blocked_steps"] += int(count_nonzero(pending & ~open_))
        self.counters["lane_change_handover_steps"] += int(count_nonzero(self._lc_handover))
        return pending, open_

    # -- actuate -----------------------------------------------------------------------------
    def _actuate(self, sim: ModuleType, snap, accel, pending, lc_open, yielding) -> None:
        """Accelerations for the next step, and lane-change modes where the gate changed its mind."""
        ci = snap.controlled.nonzero()[0]
        sumo_io.set_accelerations(sim, snap.ids, ci, accel, self.dt)
        reg, uid = self.registry, snap.uid
        shut = pending & ~lc_open & ~self._lc_handover
        # Inside a junction only a change the gate opened (SUMO's strategic changer changed lanes
        # on an internal lane of I-24's deceleration-lane junction into a gap 7.4 m from the car
        # that had just passed there: a violation no gate had seen).
        inside = (snap.lane >= 0) & self._internal_lane[np.maximum(snap.lane, 0)]
        shut |= inside & ~(pending & lc_open)
        want = np.where(shut, LC_MODE_BLOCKED, self.lc_mode)
        if self.lc_mode == LC_MODE_ALL:
            # SUMO's drivers' changes only where they keep every pair outside its radius.
            want = np.where(~shut & self._voluntary_shut, LC_MODE_STRATEGIC, want)
        change = (snap.controlled & (reg.lc_mode[uid] != want)).nonzero()[0]
        V = sim.vehicle
        for k in change.tolist():
            V.setLaneChangeMode(snap.ids[k], int(want[k]))
            reg.lc_mode[uid[k]] = want[k]
        # In a yield zone SUMO's right of way and safe speed stay on top of the command.
        mode = np.where(yielding, SPEED_MODE_YIELD, SPEED_MODE_TAKEOVER)
        for k in (snap.controlled & (reg.speed_mode[uid] != mode)).nonzero()[0].tolist():
            V.setSpeedMode(snap.ids[k], int(mode[k]))
            reg.speed_mode[uid[k]] = mode[k]

    def _disturb(self, sim: ModuleType, snap, accel: FloatArray) -> FloatArray:
        """The brake test (:mod:`sumo_pcbf.disturbance`): vehicles in a hard-braking event brake at
        its deceleration whatever their controller says; SUMO-driven ones are commanded the same
        speed with SUMO's checks off, and handed back to SUMO when the event ends."""
        events = self.brake_events
        braking = events.step(self.step_index, snap.uid)
        self.counters["disturbance_events"] = events.started
        decel = events.decel_of(self.registry.emergency_decel[snap.uid])
        target = np.maximum(snap.speed - decel * self.dt, 0.0)
        ci = snap.controlled.nonzero()[0]
        if ci.size:
            accel = np.where(braking[ci], (target[ci] - snap.speed[ci]) / self.dt, accel)
            self._a_lo_used = np.minimum(self._a_lo_used, accel)  # the event's braking, not the filter's
        V = sim.vehicle
        others = braking & ~snap.controlled
        now = set()
        for k in others.nonzero()[0].tolist():
            vid = snap.ids[k]
            if vid not in self._overridden:
                V.setSpeedMode(vid, 0)
            V.setSpeed(vid, float(target[k]))
            now.add(vid)
        present = set(snap.ids) if self._overridden - now else set()
        for vid in self._overridden - now:
            if vid in present:
                V.setSpeed(vid, -1.0)
                V.setSpeedMode(vid, 31)
        self._overridden = now
        return accel

    def _yielding(self, snap) -> BoolArray:
        """Controlled vehicles in a yield zone (:class:`~sumo_pcbf.sumo.roadrules.RoadRules`)."""
        return snap.controlled & (snap.lane >= 0) & self.rules.yield_zone[np.maximum(snap.lane, 0)]

    # -- the step ----------------------------------------------------------------------------
    def step(self, sim: ModuleType) -> StepRecord:
        """Read the state, run the pipeline, write the accelerations (before ``simulationStep``)."""
        snap = self._observe(sim)
        self._perceive(snap)
        pairs = self._pairs(snap)
        if self.estimate:
            self._update_estimator(snap.time_s)
            if self.step_index % self._release_every == 0:
                self._release_departed()
        alpha, partner_alpha = self._styles(snap, pairs)
        projected = pairs.is_lane_change
        geo = true_geo = pair_geometry(
            snap.centre, snap.heading, snap.length, self.r_safe, pairs.ego, pairs.other, projected
        )
        if self.perception is not None:
            # The controller's geometry: others where the ego perceives them, the radius grown
            # by what that may be wrong by; the record (and the audit) keep the truth.
            geo = pair_geometry(
                snap.centre,
                snap.heading,
                snap.length,
                self.r_safe,
                pairs.ego,
                pairs.other,
                projected,
                self._seen_centre,
                self._seen_margin[pairs.other],
            )
        pending, lc_open = self._lane_change_gate(snap, pairs, geo, alpha)
        stop_m = self._stop_points(snap, pairs)
        yielding = self._yielding(snap)
        row_veh, row_c, row_d = self._rows(snap, pairs, geo, alpha, lc_open, partner_alpha, stop_m, yielding)
        result, a_nom, accel = self._filter(snap, pairs, pending, stop_m, row_veh, row_c, row_d, yielding)
        if self.brake_events is not None:
            accel = self._disturb(sim, snap, accel)
        if accel.size:
            self._actuate(sim, snap, accel, pending, lc_open, yielding)
        unsafe = self._audit(snap)
        self._forward_invariance(snap, pairs, true_geo)
        self._remember(snap, pairs, alpha)
        return self._record(snap, pairs, true_geo, alpha, a_nom, accel, result, unsafe, yielding)

    def _perceive(self, snap) -> None:
        """Where the controlled vehicles perceive the others (:mod:`sumo_pcbf.observation`):
        ``_seen_centre``, ``_seen_velocity`` and the rows' margin ``_seen_margin`` per vehicle,
        and each vehicle's message of this step for the estimator."""
        n = len(snap.ids)
        if self.perception is None:
            self._seen_centre, self._seen_velocity = snap.centre, snap.velocity
            self._seen_margin = np.zeros(n)
            self._sent = (snap.centre, snap.speed, full(n, True))
        else:
            seen = self.perception.perceive(self.step_index, snap.uid, snap.centre, snap.heading, snap.speed)
            self._seen_centre, self._seen_velocity = seen.centre, seen.velocity
            worst = self.registry.emergency_decel[snap.uid]
            self._seen_margin = self.observation.margin_m(seen.age, self.dt, worst)
            self._sent = (seen.sent_centre, seen.sent_speed, seen.sent_ok)
        reg, uid = self.registry, snap.uid
        seen_speed = row_norm(self._seen_velocity)
        self._seen_speed_change = np.where(self._here_before, seen_speed - reg.seen_speed[uid], 0.0)
        reg.seen_speed[uid] = seen_speed
        if not self.estimate:
            return
        # Each vehicle's message speeds by step (NaN: lost), for the speed after a sampled step
        # and, with noise, the centred estimate of its acceleration.
        uid = snap.uid
        top = int(np.maximum.reduce(uid)) if uid.size else -1
        if top >= self._speed_ring.shape[0]:
            grow = max(2 * self._speed_ring.shape[0], top + 1) - self._speed_ring.shape[0]
            self._speed_ring = np.pad(self._speed_ring, ((0, grow), (0, 0)))
            self._speed_ring_step = np.pad(self._speed_ring_step, ((0, grow), (0, 0)), constant_values=NEVER)
        col = self.step_index % self._speed_ring.shape[1]
        self._speed_ring[uid, col] = np.where(self._sent[2], self._sent[1], np.nan)
        self._speed_ring_step[uid, col] = self.step_index

    def _message_speeds(self, uid: IntArray, steps: IntArray) -> FloatArray:
        """Message speeds [m/s] of vehicles ``uid`` (m,) at ``steps`` (w,), shape (m, w); NaN where none."""
        col = steps % self._speed_ring.shape[1]
        u = uid[:, None]
        ok = self._speed_ring_step[u, col] == steps
        return np.where(ok, self._speed_ring[u, col], np.nan)

    def _filter(self, snap, pairs, pending, stop_m, row_veh, row_c, row_d, yielding):
        """Nominal accelerations and one batched filter call for every controlled vehicle."""
        ci = snap.controlled.nonzero()[0]
        self._pair_active = np.zeros(pairs.ego.size, dtype=bool)  # each pair's row bound the answer
        if ci.size == 0:
            return None, np.zeros(0), np.zeros(0)
        reg, uid = self.registry, snap.uid
        a_nom = self._nominal(snap, pairs, pending, stop_m, yielding)
        a_lo, a_hi = reg.a_min[uid[ci]], reg.a_max[uid[ci]]
        a_lo = np.minimum(a_lo, -self._stop_braking[ci])  # a signal's stop row may brake harder
        if self._braking_rows.size and self.braking_ego == "emergency":
            a_lo = self._emergency_bounds(uid[ci], a_lo, row_veh, row_c, row_d)
        self._a_lo_used = a_lo  # what the record reports as the vehicle's lower bound
        # Built directly: every array already has its shape and dtype (build() would check).
        result = self.filter.solve(FilterProblem(a_nom, a_lo, a_hi, row_veh, row_c, row_d))
        ri = self._row_pairs
        self._pair_active = np.zeros(pairs.ego.size, dtype=bool)
        self._pair_active[ri] = result.active[: ri.size]
        # A stopped vehicle cannot brake further: SUMO clamps speed at 0, so command what happens.
        accel = np.maximum(result.accel, -snap.speed[ci] / self.dt)
        c = self.counters
        c["cav_steps"] += int(ci.size)
        c["interventions"] += int(count_nonzero(result.intervened))
        c["relaxed_steps"] += int(count_nonzero(result.status == _RELAXED))
        c["fallback_steps"] += int(count_nonzero(result.status == _FALLBACK))
        return result, a_nom, accel

    def _emergency_bounds(self, uid_ci, a_lo, row_veh, row_c, row_d) -> FloatArray:
        """The filter's lower bounds: the comfortable one, widened to the vehicle's emergencyDecel
        where its braking-barrier rows cannot be met above it (counted as ``emergency_brakings``)."""
        k = self._braking_rows
        veh, c, d = row_veh[k], row_c[k], row_d[k]
        ahead = c > C_EPS
        hi = full(a_lo.size, np.inf)
        np.minimum.at(hi, veh[ahead], d[ahead] / c[ahead])
        need = hi < a_lo
        if not count_nonzero(need):
            return a_lo
        self.counters["emergency_brakings"] += int(count_nonzero(need))
        return np.where(need, -self.registry.emergency_decel[uid_ci], a_lo)

    # -- audit -------------------------------------------------------------------------------
    def _audit(self, snap):
        """Every pair of vehicles, SUMO's geometry (:mod:`sumo_pcbf.audit`)."""
        reg, uid = self.registry, snap.uid
        lane = snap.lane
        lane_key = np.where(lane >= 0, self.rules.lane_key[np.maximum(lane, 0)], -1)
        self.counters["vehicle_steps"] += len(snap.ids)
        i, j, conflict = self._near
        return self.audit.step(
            candidates=(i, j),
            conflict=conflict,
            s=AuditInput(
                time_s=snap.time_s,
                uid=uid,
                centre=snap.centre,
                heading=snap.heading,
                length=snap.length,
                width=snap.width,
                speed=snap.speed,
                controlled=reg.designated[uid],
                lane_key=lane_key,
                emergency_decel=reg.emergency_decel[uid],
                red_crossings=snap.red_crossings,
            ),
        )

    def _remember(self, snap, pairs, alpha) -> None:
        """Keep this step for the estimator of the steps to come."""
        if self.estimate:
            for_est = snap.controlled | snap.designated
            centre, speed, sent = self._sent
            self.history.append(
                _Previous(
                    step=self.step_index,
                    uid=snap.uid,
                    centre=centre,
                    velocity=speed[:, None] * snap.heading,
                    heading=snap.heading,
                    speed=speed,
                    length=snap.length,
                    sent=sent,
                    seen_centre=self._seen_centre,
                    seen_velocity=self._seen_velocity,
                    seen_margin=self._seen_margin,
                    pairs=pairs,
                    pair_active=self._pair_active,
                    partners=self._graph_pairs,
                    alpha=np.where(for_est[:, None], alpha, np.nan),
                )
            )
            del self.history[: -self.sample_lag]
        self.step_index += 1

    def _record(self, snap, pairs, geo, alpha, a_nom, accel, result, unsafe, yielding) -> StepRecord:
        n = len(snap.ids)
        ci = snap.controlled.nonzero()[0]
        reg, uid = self.registry, snap.uid
        a_nom_all = full(n, np.nan)
        a_cmd_all = full(n, np.nan)
        lo_all = full(n, np.nan)
        hi_all = full(n, np.nan)
        status_all = full(n, -1, dtype=np.int8)
        if result is not None:
            a_nom_all[ci], a_cmd_all[ci], status_all[ci] = a_nom, accel, result.status
            lo_all[ci], hi_all[ci] = self._a_lo_used, reg.a_max[uid[ci]]
        listening = self.on_step is not None
        if listening:
            safety = snap.designated[pairs.ego] & ~pairs.is_lane_change
            both = safety & snap.designated[pairs.other]
            pair_arrays = (
                geo.h[safety],
                geo.distance[safety],
                geo.r[safety],
                pairs.ego[safety],
                pairs.other[safety],
                both[safety],
                pairs.kind[safety],
            )
        else:  # the pair arrays serve on_step callbacks only: skip the copies when nobody listens
            empty_f, empty_i = np.zeros(0), np.zeros(0, np.intp)
            pair_arrays = (
                empty_f,
                empty_f,
                empty_f,
                empty_i,
                empty_i,
                np.zeros(0, bool),
                np.zeros(0, np.int8),
            )
        record = StepRecord(
            snap.time_s,
            snap.ids,
            uid,
            snap.controlled,
            snap.lane,
            snap.lanepos,
            snap.front,
            snap.speed,
            snap.heading,
            snap.length,
            a_nom_all,
            a_cmd_all,
            status_all,
            lo_all,
            hi_all,
            *pair_arrays,
            alpha,
            result,
            yielding,
            snap.designated,
            *unsafe,
            left_safe_set=self._left_safe_set,
        )
        if listening:
            self.on_step(record)
        return record

    def _update_estimator(self, t: float) -> None:
        """Feed the estimator one past step's samples: every controlled observer o watches each
        target j it negotiated with (merge and lane-change partners; also its leader with
        ``estimator.targets = "all"``), interacting with j's leader and merge partners k.

        Only what an observer receives is used (:mod:`sumo_pcbf.observation`): j's messages (its
        centre and speed at the sampled step and its speed one step later), and k as everyone
        perceived it then (the same broadcast j perceived). With latency ``L`` and a smoothing
        half-width ``D`` the sampled step is ``L + max(D, 1)`` steps back, so that every message it
        needs has arrived. The model of j (explicit assumptions, the same for every target): j
        runs this package's P-CBF at the observer's ``R_safe``, step and row margins (the rule of
        :func:`row_margin` plus the perception margin against k); its partners are its leader and
        merge partners from lanes and positions alone (``pairs.conflict_pairs``, no route); its
        acceleration limits are its vType's. Noisy speeds: j's acceleration is the slope of its
        message speeds over the ``2D`` steps around the sampled one (without the two it is made
        of), and a sample is used only while that shows j braking and not at its vType's hardest
        braking (:func:`~sumo_pcbf.estimator.unusable_samples`).
        """
        lag = self.sample_lag
        if len(self.history) < lag:
            return
        prev = self.history[-lag]
        tau = prev.step
        reg = self.registry
        p = prev.pairs
        watched = p.is_merge | p.is_lane_change
        if self.scenario.estimator.targets == "all":
            watched |= p.is_leader
        obs_mask = reg.controlled[prev.uid[p.ego]] & watched
        if not count_nonzero(obs_mask):
            return
        # Partners of each target: its LEADER and MERGE pairs, from lanes and positions alone.
        g_pairs = prev.partners
        part = (g_pairs.is_leader | g_pairs.is_merge).nonzero()[0]
        order = part[np.argsort(g_pairs.ego[part], kind="stable")]
        n_prev = prev.uid.size
        counts = np.bincount(g_pairs.ego[order], minlength=n_prev)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        obs_pairs = obs_mask.nonzero()[0]
        tgt = p.other[obs_pairs]
        reps = counts[tgt]
        if reps.sum() == 0:
            return
        o_rep = np.repeat(p.ego[obs_pairs], reps)
        j_rep = np.repeat(tgt, reps)
        offs = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps)
        pk = order[np.repeat(starts[tgt], reps) + offs]
        k_rep = g_pairs.other[pk]
        uj_all = prev.uid[j_rep]
        d = self.smoothing_steps
        speeds = self._message_speeds(uj_all, tau + self._speed_window)
        v_next, speeds = speeds[:, 0], speeds[:, 1:]
        a_real = (v_next - prev.speed[j_rep]) / self.dt  # j's speed change over the step
        ok = np.isfinite(a_real) & prev.sent[j_rep]
        o_rep, j_rep, k_rep, pk, a_real = o_rep[ok], j_rep[ok], k_rep[ok], pk[ok], a_real[ok]
        v_next, speeds = v_next[ok], speeds[ok]
        if not o_rep.size:
            return
        projected = g_pairs.kind[pk] == KIND_LANE_CHANGE
        g = pair_geometry(
            prev.centre, prev.heading, prev.length, self.r_safe, j_rep, k_rep, projected, prev.seen_centre
        )
        # The radius j's rows used against k: its R_safe rule, the row margin, the perception margin.
        r_rows = g.r + self.row_margin + prev.seen_margin[k_rep]
        obs = self.observation
        s = style_samples(
            g.x_i,
            prev.velocity[j_rep],
            prev.heading[j_rep],
            a_real,
            g.x_j,
            prev.seen_velocity[k_rep],
            r_rows,
            self.dt,
            obs.position_noise_m,
            obs.speed_noise_mps,
        )
        uj = prev.uid[j_rep]
        cfg = self.estimator.config
        r_true = r_rows - self.row_margin
        band = r_rows**2 - r_true**2
        behind = np.zeros(o_rep.size, dtype=bool)
        if self.braking:
            s, behind, band = self._braking_samples(prev, j_rep, k_rep, g, a_real)
            # Merge partners: the target's rows use their distance to the merge point, which
            # these line-of-centres samples do not model.
            behind |= g_pairs.kind[pk] == KIND_MERGE
        sat = unusable_samples(
            a_real,
            v_next,
            s.h,
            band,
            -reg.decel[uj],  # the vType's limits, whoever drives it
            reg.accel[uj],
            cfg.saturation_tol,
            cfg.noise_sigmas,
            gate_slopes(speeds, self.gate_offsets, self.dt) if d else None,
            self._gate_se,
            obs.speed_noise_mps,
        )
        sat |= behind  # (braking barrier) partners behind the target: the paper's rows, not fitted
        if obs.noisy:
            # The observer is the target's partner and its own row for the target bound: the
            # target's samples then follow the observer's own kappa to within O(a dt), which noise
            # hides (a *mirrored* estimate). The observer knows its own rows; it drops them.
            n_prev = prev.uid.size
            bound = np.unique(p.ego[prev.pair_active].astype(np.int64) * n_prev + p.other[prev.pair_active])
            sat |= (k_rep == o_rep) & np.isin(o_rep.astype(np.int64) * n_prev + j_rep, bound)
        slots = self.estimator.slots(prev.uid[o_rep], uj)
        report = self.estimator.update(slots, s.h, s.y, sat, s.scale, s.noise)
        self.counters["estimator_samples"] += int(o_rep.size)
        self.counters["estimator_accepted"] += int(count_nonzero(report.accepted))
        if report.updated_slots.size:
            # One record per pair whose estimate changed, kept as arrays (names resolved at the end).
            up = report.updated_slots
            tgt_uid = self.estimator._target[up]
            reg.prev_pos[prev.uid] = np.arange(prev.uid.size)
            reg.prev_pos_step[prev.uid] = tau
            true_alpha = full((up.size, self.q), np.nan)
            has = reg.controlled[tgt_uid] & (reg.prev_pos_step[tgt_uid] == tau)
            true_alpha[has] = prev.alpha[reg.prev_pos[tgt_uid[has]]]
            self.estimate_log.append(
                (
                    full(up.size, t),  # when the observer has it (the sample is lag steps older)
                    self.estimator._observer[up].copy(),
                    tgt_uid.copy(),
                    self.estimator.samples_used(up),
                    self.estimator.converged(up),
                    self.estimator.alpha(up),
                    true_alpha,
                )
            )

    def _braking_samples(self, prev, j_rep, k_rep, g: PairGeometry, a_real):
        """Samples of targets that run the braking barrier (:func:`braking_style_samples`), with
        the observer's own assumptions for the target: its ``R_safe`` and row margin, its
        ``control.braking_ego``, the acceleration limit ``min(a_max, vType accel)``. Returns the
        samples, which are against partners behind the target (not fitted: their rows are the
        paper's) and the settle band [m]."""
        reg, obs = self.registry, self.observation
        uj, uk = prev.uid[j_rep], prev.uid[k_rep]
        r_rows = g.r + BRAKING_MARGIN_M + prev.seen_margin[k_rep]
        decel_j = reg.emergency_decel[uj] if self.braking_ego == "emergency" else reg.decel[uj]
        samples = braking_style_samples(
            g.x_i,
            prev.velocity[j_rep],
            prev.heading[j_rep],
            a_real,
            g.x_j,
            prev.seen_velocity[k_rep],
            r_rows,
            decel_j,
            reg.emergency_decel[uk],
            np.minimum(self.a_max, reg.accel[uj]),
            self.dt,
            self.ballistic,
            obs.position_noise_m,
            obs.speed_noise_mps,
        )
        behind = row_dot(g.x_j - g.x_i, prev.heading[j_rep]) <= 0
        return samples, behind, r_rows - g.r

    def _release_departed(self) -> None:
        """Free the estimator's pairs of vehicles not seen since before the last step (they left
        the network, or teleport), so that its memory follows the vehicles on the network."""
        seen = self.registry.seen_step[: len(self.registry.names)]
        # The estimator samples steps sample_lag back: a vehicle is gone for it only once that
        # step is past its last sighting (else a sample would create its slot again).
        last = self.step_index - self.sample_lag
        gone = ((seen >= self._released_to) & (seen < last)).nonzero()[0]
        self._released_to = last
        if gone.size:
            self.counters["estimator_pairs_released"] += self.estimator.release(gone)

    def take_estimates(self) -> dict[str, Any]:
        """The estimate updates logged since the last call, as columns; the log is emptied."""
        table = self.estimates_table()
        self.estimate_log = []
        return table

    def estimates_table(self) -> dict[str, Any]:
        """All estimate updates so far as columns (observer/target as SUMO ids)."""
        q_est, q = self.estimator.config.q, self.q
        names = np.asarray(self.registry.names, dtype=object)
        if self.estimate_log:
            parts = list(zip(*self.estimate_log, strict=True))
            time_s, obs, tgt, used, conv, alpha, true_alpha = (np.concatenate(x) for x in parts)
        else:
            time_s, used = np.zeros(0), np.zeros(0, np.int64)
            obs = tgt = np.zeros(0, np.intp)
            conv = np.zeros(0, bool)
            alpha, true_alpha = np.zeros((0, q_est)), np.zeros((0, q))
        cols: dict[str, Any] = {
            "time_s": time_s,
            "observer": names[obs] if obs.size else np.zeros(0, dtype=object),
            "target": names[tgt] if tgt.size else np.zeros(0, dtype=object),
            "target_controlled": self.registry.controlled[tgt] if tgt.size else np.zeros(0, bool),
            "samples_used": used.astype(np.int64),
            "converged": conv.astype(bool),
        }
        for p in range(q_est):
            cols[f"alpha_{p + 1}"] = alpha[:, p]
        for p in range(q):
            cols[f"true_alpha_{p + 1}"] = true_alpha[:, p]
        return cols
