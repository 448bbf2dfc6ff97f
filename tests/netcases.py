"""Small SUMO networks with demand, built with netconvert from plain XML, for the controller's tests.

Each case is one road situation the controller must survive beside SUMO-driven traffic::

    case = build_case("ramp_metering", tmp_path)
    # case.sumocfg: net + routes, 0.1 s steps, begin 0, end case.duration_s
    # case.exits["ramp"] == "m2": every vehicle of flow "ramp" (ids "ramp.0", "ramp.1", ...) must
    # arrive on edge "m2"

Cases (``CASES``):

- ``diverge_queue``: a 2-lane urban road (50 km/h) splitting into a 2-lane branch ``A`` and a 1-lane
  branch ``B`` (lane 0 feeds both). Three vehicles of flow ``halt_b`` stop for 25 s about 60 m into
  ``B``, so a queue forms right behind the diverge. The 150 m before the diverge and the first 150 m
  of both branches are cut into short edges (5-15 m node to node, as in OSM imports; the first branch
  edges are 25 m to hold the diverge's junction) with dead-end driveways at every second node (no
  demand on them): short edges alone do not shorten lane-graph lines (a lane with one successor whose
  successor has one predecessor continues its line), the driveways' extra successors do.
- ``two_merges``: a 2-lane motorway with two on-ramps 300 m apart, the first joining main lane 0 at a
  ``zipper`` node, the second through a 250 m acceleration lane.
- ``lane_drop``: a 3-lane road whose rightmost lane ends (no successor): 3 lanes -> 2 lanes.
- ``offramp_two_changes``: a 3-lane motorway with an off-ramp on the right 600 m downstream; flow
  ``off_l2`` starts on the left lane (``departLane="2"``) and must change two lanes to leave.
- ``ramp_metering``: an on-ramp with a traffic light (``meter``) at its end, where it joins a 2-lane
  motorway through an acceleration lane. The static program is G 4 s / y 2 s / r 10 s on the ramp
  link (link index 0), the main-road links (1, 2) always ``G``; it is built into the net (tll file).
- ``priority_junction``: a one-lane minor road joining a two-way major road at a ``priority`` T
  junction (major edges have the higher priority, right-before-left plays no part); minor vehicles
  turn right and left and must yield.
- ``trucks``: an on-ramp with a 250 m acceleration lane, about 25 % trucks on the main road and on the
  ramp.
- ``weave_short_exit``: a busy 3-lane motorway (about 1300 veh/h/lane, trucks among them) whose
  off-ramp leaves a 95 m deceleration lane: main lane 0 feeds both the deceleration lane and the
  next edge's lane 1, so through traffic that stays right must move over there while exit traffic
  from the middle and left lanes (two and three lane changes) crosses it the other way. Built after
  the I-24 network's second exit (``networks/real/i24_nashville``), where controlled vehicles that
  waited for those changes on the short edge blocked each other for good.

All demand is deterministic: flows with ``begin``, ``period`` and ``number`` and explicit ``departLane``
and ``departSpeed``, each with its own embedded route, so a vehicle ``X.N`` belongs to flow ``X`` and
must arrive on ``exits["X"]``. No flow id is a prefix of another one followed by ``.``. SUMO's own
randomness (``sigma``, speed factors) is fixed by the seed in the ``.sumocfg``.

Everything is written into ``out_dir`` with relative file names and netconvert's build timestamp
removed (:func:`sumo_pcbf.sumo.networks.build_network` does the same), so building a case twice gives
byte-identical files.
"""

from __future__ import annotations

import math
import subprocess
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

from sumo_pcbf.sumo.networks import (
    LANE_WIDTH_M,
    NETCONVERT_OPTIONS,
    _fmt,
    _strip_timestamp,
    find_netconvert,
)

__all__ = ["CASES", "EXTRA_CASES", "NetCase", "build_case"]

CASES: tuple[str, ...] = (
    "diverge_queue",
    "two_merges",
    "lane_drop",
    "offramp_two_changes",
    "ramp_metering",
    "priority_junction",
    "trucks",
    "weave_short_exit",
)

STEP_LENGTH_S = 0.1
DEMAND_END_S = 150.0  # flows depart in [begin, DEMAND_END_S)
SEED = 42
W = LANE_WIDTH_M
HALF_W = 0.5 * W

CAR = {"length": 5, "minGap": 2.5, "accel": 2.6, "decel": 4.5, "emergencyDecel": 9}
TRUCK = {
    "vClass": "truck",
    "length": 14,
    "minGap": 2.5,
    "accel": 1.1,
    "decel": 3.5,
    "emergencyDecel": 7,
    "maxSpeed": 25,
}

MOTORWAY_MPS = 27.78  # 100 km/h
RAMP_MPS = 22.0
URBAN_MPS = 13.89  # 50 km/h


@dataclass(frozen=True)
class NetCase:
    """One built case. Paths point into the ``out_dir`` given to :func:`build_case`.

    Attributes:
        name: The case name (one of ``CASES``).
        sumocfg: SUMO configuration naming the net and route files (relative to itself), step length
            0.1 s, begin 0, end ``duration_s`` and a fixed seed.
        net_file: The ``.net.xml``.
        route_files: The route files named in the configuration.
        exits: Flow id -> last edge of its route; every vehicle ``<flow id>.<n>`` must arrive there.
        tls_ids: Traffic-light ids in the network (empty if none).
        duration_s: Simulation end [s]; long enough for every vehicle to arrive.
    """

    name: str
    sumocfg: Path
    net_file: Path
    route_files: tuple[Path, ...]
    exits: dict[str, str]
    tls_ids: tuple[str, ...]
    duration_s: float


# --- Plain XML under construction -------------------------------------------------------------------
def _attrs(pairs: dict[str, object]) -> str:
    def text(value: object) -> str:
        if isinstance(value, float):
            return _fmt(value)
        return str(value)

    return " ".join(f"{key}={quoteattr(text(value))}" for key, value in pairs.items())


def _shape(points: list[tuple[float, float]]) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in points)


@dataclass
class _Flow:
    id: str
    vtype: str
    edges: tuple[str, ...]
    begin_s: float
    vehs_per_hour: float
    depart_lane: int
    depart_speed_mps: float
    stops: tuple[dict[str, object], ...] = ()
    number: int | None = None  # default: as many as depart before DEMAND_END_S

    @property
    def period_s(self) -> float:
        return round(3600.0 / self.vehs_per_hour, 2)

    @property
    def count(self) -> int:
        if self.number is not None:
            return self.number
        return math.ceil((DEMAND_END_S - self.begin_s) / self.period_s)


@dataclass
class _Plan:
    """Nodes, edges, connections, signal programs and flows of one case, written as SUMO XML."""

    name: str
    duration_s: float
    nodes: list[str] = field(default_factory=list)
    edges: list[str] = field(default_factory=list)
    connections: list[str] = field(default_factory=list)
    tll: list[str] = field(default_factory=list)
    tls_ids: list[str] = field(default_factory=list)
    flows: list[_Flow] = field(default_factory=list)
    vtypes: dict[str, dict[str, object]] = field(default_factory=dict)

    def node(self, node_id: str, x: float, y: float, node_type: str | None = None, **extra: object) -> None:
        attrs: dict[str, object] = {"id": node_id, "x": float(x), "y": float(y)}
        if node_type is not None:
            attrs["type"] = node_type
        attrs.update(extra)
        self.nodes.append(f"    <node {_attrs(attrs)}/>")

    def edge(
        self,
        edge_id: str,
        from_node: str,
        to_node: str,
        lanes: int,
        speed_mps: float,
        *,
        shape: list[tuple[float, float]] | None = None,
        accel_lane: bool = False,
        **extra: object,
    ) -> None:
        attrs: dict[str, object] = {
            "id": edge_id,
            "from": from_node,
            "to": to_node,
            "numLanes": lanes,
            "speed": float(speed_mps),
            "width": float(W),
        }
        attrs.update(extra)
        if shape is not None:
            attrs["shape"] = _shape(shape)
        if accel_lane:
            self.edges.append(f"    <edge {_attrs(attrs)}>")
            self.edges.append('        <lane index="0" acceleration="true"/>')
            self.edges.append("    </edge>")
        else:
            self.edges.append(f"    <edge {_attrs(attrs)}/>")

    def connect(self, from_edge: str, to_edge: str, from_lane: int, to_lane: int) -> None:
        attrs = {"from": from_edge, "to": to_edge, "fromLane": from_lane, "toLane": to_lane}
        self.connections.append(f"    <connection {_attrs(attrs)}/>")

    def straight(
        self, from_edge: str, to_edge: str, lanes: int, from_shift: int = 0, to_shift: int = 0
    ) -> None:
        """Lane-to-lane connections ``from_shift + k -> to_shift + k`` for ``k < lanes``."""
        for k in range(lanes):
            self.connect(from_edge, to_edge, from_shift + k, to_shift + k)

    def flow(self, flow: _Flow) -> None:
        self.flows.append(flow)


def _write(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8", newline="\n")
    return path


def _document(root: str, rows: list[str], name: str, what: str) -> str:
    header = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f"<!-- {what} of test case {name}, generated by tests/netcases.py: do not edit. -->\n"
    )
    return header + f"<{root}>\n" + "".join(row + "\n" for row in rows) + f"</{root}>\n"


def _routes_xml(plan: _Plan) -> str:
    rows = [f"    <vType {_attrs({'id': vtype_id, **attrs})}/>" for vtype_id, attrs in plan.vtypes.items()]
    # SUMO wants route-file elements sorted by departure time.
    for flow in sorted(plan.flows, key=lambda f: (f.begin_s, f.id)):
        attrs = {
            "id": flow.id,
            "type": flow.vtype,
            "begin": float(flow.begin_s),
            "period": flow.period_s,
            "number": flow.count,
            "departLane": flow.depart_lane,
            "departSpeed": float(flow.depart_speed_mps),
        }
        rows.append(f"    <flow {_attrs(attrs)}>")
        rows.append(f"        <route {_attrs({'edges': ' '.join(flow.edges)})}/>")
        rows.extend(f"        <stop {_attrs(stop)}/>" for stop in flow.stops)
        rows.append("    </flow>")
    return _document("routes", rows, plan.name, "Vehicle types and flows")


def _sumocfg_xml(plan: _Plan, net_name: str, route_names: list[str]) -> str:
    rows = [
        "    <input>",
        f"        <net-file value={quoteattr(net_name)}/>",
        f"        <route-files value={quoteattr(','.join(route_names))}/>",
        "    </input>",
        "    <time>",
        '        <begin value="0"/>',
        f'        <end value="{plan.duration_s:g}"/>',
        f'        <step-length value="{STEP_LENGTH_S:g}"/>',
        "    </time>",
        "    <random_number>",
        f'        <seed value="{SEED}"/>',
        "    </random_number>",
    ]
    return _document("configuration", rows, plan.name, "SUMO configuration")


def _build(plan: _Plan, out_dir: Path) -> NetCase:
    out_dir.mkdir(parents=True, exist_ok=True)
    name = plan.name
    inputs = {
        "--node-files": _write(out_dir / f"{name}.nod.xml", _document("nodes", plan.nodes, name, "Nodes")),
        "--edge-files": _write(out_dir / f"{name}.edg.xml", _document("edges", plan.edges, name, "Edges")),
        "--connection-files": _write(
            out_dir / f"{name}.con.xml", _document("connections", plan.connections, name, "Connections")
        ),
    }
    if plan.tll:
        inputs["--tllogic-files"] = _write(
            out_dir / f"{name}.tll.xml", _document("tlLogics", plan.tll, name, "Signal programs")
        )
    net_path = out_dir / f"{name}.net.xml"
    command = [str(find_netconvert())]
    for option, path in inputs.items():
        command += [option, path.name]
    command += ["--output-file", net_path.name, *NETCONVERT_OPTIONS]
    completed = subprocess.run(command, cwd=out_dir, capture_output=True, text=True, check=False, timeout=120)
    if completed.returncode != 0 or not net_path.is_file():
        message = (completed.stderr or completed.stdout).strip()
        raise RuntimeError(f"netconvert failed for case {name!r} (exit {completed.returncode}): {message}")
    _write(net_path, _strip_timestamp(net_path.read_text(encoding="utf-8")))
    route_path = _write(out_dir / f"{name}.rou.xml", _routes_xml(plan))
    cfg_path = _write(out_dir / f"{name}.sumocfg", _sumocfg_xml(plan, net_path.name, [route_path.name]))
    return NetCase(
        name=name,
        sumocfg=cfg_path,
        net_file=net_path,
        route_files=(route_path,),
        exits={flow.id: flow.edges[-1] for flow in plan.flows},
        tls_ids=tuple(plan.tls_ids),
        duration_s=float(plan.duration_s),
    )


# --- Geometry helpers ----------------------------------------------------------------------------
def _ramp_end(node_x: float, target_lane_centre_y: float, angle_deg: float) -> tuple[float, float]:
    """Last point of an on-ramp's reference line (its lane's left border, coming up from the right at
    ``angle_deg``) such that its lane centre ends on ``target_lane_centre_y`` at x = ``node_x``."""
    a = math.radians(angle_deg)
    return node_x - HALF_W * math.sin(a), target_lane_centre_y + HALF_W * math.cos(a)


def _lane_centre_y(lane: int, lanes: int) -> float:
    """Centre of lane ``lane`` of an edge of ``lanes`` lanes whose left border is y = 0."""
    return -(lanes - lane - 0.5) * W


def _on_ramp(
    plan: _Plan, edge_id: str, start_node: str, merge_node: str, merge_x: float, target_lane: int, lanes: int
) -> None:
    """A 1-lane on-ramp of 250 m at 15 deg ending on lane ``target_lane`` of the ``lanes``-lane edge
    that leaves ``merge_node`` (at x = ``merge_x`` on y = 0)."""
    angle = 15.0
    length = 250.0
    end = _ramp_end(merge_x, _lane_centre_y(target_lane, lanes), angle)
    a = math.radians(angle)
    start = (end[0] - length * math.cos(a), end[1] - length * math.sin(a))
    plan.node(start_node, *start)
    plan.edge(edge_id, start_node, merge_node, 1, RAMP_MPS, shape=[start, end])


# Node-to-node lengths of the short edges (OSM-like), cycled.
_SHORT_PATTERN_M = (9.0, 12.5, 7.0, 14.0, 10.5, 6.0, 13.0, 8.5, 11.0, 15.0)


def _short_lengths(total_m: float, phase: int) -> list[float]:
    lengths: list[float] = []
    k = phase
    while sum(lengths) + _SHORT_PATTERN_M[k % len(_SHORT_PATTERN_M)] <= total_m:
        lengths.append(_SHORT_PATTERN_M[k % len(_SHORT_PATTERN_M)])
        k += 1
    return lengths


@dataclass
class _Road:
    """A straight one-way road cut into short edges, nodes centred on the carriageway (as OSM)."""

    plan: _Plan
    prefix: str
    lanes: int
    speed_mps: float
    origin: tuple[float, float]
    angle_deg: float
    edges: list[str] = field(default_factory=list)
    lengths: list[float] = field(default_factory=list)
    _last_node: str = ""
    offset_m: float = 0.0

    def point(self, offset_m: float) -> tuple[float, float]:
        a = math.radians(self.angle_deg)
        return self.origin[0] + offset_m * math.cos(a), self.origin[1] + offset_m * math.sin(a)

    def start(self, node_id: str) -> None:
        self._last_node = node_id

    def add(self, length_m: float, node_id: str | None = None, *, driveway: str | None = None) -> str:
        """Append an edge of ``length_m`` ending at a new node (``node_id`` or ``<prefix>N``).

        ``driveway`` = ``"right"`` or ``"left"`` adds a dead-end 1-lane driveway leaving that node to
        that side, reached from the rightmost or leftmost lane.
        """
        self.offset_m += length_m
        k = len(self.edges)
        end_node = node_id or f"{self.prefix}{k + 1}"
        edge_id = f"{self.prefix}{k}"
        if node_id is None:
            self.plan.node(end_node, *self.point(self.offset_m), "priority", radius=1.0)
        self.plan.edge(
            edge_id, self._last_node, end_node, self.lanes, self.speed_mps, spreadType="center", priority=3
        )
        if self.edges:
            self.plan.straight(self.edges[-1], edge_id, self.lanes)
        self.edges.append(edge_id)
        self.lengths.append(length_m)
        self._last_node = end_node
        if driveway is not None:
            self._driveway(edge_id, end_node, driveway)
        return edge_id

    def _driveway(self, edge_id: str, node_id: str, side: str) -> None:
        a = math.radians(self.angle_deg + (-90.0 if side == "right" else 90.0))
        x, y = self.point(self.offset_m)
        reach = self.lanes * HALF_W + 12.0
        end_node = f"{node_id}_dw"
        self.plan.node(end_node, x + reach * math.cos(a), y + reach * math.sin(a))
        self.plan.edge(f"{node_id}_dw", node_id, end_node, 1, 5.0, spreadType="center", priority=1)
        self.plan.connect(edge_id, f"{node_id}_dw", 0 if side == "right" else self.lanes - 1, 0)


def _driveway_side(k: int) -> str | None:
    """Side of the driveway at the end of the ``k``-th short edge: right, left, alternating."""
    return "right" if k % 2 == 0 else "left"


# --- Cases ----------------------------------------------------------------------------------------
def _diverge_queue() -> _Plan:
    plan = _Plan("diverge_queue", duration_s=280.0)
    plan.vtypes["car"] = CAR
    diverge_x = 400.0
    plan.node("start", 0.0, 0.0)
    plan.node("diverge", diverge_x, 0.0, "priority")
    # Approach: one long edge, then 150 m of short edges up to the diverge.
    approach = _Road(plan, "in", 2, URBAN_MPS, (0.0, 0.0), 0.0)
    approach.start("start")
    short = _short_lengths(150.0, 0)
    approach.add(diverge_x - sum(short))
    for k, length in enumerate(short):
        last = k == len(short) - 1
        approach.add(length, "diverge" if last else None, driveway=None if last else _driveway_side(k))
    # Branch A: 2 lanes straight on; branch B: 1 lane bearing right at 20 deg. Both: 25 m, then short
    # edges with driveways up to 150 m, then a long edge to a dead end.
    branches = {}
    for prefix, lanes, angle, phase in (("a", 2, 0.0, 3), ("b", 1, -20.0, 6)):
        road = _Road(plan, prefix, lanes, URBAN_MPS, (diverge_x, 0.0), angle)
        road.start("diverge")
        road.add(25.0)  # long enough to hold the diverge's junction area (about 14 m)
        for k, length in enumerate(_short_lengths(125.0, phase)):
            road.add(length, driveway=_driveway_side(k))
        end = f"{prefix}_end"
        plan.node(end, *road.point(road.offset_m + 200.0))
        road.add(200.0, end)
        branches[prefix] = road
    last_in = approach.edges[-1]
    plan.connect(last_in, branches["b"].edges[0], 0, 0)
    plan.connect(last_in, branches["a"].edges[0], 0, 0)
    plan.connect(last_in, branches["a"].edges[0], 1, 1)
    to_a = (*approach.edges, *branches["a"].edges)
    to_b = (*approach.edges, *branches["b"].edges)
    plan.flow(_Flow("to_a_l1", "car", to_a, 0.0, 600.0, 1, 12.0))
    plan.flow(_Flow("to_a_l0", "car", to_a, 3.0, 300.0, 0, 12.0))
    plan.flow(_Flow("to_b", "car", to_b, 1.0, 450.0, 0, 12.0))
    # Three vehicles (t = 20, 70, 120 s) stop for 25 s on B about 60 m behind the diverge; the
    # vehicles behind them queue up.
    stop = {"lane": f"{_edge_at(branches['b'], 60.0)}_0", "endPos": 2.0, "duration": 25}
    plan.flow(_Flow("halt_b", "car", to_b, 20.0, 72.0, 0, 12.0, stops=(stop,), number=3))
    return plan


def _edge_at(road: _Road, offset_m: float) -> str:
    """The edge of ``road`` that holds node-to-node offset ``offset_m``."""
    position = 0.0
    for edge_id, length in zip(road.edges, road.lengths, strict=True):
        if position + length >= offset_m:
            return edge_id
        position += length
    raise ValueError(f"offset {offset_m} m lies beyond road {road.prefix!r}")


def _two_merges() -> _Plan:
    plan = _Plan("two_merges", duration_s=240.0)
    plan.vtypes["car"] = CAR
    plan.node("start", 0.0, 0.0)
    plan.node("zip", 300.0, 0.0, "zipper")
    plan.node("acc", 600.0, 0.0, "priority")
    plan.node("acc_end", 850.0, 0.0, "priority")
    plan.node("end", 1150.0, 0.0)
    plan.edge("m0", "start", "zip", 2, MOTORWAY_MPS)
    plan.edge("m1", "zip", "acc", 2, MOTORWAY_MPS)
    plan.edge("m2", "acc", "acc_end", 3, MOTORWAY_MPS, accel_lane=True)
    plan.edge("m3", "acc_end", "end", 2, MOTORWAY_MPS)
    _on_ramp(plan, "r1", "r1_start", "zip", 300.0, 0, 2)
    _on_ramp(plan, "r2", "r2_start", "acc", 600.0, 0, 3)
    plan.straight("m0", "m1", 2)
    plan.connect("r1", "m1", 0, 0)
    plan.straight("m1", "m2", 2, to_shift=1)
    plan.connect("r2", "m2", 0, 0)
    plan.straight("m2", "m3", 2, from_shift=1)
    main = ("m0", "m1", "m2", "m3")
    plan.flow(_Flow("main_l0", "car", main, 0.0, 700.0, 0, 22.0))
    plan.flow(_Flow("main_l1", "car", main, 1.0, 900.0, 1, 22.0))
    plan.flow(_Flow("ramp1", "car", ("r1", "m1", "m2", "m3"), 2.0, 400.0, 0, 18.0))
    plan.flow(_Flow("ramp2", "car", ("r2", "m2", "m3"), 4.0, 400.0, 0, 18.0))
    return plan


def _lane_drop() -> _Plan:
    plan = _Plan("lane_drop", duration_s=220.0)
    plan.vtypes["car"] = CAR
    plan.node("start", 0.0, 0.0)
    plan.node("drop", 500.0, 0.0, "priority")
    plan.node("end", 1000.0, 0.0)
    plan.edge("a", "start", "drop", 3, MOTORWAY_MPS)
    plan.edge("b", "drop", "end", 2, MOTORWAY_MPS)
    # Lanes 1 and 2 go on; lane 0 has no successor (it ends at the node).
    plan.straight("a", "b", 2, from_shift=1)
    route = ("a", "b")
    plan.flow(_Flow("lane0", "car", route, 0.0, 600.0, 0, 22.0))
    plan.flow(_Flow("lane1", "car", route, 1.5, 700.0, 1, 22.0))
    plan.flow(_Flow("lane2", "car", route, 0.5, 800.0, 2, 22.0))
    return plan


def _off_ramp(plan: _Plan, node_x: float, lanes: int) -> None:
    """A 300 m one-lane off-ramp ``off`` from node ``div`` (at ``node_x``) to ``off_end``, leaving at
    10 deg, its lane starting on the centre of lane 0 of the ``lanes``-lane edge it leaves."""
    a = math.radians(10.0)
    first = (node_x + HALF_W * math.sin(a), _lane_centre_y(0, lanes) + HALF_W * math.cos(a))
    last = (first[0] + 300.0 * math.cos(a), first[1] - 300.0 * math.sin(a))
    plan.node("off_end", *last)
    plan.edge("off", "div", "off_end", 1, RAMP_MPS, shape=[first, last])


def _offramp_two_changes() -> _Plan:
    plan = _Plan("offramp_two_changes", duration_s=220.0)
    plan.vtypes["car"] = CAR
    plan.node("start", 0.0, 0.0)
    plan.node("div", 600.0, 0.0, "priority")
    plan.node("end", 1100.0, 0.0)
    plan.edge("m1", "start", "div", 3, MOTORWAY_MPS)
    plan.edge("m2", "div", "end", 3, MOTORWAY_MPS)
    _off_ramp(plan, 600.0, 3)
    plan.straight("m1", "m2", 3)
    plan.connect("m1", "off", 0, 0)
    plan.flow(_Flow("thru_l0", "car", ("m1", "m2"), 0.0, 600.0, 0, 22.0))
    plan.flow(_Flow("thru_l1", "car", ("m1", "m2"), 1.0, 800.0, 1, 22.0))
    plan.flow(_Flow("thru_l2", "car", ("m1", "m2"), 0.5, 600.0, 2, 22.0))
    plan.flow(_Flow("off_l2", "car", ("m1", "off"), 3.5, 300.0, 2, 22.0))
    plan.flow(_Flow("off_l0", "car", ("m1", "off"), 5.0, 150.0, 0, 22.0))
    return plan


def _accel_lane_merge(plan: _Plan, node_type: str, accel_m: float = 250.0, **node_extra: object) -> None:
    """2-lane main road, 250 m ramp at 15 deg into an ``accel_m`` acceleration lane at node ``merge``."""
    plan.node("start", 0.0, 0.0)
    plan.node("merge", 500.0, 0.0, node_type, **node_extra)
    plan.node("merge_end", 500.0 + accel_m, 0.0, "priority")
    plan.node("end", 1100.0, 0.0)
    plan.edge("m0", "start", "merge", 2, MOTORWAY_MPS)
    plan.edge("m1", "merge", "merge_end", 3, MOTORWAY_MPS, accel_lane=True)
    plan.edge("m2", "merge_end", "end", 2, MOTORWAY_MPS)
    _on_ramp(plan, "ramp", "ramp_start", "merge", 500.0, 0, 3)
    plan.connect("ramp", "m1", 0, 0)
    plan.straight("m0", "m1", 2, to_shift=1)
    plan.straight("m1", "m2", 2, from_shift=1)


def _ramp_metering() -> _Plan:
    plan = _Plan("ramp_metering", duration_s=260.0)
    plan.vtypes["car"] = CAR
    _accel_lane_merge(plan, "traffic_light", tl="meter")
    plan.tls_ids.append("meter")
    plan.tll += [
        '    <tlLogic id="meter" type="static" programID="0" offset="0">',
        '        <phase duration="4" state="GGG"/>',
        '        <phase duration="2" state="yGG"/>',
        '        <phase duration="10" state="rGG"/>',
        "    </tlLogic>",
        '    <connection from="ramp" to="m1" fromLane="0" toLane="0" tl="meter" linkIndex="0"/>',
        '    <connection from="m0" to="m1" fromLane="0" toLane="1" tl="meter" linkIndex="1"/>',
        '    <connection from="m0" to="m1" fromLane="1" toLane="2" tl="meter" linkIndex="2"/>',
    ]
    main = ("m0", "m1", "m2")
    plan.flow(_Flow("main_l0", "car", main, 0.0, 800.0, 0, 22.0))
    plan.flow(_Flow("main_l1", "car", main, 1.0, 900.0, 1, 22.0))
    plan.flow(_Flow("ramp", "car", ("ramp", "m1", "m2"), 2.0, 400.0, 0, 15.0))
    return plan


def _priority_junction() -> _Plan:
    plan = _Plan("priority_junction", duration_s=260.0)
    plan.vtypes["car"] = CAR
    plan.node("west", 0.0, 0.0)
    plan.node("junction", 400.0, 0.0, "priority")
    plan.node("east", 800.0, 0.0)
    plan.node("south", 400.0, -300.0)
    # Two-way major road (each direction one lane, right of the common centre line), one-way minor road.
    for edge_id, a, b in (("w_in", "west", "junction"), ("e_out", "junction", "east")):
        plan.edge(edge_id, a, b, 1, URBAN_MPS, priority=2)
    for edge_id, a, b in (("e_in", "east", "junction"), ("w_out", "junction", "west")):
        plan.edge(edge_id, a, b, 1, URBAN_MPS, priority=2)
    plan.edge("s_in", "south", "junction", 1, URBAN_MPS, priority=1)
    plan.connect("w_in", "e_out", 0, 0)
    plan.connect("e_in", "w_out", 0, 0)
    plan.connect("s_in", "e_out", 0, 0)
    plan.connect("s_in", "w_out", 0, 0)
    plan.flow(_Flow("eastbound", "car", ("w_in", "e_out"), 0.0, 600.0, 0, 12.0))
    plan.flow(_Flow("westbound", "car", ("e_in", "w_out"), 2.0, 500.0, 0, 12.0))
    plan.flow(_Flow("minor_right", "car", ("s_in", "e_out"), 1.0, 150.0, 0, 12.0))
    plan.flow(_Flow("minor_left", "car", ("s_in", "w_out"), 13.0, 150.0, 0, 12.0))
    return plan


def _trucks() -> _Plan:
    plan = _Plan("trucks", duration_s=260.0)
    plan.vtypes["car"] = CAR
    plan.vtypes["truck"] = TRUCK
    _accel_lane_merge(plan, "priority")
    main = ("m0", "m1", "m2")
    ramp = ("ramp", "m1", "m2")
    plan.flow(_Flow("main_car_l0", "car", main, 3.0, 350.0, 0, 22.0))
    plan.flow(_Flow("main_car_l1", "car", main, 0.0, 800.0, 1, 22.0))
    plan.flow(_Flow("main_truck", "truck", main, 0.0, 350.0, 0, 22.0))
    plan.flow(_Flow("ramp_car", "car", ramp, 0.0, 300.0, 0, 18.0))
    plan.flow(_Flow("ramp_truck", "truck", ramp, 6.0, 100.0, 0, 15.0))
    return plan


def _weave_short_exit() -> _Plan:
    plan = _Plan("weave_short_exit", duration_s=240.0)
    plan.vtypes["car"] = CAR
    plan.vtypes["truck"] = TRUCK
    plan.node("start", 0.0, 0.0)
    plan.node("dec_start", 900.0, 0.0, "priority")
    plan.node("div", 995.0, 0.0, "priority")
    plan.node("end", 1500.0, 0.0)
    plan.edge("m1", "start", "dec_start", 3, MOTORWAY_MPS)
    plan.edge("dec", "dec_start", "div", 4, MOTORWAY_MPS)
    plan.edge("m2", "div", "end", 3, MOTORWAY_MPS)
    _off_ramp(plan, 995.0, 4)
    plan.connect("m1", "dec", 0, 0)
    plan.straight("m1", "dec", 3, to_shift=1)
    plan.straight("dec", "m2", 3, from_shift=1)
    plan.connect("dec", "off", 0, 0)
    thru, off = ("m1", "dec", "m2"), ("m1", "dec", "off")
    plan.flow(_Flow("thru_l0", "car", thru, 0.0, 1300.0, 0, 25.0))
    plan.flow(_Flow("thru_l1", "car", thru, 0.7, 1300.0, 1, 25.0))
    plan.flow(_Flow("thru_l2", "car", thru, 1.3, 1300.0, 2, 25.0))
    plan.flow(_Flow("thru_truck", "truck", thru, 2.0, 200.0, 1, 22.0))
    plan.flow(_Flow("off_l1", "car", off, 2.5, 300.0, 1, 25.0))
    plan.flow(_Flow("off_l2", "car", off, 4.0, 400.0, 2, 25.0))
    plan.flow(_Flow("off_truck", "truck", off, 9.0, 100.0, 2, 22.0))
    return plan


def _short_accel_lane() -> _Plan:
    """A 90 m acceleration lane beside a dense right lane (as on I-24's on-ramps): ramp cars of their
    own vType ``ramp_car``, so a test can control them alone among SUMO's drivers."""
    plan = _Plan("short_accel_lane", duration_s=260.0)
    plan.vtypes["car"] = CAR
    plan.vtypes["ramp_car"] = CAR
    _accel_lane_merge(plan, "priority", accel_m=90.0)
    main = ("m0", "m1", "m2")
    plan.flow(_Flow("main_l0", "car", main, 0.0, 1700.0, 0, 25.0))
    plan.flow(_Flow("main_l1", "car", main, 0.5, 1200.0, 1, 25.0))
    plan.flow(_Flow("ramp", "ramp_car", ("ramp", "m1", "m2"), 1.0, 300.0, 0, 15.0))
    return plan


# Cases a single test builds (not run by every parametrised road-case test).
def _yellow_dilemma() -> _Plan:
    """One car at 33 m/s on a 120 km/h road towards a signal 700 m on (green 18 s, yellow 2 s, red
    30 s): the yellow comes on about 106 m before the line, closer than its stop at 4.5 m/s^2
    (121 m) and farther than it covers in the yellow's 2 s (66 m). Going on would cross about
    1 s into red; it can stop at 5.1 m/s^2, within its emergencyDecel (9)."""
    plan = _Plan("yellow_dilemma", duration_s=60.0)
    plan.vtypes["car"] = {**CAR, "speedFactor": 1.0, "sigma": 0.0}
    plan.node("start", 0.0, 0.0)
    plan.node("signal", 700.0, 0.0, "traffic_light", tl="signal")
    plan.node("end", 1000.0, 0.0)
    plan.edge("approach", "start", "signal", 1, 33.34)
    plan.edge("beyond", "signal", "end", 1, 33.34)
    plan.connect("approach", "beyond", 0, 0)
    plan.tls_ids.append("signal")
    plan.tll += [
        '    <tlLogic id="signal" type="static" programID="0" offset="0">',
        '        <phase duration="18" state="G"/>',
        '        <phase duration="2" state="y"/>',
        '        <phase duration="30" state="r"/>',
        "    </tlLogic>",
        '    <connection from="approach" to="beyond" fromLane="0" toLane="0" tl="signal" linkIndex="0"/>',
    ]
    plan.flow(_Flow("car", "car", ("approach", "beyond"), 0.0, 60.0, 0, 33.0, number=1))
    return plan


EXTRA_CASES: tuple[str, ...] = ("short_accel_lane", "yellow_dilemma")

_PLANS = {
    "diverge_queue": _diverge_queue,
    "two_merges": _two_merges,
    "lane_drop": _lane_drop,
    "offramp_two_changes": _offramp_two_changes,
    "ramp_metering": _ramp_metering,
    "priority_junction": _priority_junction,
    "trucks": _trucks,
    "weave_short_exit": _weave_short_exit,
    "short_accel_lane": _short_accel_lane,
    "yellow_dilemma": _yellow_dilemma,
}
assert tuple(_PLANS) == CASES + EXTRA_CASES


def build_case(name: str, out_dir: Path) -> NetCase:
    """Write case ``name``'s plain XML, net, routes and ``.sumocfg`` into ``out_dir`` (created if
    missing); deterministic: building again gives byte-identical files."""
    if name not in _PLANS:
        raise ValueError(f"unknown case {name!r}; cases are: {', '.join(CASES)}")
    return _build(_PLANS[name](), Path(out_dir))
