"""The co-simulation on real SUMO: invariants inside the loop, determinism, mid-run disruptions."""

from __future__ import annotations

import numpy as np
import pytest
from invariants import Checks

from sumo_pcbf.runner import SUMMARY_KEYS, run

pytestmark = pytest.mark.sumo

SHORT = ["simulation.duration_s=90", "simulation.warmup_s=20"]


def test_default_scenario_invariants_hold_inside_the_loop(tmp_path):
    checks = Checks()
    result = run(None, out_dir=tmp_path, overrides=SHORT, **checks.kwargs())
    inv = checks.loop
    s = result.summary
    assert s["status"] == "ok"
    assert set(SUMMARY_KEYS) <= set(s)
    assert s["collisions"] == 0
    assert s["safe_set_violations"] == 0
    assert s["cavs_inserted"] > 5 and s["vehicles_inserted"] > s["cavs_inserted"]
    assert inv.cav_steps > 1000 and inv.checked_accel > 1000
    # The audit and a brute-force all-pairs check from SUMO's positions agree step by step.
    assert checks.sumo.pair_checks > 1000 and checks.sumo.violations == 0
    assert checks.audit_unsafe == checks.sumo.unsafe_steps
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

    checks = Checks()

    def both(sim, k):
        checks.on_sim_step(sim, k)
        disrupt(sim, k)

    result = run(None, overrides=SHORT, on_sim_step=both, on_step=checks.on_step)
    assert events["removed"] and events["moved"]
    assert result.summary["status"] == "ok"
    assert result.summary["collisions"] == 0 and checks.loop.checked_accel > 1000
    assert events["removed"] not in set(result.trajectories.loc[result.trajectories.time_s > 20, "id"])


def test_single_lane_zipper_merge(tmp_path):
    checks = Checks()
    result = run("scenarios/merge_1lane.toml", overrides=SHORT, **checks.kwargs())
    s = result.summary
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
    assert checks.loop.cav_steps > 500 and checks.sumo.violations == 0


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
        checks = Checks()
        listener = PcbfStepListener(scenario, on_step=checks.on_step)
        traci.addStepListener(listener)
        collisions = 0
        for k in range(600):
            traci.simulationStep()
            collisions += traci.simulation.getCollidingVehiclesNumber()
            checks.on_sim_step(traci, k)  # SUMO's own positions, every pair
    finally:
        traci.close()
    assert listener.records == 600
    assert checks.loop.cav_steps > 200 and checks.loop.checked_accel > 200
    assert collisions == 0 and checks.sumo.violations == 0 and checks.sumo.pair_checks > 1000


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


def test_both_filter_backends_drive_the_default_scenario_alike():
    """exact and osqp share one infeasibility policy: the same status at every vehicle-step of the
    default scenario and accelerations within 1e-6 (so the same vehicles, step by step)."""
    runs = {}
    for backend in ("exact", "osqp"):
        steps = []
        overrides = [f'control.backend="{backend}"', "output.trajectories=false"]  # the whole 300 s
        s = run(None, overrides=overrides, on_step=lambda rec, steps=steps: steps.append(rec)).summary
        runs[backend] = (steps, s)
    (exact, s_exact), (osqp, s_osqp) = runs["exact"], runs["osqp"]
    assert len(exact) == len(osqp) == 3000
    assert s_exact["infeasible_steps"] == s_osqp["infeasible_steps"] > 0  # the policy was exercised
    for a, b in zip(exact, osqp, strict=True):
        assert a.ids == b.ids
        np.testing.assert_array_equal(a.status, b.status)
        np.testing.assert_allclose(a.a_command, b.a_command, atol=1e-6, equal_nan=True)


def test_step_listener_on_a_users_sumocfg_follows_its_ballistic_update():
    """The README's TraCI example: a user's .sumocfg (0.4 s, ballistic) with the listener."""
    import sumolib
    import traci

    from sumo_pcbf.scenario import load_scenario
    from sumo_pcbf.sumo.listener import PcbfStepListener

    config = "networks/real/i24_nashville/i24_nashville.sumocfg"
    traci.start([sumolib.checkBinary("sumo"), "-c", config, "--end", "60", "--no-step-log", "true"])
    try:
        checks = Checks(dt=0.4)
        listener = PcbfStepListener(load_scenario(None, sumocfg=config), on_step=checks.on_step)
        traci.addStepListener(listener)
        collisions, k = 0, 0
        while traci.simulation.getMinExpectedNumber() > 0 and traci.simulation.getTime() < 60:
            traci.simulationStep()
            collisions += traci.simulation.getCollidingVehiclesNumber()
            checks.on_sim_step(traci, k)
            k += 1
    finally:
        traci.close()
    assert listener.controller.ballistic and listener.controller.dt == 0.4
    inv = checks.loop
    assert listener.records >= 140 and inv.cav_steps > 100 and inv.checked_accel > 100
    assert collisions == 0 and checks.sumo.violations == 0


NOISY = ["observation.position_noise_m=0.05", "observation.speed_noise_mps=0.05"]


@pytest.mark.parametrize(
    "observation",
    [NOISY, [*NOISY, "observation.latency_s=0.1", "observation.dropout=0.1"]],
    ids=["noise", "noise-latency-dropout"],
)
def test_noisy_late_and_lost_messages_keep_the_true_state_safe(observation):
    """With the default scenario's traffic perceived through noisy, late and lost messages, the
    rows' margin keeps the *true* state safe: the audit (from SUMO's positions) and a brute-force
    all-pairs check find no collision and no forward-invariance failure; with noise alone some
    estimates converge within the 90 s."""
    checks = Checks()
    result = run(None, overrides=[*SHORT, 'estimator.targets="all"', *observation], **checks.kwargs())
    s = result.summary
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
    assert checks.sumo.pair_checks > 1000 and checks.sumo.violations == 0
    assert checks.audit_unsafe == checks.sumo.unsafe_steps
    if "observation.dropout=0.1" not in observation:  # lost messages thin the samples out
        assert result.estimates.converged.any()


def test_noisy_runs_are_reproducible():
    kw = dict(
        overrides=["simulation.duration_s=30", "simulation.warmup_s=5", *NOISY, "observation.dropout=0.1"]
    )
    a = run(None, seed=7, **kw).summary["trajectory_sha256"]
    b = run(None, seed=7, **kw).summary["trajectory_sha256"]
    assert a == b


BRAKE_TEST = [
    "control.penetration=1.0",
    "control.barrier=braking",
    "nominal.time_gap_s=0.6",
    "control.lane_changes=all",
    "disturbance.rate_per_vehicle_hour=60",
    "disturbance.decel_mps2=9",
    "disturbance.duration_s=2",
]


def test_braking_barrier_brake_test_keeps_every_pair_in_the_set():
    """The brake test on the default on-ramp at 0.6 s gaps: every vehicle (SUMO's drivers
    included) brakes at 9 m/s^2 for 2 s about once a minute. Inside the loop: no controlled row
    pair leaves the braking barrier's safe set in any step, the brute-force all-pairs check from
    SUMO's positions finds no violation, and the realised accelerations are the commanded ones."""
    checks = Checks()
    left = []

    def on_step(rec):
        checks.on_step(rec)
        left.append(rec.left_safe_set)
        assert rec.left_safe_set == 0, rec.time_s

    result = run(None, overrides=[*SHORT, *BRAKE_TEST], on_step=on_step, on_sim_step=checks.on_sim_step)
    s = result.summary
    assert s["disturbance_events"] > 20
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
    assert s["forward_invariance_rate"] == 1.0 and s["invariance_pair_steps"] > 10_000
    assert checks.sumo.pair_checks > 1000 and checks.sumo.violations == 0
    assert len(left) == round(90 / 0.1)


def test_distance_barrier_at_short_gaps_fails_the_brake_test():
    """The paper's barrier at the same 0.6 s gaps: the same brake test takes controlled pairs out of
    its safe set (what the braking barrier is for)."""
    result = run(None, overrides=[*SHORT, *BRAKE_TEST, "control.barrier=distance"])
    s = result.summary
    assert s["forward_invariance_rate"] < 1.0 or s["safe_set_violations"] > 0


def test_brake_tests_are_reproducible():
    kw = dict(overrides=["simulation.duration_s=40", "simulation.warmup_s=5", *BRAKE_TEST])
    a = run(None, seed=3, **kw).summary
    b = run(None, seed=3, **kw).summary
    assert a["trajectory_sha256"] == b["trajectory_sha256"]
    assert a["disturbance_events"] == b["disturbance_events"] > 0


@pytest.mark.parametrize("controller, model", [("sumo-acc", "ACC"), ("sumo-cacc", "CACC")])
def test_sumo_acc_and_cacc_drive_the_automated_share(tmp_path, controller, model):
    """The automated share is handed to SUMO's own ACC / CACC model (a vType copy with its tau at
    nominal.time_gap_s), nothing is taken over, and the rest keeps its vType."""
    types: dict[str, str] = {}

    def on_sim_step(sim, k):
        for vid in sim.vehicle.getIDList():
            types[vid] = sim.vehicle.getTypeID(vid)

    result = run(
        None,
        out_dir=tmp_path,
        overrides=[*SHORT, f"control.controller={controller}", "nominal.time_gap_s=0.8"],
        on_sim_step=on_sim_step,
    )
    s = result.summary
    assert s["cavs_inserted"] == 0 and s["designated_inserted"] > 5
    suffix = "@" + controller.removeprefix("sumo-")
    automated = [v for v, t in types.items() if t.endswith(suffix)]
    assert len(automated) == s["designated_inserted"]
    assert len(automated) < len(types)
    written = (tmp_path / "sumo" / "baseline_types.add.xml").read_text()
    assert f'id="car{suffix}"' in written and f'carFollowModel="{model}"' in written
    assert 'tau="0.8"' in written


def test_braking_barrier_at_a_zipper_merge_keeps_merge_partners_apart():
    """The single-lane zipper merge on the braking barrier at 0.6 s gaps, every vehicle controlled:
    merge partners are held through their distance to the merge point; no collision, no
    violation from SUMO's positions, and no controlled pair leaves the set."""
    checks = Checks()
    result = run(
        "scenarios/merge_1lane.toml",
        overrides=[*SHORT, "control.penetration=1.0", "control.barrier=braking", "nominal.time_gap_s=0.6"],
        **checks.kwargs(),
    )
    s = result.summary
    assert s["collisions"] == 0 and s["safe_set_violations"] == 0
    assert s["forward_invariance_rate"] == 1.0
    assert checks.sumo.pair_checks > 1000 and checks.sumo.violations == 0
