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
# # 2. The controller: one directive per modality
#
# The trained MHC in MuJoCo, driven through the executor (`mhc_core.executor.MHCExecutor`):
# `reset(...)`, then `execute(directive, seconds)`, reading back the humanoid's state, events
# and trajectory. One directive per input modality of the paper's Figure 4: a mocap clip, a
# joystick command, their combination, 3D keypoints (as from a video pose estimator), a VR
# headset and controllers, and a text-to-motion output. The last three are *stand-ins* made
# from our own clips (`mhc_core.directives.modalities.synthesize_*`): no recording, estimator
# or text-to-motion model is involved.
#
# `MHC_CHECKPOINT` picks the policy (default `checkpoints/mhc_policy.pt`);
# `MHC_NOTEBOOK_SMALL=1` shortens the runs and videos. Outputs: `out/notebooks/02_controller/`.

# %%
from mhc_core.notebook import notebook_context

ctx = notebook_context("02_controller")
ROOT, CKPT, SMALL, OUT = ctx.root, ctx.checkpoint, ctx.small, ctx.out

import numpy as np  # noqa: E402
from IPython.display import Image, Markdown, Video, display  # noqa: E402

# %% [markdown]
# ## The directives
#
# Every builder returns a `Directive`: 30 Hz values over the 257 channels and a constant mask
# saying which of them the controller is given (docs/directives.md). Frame `humanoid` means the
# executor anchors the directive's start at the humanoid's own position and heading; frame
# `world` means the coordinates are absolute.

# %%
from mhc_core.directives import builders as B  # noqa: E402
from mhc_core.directives import modalities as M  # noqa: E402
from mhc_core.directives.layout import LAYOUT  # noqa: E402

VR_CLIP = "Atk_SlashDown"
directives = {
    "clip": B.clip("Atk_2xCombo01"),
    "joystick": B.joystick(velocity=1.2, heading=0.6),
    "combine": B.combine(upper=B.clip("Atk_SlashLeft"), lower=B.joystick(velocity=0.8, heading=0.0)),
    # 3D keypoints, H36M order, the left wrist occluded over the middle half of the clip
    "keypoints": M.keypoints(*M.synthesize_keypoints("WalkForward01", occlude=("left_hand",))),
    # a 72 Hz JSON-lines headset + controllers recording, resampled to 30 Hz
    "vr": M.vr_stream(M.synthesize_vr_stream(VR_CLIP, OUT / "vr_stream.jsonl")),
    # a T2M-GPT-style (T, 22, 3) HumanML3D file at 20 fps, retargeted to our skeleton
    "text-to-motion": M.kinematic_motion(M.synthesize_humanml3d("RunForward", OUT / "t2m_standin.npy")),
}
rows = ["| modality | label | frame | length | dims given |", "|---|---|---|---|---|"]
for name, d in directives.items():
    rows.append(f"| {name} | `{d.label[:60]}` | {d.frame} | {d.duration:.1f} s | {int(d.mask.sum())} / {LAYOUT.size} |")
display(Markdown("\n".join(rows)))

# %% [markdown]
# ## Running them
#
# The executor is batched: `MHCExecutor(checkpoint=CKPT, n=N)` simulates N independent
# humanoids in one environment and `execute_batch` gives each its own directive (with `n=1`,
# `execute(directive, seconds)` is the same thing for one humanoid: the FSM engine's
# interface). Passing the same directive object again continues it; a new object restarts.
# A joystick's heading is turned toward from the humanoid's own at 2 rad/s
# (`MHCExecutor(turn_rate=...)`; None hands it over at once).
# The humanoids start a few metres apart, standing; the VR humanoid starts in the first frame
# of the recorded clip, because a world-frame directive is not moved to the humanoid.

# %%
import time  # noqa: E402

from mhc_core import rotations as R  # noqa: E402
from mhc_core.executor import MHCExecutor  # noqa: E402
from mhc_core.motion.library import load_library  # noqa: E402

names = list(directives)
ex = MHCExecutor(checkpoint=CKPT, n=len(names), seed=0)
print(f"policy: {CKPT}; trained for {ex.meta.get('samples', '?')} samples; control step {ex.control_dt:.4f} s")

# The VR humanoid where its clip starts; the others on a 4 m grid beside it, facing +x.
vr_start = load_library().features[load_library().index(VR_CLIP)]
origin = vr_start.root_pos[0, :2]
slots = iter(range(1, len(names)))
positions, headings, poses = [], [], []
for name in names:
    if name == "vr":
        positions.append(origin)
        headings.append(float(R.heading(vr_start.root_rot[0])))
        poses.append(VR_CLIP)
    else:
        j = next(slots)
        positions.append(origin + [4.0 * (j % 3), -4.0 * (j // 3)])
        headings.append(0.0)
        poses.append(None)  # standing
ex.reset_batch(positions, headings, poses)

DURATION = 1.0 if SMALL else 5.0  # s of simulation
started = time.perf_counter()
results = ex.execute_batch(list(directives.values()), DURATION)
print(f"simulated {len(names)} humanoids x {DURATION} s in {time.perf_counter() - started:.1f} s wall")
for name, r in zip(names, results):
    s = r.state
    print(f"{name:15s} t={s.time:.1f}s  pelvis ({s.root_pos[0]:+.2f}, {s.root_pos[1]:+.2f}, {s.root_pos[2]:.2f}) m  "
          f"heading {s.heading:+.2f}  fallen={s.fallen}  events={sorted(r.events)}")

# %% [markdown]
# ## Videos
#
# The simulated humanoid of each run (not the reference motion), the camera following its
# pelvis. Where a directive gives only global body positions (keypoints, VR, text-to-motion),
# green discs mark the targets of the given bodies.

# %%
import dataclasses  # noqa: E402

from mhc_core.render import Marker, RenderConfig, render_video  # noqa: E402

step = 3 if SMALL else 2  # every step-th control step: 10 or 15 fps
cfg = RenderConfig(width=192, height=144) if SMALL else RenderConfig(width=320, height=240)
cfg = dataclasses.replace(cfg, fps=1 / (ex.control_dt * step))
gpos = LAYOUT.slices["global_pos"]


def targets(i: int, d):
    """Per video frame, markers at the directive's global positions of its given bodies."""
    given = d.mask[gpos].reshape(-1, 3).all(axis=1)
    if not given.any() or d.mask[LAYOUT.slices["dof"]].any():
        return lambda t: []
    values = ex.env.values[i]  # the directive as the executor placed it in the world

    def markers(t):
        row = values[min(t * step, ex.env.length[i] - 1), gpos].reshape(-1, 3)
        return [Marker(tuple(p), rgba=(0.1, 0.8, 0.2, 0.9), size=0.05) for p in row[given]]
    return markers


videos = {}
started = time.perf_counter()
for i, (name, d) in enumerate(directives.items()):
    tr = ex.trajectories[i]
    videos[name] = render_video(ex.env.model, np.array(tr.qpos)[::step], OUT / f"{name}.mp4", cfg,
                                caption=lambda t, name=name: f"{name}  t={t * step * ex.control_dt:.1f}s",
                                markers=targets(i, d), progress=False)
print(f"rendered {len(videos)} videos in {time.perf_counter() - started:.1f} s")
for name, path in videos.items():
    display(Markdown(f"**{name}**: `{directives[name].label[:80]}`"))
    display(Video(str(path), embed=True, width=cfg.width * 3 // 2, html_attributes="controls loop autoplay muted"))

# %% [markdown]
# ## Top-down paths
#
# `mhc_core.render.plot_topdown` draws the pelvis paths of the executor's trajectories (a dot at
# each start, events such as `fallen` annotated where they happened).

# %%
from mhc_core.render import plot_topdown  # noqa: E402

# plot_topdown colours humanoid i with matplotlib's i-th default colour
colours = ("blue", "orange", "green", "red", "purple", "brown", "pink", "grey")
legend = ", ".join(f"{c}: {n}" for c, n in zip(colours, names))
png = plot_topdown(ex.trajectories, OUT / "topdown.png", title=f"{DURATION:g} s each\n{legend}")
display(Image(filename=str(png)))
ex.close()
