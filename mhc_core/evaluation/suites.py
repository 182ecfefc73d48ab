"""The evaluation suites (paper section 6, Table 1 and Figure 6), as lists of cases.

A case is what one humanoid does in one episode: the (masked) directive it follows, where it
starts, the unmasked reference its result is measured against, the joints the metrics count and
the failure threshold. Every suite is a pure function of (library, episodes, seed).

  imitation          every clip from its first frame, full directive
  catchup            a random start (a clip frame out of sync, or a fallen pose) and a directive
                     made of two random sub-sequences; success allows 25% failed frames
  combine            the upper body of one clip on the lower body (and root) of another
  complete-channels  imitation under the full / proprio / proprio_fk / keypoints masks
  complete-joints    keypoints with 0, 25, 50, 75% of the joints dropped
  heldout            our stand-in for the paper's M_ASE: clips retimed by 10-20% faster or slower
                     (lib.sample), half of them upper/lower pairings of two retimed clips, each
                     turned by a random yaw; motions no training episode contains
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import numpy as np

from mhc_core.directives.directive import Directive, concatenate, from_features, transform_qpos, transform_qvel
from mhc_core.directives.episodes import place
from mhc_core.directives.layout import LAYOUT
from mhc_core.directives.masks import drop_joints, preset
from mhc_core.evaluation.metrics import selected_bodies
from mhc_core.motion.library import LIBRARY_FPS, MotionLibrary

SUITES = ("imitation", "catchup", "combine", "complete-channels", "complete-joints", "heldout")
TABLE1_SUITES = ("imitation", "catchup", "combine")
CHANNEL_MASKS = ("full", "proprio", "proprio_fk", "keypoints")
JOINT_FRACTIONS = (0.0, 0.25, 0.5, 0.75)
DEFAULT_SAMPLED = 256  # sampled suites (catchup, combine, heldout): episodes

SUCCESS_THRESHOLD = 0.10
CATCHUP_THRESHOLD = 0.25
CATCHUP_SEGMENT = (60, 150)  # frames of each of the two sub-sequences
CATCHUP_FALLEN = 0.3  # share of catch-up episodes that start from a fallen pose
HELDOUT_SPEED = (0.1, 0.2)  # |speed - 1|
HELDOUT_PAIRED = 0.5  # share of held-out cases that are upper/lower pairings


@dataclass
class Case:
    name: str  # unique within the suite
    directive: Directive  # what the controller sees (masked)
    ref_pos: np.ndarray  # (L, 17, 3) unmasked reference body positions
    ref_root_vel: np.ndarray  # (L, 3)
    ref_qpos: np.ndarray  # (L, 38), for videos
    joints: np.ndarray  # body indices the metrics count
    fail_threshold: float = SUCCESS_THRESHOLD
    init: tuple[np.ndarray, np.ndarray] | None = None  # (qpos, qvel); None = the directive's first frame
    group: str = "all"  # the condition (mask, joint fraction) for per-group numbers
    info: dict = field(default_factory=dict)

    @property
    def length(self) -> int:
        return self.directive.length


def suite_rng(name: str, seed: int) -> np.random.Generator:
    """Each suite draws from its own stream: changing one suite never changes another."""
    return np.random.default_rng([int(seed), zlib.crc32(name.encode())])


def make_case(name: str, full: Directive, lib: MotionLibrary, mask: np.ndarray | None = None, **kw) -> Case:
    """A case from a fully specified directive (with qpos); the reference is its unmasked motion."""
    assert full.qpos is not None, "cases need a full motion (qpos) as reference"
    d = full if mask is None else full.with_mask(mask, label=full.label)
    return Case(name=name, directive=d, ref_pos=full.field("global_pos").reshape(-1, 17, 3).astype(np.float64),
                ref_root_vel=full.field("root_linvel").astype(np.float64), ref_qpos=np.asarray(full.qpos),
                joints=selected_bodies(d.mask, lib.parents), **kw)


def pick_clips(lib: MotionLibrary, episodes: int | None) -> list[int]:
    """All clips, or `episodes` of them evenly spread over the (alphabetical) list."""
    n = len(lib.names)
    if episodes is None or episodes >= n:
        return list(range(n))
    return sorted(set(np.linspace(0, n - 1, max(episodes, 1)).round().astype(int).tolist()))


def _clip_directive(lib: MotionLibrary, i: int) -> Directive:
    return from_features(lib.features[i], label=lib.names[i], first_frame=0)


# -- suites ---------------------------------------------------------------------------------------
def imitation(lib: MotionLibrary, episodes: int | None = None, seed: int = 0) -> list[Case]:
    return [make_case(lib.names[i], _clip_directive(lib, i), lib, group="full") for i in pick_clips(lib, episodes)]


def complete_channels(lib: MotionLibrary, episodes: int | None = None, seed: int = 0) -> list[Case]:
    cases = []
    for m in CHANNEL_MASKS:
        for i in pick_clips(lib, episodes):
            cases.append(make_case(f"{m}/{lib.names[i]}", _clip_directive(lib, i), lib, preset(m), group=m,
                                   info={"mask": m, "clip": lib.names[i]}))
    return cases


def joint_group(fraction: float) -> str:
    return f"{round(fraction * 100)}%"


def complete_joints(lib: MotionLibrary, episodes: int | None = None, seed: int = 0) -> list[Case]:
    rng = suite_rng("complete-joints", seed)
    cases = []
    for f in JOINT_FRACTIONS:
        for i in pick_clips(lib, episodes):
            mask = drop_joints(preset("keypoints"), f, rng)
            cases.append(make_case(f"{joint_group(f)}/{lib.names[i]}", _clip_directive(lib, i), lib, mask,
                                   group=joint_group(f), info={"fraction": f, "clip": lib.names[i]}))
    return cases


def _pick(lib: MotionLibrary, rng: np.random.Generator, exclude: int | None = None) -> int:
    while True:
        i = int(rng.integers(len(lib.names)))
        if i != exclude or len(lib.names) == 1:
            return i


def combine(lib: MotionLibrary, episodes: int | None = None, seed: int = 0) -> list[Case]:
    rng = suite_rng("combine", seed)
    cases = []
    for k in range(DEFAULT_SAMPLED if episodes is None else episodes):
        a = _pick(lib, rng)
        b = _pick(lib, rng, exclude=a)
        motion = lib.combine(lib.names[a], lib.names[b])
        label = f"{lib.names[a]}|{lib.names[b]}"
        d = from_features(lib.features_of(motion), label=label)
        cases.append(make_case(f"{k:03d}:{label}", d, lib, info={"upper": lib.names[a], "lower": lib.names[b]}))
    return cases


def _segment(lib: MotionLibrary, rng: np.random.Generator, full: list[Directive]) -> tuple[Directive, str]:
    a = _pick(lib, rng)
    d = full[a]
    n = min(int(rng.integers(CATCHUP_SEGMENT[0], CATCHUP_SEGMENT[1] + 1)), d.length)
    start = int(rng.integers(0, d.length - n + 1))
    return d.slice(start, start + n), f"{lib.names[a]}[{start}:{start + n}]"


def catchup(lib: MotionLibrary, episodes: int | None = None, seed: int = 0, physics=None) -> list[Case]:
    """Two random sub-sequences, each turned by a random yaw, the second starting where the first
    ends; the humanoid starts at the directive's start position in a random pose: a frame of a
    random clip with its own heading and velocity (out of sync), or a fallen pose."""
    from mhc_core.sim.character import PhysicsConfig, build_model
    from mhc_core.sim.fallen import FallenPool

    rng = suite_rng("catchup", seed)
    physics = physics or PhysicsConfig()
    pool = FallenPool.get(build_model(physics), physics)
    full = [_clip_directive(lib, i) for i in range(len(lib.names))]
    cases = []
    for k in range(DEFAULT_SAMPLED if episodes is None else episodes):
        s1, l1 = _segment(lib, rng, full)
        s2, l2 = _segment(lib, rng, full)
        s1 = place(s1, rng.uniform(-np.pi, np.pi), (0.0, 0.0))
        s2 = place(s2, rng.uniform(-np.pi, np.pi), s1.values[-1, LAYOUT.slices["root_xy"]])
        d = concatenate([s1, s2], label=f"{l1}+{l2}")
        xy = d.qpos[0, :2]
        if rng.random() < CATCHUP_FALLEN:
            q, v = pool.sample(rng, xy)
            start = "fallen"
        else:
            c = _pick(lib, rng)
            f = lib.features[c]
            t = int(rng.integers(f.n_frames))
            yaw = rng.uniform(-np.pi, np.pi)
            q = transform_qpos(f.qpos[t:t + 1], yaw, f.qpos[t, :2], xy - f.qpos[t, :2])[0]
            v = transform_qvel(f.qvel[t:t + 1], yaw)[0]
            start = f"{lib.names[c]}@{t}"
        cases.append(make_case(f"{k:03d}:{d.label}", d, lib, fail_threshold=CATCHUP_THRESHOLD,
                               init=(np.asarray(q, float), np.asarray(v, float)),
                               group="fallen" if start == "fallen" else "pose", info={"start": start}))
    return cases


def _retimed(lib: MotionLibrary, name: str, speed: float):
    c = lib.clip(name)
    return lib.sample(name, np.arange(0.0, c.duration + 1e-9, speed / LIBRARY_FPS))


def heldout(lib: MotionLibrary, episodes: int | None = None, seed: int = 0) -> list[Case]:
    rng = suite_rng("heldout", seed)
    cases = []

    def speed():
        return float(1.0 + rng.choice([-1.0, 1.0]) * rng.uniform(*HELDOUT_SPEED))

    for k in range(DEFAULT_SAMPLED if episodes is None else episodes):
        a, sa = _pick(lib, rng), speed()
        motion = _retimed(lib, lib.names[a], sa)
        label = f"{lib.names[a]}x{sa:.2f}"
        info = {"clip": lib.names[a], "speed": sa}
        if rng.random() < HELDOUT_PAIRED:
            b, sb = _pick(lib, rng, exclude=a), speed()
            motion = lib.combine(motion, _retimed(lib, lib.names[b], sb))
            label += f"|{lib.names[b]}x{sb:.2f}"
            info.update(lower=lib.names[b], lower_speed=sb)
        yaw = float(rng.uniform(-np.pi, np.pi))
        motion = motion.transformed(yaw=yaw)
        info["yaw"] = yaw
        d = from_features(lib.features_of(motion), label=label)
        cases.append(make_case(f"{k:03d}:{label}", d, lib, group="paired" if "lower" in info else "single", info=info))
    return cases


BUILDERS = {
    "imitation": imitation,
    "catchup": catchup,
    "combine": combine,
    "complete-channels": complete_channels,
    "complete-joints": complete_joints,
    "heldout": heldout,
}


def build(name: str, lib: MotionLibrary, episodes: int | None = None, seed: int = 0, physics=None) -> list[Case]:
    """The suite's cases; `physics` (a PhysicsConfig) is the one the fallen poses are made with."""
    if name not in BUILDERS:
        raise KeyError(f"unknown suite '{name}'; suites: {list(SUITES)}")
    if episodes is not None and episodes < 1:
        raise ValueError(f"episodes must be at least 1, got {episodes}")
    kw = {"physics": physics} if name == "catchup" and physics is not None else {}
    cases = BUILDERS[name](lib, episodes, seed, **kw)
    if not cases:
        raise ValueError(f"suite '{name}' has no cases (episodes={episodes})")
    return cases

