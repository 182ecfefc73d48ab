"""A pool of fallen poses (section 4.1): drop the humanoid with a random orientation and random
PD targets, let it come to rest, keep the final state. Generated once, seeded, cached on disk."""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

import mujoco
import numpy as np

from mhc_core import rotations as R
from mhc_core.sim.character import PhysicsConfig

POOL_SIZE = 256
FALL_SECONDS = 2.5  # ASE's 150 physics steps at 60 Hz, then some time to settle
POOL_SEED = 1234
# m: the pelvis heights of rising_frames(): off the ground (the lowest frames are lying, what the
# dropped pool already has) to where the clips are nearly up (they stand with the pelvis at ~0.7)
RISING_PELVIS = (0.15, 0.6)


def cache_dir() -> Path:
    return Path(os.environ.get("MHC_CACHE_DIR", Path.home() / ".cache" / "mhc"))


class FallenPool:
    _cache: dict = {}

    def __init__(self, qpos: np.ndarray, qvel: np.ndarray):
        self.qpos, self.qvel = qpos, qvel

    @classmethod
    def get(cls, model: mujoco.MjModel, cfg: PhysicsConfig) -> "FallenPool":
        key = hashlib.sha1(repr((cfg, POOL_SIZE, FALL_SECONDS, POOL_SEED, model.nq)).encode()).hexdigest()[:12]
        if key not in cls._cache:
            path = cache_dir() / f"fallen_{key}.npz"
            if path.is_file():
                with np.load(path) as z:
                    pool = cls(z["qpos"], z["qvel"])
            else:
                pool = generate(model, cfg)
                path.parent.mkdir(parents=True, exist_ok=True)
                tmp = path.with_suffix(".tmp.npz")
                np.savez(tmp, qpos=pool.qpos, qvel=pool.qvel)
                tmp.replace(path)
            cls._cache[key] = pool
        return cls._cache[key]

    def sample(self, rng: np.random.Generator, xy) -> tuple[np.ndarray, np.ndarray]:
        """A random fallen pose, turned by a random yaw, with its pelvis moved to xy."""
        i = int(rng.integers(len(self.qpos)))
        q, v = self.qpos[i].copy(), self.qvel[i].copy()
        yaw = rng.uniform(-np.pi, np.pi)
        turn = R.yaw_quat(yaw)
        q[3:7] = R.to_wxyz(R.quat_mul(turn, R.from_wxyz(q[3:7])))
        q[:2] = xy
        v[:3] = R.quat_rotate(turn, v[:3])  # the free joint's linear velocity is in the world frame, its angular in the body's
        return q, v


def rising_frames(lib, pelvis_range: tuple[float, float] = RISING_PELVIS) -> FallenPool:
    """The fall clips' frames on the way back up, with their velocities: after each clip's lowest
    pelvis, those with the pelvis within pelvis_range (m). Starting there is a reverse curriculum:
    from a half-risen pose the rest of a get-up is short, and what the policy learns there reaches
    back toward the ground."""
    qpos, qvel = [], []
    for name, f in zip(lib.names, lib.features):
        if "Fall_" not in name:
            continue
        z = f.root_pos[:, 2]
        after = np.arange(len(z)) > int(np.argmin(z))
        keep = after & (z >= pelvis_range[0]) & (z <= pelvis_range[1])
        qpos.append(f.qpos[keep])
        qvel.append(f.qvel[keep])
    if not qpos:
        raise ValueError("rising starts need fall clips (Fall_*) in env.clips")
    return FallenPool(np.concatenate(qpos), np.concatenate(qvel))


def generate(model: mujoco.MjModel, cfg: PhysicsConfig, n: int = POOL_SIZE, seed: int = POOL_SEED) -> FallenPool:
    from mhc_core.sim.actions import ActionConfig, ActionMap
    from mhc_core.sim.physics import BatchedPhysics

    rng = np.random.default_rng(seed)
    phys = BatchedPhysics(model, n, cfg, nthread=2)
    amap = ActionMap(model, ActionConfig(mode="absolute"))
    qpos = np.tile(model.qpos0, (n, 1))
    qpos[:, 2] = 1.0
    qpos[:, 3:7] = R.to_wxyz(R.normalize(rng.normal(size=(n, 4))))
    phys.set_state(np.arange(n), qpos, np.zeros((n, model.nv)))
    steps = int(FALL_SECONDS * cfg.control_hz)
    for t in range(steps):
        a = rng.uniform(-0.5, 0.5, size=(n, model.nu)).astype(np.float32) if t < steps // 2 else a
        phys.step(amap.offset + amap.scale * a)
    out_q = phys.qpos.copy()
    phys.close()
    ok = np.isfinite(out_q).all(1) & (out_q[:, 2] < 0.6)
    return FallenPool(out_q[ok], np.zeros((int(ok.sum()), model.nv)))
