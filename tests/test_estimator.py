"""Online style estimation: exact recovery from a simulated P-CBF vehicle, gating, bookkeeping."""

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from sumo_pcbf.estimator import EstimatorConfig, StyleEstimator, style_samples
from sumo_pcbf.pcbf import kappa
from sumo_pcbf.synthetic import following_scenario

R_SAFE = 5.0
A_MIN_J, A_MAX_J = -5.0, 2.5


def follow_trace(alpha_j, dt=0.1, steps=600):
    """Target j (P-CBF) catches up with a leader that brakes hard once (see following_scenario)."""
    return following_scenario(alpha_j, dt=dt, steps=steps, r_safe=R_SAFE, a_min=A_MIN_J, a_max=A_MAX_J)


def observe(trace, q=3, config=None):
    """Feed the trace step by step; return the estimator, its slot and per-step
    (t, established, samples used, theta, h_ref)."""
    est = StyleEstimator(config or EstimatorConfig(q=q))
    slot = est.slots([1], [0])
    vel = trace.velocity()
    history = []
    for t in range(trace.accel.shape[0]):
        s = style_samples(
            trace.x[t, [0]],
            vel[t, [0]],
            trace.heading[[0]],
            trace.accel[t, [0]],
            trace.x[t, [1]],
            vel[t, [1]],
            R_SAFE,
            trace.dt,
        )
        sat = est.saturated(trace.accel[t, [0]], A_MIN_J, A_MAX_J)
        est.update(slot, s.h, s.y, sat, s.scale)
        history.append(
            (
                t,
                est.established(slot)[0],
                est.samples_used(slot)[0],
                est.theta(slot)[0].copy(),
                est.h_ref(slot)[0],
            )
        )
    return est, slot, history


def relative_error(theta_hat, alpha_true, h_ref):
    """||theta_hat - theta|| / ||theta|| in the pair's normalised units theta_p = alpha_p h_ref^(2p-2)."""
    q = theta_hat.size
    a = np.zeros(q)
    a[: len(alpha_true)] = alpha_true
    theta = a * h_ref ** (2.0 * np.arange(q))
    return np.linalg.norm(theta_hat - theta) / np.linalg.norm(theta)


STYLES = {
    "linear gamma*h": [0.5],
    "linear, timid": [0.05],
    "cubic h^3 alone": [0.0, 1e-7],
    "h and h^3": [0.3, 1e-7],
    "q=3 full": [0.3, 1e-7, 1e-15],
    "h and h^5": [0.05, 0.0, 1e-15],
}


@pytest.mark.parametrize("name", list(STYLES))
def test_recovers_alpha_exactly_within_ten_informative_samples(name):
    alpha_j = STYLES[name]
    trace = follow_trace(alpha_j)
    # The data really mix the three kinds of samples.
    binding = trace.active[:, 0] & (trace.status[:, 0] == 0)
    assert binding.sum() > 20 and (~binding).sum() > 20
    assert np.any(np.isclose(trace.accel[:, 0], A_MIN_J)), "no saturated samples in the trace"
    assert trace.h[:, 0].max() > 1.9e4  # distances up to ~150 m
    est, slot, history = observe(trace)
    _t_end, established, _used, theta, h_ref = history[-1]
    assert established
    assert relative_error(theta, alpha_j, h_ref) <= 1e-6
    # Within 10 informative samples of the first fit: the estimate is already exact.
    first = next(hh for hh in history if hh[1])
    assert first[2] <= 10
    assert relative_error(first[3], alpha_j, first[4]) <= 1e-6
    # And kappa itself over the observed binding range, in the paper's units.
    alpha_hat = est.alpha(slot)[0]
    h_obs = trace.h[:-1, 0][binding & (trace.h[:-1, 0] > 0)]
    a = np.zeros(3)
    a[: len(alpha_j)] = alpha_j
    np.testing.assert_allclose(kappa(alpha_hat, h_obs), kappa(a, h_obs), rtol=1e-6)
    assert est.converged(slot)[0]


@settings(max_examples=25, deadline=None)
@given(
    q=st.integers(1, 3),
    seed=st.integers(0, 2**31 - 1),
    inactive_share=st.floats(0.0, 0.6),
    saturated_share=st.floats(0.0, 0.3),
)
# A q = 3 estimate converged at h of 11000-13000 m^2 predicted an exact binding sample at 43 m^2 to
# 1.5e-9 only (it extrapolates there): it was taken as a contradiction, the estimate was dropped
# and later re-established from samples all at one h, 80 % off.
@example(q=3, seed=354150831, inactive_share=0.5911829114612307, saturated_share=0.10752925740026044)
def test_exact_samples_with_inactive_and_saturated_mixed_in(q, seed, inactive_share, saturated_share):
    """Samples y = kappa(h) in runs, mixed with slack ones (y below) and saturated ones (y above)."""
    rng = np.random.default_rng(seed)
    alpha = np.zeros(q)
    alpha[0] = rng.uniform(0.05, 1.0)
    if q >= 2:
        alpha[1] = rng.uniform(0, 1e-7)
    if q >= 3:
        alpha[2] = rng.uniform(0, 1e-15)
    est = StyleEstimator(EstimatorConfig(q=q))
    slot = est.slots([3], [9])
    d = 150.0
    kinds = []
    while len(kinds) < 300:
        kind = rng.choice(
            ["active", "inactive", "saturated"],
            p=[1 - inactive_share - saturated_share, inactive_share, saturated_share],
        )
        kinds += [kind] * int(rng.integers(3, 15))
    informative_until_exact = None
    n_active, h_last = 0, np.inf
    for kind in kinds[:300]:
        d = max(6.0, d - rng.uniform(0.3, 1.5))  # approaching at 3-15 m/s, 0.1 s steps
        h = d * d - R_SAFE**2
        k = kappa(alpha, h)
        y = {
            "active": k,
            "inactive": k * rng.uniform(0.05, 0.95),
            "saturated": k * rng.uniform(1.1, 3.0),
        }[kind]
        est.update(slot, [h], [y], [kind == "saturated"])
        # Binding samples at distinct h (the gap stops closing at 6 m: at one h alone no estimator
        # can split kappa between its terms).
        n_active += kind == "active" and h < h_last
        h_last = h
        if (
            informative_until_exact is None
            and est.established(slot)[0]
            and relative_error(est.theta(slot)[0], alpha, est.h_ref(slot)[0]) <= 1e-6
        ):
            informative_until_exact = est.samples_used(slot)[0]
    if n_active >= 20:
        assert est.established(slot)[0]
        assert relative_error(est.theta(slot)[0], alpha, est.h_ref(slot)[0]) <= 1e-6
        assert informative_until_exact is not None and informative_until_exact <= 10


def test_many_pairs_and_several_samples_per_pair_in_one_call():
    """Pair (0 -> 1): target 1 meets two partners per step; only one row binds (the closer one)."""
    est = StyleEstimator(EstimatorConfig(q=1))
    slots = est.slots([0, 0, 5], [1, 1, 2])
    assert slots[0] == slots[1] != slots[2]
    assert est.n_pairs == 2
    rng = np.random.default_rng(1)
    for _ in range(20):
        h_near, h_far = rng.uniform(10, 100), rng.uniform(500, 900)
        y_near = 0.4 * h_near  # binding row: y = kappa
        y_far = 0.4 * h_far * 0.3  # slack row: below the envelope (and itself linear in h)
        est.update(
            np.r_[slots, slots[2]],
            [h_near, h_far, 20.0, 25.0],
            [y_near, y_far, 0.2 * 20.0, 0.2 * 25.0],
        )
    np.testing.assert_allclose(est.alpha(slots[[0, 2]])[:, 0], [0.4, 0.2], rtol=1e-10)
    obs, tgt = est.pairs()
    assert obs.tolist() == [0, 5] and tgt.tolist() == [1, 2]


def test_style_change_re_establishes_from_the_buffer():
    est = StyleEstimator(EstimatorConfig(q=1))
    s = est.slots([0], [1])
    for h in np.linspace(100, 50, 20):
        est.update(s, [h], [0.3 * h])
    assert est.alpha(s)[0, 0] == pytest.approx(0.3, rel=1e-12)
    for h in np.linspace(50, 30, 20):
        est.update(s, [h], [0.9 * h])  # above the old envelope: contradiction
    assert est.alpha(s)[0, 0] == pytest.approx(0.9, rel=1e-12)


def test_uninformative_samples_are_gated():
    est = StyleEstimator(EstimatorConfig(q=1))
    s = est.slots([0], [1])
    rep = est.update(
        np.repeat(s, 5),
        [-1.0, 10.0, 10.0, np.nan, 10.0],
        [1.0, -1.0, 1.0, 1.0, 1e-9],
        [False, False, True, False, False],
        [1.0, 1.0, 1.0, 1.0, 1e4],
    )
    assert not rep.gated.any()
    assert not est.established(s)[0] and np.isnan(est.alpha(s)).all()


def test_forget_resets_a_pair():
    est = StyleEstimator(EstimatorConfig(q=1))
    s = est.slots([0], [1])
    for h in np.linspace(100, 50, 10):
        est.update(s, [h], [0.3 * h])
    assert est.established(s)[0]
    est.forget(s)
    assert not est.established(s)[0] and est.samples_used(s)[0] == 0


def test_release_frees_the_pairs_of_departed_vehicles_for_reuse():
    est = StyleEstimator(EstimatorConfig(q=1), capacity=4)
    kept, gone_obs, gone_tgt = est.slots([0, 1, 2], [9, 5, 1])
    for h in np.linspace(100, 50, 10):
        est.update([kept, gone_obs], [h, h], [0.3 * h, 0.5 * h])
    theta_kept = est.theta([kept]).copy()
    assert est.release([1]) == 2  # vehicle 1 observed one pair and was the target of another
    assert est.n_active == 1 and est.n_pairs == 3
    np.testing.assert_array_equal(est.theta([kept]), theta_kept)  # the others are untouched
    # New pairs take the freed slots first: no growth; a released pair seen again starts afresh.
    again, new = est.slots([1, 7], [5, 8])
    assert {int(again), int(new)} == {int(gone_obs), int(gone_tgt)}
    assert est.samples_used([again])[0] == 0 and not est.established([again])[0]
    assert est.slots([0], [9])[0] == kept and est.n_pairs == 5 and est._cap == 4
    assert est.release([42]) == 0


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.booleans(), st.lists(st.integers(0, 12), min_size=1, max_size=6)), max_size=30))
def test_slots_after_any_sequence_of_requests_and_releases_match_a_dictionary(ops):
    """Against a dict model: a live pair keeps its slot, live pairs never share one, and the slots
    in use never exceed the most pairs alive at once."""
    est = StyleEstimator(EstimatorConfig(q=1), capacity=2)
    model: dict[tuple[int, int], int] = {}
    most_alive = 0
    for release, ids in ops:
        if release:
            est.release(ids)
            model = {k: v for k, v in model.items() if k[0] not in ids and k[1] not in ids}
        else:
            obs, tgt = ids[::2], ids[1::2] + ids[:1] * (len(ids[::2]) - len(ids[1::2]))
            got = est.slots(obs, tgt).tolist()
            for key in zip(obs, tgt, strict=True):
                slot = got[list(zip(obs, tgt, strict=True)).index(key)]
                assert model.setdefault(key, slot) == slot
        assert len(set(model.values())) == len(model) == est.n_active
        most_alive = max(most_alive, len(model))
        assert est._n <= max(most_alive, 0)
        observer, target = est.pairs()
        for (o, t), slot in model.items():
            assert (observer[slot], target[slot]) == (o, t)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"q": 0}, "q must"),
        ({"ridge": -1.0}, "ridge"),
        ({"window": 2, "q": 3}, "window"),
        ({"converge_tol": 0.0}, "converge_tol"),
    ],
)
def test_bad_config_is_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        EstimatorConfig(**kwargs)
