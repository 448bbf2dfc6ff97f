"""The lane graph of a SUMO network as a :class:`~sumo_pcbf.pairs.LaneTable` (lines, feeds, merges).

Successors
----------
Every lane of ``readNet(path, withInternal=True)`` is a node, junction-internal lanes (ids starting
with ``:``) included: vehicles stand on them while they cross a junction, and SUMO's
``vehicle.getLanePosition`` on an internal lane runs from 0 to that internal lane's length, exactly
like on a normal lane. A connection ``from -> (via) -> to`` gives the arcs ``from -> via -> to``
(``from -> to`` if it has no via lane); the connections that leave internal lanes chain internal
junctions the same way.

Lines
-----
Lane ``l`` *continues* its predecessor ``p`` when ``l`` has exactly one predecessor and ``p`` has exactly
one successor. A line is a maximal chain of continuing lanes; along it

    s0[first lane] = 0,      s0[next] = s0[previous] + length[previous],      Lambda = sum of lengths  [m]

so ``s = s0[lane] + lanepos`` grows continuously, junctions included. A lane that does not continue
starts a new line, and each of its predecessors ``p`` gives a feed row ``(line[p], line[l], Lambda[line[p]])``
(``p`` is always the last lane of its line: either it has several successors or ``l`` has several
predecessors). Lines feeding the same line pairwise form merges. A pure cycle (a ring road without
any start) is cut at its lane with the smallest id; neither there nor where a ring line runs back into
its own start is there a feed, so pairs are not found across that seam.

Lane changes
------------
A lane without successors whose edge continues (another lane of the same edge has successors), e.g.
an acceleration lane, must be left: ``change_target`` is the lane to its left (index + 1 on the edge).

Lines are numbered in topological order of the feeds (upstream first), ties by the id of their first
lane, so the table is reproducible for a given network file.
"""

from __future__ import annotations

import heapq
import os
from collections import defaultdict
from collections.abc import Callable
from itertools import combinations

import numpy as np

from sumo_pcbf.pairs import LaneTable

__all__ = ["build_lane_table", "describe"]


def _import_sumolib():  # -> module
    try:
        import sumolib
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "sumo_pcbf.sumo.lanegraph needs sumolib: pip install sumolib==1.28.0 (or the package itself)"
        ) from exc
    return sumolib


def build_lane_table(net_file: str | os.PathLike[str]) -> LaneTable:
    """Read a SUMO ``.net.xml`` and return its lanes as lines, feeds, merges and lane-change targets."""
    sumolib = _import_sumolib()
    net = sumolib.net.readNet(os.fspath(net_file), withInternal=True)

    lanes = [lane for edge in net.getEdges(withInternal=True) for lane in edge.getLanes()]
    lane_ids = [lane.getID() for lane in lanes]
    lengths = {lane.getID(): float(lane.getLength()) for lane in lanes}
    successors: dict[str, list[str]] = {lane_id: [] for lane_id in lane_ids}
    predecessors: dict[str, list[str]] = {lane_id: [] for lane_id in lane_ids}
    for lane in lanes:
        for connection in lane.getOutgoing():
            nxt = connection.getViaLaneID() or connection.getToLane().getID()
            if nxt in successors and nxt not in successors[lane.getID()]:
                successors[lane.getID()].append(nxt)
                predecessors[nxt].append(lane.getID())

    def continues(lane_id: str) -> bool:
        preds = predecessors[lane_id]
        return len(preds) == 1 and len(successors[preds[0]]) == 1

    chains = _chains(sorted(lane_ids), successors, continues)
    chain_of_head = {chain[0]: chain for chain in chains}
    upstream_heads: dict[str, set[str]] = {}  # head lane -> heads of the lines feeding its line
    head_of_lane = {lane_id: chain[0] for chain in chains for lane_id in chain}
    for chain in chains:
        head = chain[0]
        # A head that continues its predecessor is where a ring was cut; a ring line that feeds its
        # own start (a ring with an on-ramp) gets no feed either: a line cannot feed itself.
        ups = set() if continues(head) else {head_of_lane[p] for p in predecessors[head]}
        upstream_heads[head] = ups - {head}
    ordered_heads = _topological(upstream_heads)

    line_of_head = {head: k for k, head in enumerate(ordered_heads)}
    index = {lane_id: k for k, lane_id in enumerate(lane_ids)}
    line = np.empty(len(lane_ids), dtype=np.intp)
    s0 = np.empty(len(lane_ids))
    line_length = np.empty(len(ordered_heads))
    for head in ordered_heads:
        k, position = line_of_head[head], 0.0
        for lane_id in chain_of_head[head]:
            line[index[lane_id]], s0[index[lane_id]] = k, position
            position += lengths[lane_id]
        line_length[k] = position

    feeds = []
    fed_by: dict[int, list[int]] = defaultdict(list)
    for head in ordered_heads:
        down = line_of_head[head]
        for up in sorted(line_of_head[h] for h in upstream_heads[head]):
            feeds.append((up, down, line_length[up]))
            fed_by[down].append(up)
    merges = [pair for down in sorted(fed_by) for pair in combinations(sorted(fed_by[down]), 2)]

    change_target = np.full(len(lane_ids), -1, dtype=np.intp)
    for lane in lanes:
        edge = lane.getEdge()
        if successors[lane.getID()] or edge.getFunction() == "internal":
            continue
        if any(successors[other.getID()] for other in edge.getLanes()):
            left = f"{edge.getID()}_{lane.getIndex() + 1}"
            if left in index:
                change_target[index[lane.getID()]] = index[left]

    return LaneTable(
        lane_ids=tuple(lane_ids),
        line=line,
        s0=s0,
        length=np.array([lengths[lane_id] for lane_id in lane_ids]),
        line_length=line_length,
        feeds=np.array(feeds, dtype=np.float64).reshape(-1, 3),
        merges=np.array(merges, dtype=np.intp).reshape(-1, 2),
        change_target=change_target,
    )


def _chains(
    lane_ids: list[str], successors: dict[str, list[str]], continues: Callable[[str], bool]
) -> list[list[str]]:
    """Maximal chains of continuing lanes; ``lane_ids`` sorted, so cycles are cut deterministically."""
    chains, assigned = [], set()

    def walk(head: str) -> None:
        chain = [head]
        assigned.add(head)
        while len(successors[chain[-1]]) == 1:
            nxt = successors[chain[-1]][0]
            if nxt in assigned or not continues(nxt):
                break
            chain.append(nxt)
            assigned.add(nxt)
        chains.append(chain)

    for lane_id in lane_ids:
        if not continues(lane_id):
            walk(lane_id)
    for lane_id in lane_ids:  # whatever is left lies on cycles of continuing lanes
        if lane_id not in assigned:
            walk(lane_id)
    return chains


def _topological(upstream: dict[str, set[str]]) -> list[str]:
    """Heads ordered upstream first (Kahn's algorithm, ties by id); lines on feed cycles come last."""
    downstream: dict[str, list[str]] = defaultdict(list)
    waiting = {head: len(ups - {head}) for head, ups in upstream.items()}
    for head, ups in upstream.items():
        for up in ups - {head}:
            downstream[up].append(head)
    ready = [head for head, count in waiting.items() if count == 0]
    heapq.heapify(ready)
    ordered = []
    while ready:
        head = heapq.heappop(ready)
        ordered.append(head)
        for down in downstream[head]:
            waiting[down] -= 1
            if waiting[down] == 0:
                heapq.heappush(ready, down)
    done = set(ordered)
    ordered.extend(sorted(head for head in upstream if head not in done))
    return ordered


def describe(table: LaneTable) -> str:
    """A few lines of text: every line with its lanes and their s0 [m], then feeds, merges, lane changes."""
    out = []
    for k in range(table.n_lines):
        members = table.lanes_of_line(k)
        lanes = ", ".join(f"{lane_id} @{table.s0[table.lane_index(lane_id)]:.2f}" for lane_id in members)
        out.append(f"line {k} ({table.line_length[k]:.2f} m): {lanes}")
    for up, down, offset in table.feeds:
        out.append(f"feed: line {int(up)} -> line {int(down)} (s_up = s_down + {offset:.2f} m)")
    for a, b in table.merges:
        out.append(f"merge: lines {int(a)} and {int(b)}")
    for lane_index in np.flatnonzero(table.change_target >= 0):
        target = table.lane_ids[table.change_target[lane_index]]
        out.append(f"lane change: {table.lane_ids[lane_index]} -> {target}")
    return "\n".join(out)
