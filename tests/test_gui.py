"""``--gui``: sumo-gui under a virtual screen (Xvfb) runs a short scenario with the controller through
TraCI, safely, and its own screenshot shows controlled (blue) and SUMO-driven (yellow) vehicles."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from invariants import Checks

pytestmark = [pytest.mark.sumo, pytest.mark.slow]

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "docs" / "gui"))


@pytest.fixture
def virtual_screen(monkeypatch):
    """An Xvfb display for this test (skipped without Debian's ``xvfb``)."""
    if shutil.which("Xvfb") is None:
        pytest.skip("no Xvfb: install Debian's xvfb package to test sumo-gui")
    for number in range(90, 110):
        if not Path(f"/tmp/.X{number}-lock").exists():
            break
    proc = subprocess.Popen(
        ["Xvfb", f":{number}", "-screen", "0", "1600x900x24", "-nolisten", "tcp"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    deadline = time.monotonic() + 20
    while not Path(f"/tmp/.X11-unix/X{number}").exists():
        assert proc.poll() is None and time.monotonic() < deadline, "Xvfb did not start"
        time.sleep(0.05)
    monkeypatch.setenv("DISPLAY", f":{number}")
    yield
    proc.terminate()
    proc.wait(10)


def test_gui_run_is_safe_and_its_screenshot_shows_both_kinds_of_vehicle(virtual_screen, tmp_path):
    from screenshot import WINDOW, screenshot_callback

    from sumo_pcbf.runner import run

    shot = tmp_path / "gui.png"
    take = screenshot_callback(shot, 60.0, 0.1)
    checks = Checks()

    def on_sim_step(sim, k):
        take(sim, k)
        checks.on_sim_step(sim, k)

    overrides = ["simulation.duration_s=61", "simulation.warmup_s=5", f"simulation.sumo_args={WINDOW}"]
    result = run(None, gui=True, overrides=overrides, on_sim_step=on_sim_step, on_step=checks.on_step)
    s = result.summary
    assert s["status"] == "ok" and s["cavs_inserted"] > 10
    assert s["collisions"] == s["safe_set_violations"] == 0 and checks.sumo.violations == 0
    assert shot.is_file() and shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    if importlib.util.find_spec("matplotlib") is None:
        pytest.skip("matplotlib (extra 'plot') reads the screenshot's pixels")
    import matplotlib.image

    rgb = matplotlib.image.imread(shot)[..., :3]
    blue = (rgb[..., 2] > 0.8) & (rgb[..., 0] < 0.2) & (np.abs(rgb[..., 1] - 160 / 255) < 0.15)
    yellow = (rgb[..., 0] > 0.8) & (rgb[..., 1] > 0.8) & (rgb[..., 2] < 0.2)
    assert blue.sum() > 20 and yellow.sum() > 20, (int(blue.sum()), int(yellow.sum()))
