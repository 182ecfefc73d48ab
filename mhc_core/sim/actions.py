"""Actions in [-1, 1] -> PD targets.

`absolute` is ASE's mapping (3-DoF: offset 0, scale min(1.2 max|limit|, pi); 1-DoF: offset the
range midpoint, scale 0.7 range). `residual` (default) adds `residual_scale * a` to the
directive's hinge angles for the DoFs the directive gives, and falls back to ASE's mapping for
the others: measured on a one-clip pilot, residual targets reached 66 mm vs 99 mm in equal time.
`velocity_target` (residual only) makes each given DoF's PD damp toward the directive's joint
velocity instead of zero: the position actuator's force kp (q* - q) - kv qdot becomes
kp (q* - q) + kv (qdot* - qdot) when q* is shifted by kv / kp * qdot* (0.1 s for every joint here).
"""
from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from mhc_core.directives.layout import LAYOUT
from mhc_core.rotations import wrap_angle
from mhc_core.sim.character import original_joint_limits
from mhc_core.sim.poses import directive_pose_down
from mhc_core.sim.rewards import directive_lies_down
from mhc_core.skeleton import JOINT_BODIES


@dataclass(frozen=True)
class ActionConfig:
    mode: str = "residual"  # or "absolute"
    residual_scale: float = 0.5  # radians per unit action
    # Damping toward zero velocity drags a fast swing behind its clip, beyond what the residual's
    # 0.5 rad can lead: with the root held on the clip and zero actions, Atk_SlashLeft's sword tip was
    # over 1 m off in 6 of 45 frames (the clip check fails above 10%) and its bodies 84 mm off on
    # average; damping toward the clip's velocity, 0 frames and 30 mm (the three slashes 62-84 mm ->
    # 27-30, Fall_Left 68 -> 48: `python bench/held_root.py [--velocity-target]`).
    velocity_target: bool = False
    # |qdot*| cap (rad/s) under velocity_target; None: no cap. Where a 3-hinge joint's clip angles
    # change Euler branch (x and z jump by about pi, forced by the joint ranges) the central
    # difference reads 30-47 rad/s and would lead the target 3-4.7 rad past the flip.
    velocity_cap: float | None = None
    # A humanoid down (poses.fallen_poses, at the state the action is taken in; below its directive
    # by rise_gap) under a directive that is up (actions.rising_rows at the coming step) gets ASE's
    # absolute mapping on every DoF, its directive's angles given or not: its way up needs PD targets
    # far from a standing directive's angles. The get-up teacher's labels read in a residual_scale 1.0
    # mapping under a standing clip lie beyond +-1 in 23% of their entries, and those clipped
    # labels raise none of 16 (`python bench/teacher_rise.py CONFIG --clips Idle_Ready`). Where the
    # directive lies down too (a fall clip on the ground) the residual around its pose holds it.
    absolute_when_down: bool = False
    # How far (m) the pelvis of a humanoid down must lie below its directive's pelvis height for
    # absolute_when_down to read it in the absolute mapping; None: any depth. A slash that brushes
    # the ground is down for 2 steps near the clip's own pelvis height: read at once in the absolute
    # mapping, step 60's snapshot 200 leapt 0.4 m up there (Atk_SlashDown's failed frames 37 of 69,
    # the clip check allows 6; `python bench/clip_errors.py --checkpoint CK Atk_SlashDown`). A rule
    # on the state the policy observes (pelvis and directive heights), so that the mapping an action
    # is read in can be told from what it sees; step 61 waited 5 steps down instead (history it
    # does not see) and is not kept.
    rise_gap: float | None = None

    def __post_init__(self):
        if self.mode not in ("residual", "absolute"):
            raise ValueError(f"actions.mode must be 'residual' or 'absolute', got '{self.mode}'")
        if self.velocity_target and self.mode != "residual":
            raise ValueError("actions.velocity_target needs actions.mode 'residual' (the directive's angles as PD targets)")
        if self.absolute_when_down and self.mode != "residual":
            raise ValueError("actions.absolute_when_down needs actions.mode 'residual' (absolute is absolute throughout)")
        if self.rise_gap is not None and not 0.0 <= self.rise_gap < 1.0:
            raise ValueError(f"actions.rise_gap must be a height in [0, 1) m or null, got {self.rise_gap}")
        if self.velocity_cap is not None and not self.velocity_cap > 0:
            raise ValueError(f"actions.velocity_cap must be a positive speed in rad/s or null, got {self.velocity_cap}")


def rising_rows(down: np.ndarray, ref_next: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """(N,) the humanoids down whose directive rows ref_next are up: not lying down (root height)
    and, where body positions are given, not a pose down either (poses.directive_pose_down: a slash
    that takes a hand to the ground, a fall on its way down or up). These are the rows that
    actions.absolute_when_down reads in the absolute mapping, and distill.down_view shows the
    get-up teacher through another mask; a humanoid down under a directive down follows it."""
    return np.asarray(down, bool) & ~directive_lies_down(ref_next, mask) & ~directive_pose_down(ref_next, mask)


def directive_dof_velocity(ref_before: np.ndarray, ref_after: np.ndarray, dt: float) -> np.ndarray:
    """(N, DoFs) the directive's hinge velocities at the row between two (N, D) rows 2 dt apart: a
    central difference of the wrapped angles."""
    dof = LAYOUT.slices["dof"]
    return wrap_angle(ref_after[:, dof] - ref_before[:, dof]) / (2 * dt)


class ActionMap:
    def __init__(self, model: mujoco.MjModel, cfg: ActionConfig):
        self.cfg = cfg
        lim = original_joint_limits()
        offset, scale = np.zeros(len(lim)), np.zeros(len(lim))
        k = 0
        for _, axes in JOINT_BODIES:
            for _ in axes:
                lo, hi = lim[k]
                if len(axes) == 3:
                    scale[k] = min(1.2 * max(abs(lo), abs(hi)), np.pi)
                else:
                    offset[k], scale[k] = 0.5 * (lo + hi), 0.7 * (hi - lo)
                k += 1
        self.offset, self.scale = offset.astype(np.float32), scale.astype(np.float32)
        self.dof = LAYOUT.slices["dof"]
        # the position actuators' kv / kp, in DoF order: how far ahead of q* a target velocity puts it
        self.lead = (-model.actuator_biasprm[:, 2] / model.actuator_gainprm[:, 0]).astype(np.float32)

    def targets(self, actions: np.ndarray, ref_next: np.ndarray, mask: np.ndarray,
                dof_velocity: np.ndarray | None = None, down: np.ndarray | None = None) -> np.ndarray:
        """PD targets for `actions` under directive rows ref_next (N, D); `dof_velocity`
        (directive_dof_velocity at ref_next) is needed under velocity_target, `down` (N,: which
        humanoids are down now) under absolute_when_down."""
        base, scale = self._base_and_scale(ref_next, mask, dof_velocity, down)
        return base + scale * actions

    def actions_for(self, targets: np.ndarray, ref_next: np.ndarray, mask: np.ndarray,
                    dof_velocity: np.ndarray | None = None, clip: bool = True,
                    down: np.ndarray | None = None) -> np.ndarray:
        """The actions in [-1, 1] whose PD targets are `targets` (clipped where none reach them; with
        `clip` off, beyond +-1 where they lie outside this mapping's reach): how a policy of another
        action mapping's targets read in this one's (distillation across mappings)."""
        base, scale = self._base_and_scale(ref_next, mask, dof_velocity, down)
        actions = (targets - base) / scale
        return (np.clip(actions, -1.0, 1.0) if clip else actions).astype(np.float32)

    def residual_dofs(self, ref_next: np.ndarray, mask: np.ndarray, down: np.ndarray | None = None) -> np.ndarray:
        """(N, DoFs) the entries the residual mapping reads around the directive's angles: the DoFs
        the mask gives, but none of a row rising (actions.rising_rows) under absolute_when_down."""
        given = mask[:, self.dof]
        if self.cfg.absolute_when_down:
            if down is None:
                raise ValueError("actions.absolute_when_down: the mapping needs which humanoids are down")
            given = given & ~rising_rows(down, ref_next, mask)[:, None]
        return given

    def _base_and_scale(self, ref_next: np.ndarray, mask: np.ndarray, dof_velocity: np.ndarray | None,
                        down: np.ndarray | None = None):
        """targets = base + scale * actions, each (N, DoFs)."""
        if self.cfg.mode == "absolute":
            return np.broadcast_to(self.offset, (len(ref_next), len(self.offset))), self.scale
        given = self.residual_dofs(ref_next, mask, down)
        base = ref_next[:, self.dof]
        if self.cfg.velocity_target:
            if dof_velocity is None:
                raise ValueError("actions.velocity_target: targets() needs the directive's dof_velocity")
            if self.cfg.velocity_cap is not None:
                dof_velocity = np.clip(dof_velocity, -self.cfg.velocity_cap, self.cfg.velocity_cap)
            base = base + self.lead * dof_velocity
        base = np.where(given, base, self.offset)
        return base, np.where(given, self.cfg.residual_scale, self.scale)
