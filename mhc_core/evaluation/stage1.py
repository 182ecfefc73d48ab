"""Issue 4's Stage-1 ('planning-ready') capabilities, measured with the executor:

- joystick walk/run at the commanded velocity (error averaged over 5 s),
- a locomotion clip's own root directive (velocities, heading, height; no positions) followed:
  the distance covered against the clip's (a diagnostic, no target),
- turn to a commanded heading (time to within 0.3 rad),
- stay up over 20 s with a new random command every 2 s,
- crouch-walk with the root height lowered to 0.55 m,
- fully specified clips (slashes, taunts, falls): success by the paper's failed-frame rule,
- get up from a fallen pose (pelvis above 0.7 m, head above the pelvis, within 5 s),
- back up facing away while a sword clip drives the upper body, standing and crouched (what FSM
  A2 asks for; a diagnostic, no target): distance covered along the commanded direction.
"""
from __future__ import annotations

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.builders import STAND_HEIGHT, clip, combine, joystick
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import preset
from mhc_core.evaluation.metrics import episode_metrics
from mhc_core.executor import MHCExecutor
from mhc_core.sim.poses import fallen_poses, up_again
from mhc_core.skeleton import BODY_INDEX

ROOT_FOLLOW_CLIPS = ("WalkForward01", "WalkLeft01", "WalkBackward01", "RunForward")
# None: the joystick alone (root channels only), for contrast
BACKWARD_UPPER_CLIPS = (None, "Standoff_Swing", "Atk_SlashRight", "Atk_SlashDown")
CLIPS = ("Atk_SlashRight", "Atk_SlashDown", "Atk_SlashLeft", "Taunt_Roar", "Taunt_PoundChest", "Fall_Backward", "Fall_Left")


def _velocity_error(ex: MHCExecutor, speeds, seconds=5.0, settle=1.0, height=None) -> dict:
    n = ex.n
    ex.reset_batch(poses=["Idle_Ready"] * n)
    ds = [joystick(float(v), 0.0, height=height, seconds=seconds + 1) for v in speeds]
    ex.execute_batch(ds, settle)
    start = [t.root[-1, :2].copy() for t in ex.trajectories]
    out = ex.execute_batch(ds, seconds - settle)
    rows = []
    for i, v in enumerate(speeds):
        tr = ex.trajectories[i]
        vel = np.diff(tr.root[-int((seconds - settle) / tr.dt) - 1:, :2], axis=0) / tr.dt
        rows.append({"command_m_s": float(v), "mean_velocity_error_m_s": float(np.linalg.norm(vel - [v, 0], axis=1).mean()),
                     "advance_m": float(tr.root[-1, 0] - start[i][0]), "fell": bool(any(o for o in [out[i].state.fallen]))})
    return {"cases": rows, "mean_velocity_error_m_s": float(np.mean([r["mean_velocity_error_m_s"] for r in rows]))}


def _root_follow(ex: MHCExecutor, names=ROOT_FOLLOW_CLIPS) -> dict:
    """Each clip masked to the joystick's channels, from its first pose: how far the pelvis goes."""
    full = [clip(name) for name in names]
    ex.reset_batch(poses=[f"{name}@0" for name in names])
    seconds = min(d.duration for d in full) - 0.1
    ex.execute_batch([d.with_mask(preset("root"), label=f"{d.label} root") for d in full], seconds)
    rows = []
    for name, d, tr in zip(names, full, ex.trajectories):
        n = len(tr.root) - 1
        xy = d.values[:n + 1, LAYOUT.slices["root_xy"]]
        clip_m, sim_m = float(np.linalg.norm(xy[-1] - xy[0])), float(np.linalg.norm(tr.root[-1, :2] - tr.root[0, :2]))
        rows.append({"clip": name, "seconds": round(n * tr.dt, 2), "clip_distance_m": clip_m, "distance_m": sim_m,
                     "ratio": sim_m / max(clip_m, 1e-6)})
    return {"cases": rows, "mean_ratio": float(np.mean([r["ratio"] for r in rows]))}


def _turn(ex: MHCExecutor, targets, height=None) -> dict:
    ex.reset_batch(poses=["Idle_Ready"] * ex.n)
    ex.execute_batch([joystick(0.0, float(h), height=height, seconds=4) for h in targets], 3.0)
    rows = []
    for i, h in enumerate(targets):
        q = np.array(ex.trajectories[i].qpos)
        err = np.abs(R.wrap_angle(R.heading(R.from_wxyz(q[:, 3:7])) - h))
        hit = np.flatnonzero(err < 0.3)
        rows.append({"target_rad": float(h), "time_to_heading_s": float(hit[0] * ex.control_dt) if len(hit) else None})
    ok = [r["time_to_heading_s"] is not None and r["time_to_heading_s"] <= 2.0 for r in rows]
    return {"cases": rows, "within_2s": float(np.mean(ok))}


def stay_up_check(ex: MHCExecutor, seed: int, seconds=20.0, period=2.0, height=None) -> dict:
    """Episodes from Idle_Ready under a new random joystick command every `period` s: the share that
    never falls, and each fall's episode, command number and commands (speed m/s, heading rad) at it
    and before it (None under the first command: the humanoid stood in its start pose)."""
    rng = np.random.default_rng(seed)
    ex.reset_batch(poses=["Idle_Ready"] * ex.n)
    fell = np.zeros(ex.n, bool)
    falls, before = [], [None] * ex.n
    for k in range(int(seconds / period)):
        commands = [(float(rng.uniform(0, 1.5)), float(rng.uniform(-np.pi, np.pi))) for _ in range(ex.n)]
        out = ex.execute_batch([joystick(v, h, height=height, seconds=period + 1) for v, h in commands], period)
        now = np.array(["fallen" in o.events or o.state.fallen for o in out])
        falls += [{"episode": int(i), "command": k, "before": before[i], "at": commands[i]} for i in np.flatnonzero(now & ~fell)]
        fell |= now
        before = commands
    return {"episodes": ex.n, "stay_up_rate": float(1 - fell.mean()), "falls": falls}


def _crouch(ex: MHCExecutor) -> dict:
    ex.reset_batch(poses=["Idle_Ready"] * ex.n)
    out = ex.execute_batch([joystick(0.5, 0.0, height=0.55, seconds=6)] * ex.n, 5.0)
    h = [float(t.root[-60:, 2].mean()) for t in ex.trajectories]
    return {"mean_pelvis_height_m": float(np.mean(h)), "advance_m": float(np.mean([t.root[-1, 0] - t.root[0, 0] for t in ex.trajectories])),
            "stay_up_rate": float(np.mean([not o.state.fallen for o in out]))}


def track_clip(ex: MHCExecutor, name: str, start: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Every humanoid follows clip `name`'s full directive from its pose at frame `start` (on the
    floor where the clip lies into it): humanoid 0's tracked positions (tracked_positions)."""
    d = clip(name)
    if not 0 <= start < d.length - 1:
        raise ValueError(f"track_clip: start must be a frame in [0, {d.length - 2}] of {name}, got {start}")
    ex.reset_batch(poses=[f"{name}@{start}"] * ex.n)
    if start:
        d = d.slice(start, d.length)
    ex.execute_batch([d] * ex.n, d.duration)
    return tracked_positions(ex, 0)


def tracked_positions(ex: MHCExecutor, humanoid: int) -> tuple[np.ndarray, np.ndarray]:
    """After a humanoid followed a directive from its reset: its (simulated, directive) global body
    positions, (T, 17, 3) each, the first (placed there) left out, as the evaluation harness leaves
    it out."""
    g = clip_reference(ex, humanoid)
    body = _body_positions(ex, np.array(ex.trajectories[humanoid].qpos))
    # body[k] is the state after k steps, which the env compares with directive row k
    n = min(len(g), len(body))
    return body[1:n], g[1:n].copy()  # g: not a view of the env's rows, which the next reset rewrites


def clip_reference(ex: MHCExecutor, humanoid: int = 0) -> np.ndarray:
    """(T, 17, 3) the global body positions of a humanoid's directive as its env placed it."""
    i = humanoid
    return ex.env.values[i, : ex.env.length[i], LAYOUT.slices["global_pos"]].reshape(-1, 17, 3)


def clip_check(ex: MHCExecutor) -> dict:
    rows = []
    for name in CLIPS:
        body, g = track_clip(ex, name)
        m = episode_metrics(body, g, ex.control_dt)
        # the lowest pelvis against the clip's own: a slash that ends on the ground fell
        rows.append({"clip": name, "success": m.success, "mpjpe_mm": m.mpjpe_mm,
                     "pelvis_min_m": float(body[:, 0, 2].min()), "clip_pelvis_min_m": float(g[:, 0, 2].min())})
    return {"cases": rows, "success": float(np.mean([r["success"] for r in rows]))}


def _body_positions(ex: MHCExecutor, qpos: np.ndarray) -> np.ndarray:
    import mujoco

    d = mujoco.MjData(ex.env.model)
    out = np.zeros((len(qpos), 17, 3))
    for k, q in enumerate(qpos):
        d.qpos[:] = q
        mujoco.mj_kinematics(ex.env.model, d)
        out[k] = d.xpos[1:]
    return out


def _backward_upper(clips=BACKWARD_UPPER_CLIPS, heights=(STAND_HEIGHT, 0.55), speed=0.6, seconds=5.0,
                    settle=1.0, checkpoint=None, seed: int = 0, ways=(0.0,)) -> dict:
    """Told to move along each of `ways` (world yaw; default +x) at `speed` while facing the
    other way (backward), while each clip drives the upper body, restarted when it finishes as
    FSM A2 does; distance along the command after `settle` s."""
    cases = [(name, float(h), float(w)) for name in clips for h in heights for w in ways]
    ex = MHCExecutor(checkpoint, n=len(cases), seed=seed)
    ex.reset_batch(poses=["Idle_Ready"] * ex.n, headings=[np.pi + w for _, _, w in cases])

    def directive(name, h, way):
        lower = joystick(speed, np.pi + way, direction=way, height=h, seconds=seconds + 1)
        return lower if name is None else combine(clip(name), lower)

    ds = [directive(*c) for c in cases]
    start, fell, chunk = None, np.zeros(ex.n, bool), 0.5
    for k in range(int(round(seconds / chunk))):
        if k == int(round(settle / chunk)):
            start = ex.env.state.body_pos[:, 0, :2].copy()
        out = ex.execute_batch(ds, chunk)
        fell |= np.array([o.state.fallen for o in out])
        ds = [directive(*c) if "clip_finished" in o.events else d for c, d, o in zip(cases, ds, out)]
    along = np.array([[np.cos(w), np.sin(w)] for _, _, w in cases])
    advance = ((ex.env.state.body_pos[:, 0, :2] - start) * along).sum(1)
    want = speed * (seconds - settle)
    rows = [{"upper": name or "none", "height_m": h, "way_rad": w, "advance_m": float(a), "ratio": float(a / want),
             "fell": bool(f)} for (name, h, w), a, f in zip(cases, advance, fell)]

    def mean_ratio(alone: bool):
        picked = [r["ratio"] for r in rows if (r["upper"] == "none") == alone]
        return float(np.mean(picked)) if picked else None

    return {"command_m_s": speed, "seconds": seconds - settle, "cases": rows,
            "mean_ratio": mean_ratio(alone=False), "joystick_alone_ratio": mean_ratio(alone=True),
            "fall_rate": float(fell.mean())}


def walk_forward(checkpoint=None, speed: float = 0.6, seconds: float = 5.0) -> dict:
    """Issue 4's walking test (tests/test_shipped_checkpoint.py: the root advances > 2.5 m in 5 s
    at 0.6 m/s): from Idle_Ready under a joystick along +x, the root's travel along and across it."""
    ex = MHCExecutor(checkpoint, n=1, seed=0)
    ex.reset(pose="Idle_Ready")
    r = ex.execute(joystick(speed, 0.0, seconds=seconds + 1), seconds)
    root = ex.trajectories[0].root
    ex.close()
    return {"advance_m": float(root[-1, 0] - root[0, 0]), "sideways_m": float(root[-1, 1] - root[0, 1]),
            "fell": bool(r.state.fallen)}


def _getup(ex: MHCExecutor, seed: int, seconds: float = 5.0, directive=None) -> dict:
    """Up: the pelvis above 0.7 m in a pose that is not down (poses.fallen_poses: the head above
    the pelvis, nothing but the feet and props on the ground) at some step within `seconds` (the
    check's 5 s), under `directive` (None: the check's standing joystick). Each case also says when
    it first was up (`first_up_s`, None if never) and whether the last pose is not down
    (`ended_up`): a humanoid up for a moment and down again got up by the first rule alone."""
    ex.reset_batch(poses=["fallen"] * ex.n, seed=seed)
    d = joystick(0.0, 0.0, seconds=seconds + 1) if directive is None else directive
    ex.execute_batch([d] * ex.n, seconds)
    cases = []
    for t in ex.trajectories:
        body = _body_positions(ex, np.array(t.qpos))
        up = up_again(body, fallen_poses(body))
        # where it ended: a pelvis at standing height with the head below it is folded over
        cases.append({"got_up": bool(up.any()), "first_up_s": float(np.argmax(up) * ex.control_dt) if up.any() else None,
                      "ended_up": bool(~fallen_poses(body[-1])), "end_pelvis_m": float(body[-1, 0, 2]),
                      "end_head_over_pelvis_m": float(body[-1, BODY_INDEX["head"], 2] - body[-1, 0, 2])})
    return {"episodes": ex.n, "seconds": seconds, "got_up_rate": float(np.mean([c["got_up"] for c in cases])),
            "ended_up_rate": float(np.mean([c["ended_up"] for c in cases])), "cases": cases}


CHECKS = ("walk_run", "root_follow", "turn", "stay_up_20s", "crouch_walk", "clips", "getup", "backward_upper")
# Each target: (the check it reads, whether that check's result meets it)
TARGETS = {
    "velocity_error_below_0.2": ("walk_run", lambda r: r["mean_velocity_error_m_s"] < 0.2),
    "turn_within_2s": ("turn", lambda r: r["within_2s"] >= 0.95),
    "stay_up_95": ("stay_up_20s", lambda r: r["stay_up_rate"] >= 0.95),
    "clips_success_0.8": ("clips", lambda r: r["success"] >= 0.8),
    "getup_0.8": ("getup", lambda r: r["got_up_rate"] >= 0.8),
}


def validate_checks(only) -> None:
    unknown = sorted(set(only or ()) - set(CHECKS))
    if unknown:
        raise ValueError(f"unknown Stage-1 check(s) {unknown}; known: {list(CHECKS)}")


def stage1_checks(checkpoint=None, seed: int = 0, getup_trials: int = 64, stay_up_episodes: int = 20,
                  height: float | None = None, only: tuple[str, ...] | None = None) -> dict:
    """`getup_trials` get-up trials (8 until session 21: the shipped checkpoint got up in 7 of those
    8 and in 31 of 64 in bench/getup_trials.py); `stay_up_episodes` 20 s episodes (the issue's target
    is over 20: with 8 the rate moved 0.75-1.0 between seeds); joystick commands at pelvis `height`
    (default: STAND_HEIGHT).
    `only`: the CHECKS to run (default all); `targets` then covers those alone."""
    validate_checks(only)
    height = STAND_HEIGHT if height is None else float(height)

    def ex(k: int) -> MHCExecutor:
        return MHCExecutor(checkpoint, n=k, seed=seed)

    run = {
        "walk_run": lambda: _velocity_error(ex(4), [0.5, 0.8, 1.2, 1.5], height=height),
        "root_follow": lambda: _root_follow(ex(len(ROOT_FOLLOW_CLIPS))),
        "turn": lambda: _turn(ex(4), [np.pi / 2, -np.pi / 2, np.pi, 3 * np.pi / 4], height),
        "stay_up_20s": lambda: stay_up_check(ex(stay_up_episodes), seed, height=height),
        "crouch_walk": lambda: _crouch(ex(2)),
        "clips": lambda: clip_check(ex(1)),
        "getup": lambda: _getup(ex(getup_trials), seed),
        "backward_upper": lambda: _backward_upper(checkpoint=checkpoint, seed=seed),
    }
    result = {"joystick_height_m": height}
    result.update({name: run[name]() for name in CHECKS if only is None or name in only})
    result["targets"] = {t: met(result[check]) for t, (check, met) in TARGETS.items() if check in result}
    return result
