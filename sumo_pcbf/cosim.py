"""One step of the co-simulation, as arrays over all vehicles.

Data flows one way through a step (``PcbfController.step``)::

    SUMO state --> arrays (ids, speed, lane, lane position -> centre, velocity, heading)
               --> conflict pairs (same-line leader/follower, merge partners, lane-change targets)
               --> estimator update (last step's samples of every observed target)
               --> styles (assigned, or chosen by the adaptive rule from converged estimates)
               --> P-CBF rows --> one batched filter call --> accelerations --> SUMO

The controller never imports SUMO: it is handed the API module (``libsumo`` or ``traci``), so the
same code runs in :func:`sumo_pcbf.runner.run`, in a user's TraCI loop
(:class:`sumo_pcbf.sumo.listener.PcbfStepListener`) and in sumo-gui.

Geometry. Barriers use vehicle *centres* (SUMO reports the front bumper: centre = front - L/2 e) and
``h = ||x_i - x_j||^2 - r^2`` with ``r = R_safe + max(0, (L_i + L_j)/2 - 5 m)`` (``R_safe`` is meant for
two 5 m cars; longer vehicles add their extra half-lengths); the filter's rows add a 1 mm margin to
``r`` (:data:`ROW_MARGIN_M`), the safety figures do not. Pairs on parallel lanes (lane-change
targets) use the longitudinal part of ``dx`` only: the neighbour is projected onto the ego's heading.

Nominal controller (documented, SUMO-independent): cruise to the desired speed with a comfortable
acceleration, ``a_nom = clip(k (v_des - v), -b_comf, a_comf)``, ``v_des`` = lane speed limit times the
vehicle's speed factor (or a fixed speed).

Lane changes stay with SUMO (lane-change mode 513: strategic changes only, respecting others' gaps).
A controlled vehicle on a lane it must leave (an acceleration lane) is allowed to change only while
both target-lane neighbours are at ``h >= 0`` (longitudinally); while the change is pending those
two are extra rows, and the end of the lane is a standing obstacle row.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from itertools import repeat
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .adaptive import StyleTable, pairwise_rows
from .estimator import EstimatorConfig, StyleEstimator, style_samples
from .pairs import ConflictPairs, LaneTable, PairKind, conflict_pairs
from .pcbf import kappa, pad_alphas, pair_rows
from .safety_filter import FilterProblem, FilterResult, FilterStatus, make_filter

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

__all__ = ["PcbfController", "StepRecord", "assignment"]

LC_MODE_STRATEGIC = 513  # strategic changes only, respecting the speed/brake gaps of others
LC_MODE_BLOCKED = 0
SPEED_MODE_TAKEOVER = 32  # no SUMO clamps: the commanded acceleration is realised exactly
REFERENCE_LENGTH_M = 5.0
LANE_END_MARGIN_M = 1.0
ROW_MARGIN_M = 1e-3
"""[m] the filter's rows use ``r + 1 mm``: a vehicle that settles on its boundary in steady following
(h -> 0) stays just inside the safe set measured with ``r``, instead of dithering around h = 0 by the
discrete-time residual of the one-step prediction (seen: h down to -2.6e-6 m^2, 0.2 um)."""
H_TOL = 1e-9  # [m^2] h below -H_TOL counts as a violation (the rounding of d^2 - r^2 is ~1e-12)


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

    The ``pair_*`` arrays are filled only when the controller has an ``on_step`` callback.
    """

    time_s: float
    ids: list[str]
    uid: IntArray
    controlled: NDArray[np.bool_]
    lane: IntArray
    lanepos: FloatArray
    front: FloatArray  # (n, 2) [m]
    speed: FloatArray  # [m/s]
    heading: FloatArray  # (n, 2)
    a_nominal: FloatArray  # NaN for background vehicles
    a_command: FloatArray  # NaN for background vehicles
    status: NDArray[np.int8]  # FilterStatus, -1 for background vehicles
    a_min: float
    a_max: float
    pair_h: FloatArray  # (p,) h of every safety-relevant pair with a controlled ego [m^2]
    pair_distance: FloatArray  # (p,) distance used in h [m]
    pair_r: FloatArray  # (p,) radius used in h [m]
    pair_ego: IntArray  # (p,) index into this step's vehicles
    pair_other: IntArray
    pair_both_controlled: NDArray[np.bool_]
    pair_kind: NDArray[np.int8]
    alpha: FloatArray  # (n, q) style each controlled vehicle used this step (NaN rows otherwise)
    filter_result: FilterResult | None


@dataclass
class _Registry:
    """Per-vehicle facts that do not change, indexed by an integer uid given at first sight."""

    uid_of: dict[str, int] = field(default_factory=dict)
    names: list[str] = field(default_factory=list)
    cap: int = 0

    def ensure(self, n: int) -> None:
        if n <= self.cap:
            return
        cap = max(64, self.cap)
        while cap < n:
            cap *= 2
        for name, dtype, fill in (
            ("designated", bool, False),
            ("controlled", bool, False),
            ("style", np.intp, -1),
            ("length", np.float64, REFERENCE_LENGTH_M),
            ("speed_factor", np.float64, 1.0),
            ("accel", np.float64, 2.6),
            ("decel", np.float64, 4.5),
            ("lc_mode", np.int64, -1),
            ("speed_now", np.float64, np.nan),
            ("seen_step", np.int64, -1),
            ("prev_pos", np.intp, -1),
            ("prev_pos_step", np.int64, -1),
        ):
            arr = np.full(cap, fill, dtype=dtype)
            if self.cap:
                arr[: self.cap] = getattr(self, name)
            setattr(self, name, arr)
        self.cap = cap


@dataclass
class _Previous:
    """The last step's arrays, for the estimator (which needs the speed change over the step)."""

    step: int
    uid: IntArray
    centre: FloatArray
    velocity: FloatArray
    heading: FloatArray
    speed: FloatArray
    length: FloatArray
    pairs: ConflictPairs
    alpha: FloatArray  # (n, q) style each vehicle used (NaN rows for background vehicles)


class PcbfController:
    """The P-CBF controller for every controlled vehicle of a running SUMO simulation.

    Parameters
    ----------
    scenario : a loaded :class:`sumo_pcbf.scenario.Scenario`.
    table : the network's :class:`~sumo_pcbf.pairs.LaneTable`.
    geometry : the network's :class:`~sumo_pcbf.sumo.geometry.LaneGeometry` (same lane order).
    seed : the run's seed (vehicle roles are drawn from it).
    on_step : optional callback receiving every :class:`StepRecord` (tests assert invariants there).
    """

    def __init__(self, scenario: Any, table: LaneTable, geometry: Any, seed: int, on_step=None) -> None:
        self.scenario = scenario
        self.table = table
        self.geometry = geometry
        self.seed = int(seed)
        self.on_step = on_step
        ctrl = scenario.control
        self.dt = float(scenario.simulation.step_length_s)
        self.takeover = ctrl.controller != "sumo"
        self.adaptive = ctrl.controller == "pcbf-adaptive"
        self.a_min = float(ctrl.a_min_mps2)
        self.a_max = float(ctrl.a_max_mps2)
        self.r_safe = float(ctrl.r_safe_m)
        self.horizon = float(ctrl.horizon_m)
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
        if self.adaptive:
            ad = scenario.adaptive
            self.table_rule = StyleTable(
                styles=dict(zip(names, alphas, strict=True)),
                r_safe_m=self.r_safe,
                reference_gap_m=ad.reference_gap_m,
                response=dict(ad.response),
                default=ad.default or None,
            )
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
        self.vtype_limits = {
            name: (float(vt.accel_mps2), float(vt.decel_mps2)) for name, vt in scenario.demand.vtypes.items()
        }
        self.registry = _Registry()
        self.registry.ensure(64)
        self._last_count = 0
        self.prev: _Previous | None = None
        self.step_index = 0
        self.estimate_log: list[tuple[np.ndarray, ...]] = []
        lane_edge = []
        for lane_id in table.lane_ids:
            lane_edge.append(lane_id.rsplit("_", 1)[0] if "_" in lane_id else lane_id)
        self.lane_edge = np.asarray(lane_edge, dtype=object)
        self.must_leave = table.change_target >= 0
        # Counters every run reports.
        self.counters = {
            "vehicle_steps": 0,
            "cav_steps": 0,
            "interventions": 0,
            "relaxed_steps": 0,
            "fallback_steps": 0,
            "safe_set_violations": 0,
            "safe_set_violations_mixed": 0,
            "controlled_pair_steps": 0,
            "lane_changes_blocked_steps": 0,
            "estimator_samples": 0,
            "estimator_accepted": 0,
        }
        self.min_pair_distance = np.inf
        self.min_pair_h = np.inf
        self.cavs_inserted = 0
        self.designated_inserted = 0

    # -- vehicles ----------------------------------------------------------------------------
    def _register(self, sim: ModuleType, ids: list[str]) -> IntArray:
        reg = self.registry
        uid = np.fromiter(map(reg.uid_of.get, ids, repeat(-1)), dtype=np.intp, count=len(ids))
        new = []
        for k in np.flatnonzero(uid < 0).tolist():
            vid = ids[k]
            u = len(reg.names)
            reg.uid_of[vid] = u
            reg.names.append(vid)
            new.append((k, u, vid))
            uid[k] = u
        if new:
            reg.ensure(len(reg.names))
            V = sim.vehicle
            pen = self.scenario.control.penetration
            for _, u, vid in new:
                a, b = assignment(self.seed, vid)
                pinned = self.vehicle_styles.get(vid)
                reg.designated[u] = a < pen or pinned is not None
                reg.controlled[u] = reg.designated[u] and self.takeover
                if pinned is not None:
                    reg.style[u] = pinned
                else:
                    drawn = np.searchsorted(self.style_cdf, b, side="right")
                    reg.style[u] = int(min(drawn, len(self.style_cdf) - 1))
                reg.length[u] = V.getLength(vid)
                reg.speed_factor[u] = V.getSpeedFactor(vid)
                accel, decel = self.vtype_limits.get(V.getTypeID(vid), (V.getAccel(vid), V.getDecel(vid)))
                reg.accel[u], reg.decel[u] = accel, decel
                self.designated_inserted += int(reg.designated[u])
                if reg.controlled[u]:
                    self.cavs_inserted += 1
                    V.setSpeedMode(vid, SPEED_MODE_TAKEOVER)
                    V.setLaneChangeMode(vid, LC_MODE_STRATEGIC)
                    reg.lc_mode[u] = LC_MODE_STRATEGIC
                    V.setColor(vid, (0, 160, 255, 255))
        return uid

    # -- geometry helpers --------------------------------------------------------------------
    def _pair_geometry(self, centre, heading, length, ego, other, projected):
        """Positions used in h for pairs (neighbour projected onto the ego's heading where asked)."""
        x_i, x_j = centre[ego], centre[other].copy()
        if np.any(projected):
            e = heading[ego[projected]]
            dx = x_i[projected] - x_j[projected]
            along = np.einsum("pk,pk->p", dx, e)
            x_j[projected] = x_i[projected] - along[:, None] * e
        r = self.r_safe + np.maximum(0.0, 0.5 * (length[ego] + length[other]) - REFERENCE_LENGTH_M)
        return x_i, x_j, r

    def _vehicles_by_lane(self, sim: ModuleType) -> tuple[list[str], IntArray]:
        """All vehicles on the network and their lane indices.

        With more vehicles than lanes, one ``lane.getLastStepVehicleIDs`` call per lane gives both at
        once (lanes x 1 call instead of vehicles x 2: the ID list and every ``getLaneID``); with
        fewer, the per-vehicle way is cheaper. Vehicles not on a lane (teleporting) are in neither.
        """
        lane_ids = self.table.lane_ids
        if self._last_count > len(lane_ids):
            per_lane = list(map(sim.lane.getLastStepVehicleIDs, lane_ids))
            counts = np.fromiter(map(len, per_lane), dtype=np.intp, count=len(per_lane))
            ids = [vid for group in per_lane for vid in group]
            lane = np.repeat(np.arange(len(lane_ids), dtype=np.intp), counts)
            if len(set(ids)) == len(ids):  # a continuous lane change lists a vehicle twice
                self._last_count = len(ids)
                return ids, lane
        ids = list(sim.vehicle.getIDList())
        lane = self.table.index_of(list(map(sim.vehicle.getLaneID, ids)))
        self._last_count = len(ids)
        return ids, lane

    # -- the step ----------------------------------------------------------------------------
    def step(self, sim: ModuleType) -> StepRecord:
        """Read the state, run the pipeline, write the accelerations (before ``simulationStep``)."""
        V = sim.vehicle
        t = float(sim.simulation.getTime())
        ids, lane = self._vehicles_by_lane(sim)
        n = len(ids)
        uid = self._register(sim, ids)
        self._uid_now = uid
        reg = self.registry
        # One getter per vehicle and variable is the fastest read libsumo offers (subscriptions
        # cost more per step); map() keeps the loop in C.
        speed = np.fromiter(map(V.getSpeed, ids), dtype=np.float64, count=n)
        lanepos = np.fromiter(map(V.getLanePosition, ids), dtype=np.float64, count=n)
        known = lane >= 0
        front = np.zeros((n, 2))
        heading = np.tile([1.0, 0.0], (n, 1))
        if np.any(known):
            front[known], heading[known] = self.geometry.locate(lane[known], lanepos[known])
        for k in np.flatnonzero(~known):  # off the lane table (should not happen): ask SUMO
            front[k] = V.getPosition(ids[k])
            ang = np.radians(90.0 - V.getAngle(ids[k]))
            heading[k] = (np.cos(ang), np.sin(ang))
        length = reg.length[uid]
        centre = front - 0.5 * length[:, None] * heading
        velocity = speed[:, None] * heading
        controlled = reg.controlled[uid] & known
        designated = reg.designated[uid] & known

        pairs = conflict_pairs(self.table, np.where(known, lane, -1), lanepos, None, self.horizon)

        if self.estimate:
            self._update_estimator(uid, speed, t)

        # Styles: assigned, or the adaptive rule's answer to a converged estimate of the partner.
        alpha = np.full((n, self.q), np.nan)
        alpha[controlled] = self.style_alpha[reg.style[uid[controlled]]]
        primary = self._primary_partner(pairs, n)
        partner_alpha = None
        if self.adaptive and self.estimate and np.any(controlled & (primary >= 0)):
            egos = np.flatnonzero(controlled & (primary >= 0))
            slots = self.estimator.slots(uid[egos], uid[primary[egos]])
            est_alpha = self.estimator.alpha(slots)
            conv = self.estimator.converged(slots)
            choice = self.table_rule.respond(est_alpha, conv)
            table_alpha = self.table_rule.alphas
            width = min(table_alpha.shape[1], self.q)
            # Negotiating without a converged estimate: the table's default (the most
            # conservative style unless configured), as the paper's ego without prediction.
            chosen = np.zeros((egos.size, self.q))
            chosen[:, :width] = table_alpha[choice, :width]
            alpha[egos] = chosen
            partner_alpha = (egos[conv], primary[egos[conv]], est_alpha[conv])

        # Conflict rows of the controlled vehicles.
        is_lc = pairs.kind == PairKind.LANE_CHANGE
        ego_ctrl = controlled[pairs.ego]
        x_i, x_j, r = self._pair_geometry(centre, heading, length, pairs.ego, pairs.other, is_lc)
        dxp = x_i - x_j
        dist = np.sqrt(np.einsum("pk,pk->p", dxp, dxp))
        h_pair = dist**2 - r**2

        def rows_of(sel: IntArray):
            """P-CBF rows of the pairs ``sel`` (their egos' styles, positions as used in h)."""
            e_idx, o_idx = pairs.ego[sel], pairs.other[sel]
            return pair_rows(
                x_i[sel],
                velocity[e_idx],
                heading[e_idx],
                x_j[sel],
                velocity[o_idx],
                alpha[e_idx],
                r[sel] + ROW_MARGIN_M,
                self.dt,
            )

        lc_rows = None
        if np.any(is_lc & ego_ctrl):
            li = np.flatnonzero(is_lc & ego_ctrl)
            rows = rows_of(li)
            lc_rows = (li, rows.c, rows.d)
        lc_open = self._lane_change_gate(sim, ids, uid, controlled, lane, pairs, h_pair, lc_rows)
        # The rear vehicle is responsible: a controlled vehicle does not speed up to escape a
        # same-line follower (that row would push it into a stopped queue ahead). Follower pairs
        # stay in the safety figures and the estimator; merge partners behind keep their rows
        # (that is the P-CBF negotiation of who merges first).
        # The same holds for the target lane's follower during a lane change: it is checked by
        # the lane-change gate, not enforced as a row.
        rows_mask = (
            ego_ctrl & (pairs.kind != PairKind.FOLLOWER) & (~is_lc | (lc_open[pairs.ego] & (pairs.gap_m > 0)))
        )
        ri = np.flatnonzero(rows_mask)

        local = np.full(n, -1, dtype=np.intp)
        ci = np.flatnonzero(controlled)
        local[ci] = np.arange(ci.size)
        row_veh, row_c, row_d = [], [], []
        if ri.size:
            rows = rows_of(ri)
            row_veh.append(local[pairs.ego[ri]])
            row_c.append(rows.c)
            row_d.append(rows.d)
        # The end of a lane that must be left is a standing obstacle.
        on_end_lane = controlled & known & self.must_leave[np.maximum(lane, 0)]
        if np.any(on_end_lane):
            k = np.flatnonzero(on_end_lane)
            end_xy, _ = self.geometry.locate(lane[k], self.geometry.length[lane[k]])
            r_end = 0.5 * length[k] + LANE_END_MARGIN_M
            rows = pair_rows(
                centre[k], velocity[k], heading[k], end_xy, np.zeros_like(end_xy), alpha[k], r_end, self.dt
            )
            row_veh.append(local[k])
            row_c.append(rows.c)
            row_d.append(rows.d)
        # The paper's pairwise condition with partners whose style has converged.
        if partner_alpha is not None and self.scenario.adaptive.pairwise_row and partner_alpha[0].size:
            e_idx, o_idx, a_j = partner_alpha
            a_j_full = np.zeros((a_j.shape[0], self.q))
            a_j_full[:, : a_j.shape[1]] = np.clip(a_j, 0.0, None)
            xi, xj, rr = self._pair_geometry(
                centre, heading, length, e_idx, o_idx, np.zeros(e_idx.size, bool)
            )
            c, d = pairwise_rows(xi, heading[e_idx], xj, alpha[e_idx], a_j_full, rr + ROW_MARGIN_M, self.dt)
            row_veh.append(local[e_idx])
            row_c.append(c)
            row_d.append(d)

        a_nom_all = np.full(n, np.nan)
        a_cmd_all = np.full(n, np.nan)
        status_all = np.full(n, -1, dtype=np.int8)
        result = None
        if ci.size:
            v_des = (
                self.geometry.speed_limit[lane[ci]] * reg.speed_factor[uid[ci]]
                if self.nominal_fixed is None
                else np.full(ci.size, self.nominal_fixed)
            )
            a_nom = self._nominal(ci, v_des, speed, length, pairs, lc_open)
            # The end of a lane that must be left is a standing leader while no gap is open.
            end = on_end_lane[ci] & ~lc_open[ci] & self.keep_headway
            if np.any(end):
                k = ci[end]
                gap = self.geometry.length[lane[k]] - lanepos[k] - LANE_END_MARGIN_M
                a_end = self.follow_gap_gain * (gap - self.standstill_gap - self.time_gap * speed[k]) - (
                    self.follow_speed_gain * speed[k]
                )
                a_nom[end] = np.minimum(a_nom[end], np.clip(a_end, self.a_min, self.nominal_accel))
            # Built directly: every array already has its shape and dtype (build() would check).
            problem = FilterProblem(
                a_nom,
                np.full(ci.size, self.a_min),
                np.full(ci.size, self.a_max),
                np.concatenate(row_veh) if row_veh else np.zeros(0, np.intp),
                np.concatenate(row_c) if row_c else np.zeros(0),
                np.concatenate(row_d) if row_d else np.zeros(0),
            )
            result = self.filter.solve(problem)
            accel = result.accel
            # A stopped vehicle cannot brake further: SUMO clamps speed at 0, so command what happens.
            accel = np.maximum(accel, -speed[ci] / self.dt)
            a_nom_all[ci], a_cmd_all[ci], status_all[ci] = a_nom, accel, result.status
            set_accel, dt = V.setAcceleration, self.dt
            for k, a in zip(ci.tolist(), accel.tolist(), strict=True):
                set_accel(ids[k], a, dt)
            c = self.counters
            c["cav_steps"] += int(ci.size)
            c["interventions"] += int(np.count_nonzero(result.intervened))
            c["relaxed_steps"] += int(np.count_nonzero(result.status == FilterStatus.RELAXED))
            c["fallback_steps"] += int(np.count_nonzero(result.status == FilterStatus.FALLBACK))

        # Safety figures over the conflict pairs of controlled (designated) vehicles.
        safety = designated[pairs.ego] & (~is_lc)
        both = safety & designated[pairs.other]
        # Count each unordered pair of two controlled vehicles once.
        lo = np.minimum(uid[pairs.ego], uid[pairs.other])
        hi = np.maximum(uid[pairs.ego], uid[pairs.other])
        key = lo.astype(np.int64) << 32 | hi.astype(np.int64)
        _, first = np.unique(np.where(safety, key, -1), return_index=True)
        unique_pair = np.zeros(pairs.ego.size, dtype=bool)
        unique_pair[first] = True
        unique_pair &= safety
        viol = unique_pair & (h_pair < -H_TOL)
        self.counters["safe_set_violations"] += int(np.count_nonzero(viol & both))
        self.counters["safe_set_violations_mixed"] += int(np.count_nonzero(viol & ~both))
        self.counters["controlled_pair_steps"] += int(np.count_nonzero(unique_pair))
        self.counters["vehicle_steps"] += n
        if np.any(safety):
            self.min_pair_distance = min(self.min_pair_distance, float(dist[safety].min()))
            self.min_pair_h = min(self.min_pair_h, float(h_pair[safety].min()))

        # Keep this step for the estimator of the next one.
        for_est = controlled | designated
        self.prev = _Previous(
            step=self.step_index,
            uid=uid,
            centre=centre,
            velocity=velocity,
            heading=heading,
            speed=speed,
            length=length,
            pairs=pairs,
            alpha=np.where(for_est[:, None], alpha, np.nan),
        )
        self.step_index += 1
        listening = self.on_step is not None
        empty_f, empty_i = np.zeros(0), np.zeros(0, np.intp)
        record = StepRecord(
            time_s=t,
            ids=ids,
            uid=uid,
            controlled=controlled,
            lane=lane,
            lanepos=lanepos,
            front=front,
            speed=speed,
            heading=heading,
            a_nominal=a_nom_all,
            a_command=a_cmd_all,
            status=status_all,
            a_min=self.a_min,
            a_max=self.a_max,
            # The pair arrays serve on_step callbacks only: skip the copies when nobody listens.
            pair_h=h_pair[safety] if listening else empty_f,
            pair_distance=dist[safety] if listening else empty_f,
            pair_r=r[safety] if listening else empty_f,
            pair_ego=pairs.ego[safety] if listening else empty_i,
            pair_other=pairs.other[safety] if listening else empty_i,
            pair_both_controlled=both[safety] if listening else np.zeros(0, bool),
            pair_kind=pairs.kind[safety] if listening else np.zeros(0, np.int8),
            alpha=alpha,
            filter_result=result,
        )
        if self.on_step is not None:
            self.on_step(record)
        return record

    def _nominal(self, ci, v_des, speed, length, pairs, lc_open) -> FloatArray:
        """Cruise to ``v_des``, and keep a time gap to the vehicle ahead (ACC-style):

            a_cruise = clip(k (v_des - v), -b_comf, a_comf)
            a_follow = k_s (s - s0 - T v) + k_v (v_lead - v),    s = bumper gap [m]
            a_nom    = min(a_cruise, clip(a_follow, a_min, a_comf))

        The vehicle ahead is the same-line leader, a merge partner ahead in distance-to-merge, and
        (while a lane change is pending) the target lane's leader; the end of a lane that must be
        left counts as a standing leader while no gap is open. The barrier is the safety layer;
        this headway policy is what keeps traffic at realistic gaps (the barrier alone would let a
        vehicle follow at ``R_safe`` at any speed).
        """
        a_cruise = np.clip(self.nominal_gain * (v_des - speed[ci]), -self.nominal_decel, self.nominal_accel)
        if not self.keep_headway:
            return a_cruise
        ahead = (pairs.gap_m > 0) & (
            (pairs.kind == PairKind.LEADER)
            | (pairs.kind == PairKind.MERGE)
            | ((pairs.kind == PairKind.LANE_CHANGE) & lc_open[pairs.ego])
        )
        sel = np.flatnonzero(ahead & self.registry.controlled[self._uid_now[pairs.ego]])
        a_follow = np.full(speed.size, np.inf)
        if sel.size:
            e, o = pairs.ego[sel], pairs.other[sel]
            gap = pairs.gap_m[sel] - 0.5 * (length[e] + length[o])
            acc = self.follow_gap_gain * (gap - self.standstill_gap - self.time_gap * speed[e]) + (
                self.follow_speed_gain * (speed[o] - speed[e])
            )
            np.minimum.at(a_follow, e, acc)
        a_follow = np.clip(a_follow[ci], self.a_min, self.nominal_accel)
        return np.minimum(a_cruise, a_follow)

    def _primary_partner(self, pairs: ConflictPairs, n: int) -> IntArray:
        """Each vehicle's merge or lane-change partner nearest in gap (-1 if none): its negotiator."""
        primary = np.full(n, -1, dtype=np.intp)
        sel = np.flatnonzero((pairs.kind == PairKind.MERGE) | (pairs.kind == PairKind.LANE_CHANGE))
        if sel.size:
            order = sel[np.lexsort((np.abs(pairs.gap_m[sel]), pairs.ego[sel]))]
            ego = pairs.ego[order]
            first = np.r_[True, ego[1:] != ego[:-1]]
            primary[ego[first]] = pairs.other[order[first]]
        return primary

    def _lane_change_gate(self, sim, ids, uid, controlled, lane, pairs, h_pair, lc_rows):
        """Allow SUMO's lane change off a must-leave lane only into a gap the filter can keep.

        Open when both target-lane neighbours are at ``h >= 0`` (longitudinally) and their rows
        admit an acceleration in ``[a_min / 2, a_max]``: the change must not need hard braking
        (nor a neighbour behind closing faster than the ego can pull away).
        """
        n = len(ids)
        on_end = controlled & (lane >= 0) & self.must_leave[np.maximum(lane, 0)]
        open_ = np.zeros(n, dtype=bool)
        if not np.any(on_end):
            return open_
        is_lc = pairs.kind == PairKind.LANE_CHANGE
        blocked = np.zeros(n, dtype=bool)
        np.logical_or.at(blocked, pairs.ego[is_lc & (h_pair < 0)], True)
        if lc_rows is not None:
            li, c, d = lc_rows
            ego = pairs.ego[li]
            with np.errstate(divide="ignore", invalid="ignore"):
                bound = d / c
            hi = np.full(n, self.a_max)
            lo = np.full(n, 0.5 * self.a_min)
            np.minimum.at(hi, ego[c > 0], bound[c > 0])
            np.maximum.at(lo, ego[c < 0], bound[c < 0])
            blocked |= lo > hi
        open_ = on_end & ~blocked
        reg = self.registry
        V = sim.vehicle
        for k in np.flatnonzero(on_end):
            want = LC_MODE_STRATEGIC if open_[k] else LC_MODE_BLOCKED
            u = uid[k]
            if reg.lc_mode[u] != want:
                V.setLaneChangeMode(ids[k], want)
                reg.lc_mode[u] = want
        # Vehicles that left such a lane get their normal mode back.
        back = controlled & ~on_end & (reg.lc_mode[uid] == LC_MODE_BLOCKED)
        for k in np.flatnonzero(back):
            V.setLaneChangeMode(ids[k], LC_MODE_STRATEGIC)
            reg.lc_mode[uid[k]] = LC_MODE_STRATEGIC
        self.counters["lane_changes_blocked_steps"] += int(np.count_nonzero(on_end & ~open_))
        return open_

    def _update_estimator(self, uid_now: IntArray, speed_now: FloatArray, t: float) -> None:
        """Feed the estimator last step's samples: every controlled observer o watches each target j
        it negotiates with (merge and lane-change partners; also its leader with
        ``estimator.targets = "all"``), interacting with j's leader and merge partners k."""
        prev = self.prev
        if prev is None:
            return
        reg = self.registry
        # Realised acceleration of every vehicle still present: (v(t) - v(t-1)) / dt.
        # Arrays indexed by uid are kept across steps (O(vehicles now), not O(vehicles ever seen)).
        reg.speed_now[uid_now] = speed_now
        reg.seen_step[uid_now] = self.step_index
        here = reg.seen_step[prev.uid] == self.step_index
        a_real = np.where(here, (reg.speed_now[prev.uid] - prev.speed) / self.dt, np.nan)  # NaN: gone
        p = prev.pairs
        watched = (p.kind == PairKind.MERGE) | (p.kind == PairKind.LANE_CHANGE)
        if self.scenario.estimator.targets == "all":
            watched |= p.kind == PairKind.LEADER
        obs_mask = reg.controlled[prev.uid[p.ego]] & watched
        if not np.any(obs_mask):
            return
        # Partners of each target: its LEADER and MERGE pairs.
        part = np.flatnonzero((p.kind == PairKind.LEADER) | (p.kind == PairKind.MERGE))
        order = part[np.argsort(p.ego[part], kind="stable")]
        n_prev = prev.uid.size
        counts = np.bincount(p.ego[order], minlength=n_prev)
        starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
        obs_pairs = np.flatnonzero(obs_mask)
        tgt = p.other[obs_pairs]
        reps = counts[tgt]
        if reps.sum() == 0:
            return
        o_rep = np.repeat(p.ego[obs_pairs], reps)
        j_rep = np.repeat(tgt, reps)
        offs = np.arange(reps.sum()) - np.repeat(np.cumsum(reps) - reps, reps)
        pk = order[np.repeat(starts[tgt], reps) + offs]
        k_rep = p.other[pk]
        ok = np.isfinite(a_real[j_rep])
        o_rep, j_rep, k_rep, pk = o_rep[ok], j_rep[ok], k_rep[ok], pk[ok]
        if not o_rep.size:
            return
        projected = p.kind[pk] == PairKind.LANE_CHANGE
        xj, xk, r = self._pair_geometry(prev.centre, prev.heading, prev.length, j_rep, k_rep, projected)
        s = style_samples(
            xj,
            prev.velocity[j_rep],
            prev.heading[j_rep],
            a_real[j_rep],
            xk,
            prev.velocity[k_rep],
            r + ROW_MARGIN_M,  # the radius j's rows use
            self.dt,
        )
        uj = prev.uid[j_rep]
        ctrl_j = reg.controlled[uj]
        lo = np.where(ctrl_j, self.a_min, -reg.decel[uj])
        hi = np.where(ctrl_j, self.a_max, reg.accel[uj])
        sat = StyleEstimator.saturated(a_real[j_rep], lo, hi, self.estimator.config.saturation_tol)
        # A target coasting at exactly zero acceleration is cruising, not yielding to anyone; at
        # 0.01 s steps a few such samples can fit q weights to 1e-9 by accident.
        sat |= np.abs(a_real[j_rep]) < 1e-9
        slots = self.estimator.slots(prev.uid[o_rep], uj)
        report = self.estimator.update(slots, s.h, s.y, sat, s.scale)
        self.counters["estimator_samples"] += int(o_rep.size)
        self.counters["estimator_accepted"] += int(np.count_nonzero(report.accepted))
        if report.updated_slots.size:
            # One record per pair whose estimate changed, kept as arrays (names resolved at the end).
            up = report.updated_slots
            tgt_uid = self.estimator._target[up]
            reg.prev_pos[prev.uid] = np.arange(prev.uid.size)
            reg.prev_pos_step[prev.uid] = self.step_index
            true_alpha = np.full((up.size, self.q), np.nan)
            has = reg.controlled[tgt_uid] & (reg.prev_pos_step[tgt_uid] == self.step_index)
            true_alpha[has] = prev.alpha[reg.prev_pos[tgt_uid[has]]]
            self.estimate_log.append(
                (
                    np.full(up.size, t - self.dt),
                    self.estimator._observer[up].copy(),
                    tgt_uid.copy(),
                    self.estimator.samples_used(up),
                    self.estimator.converged(up),
                    self.estimator.alpha(up),
                    true_alpha,
                )
            )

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

    def true_kappa(self, u: int, h: float) -> float:
        """kappa of a controlled vehicle's assigned style at h (for reports)."""
        return float(kappa(self.style_alpha[self.registry.style[u]], h))
