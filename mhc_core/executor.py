"""The MHC as an abstract-action executor: reset a humanoid, execute(directive, duration), read
its state, events and trajectory. Batched for planners: N independent humanoids in one env.

Implements mhc_core.executor_api.Executor (for n == 1) with the trained controller in MuJoCo.
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from mhc_core import paths
from mhc_core import rotations as R
from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.episodes import origin, place
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.turning import DEFAULT_TURN_RATE, limit_turn
from mhc_core.executor_api import HumanoidState, StepResult
from mhc_core.motion.library import load_library
from mhc_core.sim.env import MHCEnv
from mhc_core.sim.fallen import FallenPool
from mhc_core.sim.floor import START_CLEARANCE, FloorClearance

SHIPPED_CHECKPOINT = paths.REPO_ROOT / "checkpoints" / "mhc_policy.pt"
# Fallen/got-up must persist this long: a hand brushing the floor in a crouch is not a fall.
EVENT_PERSIST_STEPS = 10


@dataclass
class Trajectory:
    """What one humanoid did: per control step qpos, root, heading, the active directive label."""

    dt: float
    qpos: list = field(default_factory=list)
    labels: list = field(default_factory=list)
    events: list = field(default_factory=list)  # (time, event)
    markers: list = field(default_factory=list)  # goal positions to draw

    @property
    def root(self) -> np.ndarray:
        return np.array([q[:3] for q in self.qpos])

    def save(self, path: str | Path) -> Path:
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        np.savez_compressed(path, dt=self.dt, qpos=np.array(self.qpos), labels=np.array(self.labels),
                            events=json.dumps(self.events), markers=np.array(self.markers, float).reshape(-1, 3))
        return path

    @classmethod
    def load(cls, path: str | Path) -> "Trajectory":
        with np.load(path) as z:
            return cls(float(z["dt"]), list(z["qpos"]), list(z["labels"]), json.loads(str(z["events"])),
                       [list(m) for m in z["markers"]])


def _continues(new: Directive, old: Directive | None) -> bool:
    """A combination continues the previous one when either of its parts is the very same object."""
    if old is None or not new.parts or not old.parts:
        return False
    return any(a is b for a, b in zip(new.parts, old.parts))


class MHCExecutor:
    def __init__(self, checkpoint: str | Path | None = None, n: int = 1, seed: int = 0, record: bool = True,
                 max_directive_seconds: float = 30.0, turn_rate: float | None = DEFAULT_TURN_RATE):
        """`turn_rate` (rad/s): a directive's commanded heading (a joystick's) is turned toward at
        no more than this from the humanoid's heading when it starts (directives/turning.py);
        None gives the controller the heading at once (as it does to a humanoid on the ground)."""
        from mhc_core.training.checkpoint import load_policy

        self.model, env_cfg, self.meta = load_policy(checkpoint or SHIPPED_CHECKPOINT)
        if n < 16:  # inference on a handful of rows: a second torch thread only adds contention
            import torch

            torch.set_num_threads(1)
            # bf16 autocast re-casts every weight on each call: for a few rows fp32 is 4x faster
            self.model.actor.bf16 = False
        episode = dataclasses.replace(env_cfg.episode, length=int(max_directive_seconds * env_cfg.physics.control_hz))
        cfg = env_cfg.driven(n_envs=n, episode=episode, compute_rewards=False, seed=seed, clips=None,
                             nthread=1 if n < 16 else env_cfg.nthread)
        self.env = MHCEnv(cfg, library=load_library())
        self.n, self.seed, self.record, self.turn_rate = n, seed, record, turn_rate
        self.control_dt = cfg.physics.control_dt
        self.rng = np.random.default_rng(seed)
        self._step = np.zeros(n, np.int64)
        self._finish = np.zeros(n, np.int64)
        self._time = np.zeros(n)
        self.trajectories = [Trajectory(self.control_dt) for _ in range(n)]
        self.pool = FallenPool.get(self.env.model, cfg.physics)
        self.floor = FloorClearance(self.env.model)  # a clip frame lying into the floor starts on it
        self.action_noise, self._noise_rng = 0.0, np.random.default_rng(seed)
        self.reset_batch()

    def perturb_actions(self, sigma: float, seed: int = 0) -> None:
        """From now on add N(0, sigma) noise, drawn from a generator seeded with `seed`, to every
        action mean the policy gives (how narrow a solution is: bench/clip_noise.py); 0 stops it."""
        if not np.isfinite(sigma) or sigma < 0:
            raise ValueError(f"perturb_actions: sigma must be a finite number >= 0, got {sigma}")
        self.action_noise, self._noise_rng = float(sigma), np.random.default_rng(seed)

    def close(self) -> None:
        self.env.close()

    # -- reset -----------------------------------------------------------------------------
    def _pose(self, pose: str | None, position, heading: float):
        """qpos, qvel for a named start: 'Clip' or 'Clip@frame' (a clip frame, lifted onto the floor
        where it reaches into it: sim/floor.py), 'fallen', or standing."""
        lib = self.env.lib
        if pose == "fallen":
            q, v = self.pool.sample(self.rng, position)
            return q, v
        name, _, frame = (pose or "Idle_Ready").partition("@")
        f = lib.features[lib.index(name)]
        k = int(frame or 0)
        q, v = f.qpos[k].copy(), f.qvel[k].copy()
        yaw = heading - float(R.heading(R.from_wxyz(q[3:7])))
        q[3:7] = R.to_wxyz(R.quat_mul(R.yaw_quat(yaw), R.from_wxyz(q[3:7])))
        c, s = np.cos(yaw), np.sin(yaw)
        v[:2] = [c * v[0] - s * v[1], s * v[0] + c * v[1]]
        q[:2] = position
        return self.floor.lift(q, START_CLEARANCE), v

    def reset_batch(self, positions=None, headings=None, poses=None, seed: int | None = None) -> list[HumanoidState]:
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        n = self.n
        positions = np.zeros((n, 2)) if positions is None else np.asarray(positions, float).reshape(n, 2)
        headings = np.zeros(n) if headings is None else np.asarray(headings, float).reshape(n)
        poses = [None] * n if poses is None else list(poses)
        qv = [self._pose(poses[i], positions[i], headings[i]) for i in range(n)]
        self.env.place(np.arange(n), np.stack([q for q, _ in qv]), np.stack([v for _, v in qv]))
        self._active = [None] * n  # the directive as anchored in the world
        self._given = [None] * n  # the object the caller passed, to recognise a continuation
        self._time[:] = 0
        self._fallen = self.env.is_fallen(self.env.state)  # the debounced flag
        self._flip = np.zeros(n, np.int64)  # consecutive steps the raw flag disagreed with it
        self.trajectories = [Trajectory(self.control_dt, qpos=[self.env.state.qpos[i].copy()], labels=[""])
                             for i in range(n)]
        return [self.state(i) for i in range(n)]

    def reset(self, seed: int | None = None, position=(0.0, 0.0), heading: float = 0.0,
              pose: str | None = None) -> HumanoidState:
        return self.reset_batch([position] * self.n, [heading] * self.n, [pose] * self.n, seed)[0]

    # -- execution -------------------------------------------------------------------------
    def _start(self, i: int, d: Directive, from_step: int = 0) -> None:
        """Humanoid i follows `d`, from step `from_step` (a combination played on)."""
        if not isinstance(d, Directive):
            raise DirectiveError(f"execute() needs a Directive, got {type(d).__name__}")
        s = self.env.state
        yaw_now = float(R.heading(s.body_rot[i, 0]))
        if d.frame == "humanoid":  # anchor at the humanoid's own position and heading
            d = place(d, yaw_now - origin(d)[1], s.body_pos[i, 0, :2])
        # a humanoid on the ground has no heading to turn from: its pelvis's points anywhere
        if self.turn_rate is not None and not self._fallen[i]:
            d = limit_turn(d, yaw_now, self.turn_rate, min(from_step, d.length - 1))
        self.env.set_directive(i, d)
        self._active[i] = d
        self._step[i] = 0
        self._finish[i] = min(d.playing_length, self.env.length[i])  # the step clip_finished fires at

    def execute_batch(self, directives: list[Directive], duration: float,
                      action_offsets: np.ndarray | None = None) -> list[StepResult]:
        """Each humanoid follows its directive for `duration` s. Passing the same directive object
        again continues it where it was; a new object starts it from its first step.
        `action_offsets` (steps, n, actions), when given, is added to the policy's action means step
        by step (a search around the controller: mhc_core/training/sampling_search.py)."""
        if len(directives) != self.n:
            raise ValueError(f"execute_batch needs {self.n} directives, got {len(directives)}")
        steps = max(1, int(round(duration / self.control_dt)))
        if action_offsets is not None:
            want = (steps, self.n, self.env.model.nu)
            if np.shape(action_offsets) != want:
                raise ValueError(f"execute_batch: action_offsets must have shape {want} (steps, humanoids, "
                                 f"actions) for {duration} s, got {np.shape(action_offsets)}")
            if not np.isfinite(action_offsets).all():
                raise ValueError("execute_batch: action_offsets holds NaN or infinity")
        for i, d in enumerate(directives):
            if d is not self._given[i]:
                keep = self._step[i] if _continues(d, self._given[i]) else None
                self._start(i, d, keep or 0)
                if keep is not None:  # same clip part, new joystick part: play on
                    self._step[i] = self.env.t[i] = min(keep, self.env.length[i])
                self._given[i] = d
        events = [set() for _ in range(self.n)]
        from mhc_core.evaluation.rollout import policy_actions

        obs = self.env.observe()
        for k in range(steps):
            actions = policy_actions(self.model, obs)
            if action_offsets is not None:
                actions = actions + np.asarray(action_offsets[k], np.float32)
            if self.action_noise > 0:
                actions = actions + self.action_noise * self._noise_rng.standard_normal(actions.shape).astype(np.float32)
            out = self.env.step(actions)
            obs = out.obs
            self._step += 1
            self._time += self.control_dt
            raw = out.info["fallen"]
            self._flip = np.where(raw != self._fallen, self._flip + 1, 0)
            changed = self._flip >= EVENT_PERSIST_STEPS
            for i in range(self.n):
                if self._active[i] is not None and self._step[i] == self._finish[i]:
                    events[i].add("clip_finished")
                if changed[i]:
                    events[i].add("got_up" if self._fallen[i] else "fallen")
                if self.record:
                    tr = self.trajectories[i]
                    tr.qpos.append(self.env.state.qpos[i].copy())
                    tr.labels.append(self._active[i].label if self._active[i] is not None else "")
            self._fallen = np.where(changed, raw, self._fallen)
            self._flip[changed] = 0
        for i in range(self.n):
            self.trajectories[i].events += [(round(float(self._time[i]), 4), e) for e in sorted(events[i])]
        return [StepResult(self.state(i), frozenset(events[i])) for i in range(self.n)]

    def execute(self, directive: Directive, duration: float) -> StepResult:
        return self.execute_batch([directive] * self.n, duration)[0]

    # -- state -----------------------------------------------------------------------------
    def state(self, i: int = 0) -> HumanoidState:
        s = self.env.state
        return HumanoidState(
            time=float(self._time[i]), root_pos=s.body_pos[i, 0].copy(), heading=float(R.heading(s.body_rot[i, 0])),
            root_vel=s.qvel[i, :3].copy(), fallen=bool(self._fallen[i]), body_pos=s.body_pos[i].copy(),
            qpos=s.qpos[i].copy(), qvel=s.qvel[i].copy())
