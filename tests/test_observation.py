"""The observation model: noisy, late and lost messages, the rows' margin, and the estimator on
noisy traces."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sumo_pcbf.errors import ScenarioError
from sumo_pcbf.estimator import EstimatorConfig, SampleNoise, StyleEstimator
from sumo_pcbf.observation import (
    ObservationModel,
    Perception,
    gate_offsets,
    gate_slope_se,
    gate_slopes,
    slope_se,
    window_slope,
)
from sumo_pcbf.pcbf import kappa
from sumo_pcbf.scenario import load_scenario
from sumo_pcbf.synthetic import following_scenario, observed_samples

DT = 0.1


def _states(n, step):
    uid = np.arange(n)
    centre = np.stack([10.0 * uid + 2.0 * step, np.zeros(n)], axis=1)
    heading = np.tile([1.0, 0.0], (n, 1))
    speed = np.full(n, 20.0)
    return uid, centre, heading, speed


def test_exact_model_perceives_the_truth_and_adds_no_margin():
    model = ObservationModel()
    assert model.exact
    p = Perception(model, DT, seed=1)
    uid, centre, heading, speed = _states(4, 0)
    seen = p.perceive(0, uid, centre, heading, speed)
    np.testing.assert_array_equal(seen.centre, centre)
    np.testing.assert_array_equal(seen.velocity, speed[:, None] * heading)
    assert np.all(model.margin_m(seen.age, DT, 9.0) == 0.0)


def test_latency_delivers_messages_late_and_dead_reckons_them():
    model = ObservationModel(latency_s=0.3)
    p = Perception(model, DT, seed=1)
    for step in range(6):
        uid, centre, heading, speed = _states(3, step)
        seen = p.perceive(step, uid, centre, heading, speed)
    # The newest arrived message is three steps old; constant speed: dead reckoning is exact.
    assert np.all(seen.age == 3)
    np.testing.assert_allclose(seen.centre, centre, atol=1e-9)
    margin = model.margin_m(seen.age, DT, 9.0)
    np.testing.assert_allclose(margin, 0.5 * 9.0 * (4 * DT) ** 2)


def test_lost_messages_age_and_the_margin_grows_with_the_age():
    model = ObservationModel(dropout=0.5, position_noise_m=0.05)
    p = Perception(model, DT, seed=3)
    ages = []
    for step in range(200):
        uid, centre, heading, speed = _states(5, step)
        ages.append(p.perceive(step, uid, centre, heading, speed).age)
    ages = np.concatenate(ages)
    assert ages.max() >= 3 and np.mean(ages == 0) == pytest.approx(0.5, abs=0.08)
    m = model.margin_m(np.array([0, 1, 5]), DT, 9.0)
    assert np.all(np.diff(m) > 0) and m[0] == pytest.approx(3 * np.hypot(0.05, 0.0))


def test_the_same_seed_gives_the_same_perception():
    model = ObservationModel(position_noise_m=0.1, speed_noise_mps=0.1, dropout=0.2, latency_s=0.2)

    def run(seed):
        p = Perception(model, DT, seed)
        out = []
        for step in range(20):
            uid, centre, heading, speed = _states(6, step)
            s = p.perceive(step, uid, centre, heading, speed)
            out.append(np.concatenate([s.centre.ravel(), s.velocity.ravel(), s.age]))
        return np.concatenate(out)

    assert np.array_equal(run(7), run(7))
    assert not np.array_equal(run(7), run(8))


@settings(max_examples=30, deadline=None)
@given(
    half=st.integers(min_value=2, max_value=30),
    dt=st.sampled_from([0.01, 0.05, 0.1]),
    slope=st.floats(min_value=-5.0, max_value=3.0),
)
def test_gate_slopes_recover_a_constant_acceleration_and_skip_the_sample_itself(half, dt, slope):
    offsets = gate_offsets(half)
    assert 0 not in offsets and 1 not in offsets and offsets.size == 2 * half
    speeds = 20.0 + slope * dt * offsets
    np.testing.assert_allclose(gate_slopes(speeds, offsets, dt), slope, atol=1e-9)
    np.testing.assert_allclose(window_slope(speeds, offsets, dt), slope, atol=1e-9)
    se = gate_slope_se(0.05, offsets, dt)
    assert se[0] == pytest.approx(slope_se(0.05, offsets, dt)) and se[0] < se[1]


def test_the_standard_error_of_the_gate_slope_matches_its_spread():
    rng = np.random.default_rng(0)
    offsets = gate_offsets(10)
    noise = rng.normal(0.0, 0.05, (20000, offsets.size))
    spread = np.std(window_slope(noise, offsets, 0.01))
    assert spread == pytest.approx(slope_se(0.05, offsets, 0.01), rel=0.03)


def test_observation_keys_are_validated():
    sc = load_scenario(
        "scenarios/onramp.toml",
        ["observation.position_noise_m=0.05", "observation.latency_s=0.2", "observation.dropout=0.1"],
    )
    assert sc.observation.latency_steps(sc.simulation.step_length_s) == 2
    with pytest.raises(ScenarioError, match=r"observation\.latency_s: must be a whole number of steps"):
        load_scenario("scenarios/onramp.toml", ["observation.latency_s=0.15"])
    with pytest.raises(ScenarioError, match=r"observation\.dropout"):
        load_scenario("scenarios/onramp.toml", ["observation.dropout=1.0"])
    with pytest.raises(ScenarioError, match=r"observation\.position_noise_m"):
        load_scenario("scenarios/onramp.toml", ["observation.position_noise_m=-1"])


# -- the estimator on noisy traces -----------------------------------------------------------
R_SAFE = 5.0
LIMITS = (-5.0, 2.5)


def _estimate(alpha, noise, seed, dropout=0.0):
    trace = following_scenario(alpha, dt=DT, steps=600, r_safe=R_SAFE, a_min=LIMITS[0], a_max=LIMITS[1])
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    for _, s, unusable in observed_samples(
        trace, 0, 1, R_SAFE, LIMITS, noise, noise, dropout, smoothing_steps=3, seed=seed
    ):
        est.update(slot, s.h, s.y, unusable, s.scale, s.noise)
    href = est.h_ref(slot)[0]
    if not est.established(slot)[0]:
        return False, np.nan, np.nan
    k_hat = float(est.theta(slot)[0].sum() * href)
    k_true = float(kappa(np.r_[alpha, np.zeros(3 - len(alpha))], href))
    return bool(est.converged(slot)[0]), k_hat / k_true - 1.0, float(est.kappa_rel_se(slot)[0])


@pytest.mark.parametrize("noise", [1e-3, 1e-2, 0.05, 0.1])
def test_noisy_estimates_converge_and_their_uncertainty_covers_the_error(noise):
    """A linear-style follower observed through noisy messages: every seed converges, and the
    error of kappa(h_ref) is within three of its reported standard errors."""
    for seed in range(5):
        converged, err, rel_se = _estimate([0.5], noise, seed)
        assert converged, (noise, seed)
        assert abs(err) <= 3.0 * rel_se + 1e-12, (noise, seed, err, rel_se)


@settings(max_examples=12, deadline=None)
@given(
    log_noise=st.floats(-3.0, -1.0),
    linear=st.floats(0.2, 0.8),
    cubic=st.one_of(st.just(0.0), st.floats(1e-6, 2e-4)),
    seed=st.integers(0, 10_000),
)
def test_the_reported_uncertainty_covers_the_error_over_noise_levels_and_styles(
    log_noise, linear, cubic, seed
):
    """Followers of linear and two-term styles, observed at 1e-3 to 0.1 m and m/s: a converged
    estimate's error of kappa(h_ref) is within its stated confidence (three standard errors).

    This found that moving a pair's units (``StyleEstimator._rescale``) scaled its information
    ``R`` by ``1 / rho``: at 0.1 m the standard error then came out up to 90 times too small.
    """
    converged, err, rel_se = _estimate([linear, cubic], 10.0**log_noise, seed)
    assume(converged)  # (the parametrised test above asserts convergence)
    assert abs(err) <= 3.0 * rel_se + 1e-12, (err, rel_se)


def test_lost_messages_only_delay_the_estimate():
    """A sample needs every speed of its gate window: with 10 % of the messages lost fewer samples
    are usable, and the estimates still converge, to within 1 % of kappa."""
    for seed in range(4):
        converged, err, rel_se = _estimate([0.5], 0.05, seed=seed, dropout=0.1)
        assert converged and abs(err) <= 0.01, (seed, err, rel_se)


def test_exact_observations_keep_exact_recovery():
    converged, err, rel_se = _estimate([0.3, 1e-7], 0.0, seed=0)
    assert converged and abs(err) < 1e-10 and rel_se < 1e-6


@pytest.mark.parametrize(
    "target_radius",
    [5.5, R_SAFE + 0.25],
    ids=["another R_safe (5.5 m)", "R_safe plus a 0.25 m margin of its own"],
)
def test_a_mismatched_radius_degrades_the_estimate_without_a_false_certainty(target_radius):
    """The target keeps a larger radius than the 5 m the observer assumes (another R_safe, or a
    controller margin on top): with noise the estimate is off by what the radius moves kappa, and
    either it does not converge or it still names the style."""
    trace = following_scenario(
        [0.5], dt=DT, steps=600, r_safe=target_radius, a_min=LIMITS[0], a_max=LIMITS[1]
    )
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    for _, s, unusable in observed_samples(trace, 0, 1, R_SAFE, LIMITS, 0.05, 0.05, 0.0, 3, seed=0):
        est.update(slot, s.h, s.y, unusable, s.scale, s.noise)
    if est.converged(slot)[0]:
        h = 15.0**2 - R_SAFE**2
        z = (h / est.h_ref(slot)[0]) ** (2 * np.arange(3) + 1)
        k_hat = float(z @ est.theta(slot)[0] * est.h_ref(slot)[0])
        # The linear style 0.5 and a timid 0.2 are told apart at a 15 m gap.
        assert abs(np.log(k_hat / (0.5 * h))) < abs(np.log(k_hat / (0.2 * h)))


def _feed(est, slot, alpha, hs, rng, sd=1.0, offset=0.0):
    for h in hs:
        y = kappa(np.asarray(alpha, dtype=np.float64), h) + offset + rng.normal(0.0, sd)
        noise = SampleNoise(np.array([sd**2]), np.array([0.0]), np.array([0.0]))
        est.update(slot, np.array([h]), np.array([y]), None, None, noise)


def _kappa_ratio(est, slot, alpha):
    href = est.h_ref(slot)[0]
    return est.theta(slot)[0].sum() * href / kappa(np.asarray(alpha, dtype=np.float64), href)


def test_a_noisy_estimate_follows_a_style_change_with_bounded_memory():
    """Converged on one style, the pair is contradicted by a sustained run of samples above it and
    re-established from its window on the new style."""
    rng = np.random.default_rng(0)
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    _feed(est, slot, [0.2], np.linspace(900.0, 500.0, 200), rng)
    assert est.converged(slot)[0] and abs(_kappa_ratio(est, slot, [0.2]) - 1) < 0.01
    _feed(est, slot, [0.5], np.linspace(500.0, 200.0, 300), rng)
    assert est.converged(slot)[0] and abs(_kappa_ratio(est, slot, [0.5]) - 1) < 0.01


def test_a_single_noisy_outlier_above_does_not_reopen_a_converged_estimate():
    rng = np.random.default_rng(1)
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    _feed(est, slot, [0.2], np.linspace(900.0, 500.0, 200), rng)
    before = est.theta(slot)[0].copy()
    _feed(est, slot, [0.2], [495.0], rng, offset=50.0)  # a saturated step the gates let through
    _feed(est, slot, [0.2], np.linspace(490.0, 450.0, 20), rng)
    assert est.converged(slot)[0]
    np.testing.assert_array_equal(est.theta(slot)[0], before)


def test_moving_a_pairs_units_keeps_its_estimate_and_uncertainty():
    """A pair's units follow h (``_rescale`` when h drifts a decade): kappa(h) and its standard
    error at any h are the same in the old and the new units."""
    rng = np.random.default_rng(3)
    est = StyleEstimator(EstimatorConfig(q=3))
    slot = est.slots([1], [0])
    _feed(est, slot, [0.3, 1e-7], np.linspace(900.0, 500.0, 60), rng, sd=2.0)
    assert est.established(slot)[0]

    def kappa_and_se(h):
        href = est.h_ref(slot)[0]
        z = (h / href) ** (2 * np.arange(3) + 1)
        value = href * z @ est.theta(slot)[0]
        return value, href * np.sqrt(z @ est.covariance(slot)[0] @ z)

    before = [kappa_and_se(h) for h in (40.0, 700.0, 5000.0)]
    est._rescale(slot, np.array([50.0]))
    after = [kappa_and_se(h) for h in (40.0, 700.0, 5000.0)]
    assert np.allclose(after, before, rtol=1e-9, atol=0.0)
