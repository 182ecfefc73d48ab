"""Distillation with DAgger: the student acts, the teacher each state belongs to labels it with its
action mean, and the student's actor regresses on the labels aggregated over recent iterations.

Why: PPO fine-tunes that learnt to get up (curriculum steps 17-18) walked worse than the shipped
checkpoint, and blending their weights with it lost the get-up (model card, session 10). Regression
on the student's own states can hold both skills in one network: the get-up teacher labels the
states where env.down (on the ground now, or a fallen start not up again yet), the walking teacher
the rest. MaskedMimic distils its masked controller from a teacher with DAgger in the same way.
A teacher for one kind of episode (`label_teachers`: an episode label's prefix -> checkpoint, such as
"joystick:joystick_sword_arm" for FSM A2's crouch-walk under the sword arm) labels the states of those
episodes while they are not down. A clip teacher (`clip_teachers`: checkpoint -> clips, a full-directive
tracker such as checkpoints/clip_teacher.pt) labels the states of fully specified episodes (mask
"full", no joints masked: what such a teacher saw) while they are on one of its clips and not down.
A teacher may map actions to PD targets otherwise than the student (env.actions: a clip teacher
with actions.velocity_target, say): its label is then the student's action with the same PD targets.
A trajectory teacher (`trajectory_teachers`: files of training/trajectory_teacher.py) labels the states of
fully specified episodes on its clip, down or not, with its controller's action plus the offset the
sampling search found for the clip frame the directive is at (the fall clips: their way down and
back up on the clip's own clock, which no PPO teacher found).
With `rise_height`, the walking teacher labels a fallen start that is off the ground but not standing
yet, under a directive that stands, as if the directive asked for the pelvis at rise_height: what
tasks/get_up_and_stand.fsm.yaml asks of the controller to stand up from the crouch it otherwise
settles in, distilled so that the plain standing directive gets it up.
"""
from __future__ import annotations

from dataclasses import dataclass
from difflib import get_close_matches

import numpy as np
import torch
from torch import nn

from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import PRESETS, preset
from mhc_core.motion.clip import short_name
from mhc_core.motion.library import MotionLibrary
from mhc_core.sim.actions import ActionConfig, ActionMap, rising_rows
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.sim.observations import directive_root_heights, narrowed
from mhc_core.sim.poses import GOT_UP_PELVIS
from mhc_core.training.checkpoint import CheckpointError, load_policy, world_differences
from mhc_core.training.networks import ActorCritic
from mhc_core.training.trajectory_teacher import TrajectoryTeacher


@dataclass(frozen=True)
class DistillConfig:
    walk_teacher: str | None = None  # a policy checkpoint; set, the run distils instead of running PPO
    getup_teacher: str | None = None  # labels the states where env.down (None: walk_teacher does)
    # episode label prefix -> a teacher for those episodes' states that are not down (the first
    # prefix that matches); labels as MHCEnv.labels gives them, e.g. "joystick:joystick_sword_arm"
    label_teachers: dict[str, str] | None = None
    # checkpoint -> clips: a teacher for the states of "full" episodes on those clips, not down
    clip_teachers: dict[str, tuple[str, ...]] | None = None
    # checkpoint -> {clip: first frame}: a teacher for the states of "full" episodes on those clips
    # from that clip frame on, down or not (a fall's way back up: step 70's PPO rise teacher), but
    # not humanoids begun from the fallen pool and not up yet; a trajectory teacher overrides it
    # on the frames it covers
    frame_teachers: dict[str, dict[str, int]] | None = None
    # trajectory teacher files (bench/sampling_search.py): each labels the states of "full" episodes
    # on its clip, down or not, by its controller plus the offset of the directive's clip frame
    trajectory_teachers: tuple[str, ...] | None = None
    # m: the root height the walking teacher is shown for a fallen start off the ground but not up
    # yet, under a directive whose root height stands (given, >= GOT_UP_PELVIS); None: as given
    rise_height: float | None = None
    rise_weight: float = 1.0  # the loss weight of those labels (they are ~1% of the samples)
    # The clip teachers see each row's directive as its clip gives it, whatever the student's mask
    # hides (MHCEnv's full view: MaskedMimic's privileged teacher), and so label their clips' rows
    # under every mask (a drawn clip episode's, not a joystick's), not only "full" ones
    full_view: bool = False
    # clip -> the loss weight of the labels a clip, frame or trajectory teacher gives on that clip
    # (where the student stays furthest from its teachers: bench/student_gap.py), relative to the
    # other rows (the loss is a weighted mean) and fixed when a row is labelled; None: all weigh 1
    clip_weights: dict[str, float] | None = None
    # A mask preset (directives/masks.py) the get-up teacher sees the directives of the states down
    # through, narrowed from each row's own mask, where the directive stands (teacher_view); None: as
    # given. Get-up teachers rise from the ground under a root directive and lie still under a
    # pose-bearing one (full, proprio): labelled through "root" they teach the student to rise under
    # those too. Under the residual mapping a way up is out of reach: see actions.absolute_when_down.
    down_view: str | None = None
    lr: float = 5e-5
    buffer: int = 32768  # samples kept (DAgger's aggregate, a ring: the oldest go first)
    minibatch: int = 4096
    updates: int = 8  # minibatch steps per iteration
    max_grad_norm: float = 1.0

    @property
    def enabled(self) -> bool:
        return self.walk_teacher is not None

    def __post_init__(self):
        for field in ("getup_teacher", "label_teachers", "clip_teachers", "frame_teachers", "trajectory_teachers"):
            if getattr(self, field) and self.walk_teacher is None:
                raise ValueError(f"distill.{field} needs distill.walk_teacher (which labels the other states)")
        for path, firsts in (self.frame_teachers or {}).items():
            if not firsts or any(f < 0 for f in firsts.values()):
                raise ValueError(f"distill.frame_teachers[{path!r}]: give clips and first frames >= 0, got {firsts}")
        if self.rise_height is not None and not GOT_UP_PELVIS < self.rise_height < 2.0:
            raise ValueError(f"distill.rise_height must be in ({GOT_UP_PELVIS}, 2.0) m, got {self.rise_height}")
        if self.down_view is not None and self.down_view not in PRESETS:
            raise ValueError(f"distill.down_view: unknown mask preset '{self.down_view}'; presets: {sorted(PRESETS)}")
        if self.down_view is not None and self.getup_teacher is None:
            raise ValueError("distill.down_view needs distill.getup_teacher (which labels the states down)")
        if not self.rise_weight > 0:
            raise ValueError(f"distill.rise_weight must be positive, got {self.rise_weight}")
        bad = {c: w for c, w in (self.clip_weights or {}).items() if not 0 < w < float("inf")}
        if bad:
            raise ValueError(f"distill.clip_weights must be positive and finite, got {bad}")
        if self.full_view and not self.clip_teachers:
            raise ValueError("distill.full_view needs distill.clip_teachers (the teachers that see the full view)")
        if self.clip_weights and not (self.clip_teachers or self.frame_teachers or self.trajectory_teachers):
            raise ValueError("distill.clip_weights needs a clip, frame or trajectory teacher (whose labels they weigh)")
        if not 0 < self.minibatch <= self.buffer:
            raise ValueError(f"distill.minibatch must be in (0, buffer={self.buffer}], got {self.minibatch}")


class LabelBuffer:
    """The last `capacity` (observation, teacher action, down, raised, weight) samples: whether the
    state was down (env.down), whether its label is for a raised directive (teacher_view), and the
    label's loss weight (distill.clip_weights: Teachers.weights)."""

    def __init__(self, capacity: int, obs_size: int, n_actions: int):
        self.obs = torch.zeros(capacity, obs_size)
        self.target = torch.zeros(capacity, n_actions)
        self.down = torch.zeros(capacity, dtype=torch.bool)
        self.raised = torch.zeros(capacity, dtype=torch.bool)
        self.weight = torch.ones(capacity)
        self.size, self.pos = 0, 0

    def add(self, obs: torch.Tensor, target: torch.Tensor, down: torch.Tensor, raised: torch.Tensor | None = None,
            weight: torch.Tensor | None = None) -> None:
        capacity = len(self.obs)
        idx = (self.pos + torch.arange(len(obs))) % capacity
        self.obs[idx], self.target[idx], self.down[idx] = obs, target, down
        self.raised[idx] = False if raised is None else raised
        self.weight[idx] = 1.0 if weight is None else weight
        self.pos = int((self.pos + len(obs)) % capacity)
        self.size = min(capacity, self.size + len(obs))

    def sample(self, batch: int, generator: torch.Generator) -> tuple[torch.Tensor, ...]:
        """(observations, targets, down, raised, weight) of `batch` samples drawn with replacement."""
        idx = torch.randint(self.size, (batch,), generator=generator)
        return self.obs[idx], self.target[idx], self.down[idx], self.raised[idx], self.weight[idx]

    def state_dict(self) -> dict:
        n = self.size
        return {"obs": self.obs[:n].clone(), "target": self.target[:n].clone(), "down": self.down[:n].clone(),
                "raised": self.raised[:n].clone(), "weight": self.weight[:n].clone(), "pos": self.pos}

    def load_state_dict(self, state: dict) -> None:
        n = len(state["obs"])
        if n > len(self.obs) or state["target"].shape[1:] != self.target.shape[1:]:
            raise CheckpointError(f"a label buffer of {n} x {tuple(state['obs'].shape[1:])} does not fit this run's "
                                  f"{len(self.obs)} x {tuple(self.obs.shape[1:])} (distill.buffer changed?)")
        self.obs[:n], self.target[:n], self.down[:n] = state["obs"], state["target"], state["down"]
        self.raised[:n] = state.get("raised", False)  # a run from before distill.rise_height raised none
        self.weight[:n] = state.get("weight", 1.0)  # and one from before distill.clip_weights weighed all alike
        self.size, self.pos = n, int(state["pos"])


def load_teacher(path: str, env_cfg: EnvConfig, field: str) -> tuple[ActorCritic, ActionConfig]:
    """A teacher policy, checked to act in the student's world on the student's observations, and
    its action mapping (which may differ from the student's: its labels are translated)."""
    teacher, teacher_env, _ = load_policy(path)
    if teacher.obs_size != env_cfg.obs_size:
        raise CheckpointError(f"{path}: distill.{field} observes {teacher.obs_size} values, this run {env_cfg.obs_size}")
    differ = [f for f in world_differences(teacher_env, env_cfg) if f != "actions"]
    if differ:
        raise CheckpointError(f"{path}: distill.{field} was trained with other env.{', env.'.join(differ)}: "
                              "its actions mean something else here")
    return teacher, teacher_env.actions


def _trajectory_teacher(path: str, env_cfg: EnvConfig):
    """A trajectory teacher file checked against its controller and this run's observations and
    world: (the file's contents, its controller, the controller's action mapping)."""
    t = TrajectoryTeacher.load(path)
    t.check_controller(path)
    teacher, actions = load_teacher(t.checkpoint, env_cfg, f"trajectory_teachers[{path!r}]")
    if t.offsets.shape[1] != teacher.n_actions:
        raise CheckpointError(f"{path}: offsets of {t.offsets.shape[1]} actions for a controller of {teacher.n_actions}")
    return t, teacher, actions


class Teachers:
    def __init__(self, cfg: DistillConfig, env_cfg: EnvConfig):
        self.walk, walk_actions = load_teacher(cfg.walk_teacher, env_cfg, "walk_teacher")
        self.getup, getup_actions = (load_teacher(cfg.getup_teacher, env_cfg, "getup_teacher") if cfg.getup_teacher
                                     else (None, None))
        labelled = [(prefix, *load_teacher(path, env_cfg, f"label_teachers[{prefix!r}]"))
                    for prefix, path in (cfg.label_teachers or {}).items()]
        self.by_label = [(prefix, teacher) for prefix, teacher, _ in labelled]
        on_clips = [(frozenset(map(short_name, clips)), *load_teacher(path, env_cfg, f"clip_teachers[{path!r}]"))
                    for path, clips in (cfg.clip_teachers or {}).items()]
        self.by_clips = [clips for clips, _, _ in on_clips]
        on_frames = [({short_name(c): f for c, f in firsts.items()},
                      *load_teacher(path, env_cfg, f"frame_teachers[{path!r}]"))
                     for path, firsts in (cfg.frame_teachers or {}).items()]
        self.by_frames = [firsts for firsts, _, _ in on_frames]
        named = [c for firsts in self.by_frames for c in firsts]
        if len(set(named)) != len(named):
            raise ValueError(f"distill.frame_teachers: two teachers for one clip ({', '.join(sorted(named))})")
        on_trajectory = [_trajectory_teacher(path, env_cfg) for path in cfg.trajectory_teachers or ()]
        self.trajectories = [t for t, _, _ in on_trajectory]
        clips_named = [short_name(t.clip) for t in self.trajectories]
        if len(set(clips_named)) != len(clips_named):
            raise ValueError(f"distill.trajectory_teachers: two files for one clip ({', '.join(cfg.trajectory_teachers)})")
        # both indexed as route() numbers the teachers
        own = labelled + on_clips + on_frames + on_trajectory  # (what routes to it, teacher, its action mapping) each
        self.by_route = [self.walk, self.getup, *(teacher for _, teacher, _ in own)]
        self.actions_by_route = [walk_actions, getup_actions, *(actions for _, _, actions in own)]
        self.first_clip_route = 2 + len(labelled)
        self.first_frame_route = self.first_clip_route + len(on_clips)
        self.first_trajectory_route = self.first_frame_route + len(on_frames)
        self.student_actions = env_cfg.actions
        self._maps: dict[ActionConfig, ActionMap] = {}
        # each teacher's clips and the first frame it labels on each, by config field, for check_clips
        self._named = {"clip_teachers": {path: dict.fromkeys(clips, 0)
                                         for path, clips in zip(cfg.clip_teachers or {}, self.by_clips)},
                       "frame_teachers": dict(zip(cfg.frame_teachers or {}, self.by_frames)),
                       "trajectory_teachers": {path: {short_name(t.clip): 0}
                                               for path, t in zip(cfg.trajectory_teachers or (), self.trajectories)}}
        self.clip_weights = {}
        for clip, w in (cfg.clip_weights or {}).items():
            name = short_name(clip)
            if name in self.clip_weights:
                raise ValueError(f"distill.clip_weights: {name} given twice (the second as {clip}: {w}; "
                                 f"the first {self.clip_weights[name]:g})")
            self.clip_weights[name] = float(w)
        taught = {c for teachers in self._named.values() for firsts in teachers.values() for c in firsts}
        untaught = sorted(set(self.clip_weights) - taught)
        if untaught:
            raise ValueError(f"distill.clip_weights: no clip, frame or trajectory teacher labels {', '.join(untaught)} "
                             f"(they label {', '.join(sorted(taught))}): the weight would weigh nothing")

    def check_clips(self, lib: MotionLibrary, weights: np.ndarray) -> None:
        """Refuses a teacher named for a clip that `lib` (the run's env's: env.clips, or all 87)
        does not hold, or never draws (`weights`: the env's clip sampling weights, scaled_weights'),
        or a first frame at or past its clip's end: any of them would label nothing."""
        lengths = {short_name(name): clip.n_frames for name, clip in zip(lib.names, lib.clips)}
        never = {short_name(name) for name, w in zip(lib.names, weights) if w <= 0}
        for field, teachers in self._named.items():
            for path, firsts in teachers.items():
                missing = sorted(c for c in firsts if c not in lengths)
                if missing:
                    close = get_close_matches(missing[0], lengths, n=3)
                    hint = f"; did you mean {', '.join(close)}?" if close else ""
                    raise ValueError(f"distill.{field}[{path!r}]: no clip {', '.join(missing)} in the env's library "
                                     f"({len(lengths)} clips: env.clips, or all when it is null): it would label "
                                     f"nothing there{hint}")
                unsampled = sorted(c for c in firsts if c in never)
                if unsampled:
                    raise ValueError(f"distill.{field}[{path!r}]: the env draws {', '.join(unsampled)} at weight 0 "
                                     "(env.clip_weight_scale sets it to 0): it never draws it, so the teacher "
                                     "would label nothing there")
                past = sorted(f"{c} from frame {f} (of {lengths[c]})" for c, f in firsts.items() if f >= lengths[c])
                if past:
                    raise ValueError(f"distill.{field}[{path!r}]: {', '.join(past)}: past the clip's end, "
                                     "it would label nothing there")

    def weights(self, route: np.ndarray, clips: list[str]) -> np.ndarray | None:
        """(N,) float32: each row's loss weight, distill.clip_weights' for the rows a clip, frame or
        trajectory teacher labels (route >= first_clip_route) on a weighted clip, 1 elsewhere; None
        without clip_weights."""
        if not self.clip_weights:
            return None
        w = np.fromiter((self.clip_weights.get(short_name(c), 1.0) for c in clips), np.float32, len(clips))
        return np.where(route >= self.first_clip_route, w, np.float32(1.0))

    @property
    def needs_clips(self) -> bool:
        """Whether route() needs each row's clip (MHCEnv.clip_segments)."""
        return bool(self.by_clips) or self.needs_frames

    @property
    def needs_frames(self) -> bool:
        """Whether route() and label() need each row's clip frame (MHCEnv.clip_frames)."""
        return bool(self.trajectories) or bool(self.by_frames)

    def route(self, down: np.ndarray, labels: list[str], clips: list[str] | None = None,
              frames: np.ndarray | None = None, pool_start: np.ndarray | None = None,
              viewable: np.ndarray | None = None) -> np.ndarray:
        """(N,) int: which teacher labels each row. 0 the walking teacher, 1 the get-up teacher
        (where `down`, when there is one), 2 + k the k-th label teacher (its episodes, not down),
        then the clip teachers (rows of "full" episodes on their clips, not down), then the frame
        teachers (rows of "full" episodes on their clips from their first frames on), then the
        trajectory teachers (rows of "full" episodes on their clip at a frame they cover); these
        two down or not, but not `pool_start`: humanoids that began from the fallen pool and are
        not up yet, whose state the clip's clock says nothing of. `viewable` (N,: MHCEnv.has_full,
        under distill.full_view): rows the clip teachers label whatever their mask, seen in full."""
        out = np.zeros(len(down), np.int64)
        for k, (prefix, _) in enumerate(self.by_label):
            hit = np.fromiter((lab.startswith(prefix) for lab in labels), bool, len(labels))
            out[hit & ~down & (out == 0)] = 2 + k
        full = np.fromiter((lab == "full" for lab in labels), bool, len(labels))
        if self.needs_clips and clips is None:
            raise ValueError("Teachers.route: a clip, frame or trajectory teacher needs each row's clip (MHCEnv.clip_segments)")
        seen_whole = full if viewable is None else full | viewable
        for k, teacher_clips in enumerate(self.by_clips):
            hit = seen_whole & np.fromiter((short_name(c) in teacher_clips for c in clips), bool, len(clips))
            out[hit & ~down & (out == 0)] = 2 + len(self.by_label) + k
        if self.getup is not None:
            out[down] = 1
        if self.needs_frames:
            if frames is None:
                raise ValueError("Teachers.route: a frame or trajectory teacher needs each row's clip frame "
                                 "(MHCEnv.clip_frames)")
            own = full if pool_start is None else full & ~pool_start
            names = [short_name(c) for c in clips]
            for k, firsts in enumerate(self.by_frames):
                first = np.fromiter((firsts.get(c, -1) for c in names), np.int64, len(names))
                out[own & (first >= 0) & (frames >= first)] = self.first_frame_route + k
            for k, t in enumerate(self.trajectories):
                on = np.fromiter((short_name(c) == short_name(t.clip) for c in clips), bool, len(clips))
                out[own & on & (frames >= 0) & (frames < len(t.offsets))] = self.first_trajectory_route + k
        return out

    @torch.inference_mode()
    def label(self, obs: torch.Tensor, route: np.ndarray, env: MHCEnv | None = None,
              masks: np.ndarray | None = None, frames: np.ndarray | None = None,
              full_rows: np.ndarray | None = None) -> torch.Tensor:
        """Each row's teacher action mean, the teacher `route` (from route()) names, in the student's
        action mapping: `env` (the student's, at the state `obs` observes) is needed where a
        teacher's mapping differs, or where `masks` (N, D: the mask each row's teacher saw the
        directive through, teacher_view's; None: the student's) differs from the student's.
        `full_rows` (N,): the rows whose teacher saw the env's full view (full_teacher_view's), whose
        mapping reads that view's directive rows."""
        out = torch.empty(len(obs), self.walk.n_actions)
        inputs = None  # what the mappings read at this state, once for every route translated
        teacher_inputs = None  # ... and what the teachers' read, where some saw the full view
        for k in np.unique(route):
            rows = route == k
            a = self.by_route[int(k)].act_mean(obs if rows.all() else obs[torch.from_numpy(rows)])
            if k >= self.first_trajectory_route:
                if frames is None:
                    raise ValueError("Teachers.label: a trajectory teacher needs each row's clip frame")
                offsets = self.trajectories[int(k) - self.first_trajectory_route].offsets_at(frames[rows])
                a = (a + torch.from_numpy(offsets)).clamp(-1.0, 1.0)
            seen = None if masks is None or env is None else masks[rows]
            other_view = seen is not None and not np.array_equal(seen, env.mask[rows])
            mapping = self.actions_by_route[k]
            if mapping != self.student_actions or other_view:
                if env is None:
                    raise ValueError(f"a teacher with env.actions {mapping} labels for a student with "
                                     f"{self.student_actions}: label() needs the env to translate its actions")
                if inputs is None:
                    ref_next, dof_vel = env.action_inputs(velocity=True)
                    inputs = ref_next, dof_vel, env.down_for_actions(ref_next)
                    teacher_inputs = inputs if full_rows is None or not full_rows.any() else _full_inputs(env, full_rows, inputs)
                a = torch.from_numpy(self._translate(a.numpy(), mapping, env, rows, inputs, seen, teacher_inputs))
            out[torch.from_numpy(rows)] = a
        return out

    def _translate(self, actions: np.ndarray, mapping: ActionConfig, env: MHCEnv, rows: np.ndarray,
                   inputs: tuple[np.ndarray, np.ndarray, np.ndarray], seen: np.ndarray | None = None,
                   teacher_inputs: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> np.ndarray:
        """Teacher actions under `mapping`, given with the directive seen through masks `seen` (the
        student's where None) -> the student's actions with the same PD targets; `inputs`: every
        row's (ref_next, dof_vel, down_for_actions) at this state, `teacher_inputs` the same of what
        the teachers saw (inputs where None)."""
        if mapping not in self._maps:
            self._maps[mapping] = ActionMap(env.model, mapping)
        ref_next, dof_vel, down = (x[rows] for x in inputs)
        t_ref, t_vel, t_down = (x[rows] for x in (inputs if teacher_inputs is None else teacher_inputs))
        mask = env.mask[rows]
        reads_down = mapping.absolute_when_down or self.student_actions.absolute_when_down
        return translate(actions, self._maps[mapping], env.action_map, ref_next, dof_vel,
                         mask if seen is None else seen, mask, down if reads_down else None,
                         teacher_inputs=(t_ref, t_vel, t_down if reads_down else None))


def _full_inputs(env: MHCEnv, full_rows: np.ndarray, inputs: tuple[np.ndarray, np.ndarray, np.ndarray]
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`inputs` (every row's ref_next, dof_vel, down_for_actions) with rows `full_rows` the env's
    full view's: what a teacher that saw that view acts on."""
    ref, vel, mask = env.full_action_inputs(velocity=True)
    down = env.down_for_actions(ref, mask)
    return (np.where(full_rows[:, None], ref, inputs[0]), np.where(full_rows[:, None], vel, inputs[1]),
            np.where(full_rows, down, inputs[2]))


def translate(actions: np.ndarray, teacher_map: ActionMap, student_map: ActionMap, ref_next: np.ndarray,
              dof_vel: np.ndarray, seen: np.ndarray, mask: np.ndarray, down: np.ndarray | None,
              clip: bool = True, teacher_inputs: tuple[np.ndarray, np.ndarray, np.ndarray | None] | None = None
              ) -> np.ndarray:
    """A teacher's actions under `teacher_map`, the directive seen through masks `seen`, as its env
    would take them -> the student's actions under `student_map` and its own masks `mask` with the
    same PD targets (beyond +-1 where out of reach unless `clip`); `down` where a mapping reads it.
    `teacher_inputs`: the (ref_next, dof_vel, down) the teacher's mapping reads where they are not
    the student's (a teacher that saw the full view: directive rows the student's mask hides)."""
    t_ref, t_vel, t_down = (ref_next, dof_vel, down) if teacher_inputs is None else teacher_inputs
    targets = teacher_map.targets(np.clip(actions, -1.0, 1.0), t_ref, seen, t_vel, t_down)
    return student_map.actions_for(targets, ref_next, mask, dof_vel, clip=clip, down=down)


_ROOT_Z = LAYOUT.slices["root_z"].start


def raise_root_heights(obs: torch.Tensor, rows: np.ndarray, height: float) -> tuple[torch.Tensor, np.ndarray]:
    """Observation rows `obs` with the directive window's root heights of rows `rows` raised to at
    least `height` (a copy where any changes), and the rows that changed."""
    height = np.float32(height)
    changed = rows & (directive_root_heights(obs.numpy()) < height).any(1)
    if not changed.any():
        return obs, changed
    out = obs.clone()
    view = directive_root_heights(out.numpy())
    view[changed] = np.maximum(view[changed], height)
    return out, changed


def teacher_view(obs: torch.Tensor, route: np.ndarray, env: MHCEnv, rise_height: float | None,
                 down_view: str | None = None) -> tuple[torch.Tensor, np.ndarray, np.ndarray | None]:
    """The observations the teachers label, the rows raised, and the masks the teachers see the
    directives through (None: the student's): the student's, except (rise_height) the rows the
    walking teacher labels (route 0) of fallen starts off the ground, not up yet (env.rising), under
    a directive that stands: their window's root heights raised to rise_height; and (down_view) the
    rows the get-up teacher labels (route 1) under a directive that gives its root height and does
    not lie down at the coming step, narrowed to that preset (observations.narrowed)."""
    raised = np.zeros(len(obs), bool)
    if rise_height is not None:
        stands = directive_root_heights(obs.numpy())[:, 0] >= GOT_UP_PELVIS
        obs, raised = raise_root_heights(obs, (route == 0) & env.rising & env.mask[:, _ROOT_Z] & stands, rise_height)
    if down_view is None:
        return obs, raised, None
    # Only where the directive is up and gives its height (actions.rising_rows: lying down itself, a
    # fall clip on the ground, a directive's pose is the one to keep). The get-up teacher's rows are
    # env.down's: on the ground now, or a fallen start not up yet; actions.absolute_when_down reads
    # only the first in the absolute mapping (and of those, under actions.rise_gap, only the ones well
    # below their directive: env.down_for_actions), so the rest keep the residual mapping (their
    # labels clipped where out of reach) while the teacher goes on rising.
    ref_next, _ = env.action_inputs(velocity=False)
    down = rising_rows(route == 1, ref_next, env.mask) & env.mask[:, _ROOT_Z]
    if not down.any():
        return obs, raised, None
    masks = env.mask.copy()
    masks[down] &= preset(down_view)
    seen = obs.numpy().copy()
    seen[down] = narrowed(seen[down], masks[down])
    return torch.from_numpy(seen), raised, masks


def full_teacher_view(obs: torch.Tensor, masks: np.ndarray | None, route: np.ndarray, teachers: Teachers,
                      env: MHCEnv) -> tuple[torch.Tensor, np.ndarray | None, np.ndarray]:
    """teacher_view's (observations, masks) with the rows the clip teachers label, where the env
    has their full view (MHCEnv.has_full), seen through it (distill.full_view), and those rows."""
    rows = (route >= teachers.first_clip_route) & (route < teachers.first_frame_route) & env.has_full
    if not rows.any():
        return obs, masks, rows
    whole = env.observe_full()
    seen = obs.numpy().copy()
    seen[rows] = whole[rows]
    masks = env.mask.copy() if masks is None else masks.copy()
    masks[rows] = env.full_mask[rows]
    return torch.from_numpy(seen), masks, rows


def distill_update(model: ActorCritic, opt: torch.optim.Optimizer, buffer: LabelBuffer, cfg: DistillConfig,
                   generator: torch.Generator) -> dict[str, float]:
    """`cfg.updates` minibatch steps of the actor's mean toward the teachers' (squared error summed
    over actions, a weighted mean over the minibatch: each label weighs its clip weight, fixed when it
    was labelled (LabelBuffer.weight), and a raised one cfg.rise_weight times that). The normaliser
    stays the student's own: the teachers normalise for themselves. Logs that loss, and apart the
    plain mean error over the labels of states down (how far the get-up is learnt), over the raised
    labels and over the labels weighing a clip weight other than 1 (`distill_loss_weighted`)."""
    total, sums = 0.0, {"down": [0.0, 0], "raised": [0.0, 0], "weighted": [0.0, 0]}
    for _ in range(cfg.updates):
        obs, target, down, raised, weight = buffer.sample(cfg.minibatch, generator)
        err = (model.act_mean(obs) - target).pow(2).sum(-1)
        if cfg.rise_weight == 1.0 and bool((weight == 1.0).all()):  # the rows', not the config's: a resumed buffer keeps its weights
            loss = err.mean()
        else:
            w = (1.0 + (cfg.rise_weight - 1.0) * raised.float()) * weight
            loss = (w * err).sum() / w.sum()
        opt.zero_grad(set_to_none=True)
        loss.backward()
        nn.utils.clip_grad_norm_(model.actor.parameters(), cfg.max_grad_norm)
        opt.step()
        total += loss.item()
        for key, rows in (("down", down), ("raised", raised), ("weighted", weight != 1.0)):
            sums[key][0] += err.detach()[rows].sum().item()
            sums[key][1] += int(rows.sum())
    return {"distill_loss": total / cfg.updates,
            **{f"distill_loss_{k}": v / n if n else "" for k, (v, n) in sums.items()},
            "lr": opt.param_groups[0]["lr"]}
