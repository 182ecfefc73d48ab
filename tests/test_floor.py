import dataclasses

import numpy as np
import pytest

from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.sim.floor import FloorClearance

LYING = ("Fall_Backward", 80)  # the sword hilt and right arm ~15 cm into the floor


@pytest.fixture(scope="module")
def floor(lib):
    env = MHCEnv(EnvConfig(n_envs=1, bank_size=1, fallen_init_prob=0.0, nthread=1, clips=("Idle_Ready",)), library=lib)
    yield FloorClearance(env.model)
    env.close()


def _qpos(lib, name, frame):
    return lib.features[lib.index(name)].qpos[frame].copy()


def test_a_lying_clip_frame_reaches_into_the_floor_and_is_lifted_onto_it(lib, floor):
    q = _qpos(lib, *LYING)
    depth = floor.penetration(q)
    assert depth > 0.05
    lifted = floor.lift(q, clearance=0.01)
    assert floor.penetration(lifted) == 0.0
    assert lifted[2] == pytest.approx(q[2] + depth + 0.01)
    np.testing.assert_array_equal(np.delete(lifted, 2), np.delete(q, 2))  # only the root's height moves
    assert floor.penetration(floor.lift(q)) < 1e-9  # touching, not into it
    standing = _qpos(lib, "Idle_Ready", 0)
    assert floor.penetration(standing) == 0.0
    np.testing.assert_array_equal(floor.lift(standing), standing)
    both = floor.lift(np.stack([q, standing]), clearance=0.01)  # rows lifted each by its own depth
    np.testing.assert_array_equal(both, np.stack([lifted, standing]))
    with pytest.raises(ValueError, match="clearance"):
        floor.lift(q, clearance=-0.01)


def test_env_start_clearance_starts_a_lying_segment_on_the_floor(lib, floor):
    episode = dataclasses.replace(EnvConfig().episode, length=60, one_segment=True, any_start_min_frames=86,
                                  any_start_from=70, mplus_prob=0.0, mask_presets=("full",), joint_mask_prob=0.0)
    cfg = EnvConfig(n_envs=4, bank_size=8, fallen_init_prob=0.0, nthread=1, clips=("Fall_Backward",), episode=episode)
    placed = MHCEnv(cfg)
    placed.reset()
    assert max(floor.penetration(q) for q in placed.physics.qpos) > 0.05  # as the clip gives it
    env = MHCEnv(dataclasses.replace(cfg, start_clearance=0.01))
    env.reset()
    assert all(floor.penetration(q) == 0.0 for q in env.physics.qpos)
    assert env.physics.qpos[:, 2].min() > placed.physics.qpos[:, 2].min()
    with pytest.raises(ValueError, match="start_clearance"):
        dataclasses.replace(cfg, start_clearance=-1.0)  # refused with the config, before any env is built
    placed.close(), env.close()


def test_the_executor_starts_a_lying_clip_frame_on_the_floor(floor):
    from mhc_core.executor import MHCExecutor

    ex = MHCExecutor(n=1, seed=0)
    ex.reset(pose=f"{LYING[0]}@{LYING[1]}")
    assert floor.penetration(ex.env.state.qpos[0]) == 0.0
    assert ex.env.state.qpos[0, 2] > ex.env.lib.features[ex.env.lib.index(LYING[0])].qpos[LYING[1], 2]
