"""End-to-end plans with known answers: data -> DAC-MDP -> solve -> lifted policy -> rollout."""
import numpy as np
import pytest

from planning.dacmdp import DACMDPConfig, build_mdp
from planning.dataset import Relabelling, relabel_goals
from planning.policy import lift_policy
from planning.solve import solve
from planning.toy_worlds import corridor, grid_step, gridworld

SIZE, GOAL = 8, (7, 7)


def plan(data, gamma, **config):
    mdp = build_mdp(data, DACMDPConfig(gamma=gamma, **config))
    sol = solve(mdp)
    return mdp, sol, lift_policy(mdp, sol)


def rollout(policy, start, steps, step_fn, features=lambda pos: pos):
    pos, path = np.array(start), [tuple(start)]
    for _ in range(steps):
        pos = step_fn(pos, policy.act(features(pos).astype(float)))
        path.append(tuple(np.atleast_1d(pos)))
    return path


@pytest.fixture(scope="module")
def grid_data():
    data = gridworld(size=SIZE, n=9000, goal=GOAL, seed=0)
    counts = np.zeros((SIZE, SIZE, 4), int)
    np.add.at(counts, (data.s[:, 0].astype(int), data.s[:, 1].astype(int), data.a), 1)
    counts[GOAL] = 99
    assert counts.min() >= 11  # k_pi exact matches for every cell and move
    return data


def test_gridworld_plan_reaches_the_goal_on_shortest_paths(grid_data):
    mdp, sol, policy = plan(grid_data, gamma=0.95)
    cells = mdp.core_states.astype(int)
    manhattan = np.abs(cells - GOAL).sum(axis=1)
    moving = manhattan > 0
    # With exact matches the model is the true MDP: V = gamma^(steps - 1) * reward.
    np.testing.assert_allclose(sol.V[:-1][moving], 0.95 ** (manhattan[moving] - 1), atol=1e-6)
    for start in cells[moving]:
        path = rollout(policy, start, 20, lambda p, a: grid_step(p, a, SIZE))
        steps = path.index(GOAL)  # raises if the goal is never reached
        assert steps == np.abs(start - GOAL).sum()


def test_negated_reward_avoids_the_goal(grid_data):
    negated = grid_data.subset(slice(None))
    negated.r = -grid_data.r
    mdp, sol, policy = plan(negated, gamma=0.95)
    assert np.all(negated.r <= 0)
    away = np.any(mdp.core_states != GOAL, axis=1)  # the goal itself is only ever a successor
    np.testing.assert_allclose(sol.V[:-1][away], 0.0, atol=1e-9)  # staying away is worth 0
    for start in [(6, 7), (7, 6), (0, 0), (5, 5)]:
        path = rollout(policy, start, 40, lambda p, a: grid_step(p, a, SIZE))
        assert GOAL not in path
    # Next to the goal, the move into it is the worst action.
    q = policy.q_values(np.array([6.0, 7.0]))
    assert q[policy.action_names.index("right")] == pytest.approx(-1.0)


def corridor_step(pos, action, length=14):
    return np.clip(pos + (1 if action == 1 else -1), 0, length)


@pytest.mark.parametrize("gamma, end", [(0.5, 0), (0.99, 14)])
def test_discount_decides_between_near_small_and_far_large_reward(gamma, end):
    # From x=3: +1 is 3 steps left, +10 is 11 steps right. 0.5^2 > 10 * 0.5^10, but
    # 0.99^2 < 10 * 0.99^10.
    _, _, policy = plan(corridor(length=14, n=3000, seed=1), gamma=gamma)
    path = rollout(policy, [3], 14, lambda p, a: corridor_step(p, a),
                   features=lambda p: np.atleast_1d(p))
    first_end = next(p for p in path if p in {(0,), (14,)})
    assert first_end == (end,)


def test_relabelled_goals_give_one_goal_conditioned_plan():
    data = gridworld(size=6, n=5000, goal=(5, 5), seed=2)
    goals = [np.array([0.0, 0.0]), np.array([5.0, 0.0]), np.array([2.0, 4.0])]

    def make(goal):
        reached = lambda before, after, a: np.all(after["root_pos"] == goal, axis=1)
        return Relabelling(
            feature_fn=lambda st: np.hstack([st["root_pos"],
                                             np.tile(goal, (len(st["root_pos"]), 1))]),
            reward_fn=lambda before, after, a: reached(before, after, a).astype(float),
            done_fn=reached, feature_names=["x", "y", "gx", "gy"])

    _, _, policy = plan(relabel_goals(data, goals, make), gamma=0.9, k_pi=5)
    for goal in goals:
        path = rollout(policy, (3, 2), 12, lambda p, a: grid_step(p, a, 6),
                       features=lambda p: np.concatenate([p, goal]))
        assert tuple(goal.astype(int)) in path
