"""Regenerate ``docs/gui/onramp.png``: the default scenario in sumo-gui, controlled vehicles blue.

Run from the repository root, on a machine with a screen or under Xvfb (Debian's ``xvfb``):

    xvfb-run -a -s "-screen 0 1600x900x24" .venv/bin/python docs/gui/screenshot.py

It runs ``sumo_pcbf.runner.run(..., gui=True)`` (sumo-gui through TraCI) and takes sumo-gui's own
screenshot of the merge area at t = 120 s. Controlled (P-CBF) vehicles are drawn blue, SUMO's own
drivers in their vType's colour (yellow).
"""

from __future__ import annotations

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "docs" / "gui" / "onramp.png"
SHOT_AT_S = 120.0
# The merge area of networks/onramp_2lane.net.xml: the acceleration lane runs from x = 802 to 1046 m.
CENTRE_XY = (900.0, -10.0)
ZOOM_PERCENT = 450.0
WINDOW = '["--window-size", "1500,520", "--window-pos", "0,0"]'  # simulation.sumo_args


def screenshot_callback(path: Path, at_s: float, dt: float):
    """An ``on_sim_step`` callback that frames the merge area and asks sumo-gui for a screenshot."""
    step = round(at_s / dt)

    def on_sim_step(sim, k: int) -> None:
        if k == 0:
            sim.gui.setOffset("View #0", *CENTRE_XY)
            sim.gui.setZoom("View #0", ZOOM_PERCENT)
        if k == step:
            sim.gui.screenshot("View #0", str(path))

    return on_sim_step


def main() -> int:
    sys.path.insert(0, str(REPO))
    from sumo_pcbf.runner import run

    callback = screenshot_callback(OUT, SHOT_AT_S, 0.1)
    summary = run(
        None,
        gui=True,
        overrides=[f"simulation.duration_s={SHOT_AT_S + 1}", f"simulation.sumo_args={WINDOW}"],
        on_sim_step=callback,
    ).summary
    print(
        f"wrote {OUT.relative_to(REPO)} (collisions {summary['collisions']}, "
        f"controlled vehicles {summary['cavs_inserted']})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
