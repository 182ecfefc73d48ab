import numpy as np
import pytest
from scipy.spatial.distance import pdist

from planning.dacmdp import (DACMDPConfig, UnknownActionError, build_mdp, data_diameter,
                             feature_scale)
from planning.dataset import TransitionDataset
from planning.solve import solve
from planning.toy_worlds import random_walks


def line_dataset(groups, n_actions=2):
    """groups: (s, a, r, s2, done, count) rows on a 1-D line."""
    rows = [row[:5] for row in groups for _ in range(row[5])]
    s, a, r, s2, done = (np.array(col) for col in zip(*rows))
    return TransitionDataset(s=s[:, None], a=a, r=r, s2=s2[:, None], done=done,
                             action_names=[f"act{i}" for i in range(n_actions)],
                             feature_names=["x"])


def brute_force_model(data, config, scale):
    """R(s, a) and T(s, a, .) recomputed with dense distances: an independent check."""
    core = np.unique(data.s2, axis=0)
    lookup = {tuple(row): i for i, row in enumerate(core)}
    terminal = len(core)
    S, A = len(core) + 1, data.n_actions
    R, T = np.zeros((S, A)), np.zeros((S, A, S))
    T[terminal, :, terminal] = 1
    for i, state in enumerate(core):
        for a in range(A):
            members = np.flatnonzero(data.a == a)
            dist = np.linalg.norm((data.s[members] - state) / scale, axis=1)
            order = np.argsort(dist)[: config.k]
            d = dist[order]
            w = (np.full(config.k, 1 / config.k) if config.weighting == "uniform"
                 else (1 / (d + 1e-8)) / (1 / (d + 1e-8)).sum())
            for wj, dj, j in zip(w, d, members[order]):
                R[i, a] += wj * (data.r[j] - config.C * dj)
                T[i, a, terminal if data.done[j] else lookup[tuple(data.s2[j])]] += wj
    return R, T


def dense_T(mdp):
    S, A, _ = mdp.next_state.shape
    T = np.zeros((S, A, S))
    np.add.at(T, (np.arange(S)[:, None, None], np.arange(A)[None, :, None], mdp.next_state),
              mdp.weight)
    return T


@pytest.mark.parametrize("weighting", ["uniform", "inverse_distance"])
@pytest.mark.parametrize("scale", ["diameter", "std", "none"])
def test_model_matches_brute_force(weighting, scale):
    data = random_walks(300, d=3, n_actions=3, seed=1)
    config = DACMDPConfig(k=4, C=2.0, weighting=weighting, scale=scale)
    mdp = build_mdp(data, config)
    R, T = brute_force_model(data, config, mdp.feature_scale)
    np.testing.assert_allclose(mdp.expected_reward, R, atol=1e-9)
    np.testing.assert_allclose(dense_T(mdp), T, atol=1e-12)
    np.testing.assert_allclose(mdp.weight.sum(axis=-1), 1.0, atol=1e-12)


def test_inverse_distance_weights_sum_to_one_and_favour_near_tuples():
    data = random_walks(500, d=2, n_actions=2, seed=2)
    mdp = build_mdp(data, DACMDPConfig(k=5, weighting="inverse_distance"))
    np.testing.assert_allclose(mdp.weight.sum(axis=-1), 1.0, atol=1e-12)
    # Neighbours come nearest first, so the weights must be non-increasing along k.
    core = mdp.weight[: mdp.terminal]
    assert np.all(np.diff(core, axis=-1) <= 1e-12)
    assert not np.allclose(core, 0.2)


def test_core_states_are_distinct_next_states_plus_terminal():
    data = line_dataset([(0, 0, 0.0, 1, False, 5), (1, 0, 0.0, 1, False, 5),
                         (0, 1, 0.0, 0, False, 5), (1, 1, 1.0, 2, True, 5)])
    mdp = build_mdp(data, DACMDPConfig(k=5))
    np.testing.assert_array_equal(mdp.core_states[:, 0], [0, 1, 2])
    assert mdp.n_states == 4 and mdp.terminal == 3
    assert np.all(mdp.next_state[3] == 3) and np.all(mdp.reward[3] == 0)


def test_done_goes_to_the_value_zero_terminal():
    # act0 at x=0 ends the episode with r=1 in x=1, where act1 would collect 10 per step.
    data = line_dataset([(0, 0, 1.0, 1, True, 5), (1, 1, 10.0, 1, False, 5),
                         (0, 1, 0.0, 0, False, 5), (1, 0, 0.0, 1, False, 5)])
    mdp = build_mdp(data, DACMDPConfig(k=5, C=1.0, scale="none"))
    sol = solve(mdp, gamma=0.9, method="policy_iteration")
    x0, x1 = 0, 1  # core indices (sorted): x=0, x=1
    assert np.all(mdp.next_state[x0, 0] == mdp.terminal)
    assert sol.V[mdp.terminal] == 0
    assert sol.V[x1] == pytest.approx(10 / (1 - 0.9))
    assert sol.Q[x0, 0] == pytest.approx(1.0)  # no bootstrap from x=1's high value


def test_unknown_action_refused_with_clear_error():
    data = line_dataset([(0, 0, 0.0, 1, False, 6), (1, 0, 0.0, 0, False, 6),
                         (0, 1, 1.0, 1, False, 2)], n_actions=3)
    with pytest.raises(UnknownActionError, match=r"k=5.*'act1': 2.*'act2': 0"):
        build_mdp(data, DACMDPConfig(k=5))


def test_unknown_action_absorbed_with_large_negative_reward():
    data = line_dataset([(0, 0, 0.0, 1, False, 6), (1, 0, -1.0, 0, False, 6),
                         (0, 1, 50.0, 1, False, 2)], n_actions=3)
    mdp = build_mdp(data, DACMDPConfig(k=5, unknown_action="absorb", unknown_reward=-500.0))
    np.testing.assert_array_equal(mdp.known_actions, [True, False, False])
    sol = solve(mdp, gamma=0.9)
    core = slice(0, mdp.terminal)
    np.testing.assert_allclose(sol.Q[core, 1:], -500.0)
    assert np.all(mdp.next_state[core, 1:] == mdp.terminal)
    assert np.all(sol.policy[core] == 0)


def c_penalty_data():
    # 'stay' (act0) at x=0 is well covered; 'jump' (act1) was only ever seen at x=10, where it
    # ended the episode with +5. Believing it works at x=0 too is a model error.
    return line_dataset([(0, 0, 0.0, 0, False, 11), (10, 1, 5.0, 10, True, 11),
                         (10, 0, 0.0, 10, False, 11), (0, 1, 0.0, 0, False, 0)])


def test_C_penalty_stops_the_plan_exploiting_model_errors():
    data = c_penalty_data()
    naive = solve(build_mdp(data, DACMDPConfig(C=0.0)), gamma=0.9)
    careful_mdp = build_mdp(data, DACMDPConfig(C=100.0))
    careful = solve(careful_mdp, gamma=0.9)
    x0 = 0
    assert naive.policy[x0] == 1 and naive.Q[x0, 1] == pytest.approx(5.0)
    assert careful.policy[x0] == 0
    # d = 10 / diameter 10 = 1: R = 5 - C * 1.
    assert careful.Q[x0, 1] == pytest.approx(5.0 - 100.0)
    assert careful_mdp.feature_scale[0] == pytest.approx(10.0)


def test_scale_none_uses_raw_distances():
    mdp = build_mdp(c_penalty_data(), DACMDPConfig(C=1.0, scale="none"))
    assert mdp.expected_reward[0, 1] == pytest.approx(5.0 - 10.0)


def test_diameter_is_exact():
    rng = np.random.default_rng(3)
    for points in (rng.random((2000, 8)), rng.normal(size=(1500, 3)) * [1, 10, 0.1],
                   rng.integers(0, 5, size=(500, 2)).astype(float), np.zeros((4, 2))):
        assert data_diameter(points) == pytest.approx(pdist(points).max(), rel=1e-12)


def test_diameter_on_a_sphere_warns_and_bounds():
    rng = np.random.default_rng(4)
    x = rng.normal(size=(3000, 3))
    x /= np.linalg.norm(x, axis=1, keepdims=True)
    with pytest.warns(RuntimeWarning, match="lower bound"):
        approx = data_diameter(x, max_candidates=64)
    exact = pdist(x).max()
    assert exact / 2 <= approx <= exact


def test_std_scale_is_per_feature():
    x = np.array([[0.0, 0.0], [2.0, 0.0], [4.0, 0.0]])
    np.testing.assert_allclose(feature_scale(x, "std"), [np.std([0, 2, 4]), 1.0])


def test_build_is_deterministic_and_order_independent():
    data = random_walks(2000, d=4, n_actions=4, seed=5)
    config = DACMDPConfig(k=5)
    m1, m2 = build_mdp(data, config), build_mdp(data, config)
    for name in ("next_state", "weight", "reward", "core_states"):
        np.testing.assert_array_equal(getattr(m1, name), getattr(m2, name))
    shuffled = data.subset(np.random.default_rng(0).permutation(len(data)))
    m3 = build_mdp(shuffled, config)
    np.testing.assert_array_equal(m1.core_states, m3.core_states)
    np.testing.assert_allclose(m1.expected_reward, m3.expected_reward, atol=1e-12)
    v1, v3 = solve(m1, gamma=0.95).V, solve(m3, gamma=0.95).V
    np.testing.assert_allclose(v1, v3, atol=1e-9)


def test_config_validation():
    with pytest.raises(ValueError, match="weighting"):
        DACMDPConfig(weighting="gaussian")
    with pytest.raises(ValueError, match="gamma"):
        DACMDPConfig(gamma=1.0)


def test_z_order_is_a_local_permutation():
    from planning.dacmdp import _z_order

    rng = np.random.default_rng(0)
    points = np.unique(rng.random((5000, 3)), axis=0)  # lexicographic, as build_mdp has them
    order = _z_order(points)
    assert np.array_equal(np.sort(order), np.arange(len(points)))

    def mean_step(p):
        return np.linalg.norm(np.diff(p, axis=0), axis=1).mean()
    assert mean_step(points[order]) < 0.3 * mean_step(points)  # neighbours follow neighbours
    square = np.array([[1.0, 1.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    assert _z_order(square).tolist() == [3, 1, 2, 0]  # (0,0) (0,1) (1,0) (1,1): a Z on its side
    flat = np.column_stack([rng.random(10), np.zeros(10)])  # a constant feature is no error
    assert sorted(_z_order(flat)) == list(range(10))
