"""Where SUMO puts a vehicle that changes lanes, against :func:`sumo_pcbf.cosim.landed_pose`.

The lane-change gate checks a change with the ego where SUMO will report it afterwards. A change
made while the back is still on the lane before (the first vehicle length after a junction) leaves
the body slanted across both lanes: SUMO reports the front on the target lane and the angle from
the back, which stays where it was. These tests make SUMO do such a change, on a bend and on a
straight continuation, and compare the pose it reports with the prediction.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from sumo_pcbf.cosim import landed_pose
from sumo_pcbf.sumo.geometry import LaneGeometry
from sumo_pcbf.sumo.networks import find_netconvert

LENGTH_M = 5.0

_NODES = """<nodes>
    <node id="n0" x="0" y="0"/>
    <node id="n1" x="100" y="0" type="priority"/>
    <node id="n2" x="{x2:.3f}" y="{y2:.3f}"/>
</nodes>
"""
_EDGES = """<edges>
    <edge id="a" from="n0" to="n1" numLanes="1" speed="20"/>
    <edge id="b" from="n1" to="n2" numLanes="2" speed="20"/>
</edges>
"""
_CONNECTIONS = """<connections>
    <connection from="a" to="b" fromLane="0" toLane="0"/>
</connections>
"""
_ROUTES = f"""<routes>
    <vType id="car" length="{LENGTH_M}" minGap="2.5"/>
    <vehicle id="ego" type="car" depart="0" departPos="60" departSpeed="10">
        <route edges="a b"/>
    </vehicle>
</routes>
"""

# Runs in its own process (libsumo allows one simulation per process). argv: net, routes, stop_at.
# The ego is stopped with its front ``stop_at`` metres into edge b's lane 0, then told to change to
# lane 1: SUMO makes the change standing, so the lane position does not move.
_CHANGE = """
import json, math, sys
import libsumo
net, routes, stop_at = sys.argv[1], sys.argv[2], float(sys.argv[3])
libsumo.start(["sumo", "-n", net, "-r", routes, "--step-length", "0.1", "--no-step-log",
               "--no-warnings"])
V = libsumo.vehicle

def pose():
    x, y = V.getPosition("ego")
    a = math.radians(V.getAngle("ego"))  # SUMO: degrees clockwise from north
    return dict(lane=V.getLaneID("ego"), lanepos=V.getLanePosition("ego"), front=[x, y],
                heading=[math.sin(a), math.cos(a)])

for _ in range(400):
    libsumo.simulationStep()
    if V.getLaneID("ego") == "b_0" and V.getLanePosition("ego") + 10.0 * 0.1 >= stop_at:
        break
V.setSpeedMode("ego", 0)
V.setSpeed("ego", 0.0)
for _ in range(3):
    libsumo.simulationStep()
before = pose()
V.changeLane("ego", 1, 10.0)
libsumo.simulationStep()
after = pose()
libsumo.close()
print(json.dumps(dict(before=before, after=after)))
"""


def _network(tmp_path: Path, bend_deg: float) -> Path:
    a = math.radians(bend_deg)
    (tmp_path / "n.nod.xml").write_text(_NODES.format(x2=100 + 200 * math.cos(a), y2=200 * math.sin(a)))
    (tmp_path / "n.edg.xml").write_text(_EDGES)
    (tmp_path / "n.con.xml").write_text(_CONNECTIONS)
    net = tmp_path / "n.net.xml"
    subprocess.run(
        [str(find_netconvert()), "-n", "n.nod.xml", "-e", "n.edg.xml", "-x", "n.con.xml", "-o", net.name,
         "--no-turnarounds", "--no-warnings"],
        cwd=tmp_path, check=True, capture_output=True,
    )  # fmt: skip
    return net


def _centre(front, heading) -> np.ndarray:
    return np.asarray(front) - 0.5 * LENGTH_M * np.asarray(heading)


@pytest.mark.parametrize(("bend_deg", "stop_at"), [(20.0, 2.0), (-15.0, 3.0), (0.0, 2.0), (20.0, 9.0)])
def test_the_predicted_pose_after_a_change_is_where_sumo_reports_it(tmp_path, bend_deg, stop_at):
    net = _network(tmp_path, bend_deg)
    routes = tmp_path / "r.rou.xml"
    routes.write_text(_ROUTES)
    done = subprocess.run(
        [sys.executable, "-c", _CHANGE, str(net), str(routes), str(stop_at)],
        check=True, capture_output=True, text=True,
    )  # fmt: skip
    seen = json.loads(done.stdout.strip().splitlines()[-1])
    before, after = seen["before"], seen["after"]
    assert (before["lane"], after["lane"]) == ("b_0", "b_1")
    assert after["lanepos"] == pytest.approx(before["lanepos"], abs=1e-9)
    assert (before["lanepos"] < LENGTH_M) == (stop_at < LENGTH_M)

    geometry = LaneGeometry.from_net(net, ["b_1"])
    front, lane_heading = geometry.locate([0], [after["lanepos"]])
    centre, heading = landed_pose(
        front, lane_heading, np.array([before["lanepos"]]), np.array([LENGTH_M]),
        _centre(before["front"], before["heading"])[None, :], np.array([before["heading"]]),
    )  # fmt: skip
    reported = _centre(after["front"], after["heading"])
    assert np.linalg.norm(front[0] - after["front"]) < 0.01
    # Measured: 0.4 mm to 3 cm and at most 0.7 degrees on the bends (the back's place on the
    # curved junction lane), against 1.1-1.4 m for the body straight on the target lane.
    assert np.linalg.norm(centre[0] - reported) < 0.05
    assert np.degrees(np.arccos(np.clip(heading[0] @ after["heading"], -1, 1))) < 1.0
    if stop_at < LENGTH_M:  # the slant the prediction is for: the straight one would be off
        straight = front[0] - 0.5 * LENGTH_M * lane_heading[0]
        assert np.linalg.norm(straight - reported) > 0.3


finite = st.floats(-1e3, 1e3, allow_nan=False)
angle = st.floats(-math.pi, math.pi)


@given(finite, finite, angle, angle, st.floats(0.0, 30.0), st.floats(2.0, 20.0), st.floats(-4.0, 4.0))
def test_the_landed_body_is_a_vehicle_length_long_and_straight_once_the_back_is_on_the_lane(
    x, y, lane_angle, angle_now, lanepos, length, lateral
):
    lane_heading = np.array([[math.cos(lane_angle), math.sin(lane_angle)]])
    heading = np.array([[math.cos(angle_now), math.sin(angle_now)]])
    front = np.array([[x, y]])
    normal = np.array([[-lane_heading[0, 1], lane_heading[0, 0]]])
    centre_now = front - lateral * normal - 0.5 * length * heading
    centre, body = landed_pose(
        front, lane_heading, np.array([lanepos]), np.array([length]), centre_now, heading
    )
    assert np.linalg.norm(body[0]) == pytest.approx(1.0)
    assert np.linalg.norm(front[0] - centre[0]) == pytest.approx(0.5 * length)
    if lanepos >= length:
        np.testing.assert_allclose(centre, front - 0.5 * length * lane_heading, atol=1e-9)
        np.testing.assert_allclose(body, lane_heading, atol=1e-12)
    else:  # the body points from where the back is now to the landed front
        back_now = centre_now - 0.5 * length * heading
        towards = front[0] - back_now[0]
        if np.linalg.norm(towards) > 1e-6:
            np.testing.assert_allclose(body[0], towards / np.linalg.norm(towards), atol=1e-9)
