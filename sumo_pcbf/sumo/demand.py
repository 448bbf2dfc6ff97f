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

from ..scenario import BASELINE_MODELS, baseline_type_id

__all__ = ["write_baseline_types", "write_detectors", "write_routes"]


def _attrs(pairs: dict[str, object]) -> str:
    return " ".join(f"{k}={quoteattr(str(v))}" for k, v in pairs.items())


def _num(value: float) -> str:
    return repr(float(value))


def _vtype_attrs(vt) -> dict[str, object]:
    """A scenario vType's SUMO attributes (without its id), in the order ``write_routes`` writes."""
    attrs: dict[str, object] = {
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
    return attrs


def write_routes(scenario, path: Path) -> Path:
    """Write the scenario's vehicle types, routes and flows to ``path`` (a ``.rou.xml``)."""
    demand = scenario.demand
    end = scenario.simulation.duration_s
    lines = ["<routes>"]
    for name, vt in demand.vtypes.items():
        lines.append(f"    <vType {_attrs({'id': name, **_vtype_attrs(vt)})}/>")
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


# Attributes of one car-following model that another does not take (SUMO warns or refuses).
_MODEL_ONLY = {"carFollowModel", "sigma", "sigmaStep", "tau", "id", "probability"}


def _declared_vtypes(files: list[Path]) -> dict[str, dict[str, str]]:
    """Every ``<vType>`` of the given SUMO XML files: id -> its attributes (the first one wins)."""
    import xml.etree.ElementTree as ET

    found: dict[str, dict[str, str]] = {}
    for path in files:
        try:
            root = ET.parse(path).getroot()
        except (ET.ParseError, OSError):
            continue  # SUMO itself reports a broken input file
        for node in root.iter("vType"):
            vid = node.get("id")
            if vid and vid not in found:
                found[vid] = dict(node.attrib)
    return found


def write_baseline_types(scenario, files: list[Path], path: Path) -> set[str]:
    """Write, for every vType of the demand, a copy driven by SUMO's ACC or CACC model (controller
    ``sumo-acc`` / ``sumo-cacc``) to the additional file ``path``; returns the copies' ids.

    The copy keeps the vehicle's size, limits, speed distribution and colour; its car-following
    model is SUMO's ``ACC`` / ``CACC`` with SUMO's default gains, and its ``tau`` (the desired time
    gap [s]) is ``nominal.time_gap_s``, the gap the P-CBF nominal keeps, so that a study compares
    controllers at one time gap. SUMO's ``DEFAULT_VEHTYPE`` gets a copy too.
    """
    controller = scenario.control.controller
    model = BASELINE_MODELS[controller]
    types = _declared_vtypes(files)
    for name, vt in scenario.demand.vtypes.items():
        # The copy's colour and car-following model are its own (below).
        types.setdefault(name, {k: v for k, v in _vtype_attrs(vt).items() if k != "color"})
    types.setdefault("DEFAULT_VEHTYPE", {})
    lines = ["<additional>"]
    ids = set()
    for vtype, attrs in types.items():
        copy = {"id": baseline_type_id(vtype, controller)}
        copy.update({k: v for k, v in attrs.items() if k not in _MODEL_ONLY})
        copy["carFollowModel"] = model
        copy["tau"] = _num(scenario.nominal.time_gap_s)
        copy["color"] = "0,160,255"
        lines.append(f"    <vType {_attrs(copy)}/>")
        ids.add(copy["id"])
    lines.append("</additional>")
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return ids
