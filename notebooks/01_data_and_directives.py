# ---
# jupyter:
#   jupytext:
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 1. Motion data and directives
#
# The Reallusion sword-and-shield clips, the paper's four channels computed from them
# (q^r root, q^θ joint rotations and angles, q^l local and q^g global body positions), the
# 257-dimensional directive layout with its mask presets, an M+ combination (the upper body of
# one clip on the lower body of another) and a kinematic preview video.
#
# Settings: `MHC_NOTEBOOK_SMALL=1` shortens the video (what the tests run). Outputs go to
# `out/notebooks/01_data_and_directives/`. Docs: README.md, docs/directives.md.

# %%
from mhc_core.notebook import notebook_context

ctx = notebook_context("01_data_and_directives")
ROOT, CKPT, SMALL, OUT = ctx.root, ctx.checkpoint, ctx.small, ctx.out

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from IPython.display import Image, Markdown, Video, display  # noqa: E402


def show(fig, name: str) -> None:
    """Save a figure under OUT and display it inline."""
    path = OUT / name
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    display(Image(filename=str(path)))


# %% [markdown]
# ## The data check
#
# `mhc data check --json`, run in-process: the clips found, their frames and frame rates, and
# the character file. It says what is missing (and where to get it) when the data directory
# is not there.

# %%
import json  # noqa: E402

from click.testing import CliRunner  # noqa: E402

from mhc_core.cli import main as mhc  # noqa: E402

result = CliRunner().invoke(mhc, ["data", "check", "--json"])
check = json.loads(result.output)
print(f"exit code {result.exit_code}; ok: {check['ok']}")
print(f"data dir:  {check['data_dir']}\nclips:     {check['clips']}\nframes:    {check['frames']}\n"
      f"fps:       {check['fps']}\ncharacter: {check['character']}")
for problem in check["missing"] + check["errors"]:
    print("PROBLEM:", problem)
assert check["ok"], "the motion data is missing: see the message above"

lengths = np.array([c["frames"] / c["fps"] for c in check["clip_list"]])
fig, ax = plt.subplots(figsize=(7, 2.2))
ax.hist(lengths, bins=30, color="tab:blue")
ax.set_xlabel("clip length (s)")
ax.set_ylabel("clips")
ax.set_title(f"{check['clips']} clips, {check['frames']} frames, {lengths.sum():.0f} s in all", fontsize=9)
show(fig, "clip_lengths.png")

# %% [markdown]
# ## The channels of one clip
#
# `load_library()` resamples every clip to 30 Hz and precomputes its channels
# (`MotionFeatures`). Below: the root height and planar velocity (q^r), a few hinge angles
# (q^θ), and the right hand's position relative to the root in its heading frame (q^l) and in
# the world (q^g).

# %%
from mhc_core.motion.library import load_library  # noqa: E402
from mhc_core.sim.character import hinge_names  # noqa: E402
from mhc_core.skeleton import BODY_INDEX  # noqa: E402

lib = load_library()
CLIP = "Atk_2xCombo01"
f = lib.features[lib.index(CLIP)]
t = np.arange(f.n_frames) / f.fps
hinges = hinge_names()
hand = BODY_INDEX["right_hand"]

fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
ax = axes[0, 0]
ax.plot(t, f.root_pos[:, 2], label="root height (m)")
ax.plot(t, np.hypot(f.root_linvel[:, 0], f.root_linvel[:, 1]), label="planar speed (m/s)")
ax.set_title("q^r: root", fontsize=9)
ax.legend(fontsize=8)
ax = axes[0, 1]
for name in ("right_hip_y", "right_knee", "right_shoulder_y", "right_elbow"):
    ax.plot(t, np.rad2deg(f.dof[:, hinges.index(name)]), label=name)
ax.set_title("q^θ: hinge angles (deg)", fontsize=9)
ax.legend(fontsize=8)
for ax, values, title in ((axes[1, 0], f.local_pos[:, hand], "q^l: right hand, root heading frame (m)"),
                          (axes[1, 1], f.body_pos[:, hand], "q^g: right hand, world (m)")):
    for k, axis in enumerate("xyz"):
        ax.plot(t, values[:, k], label=axis)
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
fig.suptitle(f"{lib.names[lib.index(CLIP)]}: {f.n_frames} frames at {f.fps:g} Hz", fontsize=10)
show(fig, "channels.png")

# %% [markdown]
# ## The directive layout and the mask presets
#
# One directive step is a flat vector of 257 numbers (`mhc_core/directives/layout.py`); a
# directive's boolean mask says which of them the controller is given. Each row below is a
# preset of `mhc_core.directives.masks` (the ones training samples from, plus `vr`), the last
# rows the masks of a joystick directive and of `combine(clip, joystick)`: the upper body's
# frame-free channels from the clip, the root and lower body from the joystick.

# %%
from mhc_core.directives import builders as B  # noqa: E402
from mhc_core.directives.layout import CHANNELS, LAYOUT  # noqa: E402
from mhc_core.directives.masks import PRESETS  # noqa: E402

rows = {name: mask for name, mask in PRESETS.items()}
rows["joystick(...)"] = B.joystick(1.0, 0.0, seconds=1.0).mask
rows["combine(clip | joystick)"] = B.combine(B.clip("Atk_SlashRight"), B.joystick(1.0, 0.0, seconds=1.0)).mask
image = np.array(list(rows.values()), dtype=float)

fig, ax = plt.subplots(figsize=(13, 4.2))
ax.imshow(image, aspect="auto", cmap="Greens", interpolation="nearest", vmin=0, vmax=1.2)
ax.set_yticks(range(len(rows)), [f"{n} ({int(m.sum())})" for n, m in rows.items()], fontsize=8)
# Field boundaries (thin) and channel boundaries (thick); the five root fields share one label.
channel_starts = {LAYOUT.slices[fields[0]].start for fields in CHANNELS.values()}
for name, s in LAYOUT.slices.items():
    if s.start:
        ax.axvline(s.start - 0.5, color="k", lw=1.5 if s.start in channel_starts else 0.5)
ticks = {"root (q^r)": (0, LAYOUT.slices["root_angvel"].stop)}
ticks.update({name: (s.start, s.stop) for name, s in LAYOUT.slices.items() if not name.startswith("root")})
ax.set_xticks([(a + b - 1) / 2 for a, b in ticks.values()], [f"{n}\n[{a}:{b}]" for n, (a, b) in ticks.items()],
              fontsize=8)
ax.set_title(f"mask presets over the {LAYOUT.size} directive dimensions (green: given; in brackets: how many)",
             fontsize=9)
show(fig, "masks.png")

# %% [markdown]
# ## M+: combining two clips
#
# `MotionLibrary.combine(upper, lower)` puts the upper body of one motion on the lower body and
# root trajectory of another (the paper's M+ augmentation). Here a sword slash on a walk: the
# root path is the walk's, the right hand follows the slash relative to the body.

# %%
UPPER, LOWER = "Atk_SlashRight", "WalkForward01"
mplus = lib.combine(UPPER, LOWER)
fm = lib.features_of(mplus)
fu, fl = lib.features[lib.index(UPPER)], lib.features[lib.index(LOWER)]
n = min(fm.n_frames, fu.n_frames)
tm = np.arange(n) / fm.fps

fig, axes = plt.subplots(1, 3, figsize=(13, 3.2))
axes[0].plot(fl.root_pos[:fm.n_frames, 0], fl.root_pos[:fm.n_frames, 1], lw=3, alpha=0.4, label=LOWER)
axes[0].plot(fm.root_pos[:, 0], fm.root_pos[:, 1], "--", label="M+")
axes[0].set_title("root path (m), top-down", fontsize=9)
axes[0].set_aspect("equal", adjustable="datalim")
axes[0].legend(fontsize=8)
for ax, k in zip(axes[1:], (0, 2)):
    ax.plot(tm, fu.local_pos[:n, hand, k], lw=3, alpha=0.4, label=UPPER)
    ax.plot(tm, fm.local_pos[:n, hand, k], "--", label="M+")
    ax.set_title(f"q^l right hand {'xyz'[k]} (m)", fontsize=9)
    ax.set_xlabel("time (s)")
    ax.legend(fontsize=8)
show(fig, "mplus.png")
print(f"M+ motion: {fm.n_frames} frames (the shorter clip's), upper body of {UPPER}, lower body and root of "
      f"{LOWER}; q^l differs from the slash's where the walk's pelvis tilts and bobs")

# %% [markdown]
# ## A kinematic preview
#
# `mhc_core.render.render_video` plays a qpos sequence back headless (MuJoCo's EGL renderer,
# no physics: this is the *reference* motion, not the controller) and writes an mp4; the
# caption says it is a preview.

# %%
import dataclasses  # noqa: E402

from mhc_core.render import RenderConfig, render_video  # noqa: E402
from mhc_core.sim.character import build_model  # noqa: E402

seconds = 1.0 if SMALL else fm.n_frames / fm.fps
step = 3 if SMALL else 2  # every step-th frame: 10 or 15 fps
cfg = RenderConfig(width=192, height=144) if SMALL else RenderConfig(width=320, height=240)
cfg = dataclasses.replace(cfg, fps=fm.fps / step)
qpos = fm.qpos[: int(seconds * fm.fps)][::step]
video = render_video(build_model(), qpos, OUT / "mplus_preview.mp4", cfg, progress=False,
                     caption=lambda k: f"PREVIEW: kinematic, no physics\nM+  t={k * step / fm.fps:.1f}s")
print(f"wrote {video} ({len(qpos)} frames, {video.stat().st_size / 1024:.0f} KiB)")
display(Video(str(video), embed=True, width=cfg.width * 2, html_attributes="controls loop autoplay muted"))
