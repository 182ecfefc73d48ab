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
    a = a / np.maximum(_norm(a), 1e-8)
    b = b - np.sum(a * b, -1, keepdims=True) * a
    b = b / np.maximum(_norm(b), 1e-8)
    return np.stack([a, b, R.cross(a, b)], axis=-1)


def _norm(v: np.ndarray) -> np.ndarray:
    """np.linalg.norm(v, axis=-1, keepdims=True) without its overhead (same arithmetic)."""
    return np.sqrt((v * v).sum(-1, keepdims=True))


def per_body_sum(x: np.ndarray) -> np.ndarray:
    """(N, 3B) -> (N, B): sums over each body's 3 dims (a reduction over an axis of 3 is 3x slower)."""
    return x[:, 0::3] + x[:, 1::3] + x[:, 2::3]


def per_body_all(m: np.ndarray) -> np.ndarray:
    """(N, 3B) bool -> (N, B): whether all 3 dims of each body are set (a body is given when they are)."""
    return m[:, 0::3] & m[:, 1::3] & m[:, 2::3]


_TERMS = tuple(term for term, *_ in CASCADE)
_K = np.array([k for _, _, k, _ in CASCADE])
_THRESHOLD = np.array([th for *_, th in CASCADE])
_SL = LAYOUT.slices
# Fields compared dimension by dimension, all in [0, _DIM_END): one matmul with a 0/1 matrix sums
# each field's squared errors. Height and hinge angles average over their given dims, the rest sum.
_DIM_FIELDS = ("root_z", "root_linvel", "root_angvel", "root_xy", "dof")
_DIM_MEAN = np.array([f in ("root_z", "dof") for f in _DIM_FIELDS])
_DIM_END = max(_SL[f].stop for f in _DIM_FIELDS)
_DIM_SUM = np.zeros((_DIM_END, len(_DIM_FIELDS)))
for _j, _f in enumerate(_DIM_FIELDS):
    _DIM_SUM[_SL[_f], _j] = 1.0
_FIELD_TERM = {field: i for i, (_, field, _, _) in enumerate(CASCADE)}
_DIM_TERMS = [_FIELD_TERM[f] for f in _DIM_FIELDS]
_FACING = _FIELD_TERM["root_rot"]
# Per-body position fields (a body is given when all 3 of its dims are): q^l then q^g, adjacent.
_POS = slice(_SL["local_pos"].start, _SL["global_pos"].stop)
_POS_TERMS = [_FIELD_TERM["local_pos"], _FIELD_TERM["global_pos"]]
assert _SL["local_pos"].stop == _SL["global_pos"].start
assert set(_FIELD_TERM) == set(_DIM_FIELDS) | {"root_rot", "local_pos", "global_pos"}


def _error_arrays(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, terms) squared errors and whether each term is given, terms in CASCADE order."""
    n = len(ref)
    # The 6D orientation in the caller's precision (float32 from the env); the rest in float64
    # (exact, and float64 - float32 on strided arrays is several times slower).
    m_ref = _rot6d_to_matrix(ref[:, _SL["root_rot"]])
    ref = np.asarray(ref, np.float64)
    err, given = np.empty((n, len(CASCADE))), np.empty((n, len(CASCADE)), bool)
    root_mat = s.body_mat[:, 0]

    sim = np.zeros((n, LAYOUT.size))  # the simulated humanoid as a directive row: the fields compared below
    sim[:, _SL["root_xy"].start:_SL["root_z"].stop] = s.body_pos[:, 0]
    sim[:, _SL["root_linvel"]] = s.qvel[:, :3]
    sim[:, _SL["root_angvel"]] = np.matmul(root_mat, s.qvel[:, 3:6, None])[..., 0]  # MuJoCo's is body-frame
    sim[:, _SL["dof"]] = s.qpos[:, 7:]
    sim[:, _SL["local_pos"]] = s.local_pos.reshape(n, -1)
    sim[:, _SL["global_pos"]] = s.body_pos.reshape(n, -1)
    sq = sim  # becomes the squared differences, in place: fewer large temporaries stay in cache
    sq -= ref
    dof = sq[:, _SL["dof"]]
    # Wrapped to [-pi, pi] (only its square is used, so the edge at pi is moot): 8x faster than R.wrap_angle's modulo.
    dof -= (2 * np.pi) * np.rint(dof / (2 * np.pi))
    sq *= sq

    m = mask[:, :_DIM_END]
    count = m @ _DIM_SUM
    err[:, _DIM_TERMS] = ((sq[:, :_DIM_END] * m) @ _DIM_SUM) / np.where(_DIM_MEAN, np.maximum(count, 1), 1.0)
    given[:, _DIM_TERMS] = count > 0

    cos = ((root_mat * m_ref).sum((1, 2)) - 1) / 2  # trace(root^T ref)
    err[:, _FACING] = np.arccos(np.clip(cos, -1, 1)) ** 2
    given[:, _FACING] = mask[:, _SL["root_rot"]].all(1)

    body_given = per_body_all(mask[:, _POS])
    n_bodies = body_given.reshape(n, 2, -1).sum(-1)
    err[:, _POS_TERMS] = (per_body_sum(sq[:, _POS]) * body_given).reshape(n, 2, -1).sum(-1) / np.maximum(n_bodies, 1)
    given[:, _POS_TERMS] = n_bodies > 0
    return err, given


def tracking_errors(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per term: (squared error, given) for N humanoids against reference rows ref (N, D)."""
    err, given = _error_arrays(s, ref, mask)
    return {term: (err[:, j], given[:, j]) for j, term in enumerate(_TERMS)}


def tracking_reward(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    err, given = _error_arrays(s, ref, mask)
    r = np.exp(-_K * err)
    # A term counts when every earlier given term passes its threshold (masked terms pass).
    ok = ~given | (r >= _THRESHOLD)
    passing = np.ones_like(ok)
    np.logical_and.accumulate(ok[:, :-1], axis=1, out=passing[:, 1:])
    total = np.where(given & passing, r, 0.0).sum(1)
    terms = np.where(given, r, np.nan)
    return total / np.maximum(given.sum(1), 1), {term: terms[:, j] for j, term in enumerate(_TERMS)}


def energy_cost(actions: np.ndarray, prev_actions: np.ndarray, torque: np.ndarray, cfg: RewardConfig) -> np.ndarray:
    e = cfg.w_action_rate * np.abs(actions - prev_actions).sum(1) + cfg.w_torque * np.abs(torque).sum(1)
    return np.minimum(e, cfg.energy_clip)
