"""The paper's training/evaluation episodes (section 4.1): concatenated random sub-sequences of M+
with random in-plane rotations, and per-episode masks."""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import (Directive, concatenate, from_features, transform_qpos, transform_qvel,
                                           transform_values)
from mhc_core.directives.joystick_episodes import STAND_HEIGHT, JoystickEpisodes, command_sequence, write_commands
from mhc_core.directives.masks import TRAINING_PRESETS, drop_joints, preset
from mhc_core.directives.layout import LAYOUT
from mhc_core.motion.library import MotionLibrary, UnknownClipError


@dataclass(frozen=True)
class EpisodeConfig:
    length: int = 300  # L, control steps
    segment_frames: tuple[int, int] = (120, 240)
    mplus_prob: float = 0.5  # chance that a segment is an upper/lower recombination (M+)
    random_yaw: bool = True
    mask_presets: tuple[str, ...] = TRAINING_PRESETS
    joint_mask_prob: float = 0.5
    joint_mask_max_fraction: float = 0.75
    joystick: JoystickEpisodes = JoystickEpisodes()  # synthetic joystick root commands (off by default)
    stand_height: float = STAND_HEIGHT  # m, a joystick episode's pelvis height when not crouched


class ClipDirectives:
    """Every clip's full directive, computed once: segments are slices of these, transformed."""

    def __init__(self, lib: MotionLibrary, weight_scale: dict[str, float] | None = None):
        self.lib = lib
        self.full = [from_features(f, label=n) for f, n in zip(lib.features, lib.names)]
        self.weights = scaled_weights(lib, weight_scale)

    def segment(self, rng: np.random.Generator, cfg: EpisodeConfig, n_frames: int) -> Directive:
        lib = self.lib
        a = int(rng.choice(len(lib.clips), p=self.weights))
        if rng.random() < cfg.mplus_prob:
            b = int(rng.choice(len(lib.clips), p=self.weights))
            motion = lib.combine(lib.names[a], lib.names[b])
            n = min(n_frames, motion.n_frames)
            start = int(rng.integers(0, motion.n_frames - n + 1))
            return from_features(lib.features_of(motion.slice(start, start + n)), label=f"{lib.names[a]}+{lib.names[b]}")
        full = self.full[a]
        n = min(n_frames, full.length)
        start = int(rng.integers(0, full.length - n + 1))
        return full.slice(start, start + n)


def scaled_weights(lib: MotionLibrary, scale: dict[str, float] | None) -> np.ndarray:
    """The library's clip sampling weights (ASE's), the named clips' multiplied by `scale`, renormalised."""
    w = np.array(lib.weights, np.float64)
    for name, factor in (scale or {}).items():
        if not np.isfinite(factor) or factor < 0:
            raise ValueError(f"clip weight scale for '{name}' must be a finite number >= 0, got {factor}")
        try:
            w[lib.index(name)] *= factor
        except UnknownClipError as exc:
            raise UnknownClipError(f"env.clip_weight_scale: {exc.args[0]}") from None
    if w.sum() <= 0:
        raise ValueError("clip weight scales leave no clip to sample")
    return w / w.sum()


def place(d: Directive, yaw: float, start_xy) -> Directive:
    """Rotate a directive about its first root position and move that position to start_xy."""
    pivot = d.values[0, LAYOUT.slices["root_xy"]].astype(np.float64)
    shift = np.asarray(start_xy, np.float64) - pivot
    q = None if d.qpos is None else transform_qpos(d.qpos, yaw, pivot, shift)
    v = None if d.qvel is None else transform_qvel(d.qvel, yaw)
    return dataclasses.replace(d, values=transform_values(d.values, yaw, pivot, shift), qpos=q, qvel=v)


def sample_segments(source: ClipDirectives, rng: np.random.Generator, cfg: EpisodeConfig) -> list[Directive]:
    """Segments covering L steps, each rotated at random and placed where the previous one ended."""
    segments, total, end_xy = [], 0, np.zeros(2)
    lo, hi = cfg.segment_frames
    while total < cfg.length:
        want = min(int(rng.integers(lo, hi + 1)), cfg.length - total)
        seg = source.segment(rng, cfg, max(want, 2))
        yaw = rng.uniform(-np.pi, np.pi) if cfg.random_yaw else 0.0
        seg = place(seg, yaw, end_xy)
        segments.append(seg)
        total += seg.length
        end_xy = seg.values[-1, LAYOUT.slices["root_xy"]]
    return segments


def sample_mask(rng: np.random.Generator, cfg: EpisodeConfig, presets: tuple[str, ...] | None = None
                ) -> tuple[np.ndarray, str]:
    presets = cfg.mask_presets if presets is None else presets
    name = presets[int(rng.integers(len(presets)))]
    mask = preset(name)
    if cfg.joint_mask_prob > 0 and rng.random() < cfg.joint_mask_prob:
        mask = drop_joints(mask, rng.uniform(0.0, cfg.joint_mask_max_fraction), rng)
        name += "+joints"
    return mask, name


def sample_episode_directive(source: ClipDirectives, rng: np.random.Generator, cfg: EpisodeConfig,
                             mask: np.ndarray | None = None) -> Directive:
    # Velocities come from each segment's own features: never differentiated across the jumps.
    segments = sample_segments(source, rng, cfg)
    label = "episode"
    if mask is None:
        mask, label = sample_mask(rng, cfg)
    return concatenate(segments).slice(0, cfg.length).with_mask(mask, label=label)


class DirectiveBank:
    """A pool of pre-sampled unmasked episode directives, refreshed a few at a time.

    Building one episode costs ~5 ms (forward kinematics of the M+ segments); a reset draws from
    the bank instead and only applies a fresh random yaw and mask (~0.1 ms), so resets stay cheap
    while the bank's contents keep changing."""

    def __init__(self, source: ClipDirectives, cfg: EpisodeConfig, rng: np.random.Generator, size: int = 512):
        self.source, self.cfg, self.rng = source, cfg, rng
        # Each entry is a pure function of its own seed, so the bank is saved as its seeds.
        self.seeds = [int(s) for s in rng.integers(2**63, size=size)]
        self.items = [self._make(s) for s in self.seeds]

    def _make(self, seed: int) -> Directive:
        segments = sample_segments(self.source, np.random.default_rng(seed), self.cfg)
        return concatenate(segments).slice(0, self.cfg.length)

    def refresh(self, count: int) -> None:
        for _ in range(count):
            slot, seed = int(self.rng.integers(len(self.items))), int(self.rng.integers(2**63))
            self.seeds[slot], self.items[slot] = seed, self._make(seed)

    def restore(self, seeds: list[int]) -> None:
        changed = {i for i, s in enumerate(seeds) if i >= len(self.seeds) or self.seeds[i] != s}
        self.seeds = list(seeds)
        self.items = [self.items[i] if i not in changed else self._make(s) for i, s in enumerate(seeds)]

    def draw(self, rng: np.random.Generator, episode_cfg: EpisodeConfig, out: np.ndarray | None = None) -> EpisodeStart:
        """An entry at a fresh random yaw (about its own first root position) with a fresh mask,
        its values written into `out` (L, D) when given (a reset writes the env's buffer directly).

        What place(d, yaw, d's start).with_mask(mask) gives, without building Directive objects:
        a reset needs only the masked values and the first frame's pose (the bank's entries were
        validated when made), and transforming all frames' qpos cost ~1 ms per reset."""
        d = self.items[int(rng.integers(len(self.items)))]
        yaw = rng.uniform(-np.pi, np.pi) if episode_cfg.random_yaw else 0.0
        values = np.empty_like(d.values) if out is None else out
        np.copyto(values, d.values)
        js = episode_cfg.joystick
        if js.prob > 0 and rng.random() < js.prob:
            start_heading = float(R.heading(R.from_wxyz(d.qpos[0, 3:7])))
            write_commands(values, command_sequence(rng, js, len(values), d.fps, start_heading, episode_cfg.stand_height))
            mask, label = sample_mask(rng, episode_cfg, js.masks)
            label = "joystick:" + label
        else:
            mask, label = sample_mask(rng, episode_cfg)
        pivot = d.values[0, LAYOUT.slices["root_xy"]].astype(np.float64)
        mask = d.mask & mask
        transform_values(values, yaw, pivot, np.zeros(2), out=values)
        np.multiply(values, mask, out=values)  # zero where masked, as a Directive's are
        return EpisodeStart(values, mask, label, transform_qpos(d.qpos[:1], yaw, pivot, np.zeros(2))[0],
                            transform_qvel(d.qvel[:1], yaw)[0])


@dataclass(frozen=True)
class EpisodeStart:
    """A training episode's directive as the environment stores it, and the pose it starts in."""
    values: np.ndarray  # (L, D) float32, world frame, zero where masked
    mask: np.ndarray  # (D,) bool
    label: str
    qpos0: np.ndarray  # (38,)
    qvel0: np.ndarray  # (37,)
