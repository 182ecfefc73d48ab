"""Headless rendering of humanoid trajectories to mp4 (imageio + its bundled ffmpeg).

MuJoCo picks its GL backend from MUJOCO_GL (mhc_core defaults it to EGL). Shadows and reflections are off: 4x faster in software GL (measured).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import imageio.v2 as imageio
import mujoco
import numpy as np
from PIL import Image, ImageDraw
from tqdm import tqdm


@dataclass(frozen=True)
class RenderConfig:
    width: int = 640
    height: int = 480
    fps: float = 30.0
    distance: float = 4.0
    azimuth: float = 135.0
    elevation: float = -15.0


@dataclass(frozen=True)
class Marker:
    pos: Sequence[float]
    rgba: Sequence[float] = (1.0, 0.3, 0.1, 0.8)
    size: float = 0.15


def _add_marker(scene: mujoco.MjvScene, m: Marker) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    g = scene.geoms[scene.ngeom]
    pos = np.array([m.pos[0], m.pos[1], m.pos[2] if len(m.pos) > 2 else 0.02], dtype=np.float64)
    mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_CYLINDER, np.array([m.size, m.size, 0.02]), pos,
                        np.eye(3).flatten(), np.asarray(m.rgba, np.float32))
    scene.ngeom += 1


def _caption(frame: np.ndarray, text: str) -> np.ndarray:
    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    for i, line in enumerate(text.split("\n")):
        y = 8 + 16 * i
        draw.text((9, y + 1), line, fill=(0, 0, 0))
        draw.text((8, y), line, fill=(255, 255, 255))
    return np.asarray(img)


def render_video(model: mujoco.MjModel, qpos: np.ndarray, out: str | Path, cfg: RenderConfig = RenderConfig(),
                 caption: Callable[[int], str] | None = None, markers: Callable[[int], Sequence[Marker]] | None = None,
                 progress: bool = True) -> Path:
    """Write one mp4 of the qpos sequence (T, nq); the camera follows the pelvis."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    data = mujoco.MjData(model)
    renderer = mujoco.Renderer(model, cfg.height, cfg.width)
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.azimuth, cam.elevation = cfg.distance, cfg.azimuth, cfg.elevation
    try:
        with imageio.get_writer(out, fps=cfg.fps, codec="libx264", quality=7, macro_block_size=8) as writer:
            for t in tqdm(range(len(qpos)), desc=f"render {out.name}", disable=not progress, leave=False):
                data.qpos[:] = qpos[t]
                mujoco.mj_kinematics(model, data)
                cam.lookat[:] = [data.qpos[0], data.qpos[1], 0.9]
                renderer.update_scene(data, camera=cam)
                for m in (markers(t) if markers else ()):
                    _add_marker(renderer.scene, m)
                frame = renderer.render()
                if caption:
                    frame = _caption(frame, caption(t))
                writer.append_data(frame)
    finally:
        renderer.close()
    return out


def _point_parameters(params: dict) -> list[Marker]:
    """Goal-like parameters ([x, y] or lists of them) as floor markers."""
    out = []
    for value in params.values():
        try:
            pts = np.asarray(value, float)
        except (TypeError, ValueError):
            continue
        if pts.ndim == 1 and len(pts) in (2, 3):
            out.append(Marker(tuple(pts)))
        elif pts.ndim == 2 and pts.shape[1] in (2, 3):
            out += [Marker(tuple(p), rgba=(0.2, 0.6, 1.0, 0.8)) for p in pts]
    return out


def episode_video_hook(executor, frame_step: int = 2, cfg: RenderConfig = RenderConfig(width=480, height=360),
                       progress: bool = True):
    """An FSM-runner hook writing episode.mp4: the simulated humanoid (every control step of the
    executor's record), goal markers, and a caption with the machine's state and the directive."""
    def hook(record, out_dir) -> Path:
        tr = executor.trajectories[0]
        qpos = np.array(tr.qpos)[::frame_step]
        labels = tr.labels[::frame_step]
        ticks = np.array(record.trajectory.time)
        states = record.trajectory.state
        dt = tr.dt * frame_step
        markers = _point_parameters(record.parameters)

        def caption(t):
            k = int(np.searchsorted(ticks, t * dt, side="right")) - 1
            state = states[k] if 0 <= k < len(states) else ""
            return f"{record.machine}  t={t * dt:5.1f}s  state: {state}\n{labels[t][:70]}"

        out = Path(out_dir) / "episode.mp4"
        return render_video(executor.env.model, qpos, out, dataclasses.replace(cfg, fps=1 / dt),
                            caption=caption, markers=lambda t: markers, progress=progress)
    return hook


def plot_topdown(trajectories: Sequence, out: str | Path, goals: Sequence[Sequence[float]] = (),
                 title: str = "") -> Path:
    """Top-down pelvis paths (executor Trajectory records), start dots, goal markers."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 5))
    for i, tr in enumerate(trajectories):
        root = tr.root
        ax.plot(root[:, 0], root[:, 1], lw=1.2, label=f"humanoid {i}" if len(trajectories) > 1 else None)
        ax.plot(root[0, 0], root[0, 1], "o", color="k", ms=4)
        for t, event in tr.events:
            k = min(int(round(t / tr.dt)), len(root) - 1)
            ax.annotate(event, root[k, :2], fontsize=7)
    for g in goals:
        ax.plot(g[0], g[1], "*", color="tab:red", ms=14)
    if len(trajectories) > 1:
        ax.legend(fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return out


def render_trajectory(model: mujoco.MjModel, trajectory, out: str | Path, cfg: RenderConfig = RenderConfig(),
                      goals: Sequence[Sequence[float]] = ()) -> Path:
    """An executor Trajectory to mp4, captioned with the active directive."""
    labels = trajectory.labels
    markers = [Marker(tuple(g)) for g in goals]
    return render_video(model, np.array(trajectory.qpos), out, dataclasses.replace(cfg, fps=1 / trajectory.dt),
                        caption=lambda t: f"t={t * trajectory.dt:5.1f}s  {labels[t][:70]}",
                        markers=lambda t: markers)
