"""The batched MHC environment: N humanoids at 30 Hz following per-humanoid masked directives.

A small vec-env protocol (reset / step -> StepOutput), used by training, evaluation and the
executor alike. Episodes follow the paper's section 4.1 unless the caller sets directives itself.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np

from mhc_core import kernels
from mhc_core import rotations as R
from mhc_core.directives.builders import joystick
from mhc_core.directives.directive import Directive, place_rows
from mhc_core.directives.episodes import ClipDirectives, DirectiveBank, EpisodeConfig, place
from mhc_core.directives.layout import LAYOUT, OBS_INDEX
from mhc_core.motion.library import MotionLibrary, load_library
from mhc_core.sim.actions import ActionConfig, ActionMap, directive_dof_velocity
from mhc_core.sim.character import PhysicsConfig, build_model
from mhc_core.sim.fallen import FallenPool, rising_frames
from mhc_core.sim.floor import FloorClearance
from mhc_core.sim.observations import OBS_STEP, PROPRIO_SIZE, directive_window, proprioception
from mhc_core.sim.physics import BatchedPhysics, BodyState
from mhc_core.sim.poses import fallen_poses, up_again
from mhc_core.sim.rewards import (RewardConfig, directive_lies_down, directive_pelvis_height, energy_cost, term_scales,
                                  tracking_reward, upright)

STANDING = joystick(0.0, 0.0, seconds=10.0)  # fallen_stand_prob's directive, placed at each start
# env.clip_priority's running failure share: each episode's end moves its clip's by this much of the
# way (an average over its last ~20 episodes: a few minutes of training on 87 clips)
CLIP_FAILURE_RATE = 0.05
FALLEN_STAND_LABEL = "joystick:stand"
_DRIFT_FIELDS = np.array([LAYOUT.slices[f].start for f in ("root_xy", "root_linvel", "global_pos")])


@dataclass(frozen=True)
class EnvConfig:
    n_envs: int = 128
    physics: PhysicsConfig = PhysicsConfig()
    episode: EpisodeConfig = EpisodeConfig()
    actions: ActionConfig = ActionConfig()
    rewards: RewardConfig = RewardConfig()
    window: tuple[int, ...] = (1, 2, 4, 8, 15)  # future directive steps the policy sees
    bank_size: int = 512  # pre-sampled unmasked episode directives
    # Chance that a reset also renews one bank entry (~7 ms of forward kinematics each: at 1/16 this
    # was 40% of a reset under random actions). At 1/64 a 512-entry bank is renewed every ~30k resets,
    # about 15 minutes of training.
    bank_refresh: float = 1 / 64
    fallen_init_prob: float = 0.1
    # Of the fallen starts, the share that start from a fall clip's frame on the way back up
    # (fallen.rising_frames: a reverse curriculum) rather than a dropped pose. Needs fall clips.
    rising_start_prob: float = 0.0
    # Of the fallen starts, the share whose directive is replaced by the standing joystick facing the
    # pelvis's heading: what the Stage-1 get-up check and an FSM's idle after a fall ask.
    fallen_stand_prob: float = 0.0
    # m: a start pose that reaches into the floor (the fall clips' lying frames, 15-35 cm; the
    # rising pool's) is lifted until it is this far above it (sim/floor.py); None: placed as given,
    # as every config before session 30 ran (such a start is thrown up by the contact solver). The
    # dropped pool's settled poses rest 0-15 mm into it (contact softness) and are lifted too: they
    # start a centimetre or two up and drop onto the floor.
    start_clearance: float | None = None
    getup_grace_steps: int = 90  # after a fallen start, falls do not terminate for this long
    max_fallen_steps: int = 10  # consecutive fallen steps before termination
    terminate_on_fall: bool = True
    # Early termination on drifting from the directive (DeepMimic/PHC-style): without it a policy
    # that stands while the reference walks away keeps most of its tracking reward. Measured as
    # the mean error of the given global body positions, else the root's xy when that is given;
    # a joystick directive (no positions) never drifts. Fallen starts are exempt during their grace.
    terminate_on_drift: bool = True
    max_body_error: float = 0.5  # m, mean over given global body positions
    max_root_error: float = 1.0  # m, root xy, when only it is given
    # A velocity-only directive (a joystick) gives no position, yet its velocities integrate to a
    # path: a humanoid further than this from it has not followed them (standing scored 0.55 of a
    # perfect 1.0 under a walk's root directive, and curriculum steps 3-4 stood). None: never
    # checked (the default, so that the earlier configs in configs/ still mean what they ran).
    max_path_error: float | None = None  # m
    auto_reset: bool = True
    compute_rewards: bool = True  # the executor needs none
    clips: tuple[str, ...] | None = None  # subset of the library; None = all 87
    # Multiplies ASE's sampling weight of the named clips (a curriculum's emphasis), e.g. {RunForward: 3}
    clip_weight_scale: dict[str, float] | None = None
    # Prioritised clip sampling (PHC's hard-motion mining): 0 draws the bank's entries uniformly
    # (the clips at their sampling weights); p in (0, 1] draws entry e with probability in
    # proportion to (1 - p) + p * f(c) / mean f, f(c) the running share of the episodes begun on e's
    # first clip c that ended in a fall or drift (CLIP_FAILURE_RATE's average; a clip none has ended
    # on yet counts as the mean of those known, or 1), the mean over the entries: the clips a policy
    # fails are drawn more, in proportion to how often. Joystick episodes and fallen starts, whose
    # ends say little of their clip, are not counted. Below 1 a share of draws stays uniform, so a
    # clip whose failures vanished is still drawn and a relapse seen.
    clip_priority: float = 0.0
    nthread: int = 2
    seed: int = 0

    def __post_init__(self):
        if self.start_clearance is not None and not self.start_clearance >= 0:
            raise ValueError(f"env.start_clearance must be >= 0 m (or null), got {self.start_clearance}")
        if not 0.0 <= self.clip_priority <= 1.0:
            raise ValueError(f"env.clip_priority must be in [0, 1], got {self.clip_priority}")

    def driven(self, **changes) -> "EnvConfig":
        """This configuration as evaluation and the executor run it: the caller sets every
        directive and pose and decides when an episode ends (no early termination, no auto-reset,
        no fallen starts, a one-entry directive bank), with `changes` on top."""
        return dataclasses.replace(self, auto_reset=False, terminate_on_fall=False, terminate_on_drift=False,
                                   fallen_init_prob=0.0, bank_size=1, **changes)

    @property
    def obs_size(self) -> int:
        return PROPRIO_SIZE + OBS_STEP * (len(self.window) + 1)


@dataclass
class StepOutput:
    obs: np.ndarray  # (N, obs_size) float32, after auto-reset for finished envs
    reward: np.ndarray  # (N,)
    terminated: np.ndarray  # (N,) bool: fell or blew up (no bootstrap)
    truncated: np.ndarray  # (N,) bool: directive ended (bootstrap from final_obs)
    # (n_done, obs_size): the last observations of the humanoids that finished this step, before
    # any auto-reset, in index order (rows of np.flatnonzero(done)); only those, as copying the
    # whole (N, obs_size) array cost more than observing them
    final_obs: np.ndarray
    info: dict = field(default_factory=dict)

    @property
    def done(self) -> np.ndarray:
        return self.terminated | self.truncated


class MHCEnv:
    def __init__(self, cfg: EnvConfig = EnvConfig(), library: MotionLibrary | None = None, full_view: bool = False):
        """With `full_view`, each drawn clip episode's directive is also kept as its clip gives it,
        before the episode's mask (observe_full, full_action_inputs): what a privileged teacher sees
        (MaskedMimic's: distill.full_view). Not a config field: it changes no observation, action or
        reward of the env, only what a trainer can ask of it."""
        self.cfg = cfg
        self.n = cfg.n_envs
        self.model = build_model(cfg.physics)
        self.lib = library or load_library(cfg.clips)
        self.clip_directives = ClipDirectives(self.lib, cfg.clip_weight_scale)
        self.rng = np.random.default_rng(cfg.seed)
        self.bank = DirectiveBank(self.clip_directives, cfg.episode, self.rng, cfg.bank_size)
        self.physics = BatchedPhysics(self.model, self.n, cfg.physics, cfg.nthread)
        self.action_map = ActionMap(self.model, cfg.actions)
        self.fallen_pool = FallenPool.get(self.model, cfg.physics) if cfg.fallen_init_prob > 0 else None
        self.rising_pool = rising_frames(self.lib) if cfg.fallen_init_prob > 0 and cfg.rising_start_prob > 0 else None
        self.floor = FloorClearance(self.model) if cfg.start_clearance is not None else None
        self.max_len = cfg.episode.length
        pad = self.max_len + max(cfg.window) + 1
        self.values = np.zeros((self.n, pad, LAYOUT.size), np.float32)
        # A drawn episode's rows are placed as the window reaches them (a reset writing all 300 rows
        # was a third of its cost): humanoid i shows bank entry _slot[i] (-1: values written in full)
        # by _placement[i], rows below _written[i] in place: between steps, all that the next reads.
        self._slot = np.full(self.n, -1)
        self._placement = np.zeros((self.n, 4), np.float32)
        self._written = np.zeros(self.n, np.int64)
        self._lookahead = max(cfg.window) + 2
        # full_view: humanoid i's unmasked rows (its bank entry's own mask, full_mask[i]) placed beside
        # values as _full_written[i] says, where has_full[i] (a drawn clip episode; not a joystick's,
        # nor a directive set from outside, whose unmasked values the env never had)
        self.full_view = full_view
        self.full_values = np.zeros_like(self.values) if full_view else None
        self.full_mask = np.zeros((self.n, LAYOUT.size), bool)
        self.has_full = np.zeros(self.n, bool)
        self._full_written = np.zeros(self.n, np.int64)
        self.mask = np.zeros((self.n, LAYOUT.size), bool)
        self.length = np.full(self.n, self.max_len)
        self.t = np.zeros(self.n, np.int64)
        self.fallen_steps = np.zeros(self.n, np.int64)
        self.grace = np.zeros(self.n, np.int64)
        self.fallen_start = np.zeros(self.n, bool)  # this episode started down
        self.got_up = np.zeros(self.n, bool)  # ... and has been up since (GOT_UP_PELVIS)
        self.prev_actions = np.zeros((self.n, self.model.nu), np.float32)
        self.path_xy = np.zeros((self.n, 2))  # where the directive's given root velocities lead (world xy)
        self.labels = [""] * self.n
        # each episode's clips: (label, first step, the clip's frame at that step; -1 unknown)
        self.segments: list[tuple[tuple[str, int, int], ...]] = [()] * self.n
        self.episode_return = np.zeros(self.n)
        self.blowups = 0
        # env.clip_priority's f, by segment label (_unseen_failure where absent)
        self.clip_failure: dict[str, float] = {}
        self._window = np.asarray(cfg.window)
        self._reward_k = term_scales(cfg.rewards)
        self.state: BodyState | None = None

    def close(self) -> None:
        self.physics.close()

    # -- resumable state -------------------------------------------------------------------
    _ARRAYS = ("values", "mask", "length", "t", "fallen_steps", "grace", "prev_actions", "episode_return", "path_xy",
               "fallen_start", "got_up")

    @property
    def down(self) -> np.ndarray:
        """(N,) the humanoids on the ground now (the fall rule, under a directive that is not lying
        down), or whose fallen start is not up again yet."""
        return (self.fallen_start & ~self.got_up) | (self.fallen_steps > 0)

    @property
    def rising(self) -> np.ndarray:
        """(N,) fallen starts off the ground that have not stood up yet (the pelvis never above
        GOT_UP_PELVIS in a pose that is not down): the part of a get-up after leaving the ground."""
        return self.fallen_start & ~self.got_up & ~self.is_fallen(self.state)

    def get_state(self) -> dict:
        """Everything needed to continue bit-for-bit (the bank is stored as its seeds; every
        episode's rows are placed first, the numbers they would have had)."""
        self._place_rows(np.full(self.n, self.values.shape[1]))
        st = {k: getattr(self, k).copy() for k in self._ARRAYS}
        st.update(physics=self.physics.state.copy(), sensors=self.physics._sensors.copy(), labels=list(self.labels),
                  segments=list(self.segments),
                  blowups=self.blowups, rng=self.rng.bit_generator.state, bank_seeds=list(self.bank.seeds))
        if self.full_view:
            st.update(full_values=self.full_values.copy(), full_mask=self.full_mask.copy(), has_full=self.has_full.copy())
        if self.cfg.clip_priority > 0:
            st["clip_failure"] = dict(self.clip_failure)
        return st

    def set_state(self, st: dict) -> None:
        for k in self._ARRAYS:
            if k in st:
                getattr(self, k)[...] = st[k]
        self._slot[:] = -1  # the saved values are whole
        if self.full_view and "full_values" in st:
            self.full_values[...], self.full_mask[...], self.has_full[...] = (st["full_values"], st["full_mask"],
                                                                               st["has_full"])
        elif self.full_view:  # saved without it (a run resumed with distill.full_view on): from each next reset
            self.has_full[:] = False
        self.physics.state[...] = st["physics"]
        self.physics._sensors[...] = st["sensors"]
        self.labels, self.blowups = list(st["labels"]), int(st["blowups"])
        self.clip_failure = dict(st.get("clip_failure", {}))  # a state saved without priorities: none learnt yet
        # a state saved before segments were kept has none, one before their clip frames were kept
        # has pairs: their frames are unknown
        self.segments = [tuple((*seg, -1)[:3] for seg in segs) for segs in st.get("segments", [()] * self.n)]
        self.rng.bit_generator.state = st["rng"]
        self.bank.restore(st["bank_seeds"])
        self.state = self.physics.read()
        if "path_xy" not in st:  # a state saved before the path check: each path starts where its humanoid is
            self.path_xy[...] = self.state.body_pos[:, 0, :2]

    # -- directives ------------------------------------------------------------------------
    def set_directive(self, i: int, d: Directive) -> None:
        """Give humanoid i a new directive, starting at its first step (does not move the humanoid)."""
        self._write_directive(i, d.values, d.mask, d.label)
        self.segments[i] = ((d.label, 0, d.first_frame),)

    def _write_directive(self, i: int, values: np.ndarray, mask: np.ndarray, label: str) -> None:
        L = min(len(values), self.max_len)
        self.values[i, :L] = values[:L]  # zero where masked (a Directive's are): observe() relies on it
        self._directive_written(i, L, mask, label)

    def _directive_written(self, i: int, L: int, mask: np.ndarray, label: str) -> None:
        """Humanoid i's first L directive rows are in place: hold the last, start at step 0."""
        self.values[i, L:] = self.values[i, L - 1]  # hold the last step: the window looks past the end
        self._slot[i] = -1
        self.has_full[i] = False
        self._directive_set(i, L, mask, label)

    def _directive_set(self, i: int, L: int, mask: np.ndarray, label: str) -> None:
        """Humanoid i follows an L-step directive under `mask` from its step 0."""
        self.mask[i] = mask
        self.length[i] = L
        self.t[i] = 0
        self.labels[i] = label

    # -- reset -----------------------------------------------------------------------------
    def reset(self) -> np.ndarray:
        self._reset_ids(np.arange(self.n))
        self.state = self.physics.read()
        return self.observe()

    def _reset_ids(self, ids: np.ndarray) -> None:
        qpos = np.zeros((len(ids), self.model.nq))
        qvel = np.zeros((len(ids), self.model.nv))
        self.bank.refresh(int(self.rng.binomial(len(ids), self.cfg.bank_refresh)), self._release_slot)
        weights = self.entry_weights() if self.cfg.clip_priority > 0 else None
        for k, i in enumerate(ids):
            start = self.bank.draw(self.rng, self.cfg.episode, out=self.values[i, :self.max_len], lazy=True,
                                   entry_weights=weights)
            steps = start.length or self.max_len
            if start.values is None:
                self._slot[i], self._placement[i], self._written[i] = start.slot, start.placement, 0
                self._directive_set(i, steps, start.mask, start.label)
                if self.full_view:
                    self.full_mask[i], self.has_full[i], self._full_written[i] = self.bank.items[start.slot].mask, True, 0
            else:
                self._directive_written(i, steps, start.mask, start.label)
            qpos[k], qvel[k] = start.qpos0, start.qvel0
            self.segments[i] = start.segments
            self.grace[i] = 0
            self.fallen_start[i] = self.got_up[i] = False
            if self.fallen_pool is not None and self.rng.random() < self.cfg.fallen_init_prob:
                rising = self.rising_pool is not None and self.rng.random() < self.cfg.rising_start_prob
                pool = self.rising_pool if rising else self.fallen_pool
                qpos[k], qvel[k] = pool.sample(self.rng, start.qpos0[:2])
                self.grace[i] = self.cfg.getup_grace_steps
                self.fallen_start[i] = True
                if self.cfg.fallen_stand_prob > 0 and self.rng.random() < self.cfg.fallen_stand_prob:
                    self._stand_still(i, qpos[k])
        if self.floor is not None:
            qpos = self.floor.lift(qpos, self.cfg.start_clearance)
        self._start_at(ids, qpos, qvel)
        self.episode_return[ids] = 0
        self._place_rows(self.t + self._lookahead)

    def entry_weights(self) -> np.ndarray:
        """(bank size,) the probabilities env.clip_priority draws the bank's entries by (an entry's
        clip: its first segment's)."""
        unseen = self._unseen_failure()
        f = np.array([self.clip_failure.get(segs[0][0] if segs else "", unseen) for segs in self.bank.segments])
        p = self.cfg.clip_priority
        w = (1.0 - p) + p * (f / f.mean() if f.mean() > 0 else 1.0)
        return w / w.sum()

    def _record_outcomes(self, ids: np.ndarray, failed: np.ndarray) -> None:
        """env.clip_priority's running failure shares, moved by the episodes of humanoids `ids`
        ending now (before their reset), `failed` (len(ids),) where by a fall or drift: each counts
        for the clip it began on (its entry's, as entry_weights weighs it), but not a joystick
        episode or a fallen start."""
        for i, bad in zip(ids, failed):
            if self.labels[i].startswith("joystick:") or self.fallen_start[i] or not self.segments[i]:
                continue
            clip = self.segments[i][0][0]
            f = self.clip_failure.get(clip, self._unseen_failure())
            self.clip_failure[clip] = f + CLIP_FAILURE_RATE * (float(bad) - f)

    def _unseen_failure(self) -> float:
        """The failure share of a clip no counted episode has ended on yet: the mean of those known, or 1."""
        known = self.clip_failure.values()
        return sum(known) / len(known) if known else 1.0

    def _stand_still(self, i: int, qpos: np.ndarray) -> None:
        """Humanoid i's directive becomes the standing joystick, facing the heading of its pelvis in
        `qpos` (its start) and holding where it lies."""
        yaw = float(R.heading(R.from_wxyz(qpos[3:7])))
        d = place(STANDING, yaw, qpos[:2])
        self._write_directive(i, d.values, d.mask, FALLEN_STAND_LABEL)
        self.segments[i] = ((FALLEN_STAND_LABEL, 0, -1),)

    def _place_rows(self, upto: np.ndarray) -> None:
        """Place every lazily drawn episode's rows up to (not including) upto[i]."""
        place_rows(self.values, self.bank.table, self._slot, self._placement, self.mask, self._written, upto)
        if self.full_view:
            place_rows(self.full_values, self.bank.table, np.where(self.has_full, self._slot, -1), self._placement,
                       self.full_mask, self._full_written, upto)

    def _release_slot(self, slot: int) -> None:
        """The bank is about to renew entry `slot`: the episodes showing it get all their rows now."""
        users = self._slot == slot
        if users.any():
            self._place_rows(np.where(users, self.values.shape[1], 0))
            self._slot[users] = -1

    def clip_segments(self, ids: np.ndarray) -> tuple[list[str], np.ndarray]:
        """For humanoids `ids`: the clip each is on (its segment's label; "" where the directive
        is no clip's, a joystick's say) and the steps since that segment began (since the last jump
        between clips, or the start): the segment holding directive step t, the one the last step
        tracked, or the next step tracks where the episode goes on."""
        clips, since = [], np.zeros(len(ids), np.int64)
        for k, i in enumerate(ids):
            label, first, _ = self._segment_at(int(i))
            clips.append(label)
            since[k] = self.t[i] - first
        return clips, since

    def clip_frames(self, ids: np.ndarray) -> np.ndarray:
        """(len(ids),) the frame of its clip each humanoid's directive step t is (clip_segments'
        segment), -1 where unknown (no clip, or a state saved before frames were kept)."""
        out = np.full(len(ids), -1, np.int64)
        for k, i in enumerate(ids):
            _, first, frame = self._segment_at(int(i))
            if frame >= 0:
                out[k] = frame + self.t[i] - first
        return out

    def _segment_at(self, i: int) -> tuple[str, int, int]:
        t = int(self.t[i])
        return next((seg for seg in reversed(self.segments[i]) if seg[1] <= t), ("", 0, -1))

    def place(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Put humanoids in given states (the executor's reset)."""
        self._start_at(np.asarray(ids), qpos, qvel)
        self.state = self.physics.read()

    def _start_at(self, ids: np.ndarray, qpos: np.ndarray, qvel: np.ndarray) -> None:
        """Humanoids `ids` start over in these states: no fall count, no previous action, the
        directive's velocity path from where they stand."""
        self.physics.set_state(ids, qpos, qvel)
        self.fallen_steps[ids] = 0
        self.prev_actions[ids] = 0
        self.path_xy[ids] = np.asarray(qpos)[:, :2]

    # -- observation -----------------------------------------------------------------------
    def observe(self) -> np.ndarray:
        return self._observe(self.state, np.arange(self.n))

    def observe_full(self) -> np.ndarray:
        """(N, obs_size): what each humanoid would observe were its directive unmasked (its clip's
        own mask: full_mask), where has_full; elsewhere its own observation. Needs full_view."""
        values, mask = self._unmasked_rows()
        own = self.observe()
        full = self._observe(self.state, np.arange(self.n), values, mask)
        return np.where(self.has_full[:, None], full, own)

    def _unmasked_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """The full view's directive rows and each humanoid's mask over them (its own where it has no full view)."""
        if not self.full_view:
            raise ValueError("MHCEnv: the full view needs an env made with full_view=True")
        return self.full_values, np.where(self.has_full[:, None], self.full_mask, self.mask)

    def _observe(self, s: BodyState, ids: np.ndarray, values: np.ndarray | None = None,
                 mask: np.ndarray | None = None) -> np.ndarray:
        """Observations of humanoids `ids`, whose rows `s` holds, written into one float32 array;
        of directive rows `values` under masks `mask` (N, ...: all humanoids') where given, else the
        env's own."""
        values = self.values if values is None else values
        mask = self.mask if mask is None else mask
        n = len(ids)
        obs = np.empty((n, self.cfg.obs_size), np.float32)
        proprioception(s, obs[:, :PROPRIO_SIZE])
        directive_window(values, ids, self.t, self._window, mask, s, obs, PROPRIO_SIZE)
        kernels.mask_view_into(obs, self.cfg.obs_size - OBS_STEP, mask, ids, OBS_INDEX)
        return obs

    def reference(self, offset: int = 0, values: np.ndarray | None = None) -> np.ndarray:
        """Directive rows at each humanoid's t + offset, (N, D) world frame (of a drawn episode,
        rows up to t + max(window) + 1 are in place), of `values` (N, T, D) where given."""
        return (self.values if values is None else values)[np.arange(self.n), self.t + offset]

    def action_inputs(self, velocity: bool, values: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray | None]:
        """What an action mapping reads besides the actions and the mask at the coming step: the
        directive rows it steps toward, and (`velocity`) their hinge velocities, else None; of
        directive rows `values` where given."""
        dof_vel = (directive_dof_velocity(self.reference(0, values), self.reference(2, values),
                                          self.cfg.physics.control_dt) if velocity else None)
        return self.reference(1, values), dof_vel

    def full_action_inputs(self, velocity: bool) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
        """action_inputs of the full view (observe_full's), and its masks: (ref_next, dof_vel,
        mask), each humanoid's own where it has no full view."""
        values, mask = self._unmasked_rows()
        ref_next, dof_vel = self.action_inputs(velocity, values)
        own_ref, own_vel = self.action_inputs(velocity)
        ref_next = np.where(self.has_full[:, None], ref_next, own_ref)
        if velocity:
            dof_vel = np.where(self.has_full[:, None], dof_vel, own_vel)
        return ref_next, dof_vel, mask

    def is_fallen(self, s: BodyState) -> np.ndarray:
        return fallen_poses(s.body_pos)

    def down_for_actions(self, ref_next: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
        """(N,) the humanoids down now, their pelvis more than actions.rise_gap below the pelvis
        height of their directive rows ref_next (N, D) where set (by `mask`, else the env's): those
        the action mapping reads under absolute_when_down (where their directive is up:
        actions.rising_rows)."""
        down = self.is_fallen(self.state)
        if self.cfg.actions.rise_gap is None:
            return down
        gap = directive_pelvis_height(ref_next, self.mask if mask is None else mask) - self.state.body_pos[:, 0, 2]
        return down & (gap > self.cfg.actions.rise_gap)

    def drifted(self, s: BodyState, ref: np.ndarray) -> np.ndarray:
        """Whether each humanoid is further from its directive's given positions than allowed."""
        out = np.empty(self.n, bool)
        max_path = -1.0 if self.cfg.max_path_error is None else self.cfg.max_path_error
        kernels.drifted_into(out, s.body_pos, ref, self.mask, self.path_xy, _DRIFT_FIELDS, self.cfg.max_body_error,
                             self.cfg.max_root_error, max_path)
        return out

    # -- step ------------------------------------------------------------------------------
    def step(self, actions: np.ndarray) -> StepOutput:
        actions = np.clip(np.asarray(actions, np.float32), -1.0, 1.0)
        ref_next, dof_vel = self.action_inputs(self.cfg.actions.velocity_target)
        down = self.down_for_actions(ref_next) if self.cfg.actions.absolute_when_down else None
        ctrl = self.action_map.targets(actions, ref_next, self.mask, dof_vel, down)
        blown = self.physics.step(ctrl)
        if blown.any():  # detect, reset, report: the state is unusable, the episode ends as a failure
            self.blowups += int(blown.sum())
            bad = np.flatnonzero(blown)
            self.physics.set_state(bad, np.tile(self.model.qpos0, (len(bad), 1)), np.zeros((len(bad), self.model.nv)))
        self.t += 1
        # masked velocities are zero (a Directive's are), so the path of a directive without them stays put
        self.path_xy += ref_next[:, LAYOUT.slices["root_linvel"]][:, :2] * self.cfg.physics.control_dt
        s = self.physics.read()
        self.state = s
        # A fallen start's path waits for it: it starts from where the humanoid is once up
        in_grace = self.grace > 0
        self.path_xy[in_grace] = s.body_pos[in_grace, 0, :2]
        fallen = self.is_fallen(s)
        ref_low = directive_lies_down(ref_next, self.mask)
        if self.cfg.compute_rewards:
            track, terms = tracking_reward(s, ref_next, self.mask, self._reward_k, self.cfg.rewards.gated)
            if not self.cfg.rewards.track_when_down:
                track = np.where(fallen & ~ref_low, 0.0, track)
            energy = energy_cost(actions, self.prev_actions, s.actuator_force, self.cfg.rewards)
        else:
            track, terms, energy = np.zeros(self.n), {}, np.zeros(self.n)
        reward = self.cfg.rewards.w_track * track - energy
        if self.cfg.compute_rewards and self.cfg.rewards.w_upright > 0:
            terms["upright"] = upright(s.body_pos, ref_low)
            reward += self.cfg.rewards.w_upright * terms["upright"]
        reward[blown] = 0.0
        self.prev_actions = actions

        self.fallen_steps = np.where(fallen & ~ref_low, self.fallen_steps + 1, 0)
        self.got_up |= self.fallen_start & up_again(s.body_pos, fallen)
        self.grace = np.maximum(self.grace - 1, 0)
        terminated = blown.copy()
        if self.cfg.terminate_on_fall:
            terminated |= (self.fallen_steps > self.cfg.max_fallen_steps) & (self.grace == 0)
        drifted = np.zeros(self.n, bool)
        if self.cfg.terminate_on_drift:
            drifted = self.drifted(s, ref_next) & (self.grace == 0)
            terminated |= drifted
        truncated = (self.t >= self.length) & ~terminated
        self.t = np.minimum(self.t, self.length)  # without auto-reset a finished directive holds its last step
        self.episode_return += reward

        obs = self._observe(s, np.arange(self.n))
        ids = np.flatnonzero(terminated | truncated)
        final_obs = obs[ids]
        info = {"track": track, "terms": terms, "energy": energy, "fallen": fallen, "blowups": self.blowups,
                "pre_reset_state": s}  # the BodyState before any auto-reset (style reward)
        if self.cfg.auto_reset and len(ids):
            info["episode_return"] = self.episode_return[ids].copy()
            info["episode_length"] = self.t[ids].copy()
            info["episode_terminated"] = terminated[ids].copy()
            info["episode_fallen_start"] = self.fallen_start[ids].copy()
            info["episode_got_up"] = self.got_up[ids].copy()
            info["episode_drifted"] = drifted[ids]  # ended by the drift rule (possibly the fall rule too)
            info["episode_clip"], info["episode_since_jump"] = self.clip_segments(ids)
            if self.cfg.clip_priority > 0:
                self._record_outcomes(ids, (terminated & ~blown)[ids])
            self._reset_ids(ids)
            # Only the reset rows changed: read and observe those alone.
            fresh = self.physics.read(ids)
            self.state = s.with_rows(ids, fresh)
            obs[ids] = self._observe(fresh, ids)
        self._place_rows(self.t + self._lookahead)  # what the next step reads
        return StepOutput(obs, reward.astype(np.float32), terminated, truncated, final_obs, info)
