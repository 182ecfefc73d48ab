"""Start poses clear of the floor.

The mocap's bodies are not our capsules: lying, the fall clips reach 15-35 cm into the floor (the
upper arm, torso and sword hilt; `python bench/floor_penetration.py`), and a humanoid placed there
is thrown up by the contact solver (Fall_Backward's frame 95: the pelvis from 0.22 to 1.19 m in a
third of a second). A start lifted by its deepest penetration touches the floor instead, as
PHC-style motion libraries fix a clip's height to the ground."""
from __future__ import annotations

import mujoco
import numpy as np

START_CLEARANCE = 0.005  # m: what the executor leaves between a lifted clip pose and the floor


class FloorClearance:
    """Measures how far a pose reaches into the floor, and lifts it out, on its own MjData (the
    model's geoms, the physics' contact settings)."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.data = mujoco.MjData(model)
        self.floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        if self.floor < 0:
            raise ValueError("FloorClearance: the model has no geom named 'floor'")

    def penetration(self, qpos: np.ndarray) -> float:
        """m >= 0: how deep the pose's deepest geom is in the floor (0: clear of it)."""
        d = self.data
        d.qpos[:] = qpos
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_collision(self.model, d)
        c = d.contact
        on_floor = (c.geom1 == self.floor) | (c.geom2 == self.floor)
        return max(0.0, -float(c.dist[on_floor].min())) if on_floor.any() else 0.0

    def lift(self, qpos: np.ndarray, clearance: float = 0.0) -> np.ndarray:
        """(nq,) or (n, nq) poses, each one that reaches into the floor raised by its depth plus
        `clearance` (m); the others as given. A copy."""
        if clearance < 0:
            raise ValueError(f"clearance must be >= 0 m, got {clearance}")
        out = np.array(qpos, dtype=np.float64, copy=True)
        for q in out.reshape(-1, self.model.nq):
            depth = self.penetration(q)
            if depth > 0:
                q[2] += depth + clearance
        return out
