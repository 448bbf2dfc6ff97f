"""The two ends of a step that touch SUMO: observe (SUMO -> arrays) and actuate (arrays -> SUMO).

Everything here takes the SUMO API module (``libsumo`` or ``traci``) as an argument, so the same code
runs in the batteries-included loop, in a user's TraCI script and in sumo-gui. Reads are one getter
per vehicle and variable through ``map`` (the fastest libsumo offers); route queries are asked only
of the controlled vehicles that need them:

- ``getLeader(veh, horizon)`` (SUMO follows the vehicle's own route across junctions and diverges)
  for vehicles whose lane-graph line ends within the horizon and feeds other lines, where the lane
  table alone cannot know which branch the vehicle takes;
- ``getBestLanes`` when a vehicle enters a lane (cached per lane): how many lane changes its route
  needs from here, and how far it can drive on this lane;
- ``getNextTLS`` on lanes that approach a signal (:mod:`sumo_pcbf.sumo.roadrules`): the first signal
  ahead that is red (or yellow) is a stop point.

Positions are SUMO's own: the front bumper ``getPosition`` and the heading ``getAngle`` (navigation
degrees: 0 north, clockwise), so centres ``front - L/2 e`` are right on bends too.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import chain, repeat
from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._numpy import count_nonzero, full
from ..pairs import LaneTable
from .roadrules import RoadRules

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = [
    "RouteView",
    "Snapshot",
    "fast",
    "read_motion",
    "read_new_vehicles",
    "red_light_crossings",
    "route_view",
    "set_accelerations",
    "signal_states",
    "vehicles_by_lane",
]

RED_STATES = frozenset("rRu")  # red, red-yellow: never enter
YELLOW_STATES = frozenset("yY")  # stop if the vehicle still can
PERMISSIVE_GREEN = "g"  # a minor green: the turn yields to oncoming traffic
SIGNAL_STATES = RED_STATES | YELLOW_STATES | frozenset("gG")


@dataclass
class RouteView:
    """What each controlled vehicle's route says this step (arrays of the snapshot's length)."""

    leader: IntArray  # vehicle index of the leader along the route (-1: none or not asked)
    leader_gap: FloatArray  # front-to-front distance to it [m]
    asked_leader: BoolArray  # whether the route leader was asked (then it replaces the table's)
    change_target: IntArray  # lane-table index of the lane the route needs next (-1: none)
    lane_end_m: FloatArray  # distance the vehicle can still drive on its lane sequence [m] (inf)
    #                         while its route needs a change from the lane it is on
    sequence_end_m: FloatArray  # distance to the end of the lanes it can follow without a change
    #                             [m], where that is before its route's end (inf: none)
    changes_left: IntArray  # lane changes the route needs from this lane (0: none)
    stop_m: FloatArray  # distance to the first closed link ahead [m] (inf: none)
    stop_yellow: BoolArray  # that link is yellow: stop only if the vehicle still can
    yellow_left_s: FloatArray  # time until that yellow signal switches (to red) [s] (inf: none)
    signal_m: FloatArray  # distance to the first signal ahead, whatever its state [m] (inf: none)


@dataclass
class Snapshot:
    """SUMO's state of every vehicle on the network this step (arrays of length n)."""

    time_s: float
    ids: list[str]
    uid: IntArray
    lane: IntArray  # lane-table index (-1: not on the table)
    lanepos: FloatArray  # [m] front bumper along the lane
    speed: FloatArray  # [m/s]
    front: FloatArray  # (n, 2) [m] SUMO's position
    heading: FloatArray  # (n, 2) unit vectors from SUMO's angle
    centre: FloatArray  # (n, 2) [m]
    velocity: FloatArray  # (n, 2) [m/s]
    length: FloatArray
    width: FloatArray
    controlled: BoolArray
    designated: BoolArray
    new: IntArray  # indices of vehicles seen for the first time
    route: RouteView | None = None
    red_crossings: int = 0


def fast(sim: ModuleType, domain: str, name: str):
    """``sim.<domain>.<name>``; under libsumo the compiled function beneath its Python wrapper.

    The wrapper is one more Python call per vehicle and variable: about a third of a getter's cost,
    0.4 ms per step for the four reads of 1000 vehicles (``benchmarks/bench_cosim.py``).
    """
    raw = getattr(sim, "_libsumo", None)
    function = getattr(raw, f"{domain}_{name}", None) if raw is not None else None
    return function if function is not None else getattr(getattr(sim, domain), name)


def vehicles_by_lane(sim: ModuleType, table: LaneTable, last_count: int) -> tuple[list[str], IntArray]:
    """All vehicles and their lane indices.

    With more vehicles than lanes, one ``lane.getLastStepVehicleIDs`` call per lane gives both at
    once; with fewer, the per-vehicle way is cheaper. Vehicles not on a lane (teleporting) are in
    neither.
    """
    lane_ids = table.lane_ids
    if last_count > len(lane_ids):
        per_lane = list(map(fast(sim, "lane", "getLastStepVehicleIDs"), lane_ids))
        counts = np.fromiter(map(len, per_lane), dtype=np.intp, count=len(per_lane))
        ids = list(chain.from_iterable(per_lane))
        if len(set(ids)) == len(ids):  # a continuous lane change lists a vehicle twice
            return ids, table.lane_numbers.repeat(counts)
    ids = list(sim.vehicle.getIDList())
    return ids, table.index_of(list(map(fast(sim, "vehicle", "getLaneID"), ids)))


def read_new_vehicles(sim: ModuleType, ids: list[str], new: IntArray, reg: Any, uid: IntArray) -> list[str]:
    """Static facts of vehicles seen for the first time, into the registry; returns their vType ids."""
    V = sim.vehicle
    vtypes = []
    for k in new.tolist():
        vid, u = ids[k], uid[k]
        reg.length[u] = V.getLength(vid)
        reg.width[u] = V.getWidth(vid)
        reg.min_gap[u] = V.getMinGap(vid)
        reg.speed_factor[u] = V.getSpeedFactor(vid)
        reg.accel[u] = V.getAccel(vid)
        reg.decel[u] = V.getDecel(vid)
        reg.emergency_decel[u] = V.getEmergencyDecel(vid)
        vtypes.append(V.getTypeID(vid))
    return vtypes


def read_motion(sim: ModuleType, ids: list[str]) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """Speed [m/s], lane position [m], front position (n, 2) [m] and unit heading (n, 2)."""
    n = len(ids)
    speed = np.fromiter(map(fast(sim, "vehicle", "getSpeed"), ids), dtype=np.float64, count=n)
    lanepos = np.fromiter(map(fast(sim, "vehicle", "getLanePosition"), ids), dtype=np.float64, count=n)
    front = np.array(list(map(fast(sim, "vehicle", "getPosition"), ids)), dtype=np.float64).reshape(n, 2)
    angle = np.fromiter(map(fast(sim, "vehicle", "getAngle"), ids), dtype=np.float64, count=n)
    angle = np.radians(90.0 - angle)
    heading = np.empty((n, 2))
    np.cos(angle, out=heading[:, 0])
    np.sin(angle, out=heading[:, 1])
    return speed, lanepos, front, heading


def route_view(
    sim: ModuleType,
    snap: Snapshot,
    table: LaneTable,
    rules: RoadRules,
    reg: Any,
    horizon_m: float,
    lane_line_end: FloatArray,
) -> RouteView:
    """Ask SUMO what the routes of the controlled vehicles need (module docstring).

    ``lane_line_end`` (L,): distance from each lane's start to the end of its line [m] where that
    line feeds other lines, ``-inf`` where it does not (no route leader to ask there).
    """
    V = sim.vehicle
    n = len(snap.ids)
    ids, uid, lane, lanepos = snap.ids, snap.uid, snap.lane, snap.lanepos
    ctrl = snap.controlled.nonzero()[0]  # controlled vehicles are on known lanes
    # The fields are rows of three blocks (one allocation per dtype, not eleven).
    far = full((6, n), np.inf)
    none = full((2, n), -1, dtype=np.intp)
    no = np.zeros((2, n), dtype=bool)
    view = RouteView(
        leader=none[0],
        leader_gap=far[0],
        asked_leader=no[0],
        change_target=none[1],
        lane_end_m=far[1],
        sequence_end_m=far[2],
        changes_left=np.zeros(n, dtype=np.intp),
        stop_m=far[3],
        stop_yellow=no[1],
        yellow_left_s=far[4],
        signal_m=far[5],
    )
    if ctrl.size == 0:
        return view
    lane_c = lane[ctrl]
    to_line_end = lane_line_end[lane_c] - lanepos[ctrl]
    ask = ctrl[(to_line_end < horizon_m) & (to_line_end > -np.inf)]
    if ask.size:
        view.asked_leader[ask] = True
        position = {vid: k for k, vid in enumerate(ids)}
        found_all = map(V.getLeader, [ids[k] for k in ask], repeat(horizon_m))
        for k, found in zip(ask.tolist(), found_all, strict=True):
            if found is None or found[0] == "" or found[0] not in position:
                continue
            j = position[found[0]]
            # SUMO's gap is bumper to bumper minus the follower's minGap.
            view.leader[k] = j
            view.leader_gap[k] = found[1] + reg.min_gap[uid[k]] + snap.length[j]
    # Lane changes the route needs: cached per (vehicle, lane), asked when the vehicle enters a lane.
    uid_c = uid[ctrl]
    stale = reg.best_lane[uid_c] != lane_c
    if count_nonzero(stale):
        for k in ctrl[stale].tolist():
            offset, length, sequence = 0, np.inf, ()
            lane_id = table.lane_ids[lane[k]]
            for entry in V.getBestLanes(ids[k]):
                if entry[0] == lane_id:
                    offset, length, sequence = int(entry[3]), float(entry[1]), entry[5]
                    break
            u = uid[k]
            reg.best_lane[u], reg.best_offset[u], reg.best_length[u] = lane[k], offset, length
            # Inside a junction getBestLanes has no entry for the internal lane: the sequence goes
            # on to the lane it was heading for (a truck lost its stop row there and reached the
            # acceleration lane 4.4 m/s^2 of braking from its end).
            if sequence:
                reg.best_sequence_lane[u] = table.index_of([sequence[-1]])[0]
            elif lane_id.startswith(":") and reg.best_sequence_lane[u] >= 0:
                sequence = (table.lane_ids[reg.best_sequence_lane[u]],)
            reg.best_sequence_end[u] = _sequence_end(V, ids[k], table, sequence, lanepos[k])
            target = rules.left[lane[k]] if offset > 0 else rules.right[lane[k]] if offset < 0 else -1
            reg.best_target[u] = target
    view.sequence_end_m[ctrl] = reg.best_sequence_end[uid_c] - lanepos[ctrl]
    target = reg.best_target[uid_c]
    changing = target >= 0
    if count_nonzero(changing):
        k = ctrl[changing]
        view.change_target[k] = target[changing]
        view.lane_end_m[k] = reg.best_length[uid[k]] - lanepos[k]
        view.changes_left[k] = np.abs(reg.best_offset[uid[k]])
    # Signals ahead that are not green, on lanes that approach one.
    if rules.tls_ids:
        next_switch = sim.trafficlight.getNextSwitch
        for k in ctrl[rules.approach[lane_c]].tolist():
            view.stop_m[k], tls, view.signal_m[k] = _first_signal_stop(V, ids[k], horizon_m)
            if tls:
                view.stop_yellow[k] = True
                view.yellow_left_s[k] = next_switch(tls) - snap.time_s
    return view


def _sequence_end(V, vid: str, table: LaneTable, sequence, lanepos: float) -> float:
    """Where the lanes a vehicle can follow from its lane without a change end, as a distance from
    the start of its lane [m]; inf where they reach its route's last edge (the route ends there, the
    vehicle does not stop). ``sequence`` is ``getBestLanes``' continuation of the lane: a ramp lane
    whose acceleration lane ends is one where the route needs no change yet, but the vehicle must be
    able to stop before that end if the change never comes."""
    if not sequence:
        return np.inf
    last = sequence[-1]
    index = table.index_of([last])[0]
    if index < 0:
        return np.inf
    edge = last.rsplit("_", 1)[0]
    if edge == V.getRoute(vid)[-1]:
        return np.inf
    distance = V.getDrivingDistance(vid, edge, float(table.length[index]))
    return lanepos + float(distance) if distance >= 0 else np.inf


def _first_signal_stop(V, vid: str, horizon_m: float) -> tuple[float, str, float]:
    """Distance [m] to the first signal ahead within the horizon that is not green, the signal's id
    where it is yellow ("" where it is red, or there is none: inf), and the distance to the first
    signal whatever its state [m]."""
    first = np.inf
    for tls, _link, dist, state in V.getNextTLS(vid):
        if dist > horizon_m:
            break
        first = min(first, float(dist))
        if state in RED_STATES:
            return float(dist), "", first
        if state in YELLOW_STATES:
            return float(dist), tls, first
        if state == PERMISSIVE_GREEN:
            # A permissive turn yields to oncoming traffic inside the junction, at the end of its
            # first internal lane: with a foe approaching, that is a stop point.
            for link in V.getNextLinks(vid):
                if link[5] == PERMISSIVE_GREEN and not link[1]:
                    if link[3]:
                        return float(dist) + float(link[7]), "", first
                    break
    return np.inf, "", first


def red_light_crossings(
    sim: ModuleType,
    rules: RoadRules,
    prev_lane: IntArray,
    lane: IntArray,
    designated: BoolArray,
    states: dict[str, str],
) -> int:
    """Designated vehicles that left a signalised lane in the last step through a link that is red.

    ``states`` are the signals' states read after the step: SUMO switches signals before it moves
    the vehicles, so a vehicle that waited at red and moved off on the first green step is not a
    crossing, and one that crossed on the first red step is.
    """
    if not rules.tls_ids or not states:
        return 0
    moved = designated & (prev_lane >= 0) & (lane != prev_lane)
    moved &= rules.has_tls_lane[np.maximum(prev_lane, 0)]
    moved &= (rules.lane_key[np.maximum(prev_lane, 0)] >> 8) != (rules.lane_key[np.maximum(lane, 0)] >> 8)
    moved = moved.nonzero()[0]  # left a signalised lane for another edge (not a lane change)
    count = 0
    for k in moved.tolist():
        links = (rules.tls_from == prev_lane[k]).nonzero()[0]
        used = links[(rules.tls_via[links] == lane[k]) | (rules.tls_to[links] == lane[k])]
        if used.size == 0:
            if links.size != 1:  # changed lane before the line, or skipped ahead: not a crossing
                continue
            used = links
        link = int(used[0])
        state = states.get(rules.tls_ids[rules.tls_index[link]], "")
        if rules.tls_link[link] < len(state) and state[rules.tls_link[link]] in RED_STATES:
            count += 1
    del sim
    return count


def signal_states(sim: ModuleType, rules: RoadRules) -> dict[str, str]:
    """The state string of every signal of the network now."""
    get = sim.trafficlight.getRedYellowGreenState
    return {tls: get(tls) for tls in rules.tls_ids}


def set_accelerations(
    sim: ModuleType, ids: list[str], vehicles: IntArray, accel: FloatArray, dt: float
) -> None:
    """Command each vehicle's acceleration for the next step (realised exactly under speed mode 32)."""
    set_accel = fast(sim, "vehicle", "setAcceleration")
    names = [ids[k] for k in vehicles.tolist()]
    for _ in map(set_accel, names, accel.tolist(), repeat(dt, len(names))):
        pass
