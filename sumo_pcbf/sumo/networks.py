"""On-ramp merge road networks for SUMO: parameters, plain-XML writer, netconvert builder, CLI.

Every network is one straight main road with one straight single-lane on-ramp joining it from the
right (right-hand traffic). Coordinates are SUMO network coordinates in metres, written with
``--offset.disable-normalization`` so they are exactly the ones below.

Geometry (x along the main road, y to the left; W = ``LANE_WIDTH_M`` = 3.2 m)::

    y = 0  main_start -- main_in -- merge_point == merge == merge_end -- main_out -- main_end
           x = 0                    x = L_up                x = L_up + L_merge        x = L_end
                                  /
                         ramp   /  ramp_angle_deg
                              /
                   ramp_start

- The main road runs along +x. Its reference line is y = 0, the *left* border of the carriageway;
  the lanes lie on the right of it (negative y). Lane 0 is the rightmost lane, as in SUMO, so the
  centre of main lane ``i`` is at y = -(main_lanes - i - 0.5) * W.
- ``main_in`` runs from ``main_start`` (x = 0) to the merge point node ``merge_point``
  (x = ``main_upstream_length_m`` = L_up, y = 0).
- ``ramp`` is a straight line of ``ramp_length_m`` at ``ramp_angle_deg`` to the main road, coming
  from below (negative y). It ends at x = L_up where its lane centre meets the centre of the lane
  it feeds (``merge`` lane 0), so there is no lateral jump at the junction.
- ``merge`` runs from ``merge_point`` to ``merge_end``; its length L_merge is
  ``accel_lane_length_m`` if that is > 0, else ``MERGE_EDGE_LENGTH_WITHOUT_ACCEL_LANE_M``.

  * ``accel_lane_length_m > 0``: ``merge`` has ``main_lanes + 1`` lanes. Lane 0 is the acceleration
    lane (the ramp lane continues into it; marked ``acceleration="1"`` in the net); lane ``k + 1``
    continues main lane ``k``. Lane 0 has no successor: it ends at ``merge_end``, so ramp cars must
    change lanes into lane 1 before then. ``merge_point`` is a ``priority`` node without conflicts
    (every incoming lane has its own outgoing lane).
  * ``accel_lane_length_m == 0``: ``merge_point`` is a ``zipper`` node where the ramp lane and main
    lane 0 both continue into ``merge`` lane 0, and drivers alternate (a ``priority`` node would
    starve the ramp at realistic main-road flows). ``merge`` is then a short edge with
    ``main_lanes`` lanes that only exists so that every network has the same routes (see
    ``MAIN_ROUTE_EDGES`` and ``RAMP_ROUTE_EDGES``).

- ``main_out`` (``main_lanes`` lanes, ``main_downstream_length_m``) runs from ``merge_end`` to
  ``main_end`` (x = L_end = L_up + L_merge + L_down). Throughput is counted here.

The spec's lengths are node-to-node distances. SUMO cuts each edge where the junction area begins,
so lane lengths in the ``.net.xml`` are a little shorter; at a zipper merge the junction (the
physical conflict area of the two converging lanes) starts roughly W / tan(ramp_angle) before the
merge point (13.7 m at 15 deg, 38 m at 5 deg). Read exact lane lengths from the built network with
sumolib.

The module is also a command-line tool: ``python -m sumo_pcbf.sumo.networks build [NAME ...]``
(the same as ``sumo-pcbf network build``).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import numbers
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from .._data import shipped_dir

__all__ = [
    "ACCEL_LANE_INDEX",
    "EDGE_MAIN_IN",
    "EDGE_MAIN_OUT",
    "EDGE_MERGE",
    "EDGE_RAMP",
    "LANE_WIDTH_M",
    "MAIN_ROUTE_EDGES",
    "MERGE_EDGE_LENGTH_WITHOUT_ACCEL_LANE_M",
    "NETCONVERT_OPTIONS",
    "NODE_MAIN_END",
    "NODE_MAIN_START",
    "NODE_MERGE_END",
    "NODE_MERGE_POINT",
    "NODE_RAMP_START",
    "RAMP_ROUTE_EDGES",
    "SHIPPED",
    "NetworkSpec",
    "add_network_arguments",
    "build_network",
    "find_netconvert",
    "network_command",
    "shipped_networks_dir",
    "write_plain_xml",
]

# --- Fixed ids shared by every network --------------------------------------------------------
EDGE_MAIN_IN = "main_in"
EDGE_RAMP = "ramp"
EDGE_MERGE = "merge"
EDGE_MAIN_OUT = "main_out"

NODE_MAIN_START = "main_start"
NODE_RAMP_START = "ramp_start"
NODE_MERGE_POINT = "merge_point"
NODE_MERGE_END = "merge_end"
NODE_MAIN_END = "main_end"

MAIN_ROUTE_EDGES: tuple[str, ...] = (EDGE_MAIN_IN, EDGE_MERGE, EDGE_MAIN_OUT)
RAMP_ROUTE_EDGES: tuple[str, ...] = (EDGE_RAMP, EDGE_MERGE, EDGE_MAIN_OUT)

# Index of the acceleration lane on the ``merge`` edge (only when accel_lane_length_m > 0).
ACCEL_LANE_INDEX = 0

# --- Geometry constants -----------------------------------------------------------------------
# SUMO's default lane width, written explicitly so that the geometry does not depend on defaults.
LANE_WIDTH_M = 3.2
# Length of the ``merge`` edge when there is no acceleration lane: just enough for a clean edge
# downstream of the zipper junction (which reaches about 2 m past the merge point).
MERGE_EDGE_LENGTH_WITHOUT_ACCEL_LANE_M = 20.0
# Shorter edges get swallowed by SUMO's junction areas (up to ~40 m at a 5 deg zipper merge).
MIN_EDGE_LENGTH_M = 50.0
# Below 5 deg the converging lanes overlap over a very long zipper junction; above 45 deg the
# merge is no longer a motorway-style on-ramp.
MIN_RAMP_ANGLE_DEG = 5.0
MAX_RAMP_ANGLE_DEG = 45.0

# Every option besides the file names, in the order passed to netconvert. The defaults already
# leave out traffic lights, junction joining and ramp guessing; the inputs name everything else.
NETCONVERT_OPTIONS: tuple[str, ...] = (
    # Keep the coordinates exactly as written (without it netconvert shifts the network).
    "--offset.disable-normalization",
    # One-way road: no U-turn connections at the dead ends.
    "--no-turnarounds",
)
REQUIRED_SUMO_VERSION = "1.28.0"
_INSTALL_HINT = f"pip install eclipse-sumo=={REQUIRED_SUMO_VERSION}"
# Single separators only: the name ends up in XML comments, where "--" is not allowed.
_NAME_PATTERN = re.compile(r"[A-Za-z0-9]+(?:[_.-][A-Za-z0-9]+)*")
# netconvert starts its output with "<!-- generated on <timestamp> by Eclipse SUMO netconvert ...";
# the timestamp is the only part that changes between builds.
_TIMESTAMP_HEADER = re.compile(r"<!-- generated on \S+ by ")


@dataclass(frozen=True)
class NetworkSpec:
    """Parameters of one on-ramp merge network (see the module docstring for the geometry).

    Attributes:
        name: Network name, used for the file names ``<name>.net.xml`` etc.: letters and digits,
            optionally joined by single ``_``, ``-`` or ``.``.
        main_lanes: Number of main-road lanes (>= 1) upstream and downstream of the merge.
        main_upstream_length_m: Length of ``main_in`` in m, from ``main_start`` to ``merge_point``.
        main_downstream_length_m: Length of ``main_out`` in m, from ``merge_end`` to ``main_end``.
        ramp_length_m: Length of ``ramp`` in m, from ``ramp_start`` to the merge point.
        ramp_angle_deg: Angle between ramp and main road in degrees, in [5, 45].
        accel_lane_length_m: Length of the acceleration lane in m (the ``merge`` edge). 0 means no
            acceleration lane: the ramp joins main lane 0 at a zipper merge point. Otherwise >= 50.
        main_speed_mps: Speed limit of the main road and of the ``merge`` edge (including the
            acceleration lane, where ramp cars should reach main-road speed) in m/s.
        ramp_speed_mps: Speed limit of the ramp in m/s.
    """

    name: str
    main_lanes: int
    main_upstream_length_m: float
    main_downstream_length_m: float
    ramp_length_m: float
    ramp_angle_deg: float
    accel_lane_length_m: float
    main_speed_mps: float
    ramp_speed_mps: float

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not _NAME_PATTERN.fullmatch(self.name):
            raise ValueError(
                f"name must be letters and digits, optionally joined by single '_', '-' or '.', "
                f"got {self.name!r}"
            )
        if (
            isinstance(self.main_lanes, bool)
            or not isinstance(self.main_lanes, numbers.Integral)
            or self.main_lanes < 1
        ):
            raise ValueError(f"main_lanes must be an integer >= 1, got {self.main_lanes!r}")
        object.__setattr__(self, "main_lanes", int(self.main_lanes))
        for field_name in (
            "main_upstream_length_m",
            "main_downstream_length_m",
            "ramp_length_m",
            "ramp_angle_deg",
            "accel_lane_length_m",
            "main_speed_mps",
            "ramp_speed_mps",
        ):
            value = getattr(self, field_name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
                raise ValueError(f"{field_name} must be a finite number, got {value!r}")
            # Store plain floats: the spec's repr goes into the plain XML's header comment, which
            # must not depend on whether a caller passed 300, 300.0 or numpy.float64(300).
            object.__setattr__(self, field_name, float(value))
        for field_name in ("main_upstream_length_m", "main_downstream_length_m", "ramp_length_m"):
            value = getattr(self, field_name)
            if value < MIN_EDGE_LENGTH_M:
                raise ValueError(f"{field_name} must be >= {MIN_EDGE_LENGTH_M:g} m, got {value!r}")
        if not MIN_RAMP_ANGLE_DEG <= self.ramp_angle_deg <= MAX_RAMP_ANGLE_DEG:
            raise ValueError(
                f"ramp_angle_deg must be in [{MIN_RAMP_ANGLE_DEG:g}, {MAX_RAMP_ANGLE_DEG:g}] deg, "
                f"got {self.ramp_angle_deg!r}"
            )
        if self.accel_lane_length_m != 0.0 and self.accel_lane_length_m < MIN_EDGE_LENGTH_M:
            raise ValueError(
                f"accel_lane_length_m must be 0 (no acceleration lane) or >= "
                f"{MIN_EDGE_LENGTH_M:g} m, got {self.accel_lane_length_m!r}"
            )
        for field_name in ("main_speed_mps", "ramp_speed_mps"):
            value = getattr(self, field_name)
            if value <= 0.0:
                raise ValueError(f"{field_name} must be > 0 m/s, got {value!r}")

    # --- Derived geometry -------------------------------------------------------------------
    @property
    def has_accel_lane(self) -> bool:
        """Whether the ramp continues into an acceleration lane (else: zipper merge point)."""
        return self.accel_lane_length_m > 0.0

    @property
    def merge_lanes(self) -> int:
        """Number of lanes of the ``merge`` edge."""
        return self.main_lanes + 1 if self.has_accel_lane else self.main_lanes

    @property
    def merge_edge_length_m(self) -> float:
        """Node-to-node length of the ``merge`` edge in m."""
        if self.has_accel_lane:
            return self.accel_lane_length_m
        return MERGE_EDGE_LENGTH_WITHOUT_ACCEL_LANE_M

    @property
    def merge_point_xy_m(self) -> tuple[float, float]:
        """Position of node ``merge_point`` (where the ramp meets the main road) in m."""
        return (self.main_upstream_length_m, 0.0)

    @property
    def merge_end_x_m(self) -> float:
        """x of node ``merge_end`` in m (end of the acceleration lane, if any)."""
        return self.main_upstream_length_m + self.merge_edge_length_m

    @property
    def main_end_x_m(self) -> float:
        """x of node ``main_end`` (downstream end of the main road) in m."""
        return self.merge_end_x_m + self.main_downstream_length_m

    @property
    def ramp_end_xy_m(self) -> tuple[float, float]:
        """Last point of the ramp's reference line (the left border of its lane) in m.

        Chosen so that the ramp's lane centre ends on the centre of ``merge`` lane 0: the
        acceleration lane if there is one, else main lane 0.
        """
        angle_rad = math.radians(self.ramp_angle_deg)
        target_lane_centre_y_m = -(self.merge_lanes - 0.5) * LANE_WIDTH_M
        half_width_m = 0.5 * LANE_WIDTH_M
        # The lane centre lies half a lane width to the right of the reference line.
        return (
            self.main_upstream_length_m - half_width_m * math.sin(angle_rad),
            target_lane_centre_y_m + half_width_m * math.cos(angle_rad),
        )

    @property
    def ramp_start_xy_m(self) -> tuple[float, float]:
        """Position of node ``ramp_start`` in m: ``ramp_length_m`` back along the ramp's angle."""
        angle_rad = math.radians(self.ramp_angle_deg)
        end_x_m, end_y_m = self.ramp_end_xy_m
        return (
            end_x_m - self.ramp_length_m * math.cos(angle_rad),
            end_y_m - self.ramp_length_m * math.sin(angle_rad),
        )

    def replace(self, **changes: object) -> NetworkSpec:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)


SHIPPED: dict[str, NetworkSpec] = {
    # The paper's geometry: single-lane main road and single-lane ramp meeting at a merge point.
    "merge_1lane": NetworkSpec(
        name="merge_1lane",
        main_lanes=1,
        main_upstream_length_m=300.0,
        main_downstream_length_m=300.0,
        ramp_length_m=300.0,
        ramp_angle_deg=15.0,
        accel_lane_length_m=0.0,
        main_speed_mps=25.0,
        ramp_speed_mps=25.0,
    ),
    # A realistic motorway on-ramp: 120 km/h two-lane main road, 250 m acceleration lane.
    "onramp_2lane": NetworkSpec(
        name="onramp_2lane",
        main_lanes=2,
        main_upstream_length_m=800.0,
        main_downstream_length_m=600.0,
        ramp_length_m=300.0,
        ramp_angle_deg=15.0,
        accel_lane_length_m=250.0,
        main_speed_mps=120.0 / 3.6,
        ramp_speed_mps=22.0,
    ),
}


# --- Plain XML ----------------------------------------------------------------------------------
def _fmt(value_m: float) -> str:
    # Two decimals, as netconvert writes; "-0.00" would differ from "0.00" for no reason.
    text = f"{value_m:.2f}"
    return "0.00" if text == "-0.00" else text


def _provenance_comment(spec: NetworkSpec) -> str:
    fields = ", ".join(f"{f.name}={getattr(spec, f.name)!r}" for f in dataclasses.fields(spec))
    return (
        f"<!-- Generated by sumo_pcbf.sumo.networks from NetworkSpec({fields}).\n"
        f"     Do not edit: rebuild with `python -m sumo_pcbf.sumo.networks build`. -->\n"
    )


def _nodes_xml(spec: NetworkSpec) -> str:
    ramp_start_x_m, ramp_start_y_m = spec.ramp_start_xy_m
    merge_x_m, merge_y_m = spec.merge_point_xy_m
    merge_point_type = "priority" if spec.has_accel_lane else "zipper"
    # The end nodes get no type: netconvert makes them dead ends.
    rows = [
        f'    <node id="{NODE_MAIN_START}" x="0.00" y="0.00"/>',
        f'    <node id="{NODE_RAMP_START}" x="{_fmt(ramp_start_x_m)}" y="{_fmt(ramp_start_y_m)}"/>',
        f'    <node id="{NODE_MERGE_POINT}" x="{_fmt(merge_x_m)}" y="{_fmt(merge_y_m)}" '
        f'type="{merge_point_type}"/>',
        f'    <node id="{NODE_MERGE_END}" x="{_fmt(spec.merge_end_x_m)}" y="0.00" type="priority"/>',
        f'    <node id="{NODE_MAIN_END}" x="{_fmt(spec.main_end_x_m)}" y="0.00"/>',
    ]
    return "<nodes>\n" + "\n".join(rows) + "\n</nodes>\n"


def _edges_xml(spec: NetworkSpec) -> str:
    main_speed = _fmt(spec.main_speed_mps)
    width = _fmt(LANE_WIDTH_M)
    ramp_start_x_m, ramp_start_y_m = spec.ramp_start_xy_m
    ramp_end_x_m, ramp_end_y_m = spec.ramp_end_xy_m
    # The explicit shape ends the ramp beside the main road instead of at the merge point node
    # (which lies on the main road's left border), so its lane lines up with the lane it feeds.
    ramp_shape = f"{_fmt(ramp_start_x_m)},{_fmt(ramp_start_y_m)} {_fmt(ramp_end_x_m)},{_fmt(ramp_end_y_m)}"
    lines = [
        "<edges>",
        f'    <edge id="{EDGE_MAIN_IN}" from="{NODE_MAIN_START}" to="{NODE_MERGE_POINT}" '
        f'numLanes="{spec.main_lanes}" speed="{main_speed}" width="{width}"/>',
        f'    <edge id="{EDGE_RAMP}" from="{NODE_RAMP_START}" to="{NODE_MERGE_POINT}" '
        f'numLanes="1" speed="{_fmt(spec.ramp_speed_mps)}" width="{width}" '
        f'shape="{ramp_shape}"/>',
    ]
    merge_open = (
        f'    <edge id="{EDGE_MERGE}" from="{NODE_MERGE_POINT}" to="{NODE_MERGE_END}" '
        f'numLanes="{spec.merge_lanes}" speed="{main_speed}" width="{width}"'
    )
    if spec.has_accel_lane:
        lines += [
            merge_open + ">",
            f'        <lane index="{ACCEL_LANE_INDEX}" acceleration="true"/>',
            "    </edge>",
        ]
    else:
        lines.append(merge_open + "/>")
    lines += [
        f'    <edge id="{EDGE_MAIN_OUT}" from="{NODE_MERGE_END}" to="{NODE_MAIN_END}" '
        f'numLanes="{spec.main_lanes}" speed="{main_speed}" width="{width}"/>',
        "</edges>",
    ]
    return "\n".join(lines) + "\n"


def _connections_xml(spec: NetworkSpec) -> str:
    # Explicit lane-to-lane connections: netconvert then guesses none for these edges, so the
    # acceleration lane really ends (no connection from merge lane 0 to main_out).
    shift = 1 if spec.has_accel_lane else 0
    rows = [
        f'    <connection from="{EDGE_RAMP}" to="{EDGE_MERGE}" fromLane="0" toLane="0"/>',
        *(
            f'    <connection from="{EDGE_MAIN_IN}" to="{EDGE_MERGE}" '
            f'fromLane="{lane}" toLane="{lane + shift}"/>'
            for lane in range(spec.main_lanes)
        ),
        *(
            f'    <connection from="{EDGE_MERGE}" to="{EDGE_MAIN_OUT}" '
            f'fromLane="{lane + shift}" toLane="{lane}"/>'
            for lane in range(spec.main_lanes)
        ),
    ]
    return "<connections>\n" + "\n".join(rows) + "\n</connections>\n"


def write_plain_xml(spec: NetworkSpec, directory: str | os.PathLike[str]) -> dict[str, Path]:
    """Write ``<name>.nod.xml``, ``<name>.edg.xml`` and ``<name>.con.xml`` into ``directory``.

    Returns the paths keyed by ``"nodes"``, ``"edges"`` and ``"connections"``. The output depends
    on ``spec`` only (no dates, no paths), so writing twice gives identical files.
    """
    out_dir = Path(directory)
    out_dir.mkdir(parents=True, exist_ok=True)
    header = '<?xml version="1.0" encoding="UTF-8"?>\n' + _provenance_comment(spec)
    contents = {
        "nodes": (f"{spec.name}.nod.xml", _nodes_xml(spec)),
        "edges": (f"{spec.name}.edg.xml", _edges_xml(spec)),
        "connections": (f"{spec.name}.con.xml", _connections_xml(spec)),
    }
    paths: dict[str, Path] = {}
    for kind, (file_name, body) in contents.items():
        path = out_dir / file_name
        # newline="\n": identical bytes on every platform.
        path.write_text(header + body, encoding="utf-8", newline="\n")
        paths[kind] = path
    return paths


# --- netconvert ---------------------------------------------------------------------------------
def find_netconvert() -> Path:
    """Locate the netconvert binary.

    Looks next to the running interpreter (a virtual environment's ``bin/``), then on ``PATH``,
    then inside the ``sumo`` package of the eclipse-sumo wheel.
    """
    executable_name = "netconvert.exe" if os.name == "nt" else "netconvert"
    # No resolve(): a venv's python is a symlink to the base interpreter, but the venv's bin/ is
    # where pip put netconvert.
    beside_interpreter = Path(sys.executable).parent / executable_name
    if beside_interpreter.is_file() and os.access(beside_interpreter, os.X_OK):
        return beside_interpreter
    on_path = shutil.which("netconvert")
    if on_path is not None:
        return Path(on_path)
    try:
        import sumo  # the eclipse-sumo wheel

        sumo_home = Path(sumo.SUMO_HOME)
    except (ImportError, AttributeError):
        sumo_home = None
    if sumo_home is not None:
        in_wheel = sumo_home / "bin" / executable_name
        if in_wheel.is_file():
            return in_wheel
    raise RuntimeError(
        f"netconvert not found (looked beside {sys.executable}, on PATH and in the "
        f"eclipse-sumo package); install SUMO with `{_INSTALL_HINT}`"
    )


def _strip_timestamp(net_xml: str) -> str:
    # Keep netconvert's configuration comment (it names only the relative file names and the
    # options, see build_network) but drop the build time, the one thing that is not reproducible.
    stripped, count = _TIMESTAMP_HEADER.subn("<!-- generated by ", net_xml, count=1)
    if count != 1:
        raise RuntimeError("netconvert output has no 'generated on' header; unexpected version?")
    return stripped


def build_network(spec: NetworkSpec, directory: str | os.PathLike[str]) -> Path:
    """Write the plain XML of ``spec`` into ``directory`` and build ``<name>.net.xml`` there.

    netconvert runs inside ``directory`` with relative file names, so its output names no absolute
    paths, and the timestamp it writes is removed: building twice gives byte-identical files.
    Returns the path of the ``.net.xml``. Raises RuntimeError if netconvert is missing or fails.
    """
    out_dir = Path(directory)
    plain_paths = write_plain_xml(spec, out_dir)
    net_file_name = f"{spec.name}.net.xml"
    command = [
        str(find_netconvert()),
        "--node-files",
        plain_paths["nodes"].name,
        "--edge-files",
        plain_paths["edges"].name,
        "--connection-files",
        plain_paths["connections"].name,
        "--output-file",
        net_file_name,
        *NETCONVERT_OPTIONS,
    ]
    completed = subprocess.run(command, cwd=out_dir, capture_output=True, text=True, check=False, timeout=120)
    net_path = out_dir / net_file_name
    if completed.returncode != 0 or not net_path.is_file():
        message = (completed.stderr or completed.stdout).strip()
        raise RuntimeError(
            f"netconvert failed for network {spec.name!r} (exit {completed.returncode}): {message}"
        )
    text = _strip_timestamp(net_path.read_text(encoding="utf-8"))
    net_path.write_text(text, encoding="utf-8", newline="\n")
    return net_path


# --- Where the shipped networks live -------------------------------------------------------------
def _source_checkout_networks_dir() -> Path | None:
    # sumo_pcbf/sumo/networks.py -> parents[2] is the repository root in a source checkout.
    candidate = Path(__file__).resolve().parents[2] / "networks"
    return candidate if candidate.is_dir() else None


def shipped_networks_dir() -> Path:
    """Folder holding the shipped ``<name>.net.xml`` files (and their plain-XML sources).

    In an installed wheel that is the package data ``sumo_pcbf/data/networks``; in a source
    checkout it is the repository's top-level ``networks/`` folder.
    """
    return shipped_dir("networks")


# --- Command line ---------------------------------------------------------------------------------
class _UsageError(Exception):
    """A bad command line: reported as one line on stderr with exit status 2."""


# One flag per NetworkSpec field except name: (field, flag, metavar, converter).
_FIELD_FLAGS: tuple[tuple[str, str, str, type], ...] = (
    ("main_lanes", "--main-lanes", "N", int),
    ("main_upstream_length_m", "--main-upstream-length-m", "M", float),
    ("main_downstream_length_m", "--main-downstream-length-m", "M", float),
    ("ramp_length_m", "--ramp-length-m", "M", float),
    ("ramp_angle_deg", "--ramp-angle-deg", "DEG", float),
    ("accel_lane_length_m", "--accel-lane-length-m", "M", float),
    ("main_speed_mps", "--main-speed-mps", "MPS", float),
    ("ramp_speed_mps", "--ramp-speed-mps", "MPS", float),
)


def add_network_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``build`` subcommand and its options to ``parser`` (the ``network`` command)."""
    actions = parser.add_subparsers(dest="network_action", metavar="ACTION", required=True)
    build = actions.add_parser(
        "build",
        help="build networks with netconvert",
        description=(
            "Build on-ramp merge networks (plain XML + .net.xml). Without NAME, rebuild every "
            "shipped network. Field flags change the spec of a single NAME; with --name they "
            "create a new network from that shipped base."
        ),
    )
    build.add_argument("names", nargs="*", metavar="NAME", help=f"shipped network(s): {', '.join(SHIPPED)}")
    build.add_argument(
        "--out",
        metavar="DIR",
        default=None,
        help="output folder (default: the source checkout's networks/ folder, i.e. in place)",
    )
    build.add_argument(
        "--name", dest="new_name", metavar="NEWNAME", default=None, help="name of the new network"
    )
    # Values are parsed in network_command, so that a bad value is one clear line, not argparse's
    # usage dump.
    for field_name, flag, metavar, _converter in _FIELD_FLAGS:
        build.add_argument(
            flag,
            dest=field_name,
            metavar=metavar,
            default=None,
            help=f"override NetworkSpec.{field_name}",
        )


def _parse_overrides(args: argparse.Namespace) -> dict[str, int | float]:
    overrides: dict[str, int | float] = {}
    for field_name, flag, _metavar, converter in _FIELD_FLAGS:
        raw = getattr(args, field_name, None)
        if raw is None:
            continue
        try:
            overrides[field_name] = converter(raw)
        except ValueError:
            kind = "an integer" if converter is int else "a number"
            raise _UsageError(f"{flag} expects {kind}, got {raw!r}") from None
    return overrides


def _specs_to_build(args: argparse.Namespace) -> list[NetworkSpec]:
    names: list[str] = list(args.names) or list(SHIPPED)
    unknown = [name for name in names if name not in SHIPPED]
    if unknown:
        raise _UsageError(f"unknown network {unknown[0]!r}; shipped networks are: {', '.join(SHIPPED)}")
    overrides = _parse_overrides(args)
    if not overrides and args.new_name is None:
        return [SHIPPED[name] for name in names]
    if len(args.names) != 1:
        raise _UsageError("field flags and --name need exactly one shipped NAME as the base")
    changes: dict[str, object] = dict(overrides)
    if args.new_name is not None:
        changes["name"] = args.new_name
    try:
        return [SHIPPED[args.names[0]].replace(**changes)]
    except ValueError as error:
        raise _UsageError(str(error)) from None


def _output_dir(args: argparse.Namespace) -> tuple[Path, bool]:
    """The output folder and whether it is the source checkout's shipped folder."""
    checkout = _source_checkout_networks_dir()
    if args.out is not None:
        out_dir = Path(args.out)
        is_shipped = checkout is not None and out_dir.resolve() == checkout
        return out_dir, is_shipped
    if checkout is None:
        raise _UsageError("no source checkout with a networks/ folder here; pass --out DIR")
    return checkout, True


def _build_command(args: argparse.Namespace) -> int:
    try:
        specs = _specs_to_build(args)
        out_dir, is_shipped_dir = _output_dir(args)
        for spec in specs:
            shipped = SHIPPED.get(spec.name)
            if is_shipped_dir and shipped is not None and spec != shipped:
                # Regenerating in place must reproduce the shipped files, never change them.
                raise _UsageError(
                    f"refusing to overwrite shipped network {spec.name!r} with changed "
                    f"parameters; pass --name NEWNAME or --out DIR"
                )
    except _UsageError as error:
        print(f"sumo-pcbf network build: error: {error}", file=sys.stderr)
        return 2
    for spec in specs:
        try:
            net_path = build_network(spec, out_dir)
        except (RuntimeError, OSError, subprocess.SubprocessError) as error:
            print(f"sumo-pcbf network build: error: {error}", file=sys.stderr)
            return 1
        print(net_path)
    return 0


def network_command(args: argparse.Namespace) -> int:
    """Run the ``network`` command parsed by a parser set up with :func:`add_network_arguments`.

    Returns the exit status: 0 on success, 2 for bad arguments (one line on stderr), 1 when
    netconvert fails.
    """
    if args.network_action == "build":
        return _build_command(args)
    print(f"sumo-pcbf network: error: unknown action {args.network_action!r}", file=sys.stderr)
    return 2


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m sumo_pcbf.sumo.networks``."""
    parser = argparse.ArgumentParser(
        prog="python -m sumo_pcbf.sumo.networks",
        description="Build the on-ramp merge networks of sumo-pcbf.",
    )
    add_network_arguments(parser)
    return network_command(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
