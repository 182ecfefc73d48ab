"""Headless rendering of humanoid trajectories to mp4 (imageio + its bundled ffmpeg).

MuJoCo picks its GL backend from MUJOCO_GL; we default it to EGL (Mesa's software EGL runs on
CPU-only machines). Shadows and reflections are off: 4x faster in software GL (measured).
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

os.environ.setdefault("MUJOCO_GL", "egl")

import imageio.v2 as imageio  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
from PIL import Image, ImageDraw  # noqa: E402
from tqdm import tqdm  # noqa: E402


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
