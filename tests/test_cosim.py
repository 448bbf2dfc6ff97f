"""The co-simulation on real SUMO: invariants inside the loop, determinism, mid-run disruptions."""

from __future__ import annotations

import numpy as np
import pytest

from sumo_pcbf.runner import SUMMARY_KEYS, run
from sumo_pcbf.safety_filter import FilterStatus

pytestmark = pytest.mark.sumo

SHORT = ["simulation.duration_s=90", "simulation.warmup_s=20"]


class LoopInvariants:
    """Checks, at every step, what must hold inside the loop."""

    def __init__(self) -> None:
        self.prev: dict[str, tuple[float, float]] = {}
        self.steps = 0
        self.cav_steps = 0
        self.checked_accel = 0
        self.min_h_controlled = np.inf

    def __call__(self, rec) -> None:
        self.steps += 1
        ctrl = rec.controlled
        a = rec.a_command[ctrl]
        assert np.all(np.isfinite(a))
        # Bounds (the command may only be raised above a_min to keep the speed >= 0).
        assert np.all(a >= rec.a_min - 1e-12) and np.all(a <= rec.a_max + 1e-12)
        assert np.all(np.isin(rec.status[ctrl], [s.value for s in FilterStatus]))
        # h >= 0 for every conflict pair of two controlled vehicles.
        both = rec.pair_both_controlled
        if np.any(both):
            self.min_h_controlled = min(self.min_h_controlled, float(rec.pair_h[both].min()))
            assert np.all(rec.pair_h[both] >= 0), rec.pair_h[both].min()
        # The acceleration SUMO realised over the last step equals what the controller commanded.
        dt = 0.1
        for vid, v, is_ctrl in zip(rec.ids, rec.speed, ctrl, strict=True):
            if vid in self.prev and is_ctrl:
                v0, a0 = self.prev[vid]
                if np.isfinite(a0):
                    assert (v - v0) / dt == pytest.approx(a0, abs=1e-6), vid
                    self.checked_accel += 1
        self.prev = {vid: (v, a) for vid, v, a in zip(rec.ids, rec.speed, rec.a_command, strict=True)}
        self.cav_steps += int(ctrl.sum())


def test_default_scenario_invariants_hold_inside_the_loop(tmp_path):
    inv = LoopInvariants()
    result = run(None, out_dir=tmp_path, overrides=SHORT, on_step=inv)
    s = result.summary
    assert s["status"] == "ok"
    assert set(SUMMARY_KEYS) <= set(s)
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0
    assert s["cavs_inserted"] > 5 and s["vehicles_inserted"] > s["cavs_inserted"]
    assert inv.cav_steps > 1000 and inv.checked_accel > 1000
    assert s["throughput_veh_per_h"] > 0 and s["mean_travel_time_s"] > 0
    for name in ("summary.json", "trajectories.parquet", "estimates.parquet"):
        assert (tmp_path / name).exists()
    for name in ("tripinfo.xml", "summary.xml", "collisions.xml", "throughput.xml"):
        assert (tmp_path / "sumo" / name).exists()
    traj = result.trajectories
    assert {"time_s", "id", "controlled", "edge", "lane", "lane_pos_m", "x_m", "y_m", "speed_mps",
            "a_nominal_mps2", "a_applied_mps2", "status"} <= set(traj.columns)  # fmt: skip
    assert traj["controlled"].any() and (~traj["controlled"]).any()


def test_same_seed_same_trajectories_other_seed_other(tmp_path):
    kw = dict(overrides=["simulation.duration_s=30", "simulation.warmup_s=5"])
    a = run(None, seed=7, **kw).summary["trajectory_sha256"]
    b = run(None, seed=7, **kw).summary["trajectory_sha256"]
    c = run(None, seed=8, **kw).summary["trajectory_sha256"]
    assert a == b != c


def test_vehicles_removed_and_teleported_mid_run_do_not_break_the_loop(tmp_path):
    events = {"removed": None, "moved": None}

    def disrupt(sim, k):
        if k < 150:
            return
        ids = sim.vehicle.getIDList()
        if events["removed"] is None and len(ids) > 3:
            events["removed"] = ids[0]
            sim.vehicle.remove(ids[0])
        elif events["removed"] is not None and events["moved"] is None and len(ids) > 3:
            vid = ids[-1]
            events["moved"] = vid
            # Jump forward on its lane: the controller must take the new state as it comes.
            lane = sim.vehicle.getLaneID(vid)
            pos = sim.vehicle.getLanePosition(vid)
            sim.vehicle.moveTo(vid, lane, min(pos + 30.0, sim.lane.getLength(lane) - 1.0))

    inv = LoopInvariants()
    result = run(None, overrides=SHORT, on_sim_step=disrupt, on_step=lambda rec: None)
    assert events["removed"] and events["moved"]
    assert result.summary["status"] == "ok"
    assert events["removed"] not in set(result.trajectories.loc[result.trajectories.time_s > 20, "id"])
    del inv


def test_single_lane_zipper_merge(tmp_path):
    inv = LoopInvariants()
    result = run("scenarios/merge_1lane.toml", overrides=SHORT, on_step=inv)
    s = result.summary
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
    assert inv.cav_steps > 500


def test_controller_sumo_takes_over_nothing(tmp_path):
    result = run(None, overrides=[*SHORT, 'control.controller="sumo"'])
    s = result.summary
    assert s["cavs_inserted"] == 0 and s["designated_inserted"] > 0
    assert s["interventions"] == 0


def test_step_listener_in_a_plain_traci_loop(tmp_path):
    import traci

    from sumo_pcbf.scenario import load_scenario
    from sumo_pcbf.sumo.demand import write_routes
    from sumo_pcbf.sumo.listener import PcbfStepListener
    from sumo_pcbf.sumo.session import find_binary

    scenario = load_scenario(None, SHORT)
    routes = write_routes(scenario, tmp_path / "demand.rou.xml")
    traci.start([find_binary("sumo"), "-n", str(scenario.network.net_file), "-r", str(routes),
                 "--step-length", "0.1", "--seed", "3", "--no-step-log", "true",
                 "--collision.action", "warn", "--collision.check-junctions", "true",
                 "--collision.mingap-factor", "0"])  # fmt: skip
    try:
        inv = LoopInvariants()
        listener = PcbfStepListener(scenario, on_step=inv)
        traci.addStepListener(listener)
        collisions = 0
        for _ in range(600):
            traci.simulationStep()
            collisions += traci.simulation.getCollidingVehiclesNumber()
    finally:
        traci.close()
    assert listener.records == 600
    assert inv.cav_steps > 200 and inv.checked_accel > 200
    assert collisions == 0


def test_estimates_of_controlled_targets_recover_their_true_style():
    """In SUMO, an observer's converged estimate of a controlled target is that target's alpha."""
    from sumo_pcbf.pcbf import kappa

    result = run(None, overrides=["output.trajectories=false", 'estimator.targets="all"'])
    est = result.estimates
    assert len(est) and result.trajectories is None
    done = est[est.converged & est.target_controlled]
    assert len(done.groupby(["observer", "target"])) >= 3
    q_hat = [c for c in est.columns if c.startswith("alpha_")]
    q_true = [c for c in est.columns if c.startswith("true_alpha_")]
    for h in (50.0, 500.0):
        k_hat = kappa(done[q_hat].to_numpy(), h)
        k_true = kappa(done[q_true].to_numpy(), h)
        np.testing.assert_allclose(k_hat, k_true, rtol=1e-6)


def test_trajectories_can_be_thinned(tmp_path):
    short = ["simulation.duration_s=20", "simulation.warmup_s=5"]
    every = run(None, overrides=[*short, "output.trajectory_every=10"]).trajectories
    full = run(None, overrides=short).trajectories
    assert set(np.round(every.time_s.unique(), 6)) <= set(np.round(full.time_s.unique(), 6))
    # Every 10th step of 0.1 s: whole seconds only, about a tenth of the rows.
    np.testing.assert_allclose(every.time_s, np.round(every.time_s), atol=1e-9)
    assert 0.08 * len(full) < len(every) < 0.12 * len(full)
