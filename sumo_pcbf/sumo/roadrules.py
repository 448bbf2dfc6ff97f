"""What a network's junctions ask of a vehicle, as arrays over its lanes (built once per network).

- ``lane_key`` (L,): ``edge index << 8 | lane index`` of every lane of the lane table (-1 for none):
  two lanes of one edge differ only in the low byte, which is how a lane change is told apart from
  driving on to the next edge.
- ``left`` / ``right`` (L,): the neighbouring lane of the same edge (-1 if none).
- ``approach`` (L,): a traffic-light link lies at most ``horizon_m`` ahead (some point of the lane is
  that close to it along the lane graph). Only vehicles on such lanes ask SUMO for the signals
  ahead, so a network without signals pays nothing.
- ``yield_zone`` (L,): the lane is inside, or at most ``horizon_m`` before, a junction where some
  link has to yield without a signal (SUMO link states ``m`` minor, ``s`` stop, ``=`` all-way stop,
  ``w`` right before left, ``o`` blinking): every approach of that junction, the major ones too,
  because crossing traffic is resolved by right of way there, not by the merge barrier. Major
  links (``M``) and zipper links (``Z``, which the P-CBF negotiates) make no yield zone.
- the traffic-light links: from lane, via lane, to lane, signal and link index, for the red-light
  audit (which link did a vehicle that left a lane just use).
- ``overlapping`` (sorted keys ``a * L + b``, both orders): pairs of lanes on different lines whose
  centre lines come closer than :data:`OVERLAP_M` somewhere while running the same way (within 60
  degrees). Their vehicles can touch without ever sharing a lane: a ramp drawn alongside a
  motorway, or the two branches of a diverge; the controller pairs them (``cosim``).
"""

from __future__ import annotations

import heapq
import os
from dataclasses import dataclass, field
from itertools import pairwise

import numpy as np
from numpy.typing import NDArray

from ..pairs import LaneTable

IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

__all__ = ["CONDITIONAL_STATES", "RoadRules"]

OVERLAP_M = 2.5  # [m] lane centre lines closer than this let two cars' bodies overlap
SHAPE_STEP_M = 1.0  # [m] lane shapes are sampled this densely to find overlaps

CONDITIONAL_STATES = frozenset("msw=o")
"""SUMO link states of links without a signal that may be closed for an approaching vehicle."""


@dataclass(frozen=True, eq=False)
class RoadRules:
    """Per-lane junction facts of one network (module docstring), in the lane table's order."""

    lane_key: NDArray[np.int64]
    left: IntArray
    right: IntArray
    approach: BoolArray
    yield_zone: BoolArray
    tls_ids: tuple[str, ...]
    tls_from: IntArray  # (K,) lane the traffic-light link leaves
    tls_via: IntArray  # (K,) its internal lane (or the lane it enters when it has none)
    tls_to: IntArray  # (K,) the lane it enters
    tls_index: IntArray  # (K,) index of the signal in tls_ids
    tls_link: IntArray  # (K,) link index in the signal's state string
    overlapping: NDArray[np.int64] = field(default_factory=lambda: np.zeros(0, np.int64))

    @property
    def has_overlap(self) -> BoolArray:
        """(L,) lanes that overlap some lane of another line."""
        out = np.zeros(self.lane_key.size, dtype=bool)
        out[(self.overlapping // max(self.lane_key.size, 1)).astype(np.intp)] = True
        return out

    @property
    def has_tls_lane(self) -> BoolArray:
        out = np.zeros(self.lane_key.size, dtype=bool)
        out[self.tls_from] = True
        return out

    @classmethod
    def from_net(cls, net_file: str | os.PathLike[str], table: LaneTable, horizon_m: float) -> RoadRules:
        """Read the junction facts of ``net_file`` for the lanes of ``table``."""
        import sumolib

        net = sumolib.net.readNet(os.fspath(net_file), withInternal=True)
        n = table.n_lanes
        index = table.lane_index
        edge_index: dict[str, int] = {}
        lane_key = np.full(n, -1, dtype=np.int64)
        left = np.full(n, -1, dtype=np.intp)
        right = np.full(n, -1, dtype=np.intp)
        for k, lane_id in enumerate(table.lane_ids):
            edge_id, _, lane_no = lane_id.rpartition("_")
            if not edge_id or not lane_no.isdigit():
                continue
            e = edge_index.setdefault(edge_id, len(edge_index))
            lane_key[k] = e << 8 | int(lane_no)
            left[k] = index(f"{edge_id}_{int(lane_no) + 1}")
            right[k] = index(f"{edge_id}_{int(lane_no) - 1}") if int(lane_no) > 0 else -1

        successors: list[list[int]] = [[] for _ in range(n)]
        predecessors: list[list[int]] = [[] for _ in range(n)]
        signalled = np.zeros(n, dtype=bool)
        yielding_nodes: set[str] = set()
        tls_ids: list[str] = []
        rows: list[tuple[int, int, int, int, int]] = []
        for edge in net.getEdges(withInternal=True):
            for lane in edge.getLanes():
                src = index(lane.getID())
                if src < 0:
                    continue
                for con in lane.getOutgoing():
                    via_id = con.getViaLaneID() or con.getToLane().getID()
                    via, to = index(via_id), index(con.getToLane().getID())
                    if via >= 0:
                        successors[src].append(via)
                        predecessors[via].append(src)
                    tls = con.getTLSID()
                    if tls:
                        if tls not in tls_ids:
                            tls_ids.append(tls)
                        rows.append((src, via, to, tls_ids.index(tls), int(con.getTLLinkIndex())))
                        signalled[src] = True
                    elif con.getState() in CONDITIONAL_STATES:
                        yielding_nodes.add(con.getFrom().getToNode().getID())
        approach = _within_upstream(signalled, predecessors, table.length, horizon_m)
        # Lanes entering or inside a yielding junction, and everything within the horizon before.
        at_junction = np.zeros(n, dtype=bool)
        for node_id in yielding_nodes:
            node = net.getNode(node_id)
            for edge in node.getIncoming():
                for lane in edge.getLanes():
                    if index(lane.getID()) >= 0:
                        at_junction[index(lane.getID())] = True
        for k, lane_id in enumerate(table.lane_ids):  # internal lanes are named ':<node>_<i>_<j>'
            if lane_id.startswith(":") and lane_id[1:].rsplit("_", 2)[0] in yielding_nodes:
                at_junction[k] = True
        yield_zone = _within_upstream(at_junction, predecessors, table.length, horizon_m)
        tls = np.array(rows, dtype=np.intp).reshape(-1, 5)
        shapes = [net.getLane(lane_id).getShape() for lane_id in table.lane_ids]
        return cls(
            overlapping=_overlapping_lanes(shapes, table.line),
            lane_key=lane_key,
            left=left,
            right=right,
            approach=approach,
            yield_zone=yield_zone,
            tls_ids=tuple(tls_ids),
            tls_from=tls[:, 0].copy(),
            tls_via=tls[:, 1].copy(),
            tls_to=tls[:, 2].copy(),
            tls_index=tls[:, 3].copy(),
            tls_link=tls[:, 4].copy(),
        )


def _within_upstream(
    target: BoolArray, predecessors: list[list[int]], length: NDArray[np.float64], horizon_m: float
) -> BoolArray:
    """Lanes with some point at most ``horizon_m`` before the end of a ``target`` lane (Dijkstra upstream).

    ``dist[k]`` is the distance from the start of lane ``k`` to the nearest target lane's end; a
    vehicle on ``k`` is at least ``dist[k] - length[k]`` away.
    """
    dist = np.full(target.size, np.inf)
    heap = [(float(length[k]), int(k)) for k in np.flatnonzero(target)]
    for d, k in heap:
        dist[k] = d
    heapq.heapify(heap)
    while heap:
        d, k = heapq.heappop(heap)
        if d > dist[k] or d - length[k] > horizon_m:
            continue
        for p in predecessors[k]:
            nd = d + float(length[p])
            if nd < dist[p]:
                dist[p] = nd
                heapq.heappush(heap, (nd, p))
    return dist - length <= horizon_m


def _overlapping_lanes(shapes: list, line: IntArray) -> NDArray[np.int64]:
    """Sorted keys ``a * L + b`` of lane pairs on different lines whose centre lines come within
    :data:`OVERLAP_M` of each other running the same way (sampled every :data:`SHAPE_STEP_M`)."""
    from ..audit import SAME_WAY_COS, near_pairs

    points, directions, owner = [], [], []
    for k, shape in enumerate(shapes):
        pts = np.asarray(shape, dtype=np.float64)[:, :2]
        for a, b in pairwise(pts):
            seg = b - a
            length = float(np.hypot(*seg))
            if length < 1e-9:
                continue
            steps = np.arange(0.0, length, SHAPE_STEP_M) / length
            points.append(a + steps[:, None] * seg)
            directions.append(np.repeat((seg / length)[None, :], steps.size, axis=0))
            owner.append(np.full(steps.size, k, dtype=np.int64))
    if not points:
        return np.zeros(0, np.int64)
    pts, dirs, lane = np.concatenate(points), np.concatenate(directions), np.concatenate(owner)
    i, j = near_pairs(pts, OVERLAP_M)
    keep = (line[lane[i]] != line[lane[j]]) & (np.einsum("pk,pk->p", dirs[i], dirs[j]) > SAME_WAY_COS)
    keep &= np.hypot(*(pts[i] - pts[j]).T) < OVERLAP_M
    a, b = lane[i[keep]], lane[j[keep]]
    n = np.int64(len(shapes))
    return np.unique(np.concatenate([a * n + b, b * n + a]))
