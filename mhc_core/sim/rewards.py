"""Tracking reward (paper eq. 1-4): a prioritised cascade gated by the mask, and the energy cost (eq. 5).

Each term is exp(-k * error^2) over the dimensions the directive gives. A term counts only when
every earlier *given* term passes its threshold; terms of masked channels are neither counted nor
gate anything, so a fully masked channel cannot leak into the others. The sum is divided by the
number of given terms, so a perfect match scores 1 under every mask.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.layout import LAYOUT
from mhc_core.motion.features import to_heading_frame
from mhc_core.sim.physics import BodyState

# (term, directive field, error scale k, threshold that gates later terms)
CASCADE = (
    ("height", "root_z", 25.0, 0.85),  # passes within 8 cm
    ("facing", "root_rot", 2.0, 0.85),
    # k = 1 made standing still under a 0.8 m/s command score 0.53 on this term (0.88 averaged
    # with the others): staying put beat walking and risking a fall. k = 4 scores it 0.08.
    ("root_vel", "root_linvel", 4.0, 0.75),  # passes within 0.27 m/s
    ("root_angvel", "root_angvel", 0.25, 0.75),  # passes within 1.1 rad/s
    ("root_xy", "root_xy", 2.0, 0.0),
    ("dof", "dof", 2.0, 0.0),
    ("local_pos", "local_pos", 40.0, 0.0),
    ("global_pos", "global_pos", 20.0, 0.0),
)


@dataclass(frozen=True)
class RewardConfig:
    w_track: float = 0.5
    w_style: float = 0.5
    # The paper's 0.01 and 0.0002 made the per-step reward negative from the start (torques of
    # ~1 kNm summed), which with early termination teaches the policy to fall early (measured in
    # the first pilot: reward -0.19, falls rising); a tenth of each keeps the reward positive.
    w_action_rate: float = 0.001  # * sum |a_t - a_{t-1}|
    w_torque: float = 0.00002  # * sum |tau|
    energy_clip: float = 25.0


def _rot6d_to_matrix(r6: np.ndarray) -> np.ndarray:
    a, b = r6[..., :3], r6[..., 3:]
    a = a / np.maximum(np.linalg.norm(a, axis=-1, keepdims=True), 1e-8)
    b = b - np.sum(a * b, -1, keepdims=True) * a
    b = b / np.maximum(np.linalg.norm(b, axis=-1, keepdims=True), 1e-8)
    return np.stack([a, b, R.cross(a, b)], axis=-1)


def _masked_mse(err2: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Mean of err2 over the given dims; and whether any dim is given."""
    n = m.sum(axis=1)
    return (err2 * m).sum(axis=1) / np.maximum(n, 1), n > 0


def tracking_errors(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per term: (squared error, given) for N humanoids against reference rows ref (N, D)."""
    sl = LAYOUT.slices
    root_pos, root_rot = s.body_pos[:, 0], s.body_rot[:, 0]
    ang_world = R.quat_rotate(root_rot, s.qvel[:, 3:6])
    m_rot = _rot6d_to_matrix(ref[:, sl["root_rot"]])
    rel = np.einsum("nji,njk->nik", R.quat_to_matrix(root_rot), m_rot)
    angle = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
    n = len(ref)
    sim = {
        "root_z": root_pos[:, 2:3],
        "root_linvel": s.qvel[:, :3],
        "root_angvel": ang_world,
        "root_xy": root_pos[:, :2],
        "dof": s.qpos[:, 7:],
        "local_pos": _local_pos(s).reshape(n, -1),
        "global_pos": s.body_pos.reshape(n, -1),
    }
    out = {}
    for term, field, _, _ in CASCADE:
        m = mask[:, sl[field]]
        if field == "root_rot":
            out[term] = (angle ** 2, m.all(axis=1))
            continue
        diff = sim[field] - ref[:, sl[field]]
        if field == "dof":
            diff = R.wrap_angle(diff)
        if field in ("local_pos", "global_pos"):  # per-body squared distance, bodies given when all 3 dims are
            d2 = (diff.reshape(n, -1, 3) ** 2).sum(-1)
            out[term] = _masked_mse(d2, m.reshape(n, -1, 3).all(-1))
        elif field in ("root_linvel", "root_angvel", "root_xy"):
            out[term] = ((diff ** 2 * m).sum(1), m.any(1))
        else:
            out[term] = _masked_mse(diff ** 2, m)
    return out


def _local_pos(s: BodyState) -> np.ndarray:
    return to_heading_frame(s.body_pos[:, 0], s.body_rot[:, 0], s.body_pos)


def tracking_reward(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    errors = tracking_errors(s, ref, mask)
    n = len(ref)
    total = np.zeros(n)
    n_given = np.zeros(n)
    passing = np.ones(n, dtype=bool)
    terms = {}
    for term, _, k, threshold in CASCADE:
        err2, given = errors[term]
        r = np.exp(-k * err2)
        terms[term] = np.where(given, r, np.nan)
        total += np.where(given & passing, r, 0.0)
        n_given += given
        passing &= ~given | (r >= threshold)
    return total / np.maximum(n_given, 1), terms


def energy_cost(actions: np.ndarray, prev_actions: np.ndarray, torque: np.ndarray, cfg: RewardConfig) -> np.ndarray:
    e = cfg.w_action_rate * np.abs(actions - prev_actions).sum(1) + cfg.w_torque * np.abs(torque).sum(1)
    return np.minimum(e, cfg.energy_clip)
