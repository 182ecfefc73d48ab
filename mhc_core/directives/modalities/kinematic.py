"""Text-to-motion output (HumanML3D's 22 SMPL joint positions, as T2M-GPT and MDM write them)
-> a directive of global body positions, retargeted onto our skeleton. See docs/directives.md.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from mhc_core.directives.directive import Directive, DirectiveError
from mhc_core.directives.modalities import _common as C
from mhc_core.directives.modalities.keypoints import JointOrder, map_to_bodies

HUMANML3D_FPS = 20.0

# HumanML3D / SMPL's first 22 joints. Our pelvis origin is the midpoint of the hips (the thighs
# hang at +-0.085 m beside it), SMPL's pelvis joint sits some centimetres above that, so our
# pelvis is the mean of SMPL's hips. Our head body's origin is the neck base: SMPL's neck.
SMPL22 = JointOrder(
    "smpl22",
    ("pelvis", "left_hip", "right_hip", "spine1", "left_knee", "right_knee", "spine2", "left_ankle", "right_ankle",
     "spine3", "left_foot", "right_foot", "neck", "left_collar", "right_collar", "head", "left_shoulder",
     "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist"),
    {"pelvis": (1, 2), "torso": (6,), "head": (12,),
     "right_upper_arm": (17,), "right_lower_arm": (19,), "right_hand": (21,),
     "left_upper_arm": (16,), "left_lower_arm": (18,), "left_hand": (20,),
     "right_thigh": (2,), "right_shin": (5,), "right_foot": (8,),
     "left_thigh": (1,), "left_shin": (4,), "left_foot": (7,)},
    # stand-ins for the generator (synthetic.synthesize_humanml3d): offsets in the named body's frame
    {"pelvis": ("pelvis", (0.0, 0.0, 0.08)), "spine1": ("pelvis", (0.0, 0.0, 0.12)),
     "spine3": ("torso", (0.0, 0.0, 0.06)), "left_foot": ("left_foot", (0.12, 0.0, -0.03)),
     "right_foot": ("right_foot", (0.12, 0.0, -0.03)), "left_collar": ("torso", (-0.01, 0.08, 0.22)),
     "right_collar": ("torso", (-0.01, -0.08, 0.22)), "head": ("head", (0.02, 0.0, 0.1))},
    approximate=("torso",),
)
MAX_SPEED = 12.0  # m/s: a pelvis faster than this (95th percentile) means the frame rate is wrong


def load_humanml3d(file, sample: int = 0, allow_pickle: bool = False) -> np.ndarray:
    """(T, 22, 3) joint positions from a .npy file: T2M-GPT's (T, 22, 3) or (1, T, 22, 3), or MDM's
    results.npy (a pickled dict: 'motion' (N, 22, 3, T) and 'lengths'; needs allow_pickle=True)."""
    path = Path(file)
    if not path.is_file():
        raise DirectiveError(f"{path}: argument 'file': no such file")
    try:
        raw = np.load(path, allow_pickle=allow_pickle)
    except ValueError as exc:
        if "allow_pickle" in str(exc):
            raise DirectiveError(f"{path}: holds a pickled object (MDM's results.npy is a dict); pass "
                                 f"allow_pickle=True if you trust the file") from None
        raise DirectiveError(f"{path}: not a .npy array ({exc})") from None
    except (OSError, EOFError) as exc:
        raise DirectiveError(f"{path}: cannot read it as .npy ({exc})") from None
    if isinstance(raw, np.lib.npyio.NpzFile):
        raw.close()
        raise DirectiveError(f"{path}: an .npz archive; save the (T, 22, 3) joint positions with np.save")
    if raw.dtype == object and raw.shape == ():
        raw = _from_mdm(path, raw.item(), sample)
    a = np.asarray(raw)
    if a.ndim == 4 and a.shape[0] == 1:
        a = a[0]
    if a.ndim != 3 or a.shape[1:] != (22, 3):
        hint = ""
        if a.ndim == 2 and a.shape[-1] == 263:
            hint = ": HumanML3D feature vectors (263 per frame); convert them with recover_from_ric first"
        elif a.ndim == 3 and a.shape[:2] == (22, 3):
            hint = ": MDM's (22, 3, T) layout; transpose it to (T, 22, 3)"
        raise DirectiveError(f"{path}: expected joint positions of shape (T, 22, 3), got {a.shape}{hint}")
    if not np.issubdtype(a.dtype, np.number):
        raise DirectiveError(f"{path}: expected numbers, got dtype {a.dtype}")
    return a.astype(np.float64)


def _from_mdm(path: Path, d, sample: int) -> np.ndarray:
    if not isinstance(d, dict) or "motion" not in d:
        raise DirectiveError(f"{path}: a pickled {type(d).__name__}, not MDM's results dict with a 'motion' entry")
    motion = np.asarray(d["motion"])
    if motion.ndim != 4 or motion.shape[1:3] != (22, 3):
        raise DirectiveError(f"{path}: MDM 'motion' must have shape (N, 22, 3, T), got {motion.shape}")
    if not isinstance(sample, (int, np.integer)) or not 0 <= sample < len(motion):
        raise DirectiveError(f"{path}: argument 'sample' must be in [0, {len(motion)}), got {sample!r}")
    n = int(np.asarray(d["lengths"])[sample]) if "lengths" in d else motion.shape[-1]
    return motion[sample, :, :, :n].transpose(2, 0, 1)


def kinematic_motion(file, fps: float = HUMANML3D_FPS, *, sample: int = 0, allow_pickle: bool = False,
                     units: str = "m", up_axis: str = "y", frame: str = "humanoid", scale="auto",
                     label: str | None = None) -> Directive:
    """A text-to-motion .npy (HumanML3D joints, y up, 20 fps) -> global positions of our 15 mapped
    bodies at 30 Hz, scaled to our leg length (scale='auto'), the lowest foot on the ground, and
    for frame='humanoid' starting at the origin facing +x. A `<stem>.txt` beside the file (MDM
    writes the prompt there) goes into the label."""
    path = Path(file)
    C.check_choice("up_axis", up_axis, C.UP_AXES, path)
    C.check_choice("frame", frame, ("humanoid", "world"), path)
    fps = C.check_fps("fps", fps, path)
    pos = load_humanml3d(path, sample, allow_pickle)
    if len(pos) < 2:
        raise DirectiveError(f"{path}: needs at least 2 frames, got {len(pos)}")
    C.check_finite("file", pos, SMPL22.joints, file=path)
    valid = np.ones(pos.shape[:2], bool)
    pos = C.to_z_up(C.check_units("file", pos, valid, units, path), up_axis)
    pelvis = pos[:, [1, 2]].mean(1)
    speed = np.linalg.norm(np.diff(pelvis, axis=0), axis=-1) * fps
    if np.percentile(speed, 95) > MAX_SPEED:
        raise DirectiveError(f"{path}: at fps={fps:g} the pelvis moves at {np.percentile(speed, 95):.1f} m/s "
                             f"(95th percentile): is the frame rate right? (HumanML3D: {HUMANML3D_FPS:g})")
    body_pos, _ = map_to_bodies(pos, valid, SMPL22)
    kept = list(SMPL22.bodies)
    s = C.leg_scale(body_pos, kept, scale, path)  # at the source rate: interpolation shortens chords
    body_pos = C.place(C.resample(body_pos, fps, cubic=True), kept, frame, s, grounded=True)
    if label is None:
        label = f"kinematic_motion({path.stem})"
        txt = path.with_suffix(".txt")
        if txt.is_file():
            first = txt.read_text(errors="replace").strip().splitlines()
            if first:
                label = f"kinematic_motion({path.stem}: {first[0][:80]})"
    return C.positions_directive(body_pos, kept, label, frame)
