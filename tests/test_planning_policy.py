import numpy as np
import pytest

from planning.dacmdp import DACMDPConfig, build_mdp
from planning.npz_io import PlannerFileError, save_npz
from planning.policy import FORMAT_VERSION, LiftedPolicy, lift_policy
from planning.solve import solve
from planning.toy_worlds import random_walks


@pytest.fixture(scope="module")
def solved():
    mdp = build_mdp(random_walks(3000, d=3, n_actions=4, seed=0),
                    DACMDPConfig(k=5, k_pi=5, C=1.0))
    sol = solve(mdp, gamma=0.95)
    return mdp, sol, lift_policy(mdp, sol)


def test_lifted_q_at_core_states_equals_the_solved_q(solved):
    # With k_pi = k and uniform weights the lifting formula is the model's own backup.
    mdp, sol, policy = solved
    core = mdp.core_states[:500]
    np.testing.assert_allclose(policy.q_values(core), sol.Q[:500], atol=1e-9)
    np.testing.assert_array_equal(policy.act(core), sol.policy[:500])


def test_lifted_q_matches_the_formula_by_brute_force(solved):
    mdp, sol, _ = solved
    policy = lift_policy(mdp, sol)
    policy.config = DACMDPConfig(k=5, k_pi=11, C=3.0)
    rng = np.random.default_rng(1)
    queries = rng.random((7, 3))
    scaled_tuples = mdp.tuple_s / mdp.feature_scale
    expected = np.empty((7, 4))
    for b, q in enumerate(queries):
        d = np.linalg.norm(scaled_tuples - q / mdp.feature_scale, axis=1)
        for a in range(4):
            members = np.flatnonzero(mdp.tuple_a == a)
            near = members[np.argsort(d[members])[:11]]
            expected[b, a] = np.mean(mdp.tuple_r[near] - 3.0 * d[near]
                                     + 0.95 * sol.V[mdp.tuple_next[near]])
    np.testing.assert_allclose(policy.q_values(queries), expected, atol=1e-9)


def test_batch_and_single_queries_agree(solved):
    _, _, policy = solved
    states = np.random.default_rng(2).random((5, 3))
    batch = policy.q_values(states)
    for i, state in enumerate(states):
        np.testing.assert_allclose(policy.q_values(state), batch[i])
        assert policy.act(state) == batch[i].argmax()
        assert policy.action_name(state) == policy.action_names[batch[i].argmax()]
    with pytest.raises(ValueError, match="features"):
        policy.q_values(np.zeros((2, 4)))


def test_policy_save_load_round_trip(solved, tmp_path):
    _, _, policy = solved
    path = tmp_path / "policy.npz"
    policy.save(path)
    loaded = LiftedPolicy.load(path)
    assert loaded.config == policy.config and loaded.gamma == policy.gamma
    assert loaded.action_names == policy.action_names
    assert loaded.feature_names == policy.feature_names
    states = np.random.default_rng(3).random((50, 3))
    np.testing.assert_array_equal(loaded.q_values(states), policy.q_values(states))


def test_policy_file_errors(solved, tmp_path):
    _, _, policy = solved
    path = tmp_path / "policy.npz"
    policy.save(path)
    path.write_bytes(path.read_bytes()[:1000])
    with pytest.raises(PlannerFileError, match=r"policy\.npz: not a readable"):
        LiftedPolicy.load(path)

    future = tmp_path / "future.npz"
    save_npz(future, "dacmdp_policy", FORMAT_VERSION + 1, {})
    with pytest.raises(PlannerFileError, match=r"future\.npz.*'format_version'"):
        LiftedPolicy.load(future)

    dataset_file = tmp_path / "data.npz"
    random_walks(10, d=3).save(dataset_file)
    with pytest.raises(PlannerFileError, match=r"data\.npz: field 'kind' is 'transition_dataset'"):
        LiftedPolicy.load(dataset_file)


def test_policy_file_with_inconsistent_field(solved, tmp_path):
    _, _, policy = solved
    path = tmp_path / "bad.npz"
    broken = LiftedPolicy(**{**policy.__dict__, "V": policy.V[:-3], "_neighbors": None})
    broken.save(path)
    with pytest.raises(PlannerFileError, match=r"bad\.npz: field 'V'"):
        LiftedPolicy.load(path)


def test_unknown_actions_score_unknown_reward_when_lifted():
    data = random_walks(400, d=2, n_actions=3, seed=0)
    keep = np.concatenate([np.flatnonzero(data.a != 2)[:300], np.flatnonzero(data.a == 2)[:1]])
    data = data.subset(keep)  # action 2 keeps a single sample: fewer than k
    mdp = build_mdp(data, DACMDPConfig(unknown_action="absorb", unknown_reward=-777.0))
    policy = lift_policy(mdp, solve(mdp, gamma=0.9))
    Q = policy.q_values(np.random.default_rng(0).random((10, 2)))
    np.testing.assert_array_equal(Q[:, 2], -777.0)
    assert np.all(policy.act(np.random.default_rng(0).random((10, 2))) != 2)
