"""Tracking reward (paper eq. 1-4): a prioritised cascade gated by the mask, and the energy cost (eq. 5).

Each term is exp(-k * error^2) over the dimensions the directive gives. A term counts only when
every earlier *given* term passes its threshold; terms of masked channels are neither counted nor
gate anything, so a fully masked channel cannot leak into the others. The sum is divided by the
number of given terms, so a perfect match scores 1 under every mask.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core import kernels
from mhc_core.directives.layout import LAYOUT
from mhc_core.sim.physics import BodyState
from mhc_core.skeleton import BODY_INDEX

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
    # The facing term's k (CASCADE's default, 2.0): at k = 2 a pelvis tilted 1.7 rad (a body
    # folded over on all fours) scores 0.003 and gates every later term off, so that pose keeps the
    # height term alone. A smaller k slopes the facing term toward standing, though at 0.5 it did
    # not lead off the pose (curriculum step 14, model card); w_upright below does.
    facing_k: float = 2.0
    # An ungated shaping term for getting up (0: off, as in the earlier runs): w_upright * upright()
    # beside the tracking reward. Folded over on feet, sword and shield with the pelvis at a standing
    # joystick directive's 0.73 m, the height term is 1, the facing term ~0 and it gates off the
    # rest: a quarter of a full score under a root directive, and a way up that first lowers the
    # pelvis loses reward (the height term halves 17 cm off). upright() pays for raising the head
    # whatever the pelvis does.
    w_upright: float = 0.0
    # False: a humanoid down (poses.fallen_poses) while its directive stands scores no tracking reward,
    # so that down, upright() alone slopes the way up. With w_upright 0.3 the folded pose scores 0.07
    # instead of 0.19 (under a root directive: the height term's 0.125 and 0.3 x upright()'s 0.22),
    # below kneeling on the fall clips' way up (upright() 0.45-0.7: 0.13-0.21); standing scores
    # 0.3 + 0.5 x track.
    track_when_down: bool = True
    # True: the paper's prioritised cascade (a term counts only when every earlier given term passes).
    # False: every given term counts, as in DeepMimic and MaskedMimic's full-directive teacher. Under
    # a full clip directive the cascade almost never reached the pose terms: rolling out curriculum
    # step 27's snapshot 750 on its clips, the root terms passed on 4% of steps on the slashes, 14% on
    # the falls and 16% on the taunts (`python bench/reward_gates.py --config
    # configs/stage1_clip_teacher_loose.yaml --checkpoint CK`), so sword, hands and limbs went unpaid.
    # Turned off for that teacher (curriculum step 28), 40 minutes of PPO did not move the Stage-1 clip
    # check (docs/model_card.md, 'Session 18').
    gated: bool = True


# upright(): half from the head's height over the pelvis, half from the head's height, each a ramp
# between these (m). The ramps' tops sit low (head over pelvis: the non-fall clips' 1st percentile is
# 0.32; head: 5th percentile 1.0): 97.9% of those clips' frames score 1, so the term's slope
# is in the poses on the ground: folded over (head 0.2 m below the pelvis, head ~0.5 m) scores 0.2,
# lying on the back ~0.2, kneeling on the fall clips' way up 0.45-0.7.
UPRIGHT_OVER = (-0.2, 0.3)
UPRIGHT_HEAD = (0.2, 0.9)
# m: a directive whose pelvis is below this lies down itself (the fall clips): upright() is 1, and
# the env does not count the humanoid's fall
UPRIGHT_EXEMPT_BELOW = 0.5


_TERMS = tuple(term for term, *_ in CASCADE)
_K = np.array([k for _, _, k, _ in CASCADE])
_THRESHOLD = np.array([th for *_, th in CASCADE])
# The kernel computes one term per field in CASCADE's order, reading these fields' first columns.
_KERNEL_FIELDS = np.array([LAYOUT.slices[f].start for f in ("root_xy", "root_z", "root_rot", "root_linvel",
                                                                "root_angvel", "dof", "local_pos", "global_pos")])
assert [f for _, f, _, _ in CASCADE] == ["root_z", "root_rot", "root_linvel", "root_angvel", "root_xy", "dof",
                                          "local_pos", "global_pos"]


def _error_arrays(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(N, terms) squared errors and whether each term is given, terms in CASCADE order."""
    n = len(ref)
    err, given = np.empty((n, len(CASCADE))), np.empty((n, len(CASCADE)), bool)
    kernels.tracking_errors_into(err, given, s.body_pos, s.body_mat, s.qpos, s.qvel, *s.heading_cos_sin, ref, mask,
                                 _KERNEL_FIELDS)
    return err, given


def tracking_errors(s: BodyState, ref: np.ndarray, mask: np.ndarray) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Per term: (squared error, given) for N humanoids against reference rows ref (N, D)."""
    err, given = _error_arrays(s, ref, mask)
    return {term: (err[:, j], given[:, j]) for j, term in enumerate(_TERMS)}


def term_scales(cfg: RewardConfig) -> np.ndarray:
    """Each CASCADE term's k under cfg (the facing term's may be set)."""
    k = _K.copy()
    k[_TERMS.index("facing")] = cfg.facing_k
    return k


def cascade_passing(r: np.ndarray, given: np.ndarray) -> np.ndarray:
    """(N, terms) whether each term counts under the cascade: every earlier given term passes its
    threshold (masked terms pass)."""
    ok = ~given | (r >= _THRESHOLD)
    passing = np.ones_like(ok)
    np.logical_and.accumulate(ok[:, :-1], axis=1, out=passing[:, 1:])
    return passing


def tracking_reward(s: BodyState, ref: np.ndarray, mask: np.ndarray, k: np.ndarray = _K,
                    gated: bool = True) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """(N,) tracking reward in [0, 1] and each term's value (NaN where not given). `gated`: the
    cascade (RewardConfig.gated); else every given term counts."""
    err, given = _error_arrays(s, ref, mask)
    r = np.exp(-k * err)
    counts = given & cascade_passing(r, given) if gated else given
    total = np.where(counts, r, 0.0).sum(1)
    terms = np.where(given, r, np.nan)
    return total / np.maximum(given.sum(1), 1), {term: terms[:, j] for j, term in enumerate(_TERMS)}


def _ramp(x: np.ndarray, lo_hi: tuple[float, float]) -> np.ndarray:
    lo, hi = lo_hi
    return np.clip((x - lo) / (hi - lo), 0.0, 1.0)


def upright(body_pos: np.ndarray, lying: np.ndarray) -> np.ndarray:
    """(N,) in [0, 1]: how far each humanoid (world body positions (N, 17, 3)) is up off the ground,
    1 where its directive lies down itself (`lying`: directive_lies_down's, which the env has at
    hand for its fall count)."""
    head, pelvis = body_pos[:, BODY_INDEX["head"], 2], body_pos[:, 0, 2]
    u = 0.5 * _ramp(head - pelvis, UPRIGHT_OVER) + 0.5 * _ramp(head, UPRIGHT_HEAD)
    return np.where(lying, 1.0, u)


_ROOT_Z = LAYOUT.slices["root_z"].start
_PELVIS_GLOBAL_Z = LAYOUT.slices["global_pos"].start + 2  # body 0's z


def directive_pelvis_height(ref: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N,) each directive row's pelvis height: its root height where given, else its pelvis's
    global position where given, else inf. (Masked values are zero: read unmasked, a directive
    without root height would always be lying down.)"""
    return np.where(mask[:, _ROOT_Z], ref[:, _ROOT_Z], np.where(mask[:, _PELVIS_GLOBAL_Z], ref[:, _PELVIS_GLOBAL_Z], np.inf))


def directive_lies_down(ref: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N,) whether each directive row puts the pelvis below UPRIGHT_EXEMPT_BELOW (where it gives
    a pelvis height at all)."""
    return directive_pelvis_height(ref, mask) < UPRIGHT_EXEMPT_BELOW


def energy_cost(actions: np.ndarray, prev_actions: np.ndarray, torque: np.ndarray, cfg: RewardConfig) -> np.ndarray:
    e = cfg.w_action_rate * np.abs(actions - prev_actions).sum(1) + cfg.w_torque * np.abs(torque).sum(1)
    return np.minimum(e, cfg.energy_clip)
