"""Conflict pairs: which vehicles constrain which, every step, vectorised over all vehicles.

Coordinates
-----------
Every lane ``l`` of the network (junction-internal lanes included) lies on exactly one *line*
``lambda(l)``: a chain of lanes driven straight one after another. A vehicle on lane ``l`` at lane
position ``p`` [m] (SUMO's ``vehicle.getLanePosition``, front bumper) has the line coordinate

    s = s0[l] + p                                                                  [m]

and each line ``lambda`` has length ``Lambda_lambda`` [m]. A *feed* row ``(u, d, o)`` says that line ``d``
starts where line ``u`` ends, so one physical point has ``s_u = s_d + o`` with ``o = Lambda_u``. Two lines
feeding the same line form a *merge*; a vehicle on such a line is at distance to the merge point

    delta = Lambda_lambda - s                                                      [m].

Pairs (``gap = other - ego`` along the shared coordinate [m], ``> 0``: the other is ahead)
-------------------------------------------------------------------------------------------
Vehicles are totally ordered on a line by ``(s, vehicle index)``: equal positions are broken by the
index, so every result is deterministic. With ``h`` = ``horizon_m``, only pairs with ``|gap| <= h``:

- ``LEADER`` of ego ``i`` on line ``lambda``: the next vehicle ``j`` on ``lambda``, ``gap = s_j - s_i``.
  If ``i`` is the last vehicle on ``lambda`` and ``lambda`` feeds exactly one line ``d``: the first vehicle
  on ``d``, ``gap = s_j + Lambda_lambda - s_i``.
- ``FOLLOWER`` of ``i``: the previous vehicle on ``lambda``, ``gap = s_j - s_i <= 0``. If ``i`` is the first
  vehicle on ``lambda``: for *each* feed ``(u, lambda, o)`` the last vehicle on ``u``, ``gap = s_j - o - s_i``
  (behind a merge the first vehicle has one follower per feeding line). LEADER and FOLLOWER are
  mutually consistent: ``j`` is ``i``'s LEADER iff ``i`` is ``j``'s FOLLOWER (with the opposite gap).
- ``MERGE`` for lines ``a`` and ``b`` that feed the same line: ego ``i`` on ``a`` with ``delta_i <= h`` and,
  among the vehicles ``j`` on ``b`` with ``delta_j <= h``, the nearest one ahead and the nearest one behind
  in the order of ``(-delta, index)``; ``gap = delta_i - delta_j``. Symmetric between the two lines.
- ``LANE_CHANGE`` for ego ``i`` that must change to lane ``t`` (the per-vehicle ``change_target`` of
  :func:`conflict_pairs`, e.g. the lane change its route needs; by default the table's
  ``change_target[l]`` of its lane ``l``): the ego is projected onto the target lane's line at
  ``s~ = s0[t] + p_i`` (same lane position) and gets the nearest vehicle ahead and behind on that
  line, ``gap = s_j - s~``; for a vehicle on ``t`` itself this is the difference of lane positions.
  Only the vehicle that must change lane gets these pairs.

Algorithm
---------
The order key ``K = B[lambda] + s`` with ``B[lambda] = KEY_MARGIN_M / 2 + sum_{mu < lambda} (Lambda_mu +
KEY_MARGIN_M)`` [m] puts all lines one after another, ``KEY_MARGIN_M`` apart, on one positive real axis,
so a single sort orders every line at once, O(n log n). The sort is an integer sort of

    c = (bits(K) with its lowest b mantissa bits cleared) | rank,      b = ceil(log2 k),

where ``bits`` is the IEEE-754 pattern read as int64 (for positive floats it orders like the float)
and ``rank`` is the vehicle's position among the k vehicles on the table (ascending vehicle index):
one sort yields the order and breaks ties by vehicle index. Every key is thereby truncated by up to
``2^b`` ulp (1e-8 m for 1000 vehicles on ~100 km of lines); positions closer than that count as equal.
All gaps are differences of truncated keys, so each gap's sign agrees with the order.

- LEADER/FOLLOWER on a line are neighbours in the sorted order with the same line: O(n).
- Across a feed ``(u, d, o)``: the last vehicle on ``u`` and the first on ``d``, found by one
  ``searchsorted`` of all line ids in the sorted line ids: O(n_lines log n + F).
- MERGE and LANE_CHANGE are *queries* ``(K~, rank of the ego)`` for the projected ego position on
  another line, located by ``searchsorted`` among the sorted ``c``; the vehicles at the insertion
  point and just before it are the nearest ahead and behind if they are on the queried line:
  O(q log n). The sorted arrays carry a sentinel at each end, so these lookups need no bounds checks.
- The result is gathered in an ``(n, n_slots)`` matrix, one column per possible pair of each ego
  (LEADER | FOLLOWER per feeding line | MERGE ahead/behind per partner line | LANE_CHANGE ahead/behind),
  filled so that each row is already ordered by (kind, other); reading it row-major gives the output
  order without sorting the pairs. (Only where a line converges with several partner lines are the
  pairs sorted at the end.)

Limitations: a leader is searched one feed level ahead (and a follower one level behind), and at a
diverge (a line feeding several lines) the downstream line is ambiguous, so the leader search stops
at the line's end, while the first vehicle on each branch still gets the last vehicle before the
diverge as its FOLLOWER (the one place where LEADER/FOLLOWER are not mutual). The controller covers
both with SUMO's route-following leader where a line ends within the horizon and feeds other lines
(:func:`sumo_pcbf.cosim.with_route_leaders`). The lanepos of a vehicle is expected within
``[0, length]`` of its lane (SUMO guarantees it); the key tolerates excursions of up to
``KEY_MARGIN_M / 2`` beyond a line's ends (a key below 0 is refused).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import IntEnum
from itertools import repeat

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["KEY_MARGIN_M", "ConflictPairs", "LaneTable", "PairKind", "conflict_pairs"]

KEY_MARGIN_M = 1000.0  # [m] empty stretch between consecutive lines on the sort key's axis

IntArray = NDArray[np.intp]
FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


class PairKind(IntEnum):
    """Why ``other`` constrains ``ego`` (the module docstring has the exact definitions)."""

    LEADER = 0  # nearest vehicle ahead on the same line or, past the line's end, on the line it feeds
    FOLLOWER = 1  # nearest vehicle behind (same line, or each line feeding this one near its start)
    MERGE = 2  # on a line converging with ours: nearest ahead and behind in distance-to-merge
    LANE_CHANGE = 3  # on a lane that must be left: nearest ahead and behind on the target lane


# The kinds as plain ints for the hot path: an IntEnum member lookup costs about 1.5 us in
# Python 3.11 (``EnumType.__getattr__``), dozens of times per step.
KIND_LEADER, KIND_FOLLOWER, KIND_MERGE, KIND_LANE_CHANGE = (int(k) for k in PairKind)


_N_KINDS = len(PairKind)
_LEADER_SLOT, _FOLLOWER_SLOT = 0, 1  # the first two columns of the pair matrix


def _frozen(array: ArrayLike, dtype: type, name: str, ndim: int) -> NDArray:
    """A read-only copy of ``array`` with the given dtype and number of dimensions."""
    try:
        out = np.array(array, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"LaneTable.{name} must be numeric, got {array!r}") from exc
    if ndim == 2 and out.size == 0:
        out = out.reshape(0, 3 if name == "feeds" else 2)
    if out.ndim != ndim:
        raise ValueError(f"LaneTable.{name} must be {ndim}-D, got shape {out.shape}")
    out.setflags(write=False)
    return out


def _rank_within_groups(group: IntArray) -> IntArray:
    """For each entry, how many earlier entries have the same group value (0, 1, ...)."""
    rank = np.zeros(group.size, dtype=np.intp)
    for value in np.unique(group):  # a loop over lines, never over vehicles
        members = np.flatnonzero(group == value)
        rank[members] = np.arange(members.size)
    return rank


@dataclass(frozen=True, eq=False)
class LaneTable:
    """Per-network lane geometry as arrays: built once (``sumo_pcbf.sumo.lanegraph``, or by hand).

    Shapes: ``L`` lanes, ``n_lines`` lines, ``F`` feeds, ``G`` merges. All lengths in m. The arrays are
    stored as read-only copies; everything :func:`conflict_pairs` needs per network is derived here once.
    """

    lane_ids: tuple[str, ...]  # index -> SUMO lane id (internal lanes included, ids starting with ':')
    line: IntArray  # (L,) line of each lane: lanes chained straight one after another share a line
    s0: FloatArray  # (L,) coordinate of the lane's start along its line [m]; s = s0[lane] + lanepos
    length: FloatArray  # (L,) lane length [m]
    line_length: FloatArray  # (n_lines,) total length of each line [m]
    feeds: FloatArray  # (F, 3) rows (upstream_line, downstream_line, offset_m): s_up = s_down + offset_m
    merges: IntArray  # (G, 2) pairs of upstream lines that both feed the same downstream line
    change_target: IntArray  # (L,) lane a vehicle on this lane must change to, -1 if it need not leave

    # Derived once in __post_init__ (not constructor arguments). K = sort key [m], see module docstring.
    _index: dict[str, int] = field(init=False, repr=False)
    lane_numbers: IntArray = field(init=False, repr=False)  # (L,) 0, 1, ..., L - 1
    _lane_key0: FloatArray = field(init=False, repr=False)  # (L,) K at lanepos 0: B[line] + s0
    _line_key0: FloatArray = field(init=False, repr=False)  # (n_lines,) B[line]
    _line_ids_and_end: IntArray = field(init=False, repr=False)  # (n_lines + 1,) 0, 1, ..., n_lines
    _feed_up: IntArray = field(init=False, repr=False)  # (F,)
    _feed_down: IntArray = field(init=False, repr=False)  # (F,)
    _feed_shift: FloatArray = field(init=False, repr=False)  # (F,) gap = K_down - K_up + shift
    _feed_leads: BoolArray = field(init=False, repr=False)  # (F,) the upstream line feeds only this line
    # Merges by partner rank r (a line converging with several lines has partners r = 0, 1, ...):
    _merge_partner: IntArray = field(init=False, repr=False)  # (R, n_lines) r-th partner line, -1 none
    _merge_end: FloatArray = field(init=False, repr=False)  # (R, n_lines) K at the merge point, +inf none
    _merge_shift: FloatArray = field(init=False, repr=False)  # (R, n_lines) K_end(partner) - K_end(line)
    # Pair matrix: column j holds pairs of kind _slot_kind[j] (module docstring, "Algorithm").
    _slot_kind: NDArray[np.int8] = field(init=False, repr=False)  # (n_slots,)
    _merge_slot: IntArray = field(init=False, repr=False)  # (R,) first MERGE column of partner rank r
    _change_slot: int = field(init=False, repr=False)  # first of the two LANE_CHANGE columns
    _rows_ordered: bool = field(init=False, repr=False)  # False: sort the pairs at the end

    def __post_init__(self) -> None:
        set_ = object.__setattr__  # frozen dataclass: normalised copies replace the given arrays
        lane_ids = tuple(str(lane_id) for lane_id in self.lane_ids)
        set_(self, "lane_ids", lane_ids)
        for name, dtype, ndim in (
            ("line", np.intp, 1),
            ("s0", np.float64, 1),
            ("length", np.float64, 1),
            ("line_length", np.float64, 1),
            ("feeds", np.float64, 2),
            ("merges", np.intp, 2),
            ("change_target", np.intp, 1),
        ):
            set_(self, name, _frozen(getattr(self, name), dtype, name, ndim))
        n_lanes, n_lines = len(lane_ids), self.line_length.size
        self._validate(n_lanes, n_lines)

        set_(self, "_index", {lane_id: k for k, lane_id in enumerate(lane_ids)})
        set_(self, "lane_numbers", np.arange(n_lanes, dtype=np.intp))
        # B[line]: lines one after another, KEY_MARGIN_M apart, the first at KEY_MARGIN_M / 2 (K > 0).
        line_key0 = np.full(n_lines, KEY_MARGIN_M / 2)
        line_key0[1:] += np.cumsum(self.line_length[:-1] + KEY_MARGIN_M)
        line_end = line_key0 + self.line_length
        set_(self, "_line_key0", line_key0)
        set_(self, "_line_ids_and_end", np.arange(n_lines + 1))
        set_(self, "_lane_key0", line_key0[self.line] + self.s0)

        up = self.feeds[:, 0].astype(np.intp)
        down = self.feeds[:, 1].astype(np.intp)
        set_(self, "_feed_up", up)
        set_(self, "_feed_down", down)
        # gap = (K_d - B_d) + offset - (K_u - B_u) = K_d - K_u + (offset + B_u - B_d)
        set_(self, "_feed_shift", self.feeds[:, 2] + line_key0[up] - line_key0[down])
        set_(self, "_feed_leads", np.bincount(up, minlength=n_lines)[up] == 1)

        pairs = np.unique(np.sort(self.merges, axis=1), axis=0).reshape(-1, 2)
        src = np.concatenate([pairs[:, 0], pairs[:, 1]])
        dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
        merge_rank = _rank_within_groups(src)
        merge_width = int(merge_rank.max()) + 1 if merge_rank.size else 0
        partner = np.full((merge_width, n_lines), -1, dtype=np.intp)
        partner[merge_rank, src] = dst
        has_partner = partner >= 0
        merge_end = np.where(has_partner, line_end, np.inf)
        set_(self, "_merge_partner", partner)
        set_(self, "_merge_end", merge_end)
        set_(self, "_merge_shift", np.where(has_partner, line_end[np.maximum(partner, 0)] - line_end, 0.0))

        # Columns: LEADER | FOLLOWER x (most feeds into one line, >= 1) | MERGE x 2 per partner line
        # (ordered pair) | LANE_CHANGE x 2 (ordered pair) if any lane must be left.
        feeds_into = np.bincount(down, minlength=n_lines)
        follower_width = max(1, int(feeds_into.max()) if feeds_into.size else 1)
        change_width = 2  # lane changes a route needs are known only per vehicle (conflict_pairs)
        set_(self, "_merge_slot", 1 + follower_width + 2 * np.arange(merge_width))
        set_(self, "_change_slot", 1 + follower_width + 2 * merge_width)
        slot_kind = [PairKind.LEADER] + [PairKind.FOLLOWER] * follower_width
        slot_kind += [PairKind.MERGE] * (2 * merge_width) + [PairKind.LANE_CHANGE] * change_width
        set_(self, "_slot_kind", np.array(slot_kind, dtype=np.int8))
        # Each column pair and the FOLLOWER columns are filled in order; pairs from several merge
        # partners of one line are not, so they need the final sort.
        set_(self, "_rows_ordered", merge_width <= 1)

    def _validate(self, n_lanes: int, n_lines: int) -> None:
        for name in ("line", "s0", "length", "change_target"):
            if getattr(self, name).shape != (n_lanes,):
                raise ValueError(
                    f"LaneTable.{name} must have one entry per lane ({n_lanes}), "
                    f"got shape {getattr(self, name).shape}"
                )
        if len(set(self.lane_ids)) != n_lanes:
            raise ValueError("LaneTable.lane_ids must be unique")
        if n_lanes and (self.line.min() < 0 or self.line.max() >= n_lines):
            raise ValueError(f"LaneTable.line entries must be in [0, {n_lines}) (one per line_length)")
        if not (np.all(np.isfinite(self.s0)) and np.all(self.length >= 0) and np.all(self.line_length >= 0)):
            raise ValueError("LaneTable.s0 must be finite, length and line_length non-negative")
        if self.feeds.shape[1] != 3:
            raise ValueError(f"LaneTable.feeds must have shape (F, 3), got {self.feeds.shape}")
        if self.merges.shape[1] != 2:
            raise ValueError(f"LaneTable.merges must have shape (G, 2), got {self.merges.shape}")
        feed_lines = self.feeds[:, :2]
        if np.any((feed_lines < 0) | (feed_lines >= n_lines) | (feed_lines != np.round(feed_lines))):
            raise ValueError(f"LaneTable.feeds lines must be integers in [0, {n_lines})")
        if np.any(self.feeds[:, 0] == self.feeds[:, 1]):
            raise ValueError("LaneTable.feeds: a line cannot feed itself")
        if len({(up, down) for up, down in feed_lines.tolist()}) != len(feed_lines):
            raise ValueError("LaneTable.feeds: each (upstream_line, downstream_line) may appear once")
        if not np.all(np.isfinite(self.feeds[:, 2])):
            raise ValueError("LaneTable.feeds offsets must be finite")
        merges = self.merges
        if np.any((merges < 0) | (merges >= n_lines)) or np.any(merges[:, 0] == merges[:, 1]):
            raise ValueError(f"LaneTable.merges must hold two different lines in [0, {n_lines})")
        targets = self.change_target
        if np.any((targets < -1) | (targets >= n_lanes)):
            raise ValueError(f"LaneTable.change_target entries must be -1 or a lane in [0, {n_lanes})")
        has_target = targets >= 0
        if np.any(self.line[targets[has_target]] == self.line[has_target]):
            raise ValueError("LaneTable.change_target must point to a lane on another line")

    @property
    def n_lanes(self) -> int:
        return len(self.lane_ids)

    @property
    def n_lines(self) -> int:
        return int(self.line_length.size)

    def lane_index(self, lane_id: str) -> int:
        """Index of ``lane_id`` in the table, -1 if unknown."""
        return self._index.get(lane_id, -1)

    def index_of(self, lane_ids: Sequence[str]) -> IntArray:
        """Indices of many lane ids at once (-1 for unknown ones), through the dict built once."""
        # map() over the dict's bound get runs in C: ~30 % faster than a generator expression.
        return np.fromiter(map(self._index.get, lane_ids, repeat(-1)), dtype=np.intp, count=len(lane_ids))

    def lanes_of_line(self, line: int) -> list[str]:
        """Lane ids of one line, from its start to its end."""
        members = np.flatnonzero(self.line == line)
        return [self.lane_ids[k] for k in members[np.argsort(self.s0[members], kind="stable")]]


@dataclass(frozen=True, eq=False)
class ConflictPairs:
    """One row per (ego, other, kind), sorted by ego, then kind, then other."""

    ego: IntArray  # (m,) vehicle index (into the step's arrays)
    other: IntArray  # (m,)
    kind: NDArray[np.int8]  # (m,) PairKind
    gap_m: FloatArray  # (m,) signed distance other - ego along the shared coordinate [m] (> 0: ahead)

    def __len__(self) -> int:
        return int(self.ego.size)

    # Masks (m,) of the kinds and of ``gap_m > 0``, computed once per set of pairs (every stage of
    # a step asks for them). Shared arrays: combine them into new ones, never modify them in place.
    @property
    def is_leader(self) -> BoolArray:
        return self._mask("is_leader", KIND_LEADER)

    @property
    def is_follower(self) -> BoolArray:
        return self._mask("is_follower", KIND_FOLLOWER)

    @property
    def is_merge(self) -> BoolArray:
        return self._mask("is_merge", KIND_MERGE)

    @property
    def is_lane_change(self) -> BoolArray:
        return self._mask("is_lane_change", KIND_LANE_CHANGE)

    @property
    def is_ahead(self) -> BoolArray:
        """``gap_m > 0``: the other vehicle is ahead of the ego."""
        return self._mask("is_ahead", None)

    def _mask(self, name: str, kind: int | None) -> BoolArray:
        # Kept in the instance dict (functools.cached_property takes a lock per access in 3.11).
        mask = self.__dict__.get(name)
        if mask is None:
            mask = self.__dict__[name] = self.gap_m > 0 if kind is None else self.kind == kind
        return mask


class _Step:
    """One call's vehicles sorted by key, padded with a sentinel at both ends, and its pair matrix.

    Sentinels (line -1, key -inf / +inf) make "the vehicle before / after position k" always exist, so
    lookups need no bounds checks: a sentinel never lies on a queried line.
    """

    __slots__ = (
        "composite",
        "gap",
        "horizon_m",
        "index_mask",
        "key_pad",
        "key_sorted",
        "line_pad",
        "line_sorted",
        "other",
        "rank_sorted",
        "veh_pad",
        "veh_sorted",
    )

    def __init__(
        self,
        composite: NDArray[np.int64],  # (k,) sorted: truncated key bits | rank (module docstring)
        index_mask: int,  # the low bits of `composite` that hold the rank
        rank_sorted: IntArray,  # (k,) rank (position in the call's `vehicles`) of each sorted vehicle
        veh_pad: IntArray,  # (k + 2,) vehicle index, sorted by key; -1 at both ends
        key_pad: FloatArray,  # (k + 2,) truncated sort key K [m]; -inf, +inf at the ends
        line_pad: IntArray,  # (k + 2,) line; -1 at both ends
        other: IntArray,  # (n, n_slots) pair matrix: other vehicle, -1: empty slot
        gap: FloatArray,  # (n, n_slots) gap [m] where other >= 0
        horizon_m: float,
    ) -> None:
        self.composite, self.index_mask, self.rank_sorted = composite, index_mask, rank_sorted
        self.veh_pad, self.key_pad, self.line_pad = veh_pad, key_pad, line_pad
        self.veh_sorted, self.key_sorted, self.line_sorted = veh_pad[1:-1], key_pad[1:-1], line_pad[1:-1]
        self.other, self.gap, self.horizon_m = other, gap, horizon_m

    def put(self, ego: IntArray, slot: IntArray | int, other: IntArray, gap: FloatArray) -> None:
        if isinstance(slot, int):  # a 1-D assignment into the column view is the fastest scatter
            self.other[:, slot][ego] = other
            self.gap[:, slot][ego] = gap
        else:
            cell = ego * self.other.shape[1] + slot
            self.other.reshape(-1)[cell] = other
            self.gap.reshape(-1)[cell] = gap


def _padded_take(values: NDArray, order: IntArray, sentinel_low: float, sentinel_high: float) -> NDArray:
    """``values[order]`` with one sentinel before and one after."""
    out = np.empty(order.size + 2, dtype=values.dtype)
    out[0], out[-1] = sentinel_low, sentinel_high
    out[1:-1] = values[order]
    return out


def conflict_pairs(
    table: LaneTable,
    lane: ArrayLike,
    lanepos: ArrayLike,
    egos: ArrayLike | None = None,
    horizon_m: float = 100.0,
    change_target: ArrayLike | None = None,
) -> ConflictPairs:
    """The conflict pairs of every ego this step (definitions and algorithm: module docstring).

    ``lane`` (n,) lane indices into ``table`` (-1: not on the table, ignored); ``lanepos`` (n,) [m];
    ``egos`` (n,) bool mask of the vehicles whose pairs are wanted (default all); ``horizon_m`` [m]:
    only pairs with ``|gap_m| <= horizon_m``; ``change_target`` (n,) the lane each vehicle must change
    to (-1: none), e.g. the lane changes its route needs; ``None``: the table's ``change_target`` of
    the vehicle's lane.
    """
    lane = np.asarray(lane, dtype=np.intp)
    lanepos = np.asarray(lanepos, dtype=np.float64)
    n = lane.size
    if lane.ndim != 1 or lanepos.shape != lane.shape:
        raise ValueError(f"lane and lanepos must be 1-D of equal length, got {lane.shape}, {lanepos.shape}")
    if not (horizon_m >= 0.0 and np.isfinite(horizon_m)):
        raise ValueError(f"horizon_m must be a finite number >= 0, got {horizon_m!r}")
    all_valid = n == 0 or np.minimum.reduce(lane) >= 0
    is_ego = None  # None: every vehicle on the table is an ego
    if egos is not None:
        is_ego = np.asarray(egos, dtype=bool)
        if is_ego.shape != lane.shape:
            raise ValueError(f"egos must be a bool mask of shape {lane.shape}, got {is_ego.shape}")
    if not all_valid:
        is_ego = lane >= 0 if is_ego is None else is_ego & (lane >= 0)

    if all_valid:
        vehicles, lanes, positions = np.arange(n), lane, lanepos
    else:
        vehicles = (lane >= 0).nonzero()[0]  # ascending vehicle index
        lanes, positions = lane[vehicles], lanepos[vehicles]
    try:
        keys = table._lane_key0[lanes] + positions
    except IndexError as exc:
        raise ValueError(f"lane indices must be < {table.n_lanes} (the table's lanes)") from exc
    # Sort (key, rank) pairs as one int64: the bits of a positive float order like the float, and
    # the rank in the lowest mantissa bits breaks ties by vehicle index (module docstring).
    k = keys.size
    index_mask = (1 << max(1, (k - 1).bit_length())) - 1
    composite = keys.view(np.int64) & ~index_mask
    composite |= vehicles if all_valid else np.arange(k)
    composite.sort()
    rank_sorted = composite & index_mask
    key_pad = np.empty(k + 2)
    key_pad[0], key_pad[-1] = -np.inf, np.inf
    np.bitwise_and(composite, ~index_mask, out=key_pad[1:-1].view(np.int64))
    if k and not (key_pad[1] > 0.0 and key_pad[-2] < np.inf):  # negative keys sort first, NaN last
        raise ValueError(
            f"lanepos must be finite (and not below -{KEY_MARGIN_M / 2} m) for every vehicle on the table"
        )
    n_slots = table._slot_kind.size
    other = np.empty((n, n_slots), dtype=np.intp)
    other.fill(-1)
    step = _Step(
        composite=composite,
        index_mask=index_mask,
        rank_sorted=rank_sorted,
        veh_pad=_padded_take(vehicles, rank_sorted, -1, -1),
        key_pad=key_pad,
        line_pad=_padded_take(table.line, lanes[rank_sorted], -1, -1),
        other=other,
        gap=np.empty((n, n_slots)),
        horizon_m=horizon_m,
    )

    _same_line(step)
    if table._feed_up.size:
        _across_feeds(table, step)
    for rank in range(table._merge_slot.size):  # a loop over partner ranks (1 for two-line merges)
        _merges(table, step, rank, is_ego)
    if change_target is None:
        targets = table.change_target[lanes]
    else:
        targets = np.asarray(change_target, dtype=np.intp)
        if targets.shape != lane.shape:
            raise ValueError(f"change_target must have shape {lane.shape}, got {targets.shape}")
        targets = targets[vehicles]
    _lane_changes(table, step, vehicles, targets, positions, is_ego)
    return _collect(table, step, is_ego)


def _same_line(step: _Step) -> None:
    """LEADER and FOLLOWER on the same line: neighbours in the sorted order."""
    key, line, veh = step.key_sorted, step.line_sorted, step.veh_sorted
    spacing = key[1:] - key[:-1]
    near = line[1:] == line[:-1]
    near &= spacing <= step.horizon_m
    # Every vehicle is once the one behind and once the one ahead, so whole columns can be written.
    behind, ahead = veh[:-1], veh[1:]
    step.put(behind, _LEADER_SLOT, np.where(near, ahead, -1), spacing)
    step.put(ahead, _FOLLOWER_SLOT, np.where(near, behind, -1), -spacing)


def _across_feeds(table: LaneTable, step: _Step) -> None:
    """LEADER of the last vehicle on each upstream line, FOLLOWER of the first on each downstream one."""
    up, down = table._feed_up, table._feed_down
    # Sorted position where each line starts; line l ends where line l + 1 starts.
    line_start = np.searchsorted(step.line_sorted, table._line_ids_and_end)
    last_up = line_start[up + 1]  # padded positions; an empty line points at a neighbour or a sentinel
    first_down = line_start[down] + 1
    feed_gap = step.key_pad[first_down] - step.key_pad[last_up] + table._feed_shift
    near = (step.line_pad[last_up] == up) & (step.line_pad[first_down] == down)
    near &= np.abs(feed_gap) <= step.horizon_m
    ego_up, ego_down = step.veh_pad[last_up], step.veh_pad[first_down]
    leads = near & table._feed_leads
    step.put(ego_up[leads], _LEADER_SLOT, ego_down[leads], feed_gap[leads])
    # The first vehicle on a line gets one FOLLOWER per feeding line, in columns ordered by index.
    rows = near.nonzero()[0]
    rows = rows[np.lexsort((ego_up[rows], down[rows]))]
    groups = down[rows]
    column = _FOLLOWER_SLOT + np.arange(rows.size) - np.searchsorted(groups, groups, side="left")
    step.put(ego_down[rows], column, ego_up[rows], -feed_gap[rows])


def _merges(table: LaneTable, step: _Step, rank: int, is_ego: BoolArray | None) -> None:
    """MERGE with the ``rank``-th partner line: egos within ``horizon_m`` of the merge point, projected
    onto the partner line at equal distance to the merge."""
    horizon_m = step.horizon_m
    merge_end = table._merge_end[rank][step.line_sorted]  # +inf on lines without such a partner
    sorted_pos = (step.key_sorted >= merge_end - horizon_m).nonzero()[0]
    if sorted_pos.size == 0:
        return
    ego = step.veh_sorted[sorted_pos]
    if is_ego is not None:
        keep = is_ego[ego]
        sorted_pos, ego = sorted_pos[keep], ego[keep]
    line = step.line_sorted[sorted_pos]
    shift = table._merge_shift[rank][line]
    # Equal distance to the merge: K~ - K_end(partner) = K - K_end(line).
    query_key = step.key_sorted[sorted_pos] + shift
    partner_end = merge_end[sorted_pos] + shift
    _answer(
        step,
        ego,
        step.rank_sorted[sorted_pos],
        table._merge_partner[rank][line],
        query_key,
        int(table._merge_slot[rank]),
        min_key=partner_end - horizon_m,  # the other vehicle must be within horizon_m of the merge, too
    )


def _lane_changes(
    table: LaneTable,
    step: _Step,
    vehicles: IntArray,
    targets: IntArray,
    positions: FloatArray,
    is_ego: BoolArray | None,
) -> None:
    """LANE_CHANGE: egos that must change to lane ``targets`` (>= 0), projected onto its line."""
    changing = targets >= 0
    if is_ego is not None:
        changing &= is_ego[vehicles]
    rows = changing.nonzero()[0]
    if rows.size == 0:
        return
    target = targets[rows]
    _answer(
        step,
        vehicles[rows],
        rows,
        table.line[target],
        table._lane_key0[target] + positions[rows],
        table._change_slot,
        min_key=None,
    )


_AHEAD_BEHIND = np.array([[1], [0]])  # padded position of the nearest ahead / behind: insert + this
_FIRST_SECOND = np.array([[0], [1]])  # column offsets of ahead / behind before a swap


def _answer(
    step: _Step,
    ego: IntArray,
    ego_rank: IntArray,
    line: IntArray,
    key: FloatArray,
    slot: int,
    min_key: FloatArray | None,
) -> None:
    """Nearest vehicle ahead and behind each query (ego, line, key), into columns ``slot``, ``slot + 1``.

    Vehicles are ordered by (key, vehicle index); only those on the queried ``line`` with
    ``|gap| <= horizon_m`` and, if given, a key of at least ``min_key`` count. The two found vehicles
    go into the two columns in the order of their vehicle index. The ego itself is never found: it
    lies on another line (the table's validation guarantees it).
    """
    key_bits = key.view(np.int64) & ~step.index_mask  # truncated like the vehicles' keys
    key = key_bits.view(np.float64)
    # (key, ego rank) against the sorted (key, rank) composites: ties go by vehicle index.
    insert = np.searchsorted(step.composite, key_bits | ego_rank)
    at = insert + _AHEAD_BEHIND  # (2, q) padded positions: row 0 ahead, row 1 behind
    found_key = step.key_pad[at]
    found_gap = found_key - key
    ok = step.line_pad[at] == line
    ok &= np.abs(found_gap) <= step.horizon_m
    if min_key is not None:
        ok &= found_key >= min_key
    found = step.veh_pad[at]
    # Put the smaller vehicle index first when both exist (rows stay ordered by other).
    swap = ok[0] & ok[1] & (found[0] > found[1])
    column = slot + (_FIRST_SECOND ^ swap)
    cell = (ego * step.other.shape[1] + column)[ok]
    step.other.reshape(-1)[cell] = found[ok]
    step.gap.reshape(-1)[cell] = found_gap[ok]


def _collect(table: LaneTable, step: _Step, is_ego: BoolArray | None) -> ConflictPairs:
    """Read the pair matrix row-major: by ego, then kind (columns are grouped by kind), then other."""
    other, gap = step.other, step.gap
    if is_ego is not None:
        other[~is_ego] = -1
    flat = (other >= 0).ravel().nonzero()[0]
    n_slots = other.shape[1]
    ego = flat // n_slots
    pairs_other = other.ravel()[flat]
    kind = table._slot_kind[flat - ego * n_slots]
    pairs_gap = gap.ravel()[flat]
    if not table._rows_ordered:
        order = np.argsort((ego * _N_KINDS + kind) * max(other.shape[0], 1) + pairs_other, kind="stable")
        ego, pairs_other, kind, pairs_gap = ego[order], pairs_other[order], kind[order], pairs_gap[order]
    return ConflictPairs(ego=ego, other=pairs_other, kind=kind, gap_m=pairs_gap)
