import numpy as np
import pytest
import yaml

from planning.dacmdp import DACMDPConfig, build_mdp
from planning.policy import lift_policy
from planning.solve import solve
from planning.to_fsm import FSMExportConfig, cluster_fsm, policy_fsm
from planning.toy_worlds import grid_step, gridworld


@pytest.fixture(scope="module")
def grid_policy():
    mdp = build_mdp(gridworld(size=4, n=1500, goal=(3, 3), seed=1), DACMDPConfig(k=5, k_pi=5))
    return lift_policy(mdp, solve(mdp, gamma=0.9))


def test_policy_fsm_is_one_decision_state(grid_policy):
    fsm = policy_fsm(grid_policy, FSMExportConfig(decision_period=0.25, policy_file="p.npz"))
    assert fsm["initial"] == "decide" and list(fsm["states"]) == ["decide"]
    decide = fsm["states"]["decide"]
    assert decide["policy"]["file"] == "p.npz"
    assert decide["policy"]["decision_period"] == 0.25
    assert decide["policy"]["actions"] == ["up", "down", "left", "right"]
    assert decide["transitions"] == [{"to": "decide", "after": 0.25}]
    assert yaml.safe_load(yaml.safe_dump(fsm)) == fsm  # plain data only


def test_cluster_fsm_structure_and_majorities(grid_policy):
    fsm = cluster_fsm(grid_policy, FSMExportConfig(n_clusters=3, seed=0))
    assert yaml.safe_load(yaml.safe_dump(fsm)) == fsm
    clusters = [name for name in fsm["states"] if name != "start"]
    assert len(clusters) == len(fsm["centres"]) == 3
    assert sum(fsm["states"][c]["size"] for c in clusters) == len(grid_policy.core_states)
    # Recompute each cluster's majority by assigning core states to their nearest centre.
    centres = np.array([fsm["centres"][c] for c in clusters])
    scale = np.array(fsm["feature_scale"])
    core = grid_policy.core_states
    nearest = np.argmin(np.linalg.norm((core[:, None] - centres[None]) / scale, axis=2), axis=1)
    for j, name in enumerate(clusters):
        actions = grid_policy.core_policy[: len(core)][nearest == j]
        counts = np.bincount(actions, minlength=4)
        assert fsm["states"][name]["action"] == grid_policy.action_names[counts.argmax()]
        targets = {t["to"] for t in fsm["states"][name]["transitions"]}
        assert targets == set(clusters) - {name}


def test_cluster_fsm_with_one_cluster_per_cell_reaches_the_goal(grid_policy):
    fsm = cluster_fsm(grid_policy, FSMExportConfig(n_clusters=100))
    names = [n for n in fsm["states"] if n != "start"]
    assert len(names) == 16  # capped at the 16 distinct core states
    centres = np.array([fsm["centres"][n] for n in names])
    scale = np.array(fsm["feature_scale"])
    actions = grid_policy.action_names
    for start in [(0, 0), (0, 3), (2, 1)]:
        pos = np.array(start)
        for _ in range(6):  # an interpreter of the nearest-centre guards
            state = names[int(np.argmin(np.linalg.norm((pos - centres) / scale, axis=1)))]
            pos = grid_step(pos, actions.index(fsm["states"][state]["action"]), 4)
            if tuple(pos) == (3, 3):
                break
        assert tuple(pos) == (3, 3)


def test_export_config_validation():
    with pytest.raises(ValueError, match="decision_period"):
        FSMExportConfig(decision_period=0)
