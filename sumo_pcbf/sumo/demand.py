"""SUMO input files generated from a scenario: vehicle types, routes and flows; throughput detectors.

Background flows are written as SUMO ``<flow>`` elements, with exponential headways
(``period="exp(rate)"``, rate in veh/s) for random arrivals or ``vehsPerHour`` for regular ones.
Which vehicles are P-CBF controlled is decided by the controller at insertion (see
:func:`sumo_pcbf.cosim.assignment`), so the same files serve every penetration rate and the
background traffic is the same vehicle for vehicle across controllers for a given seed.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

__all__ = ["write_detectors", "write_routes"]


def _attrs(pairs: dict[str, object]) -> str:
    return " ".join(f"{k}={quoteattr(str(v))}" for k, v in pairs.items())


def _num(value: float) -> str:
    return repr(float(value))


def write_routes(scenario, path: Path) -> Path:
    """Write the scenario's vehicle types, routes and flows to ``path`` (a ``.rou.xml``)."""
    demand = scenario.demand
    end = scenario.simulation.duration_s
    lines = ["<routes>"]
    for name, vt in demand.vtypes.items():
        attrs = {
            "id": name,
            "length": _num(vt.length_m),
            "minGap": _num(vt.min_gap_m),
            "accel": _num(vt.accel_mps2),
            "decel": _num(vt.decel_mps2),
            "emergencyDecel": _num(vt.emergency_decel_mps2),
            "maxSpeed": _num(vt.max_speed_mps),
            "sigma": _num(vt.sigma),
            "tau": _num(vt.tau_s),
            "speedFactor": _num(vt.speed_factor),
            "speedDev": _num(vt.speed_dev),
            "carFollowModel": vt.car_follow_model,
        }
        if vt.color:
            attrs["color"] = vt.color
        attrs.update({str(k): v for k, v in vt.extra.items()})
        lines.append(f"    <vType {_attrs(attrs)}/>")
    for flow in demand.flows:
        if flow.vehs_per_hour <= 0:
            continue
        lines.append(f"    <route {_attrs({'id': 'route_' + flow.id, 'edges': ' '.join(flow.route)})}/>")
        attrs = {
            "id": flow.id,
            "type": flow.vtype,
            "route": "route_" + flow.id,
            "begin": "0",
            "end": _num(end),
            "departLane": flow.depart_lane,
            "departSpeed": flow.depart_speed,
        }
        if flow.arrivals == "random":
            attrs["period"] = f"exp({flow.vehs_per_hour / 3600.0!r})"
        else:
            attrs["vehsPerHour"] = _num(flow.vehs_per_hour)
        lines.append(f"    <flow {_attrs(attrs)}/>")
    lines.append("</routes>")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def write_detectors(lane_ids: list[str], pos_m: float, output: Path, path: Path) -> Path:
    """E1 induction loops at ``pos_m`` on every lane of the throughput edge, 1 s intervals."""
    lines = ["<additional>"]
    for lane in lane_ids:
        attrs = {
            "id": f"throughput_{lane}",
            "lane": lane,
            "pos": _num(pos_m),
            "period": "1",
            "file": output.name,
        }
        lines.append(f"    <inductionLoop {_attrs(attrs)}/>")
    lines.append("</additional>")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
