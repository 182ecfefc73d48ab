"""The paper's training/evaluation episodes (section 4.1): concatenated random sub-sequences of M+
with random in-plane rotations, and per-episode masks."""
from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mhc_core import rotations as R
from mhc_core.directives.directive import (Directive, concatenate, from_features, place_values, placement,
                                           transform_qpos, transform_qvel, transform_values)
from mhc_core.directives.joystick_episodes import STAND_HEIGHT, JoystickEpisodes, command_sequence, write_commands
from mhc_core.directives.masks import TRAINING_PRESETS, drop_joints, preset
from mhc_core.directives.layout import LAYOUT
from mhc_core.motion.library import MotionLibrary, UnknownClipError, combined_frames


@dataclass(frozen=True)
class EpisodeConfig:
    length: int = 300  # L, control steps
    segment_frames: tuple[int, int] = (120, 240)
    # 0: a segment shorter than its clip starts where it fits (a clip no longer than the segment,
    # at its first frame). k > 0: at any frame leaving at least k frames (DeepMimic's reference
    # state initialisation): a fall clip's way back up is trained without first following its fall.
    any_start_min_frames: int = 0
    # With any_start_min_frames: the earliest frame a start is drawn from (a clip too short for both
    # starts where it still leaves the frames): a one-clip teacher of a fall's way back up starts on
    # the ground, not in the drop before it.
    any_start_from: int = 0
    # An episode is its first segment alone, ending (truncated, so bootstrapped) where the segment
    # does, at most `length` steps: no jump between clips, which a full-directive teacher cannot
    # follow (it has no catch-up to learn; step 24b lost 15% of its episodes at the jumps).
    one_segment: bool = False
    # The chance that an episode is one segment when one_segment is off: a distilled student meets
    # a full-directive teacher's clips as the teacher was trained on them (no jump into the clip)
    # and still learns to catch up across jumps in the other episodes.
    one_segment_prob: float = 0.0
    mplus_prob: float = 0.5  # chance that a segment is an upper/lower recombination (M+)
    random_yaw: bool = True
    mask_presets: tuple[str, ...] = TRAINING_PRESETS
    joint_mask_prob: float = 0.5
    joint_mask_max_fraction: float = 0.75
    joystick: JoystickEpisodes = JoystickEpisodes()  # synthetic joystick root commands (off by default)
    stand_height: float = STAND_HEIGHT  # m, a joystick episode's pelvis height when not crouched

    def __post_init__(self):
        if self.any_start_from < 0:
            raise ValueError(f"episode.any_start_from must be >= 0, got {self.any_start_from}")
        if self.any_start_from > 0 and self.any_start_min_frames <= 0:
            raise ValueError("episode.any_start_from needs episode.any_start_min_frames > 0 (starts at any frame)")
        if not 0.0 <= self.one_segment_prob <= 1.0:
            raise ValueError(f"episode.one_segment_prob must be in [0, 1], got {self.one_segment_prob}")


class ClipDirectives:
    """Every clip's full directive, computed once: segments are slices of these, transformed."""

    def __init__(self, lib: MotionLibrary, weight_scale: dict[str, float] | None = None):
        self.lib = lib
        self.full = [from_features(f, label=n, first_frame=0) for f, n in zip(lib.features, lib.names)]
        self.weights = scaled_weights(lib, weight_scale)

    def segment(self, rng: np.random.Generator, cfg: EpisodeConfig, n_frames: int) -> Directive:
        lib = self.lib
        a = int(rng.choice(len(lib.clips), p=self.weights))
        if rng.random() < cfg.mplus_prob:
            b = int(rng.choice(len(lib.clips), p=self.weights))
            start, stop = segment_span(rng, combined_frames(lib.clips[a].n_frames, lib.clips[b].n_frames), n_frames,
                                       cfg.any_start_min_frames, cfg.any_start_from)
            return from_features(lib.combine_features(lib.names[a], lib.names[b], start, stop),
                                 label=f"{lib.names[a]}+{lib.names[b]}")
        full = self.full[a]
        return full.slice(*segment_span(rng, full.length, n_frames, cfg.any_start_min_frames, cfg.any_start_from))


def segment_span(rng: np.random.Generator, total: int, n_frames: int, any_start_min_frames: int = 0,
                 any_start_from: int = 0) -> tuple[int, int]:
    """[start, stop) of an n_frames segment of a `total`-frame clip (EpisodeConfig.any_start_min_frames,
    any_start_from)."""
    if any_start_min_frames > 0:
        last = total - min(any_start_min_frames, total)
        start = int(rng.integers(min(any_start_from, last), last + 1))
        return start, min(total, start + n_frames)
    n = min(n_frames, total)
    start = int(rng.integers(0, total - n + 1))
    return start, start + n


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


def origin(d: Directive) -> tuple[np.ndarray, float]:
    """A directive's first root position (x, y) and heading: its root channels' where it gives them,
    else those of the motion it was made from (a clip masked to its keypoints keeps its qpos); zero
    where it has neither."""
    xy = d.values[0, LAYOUT.slices["root_xy"]].astype(np.float64)
    yaw = float(R.yaw_of_6d(d.values[0, LAYOUT.slices["root_rot"]]))
    if d.qpos is not None:
        if not d.has("root_xy"):
            xy = np.asarray(d.qpos[0, :2], np.float64)
        if not d.has("root_rot"):
            yaw = float(R.heading(R.from_wxyz(d.qpos[0, 3:7])))
    return xy, yaw


def place(d: Directive, yaw: float, start_xy) -> Directive:
    """Rotate a directive about its first root position (origin()'s) and move that position to start_xy."""
    pivot = origin(d)[0]
    shift = np.asarray(start_xy, np.float64) - pivot
    q = None if d.qpos is None else transform_qpos(d.qpos, yaw, pivot, shift)
    v = None if d.qvel is None else transform_qvel(d.qvel, yaw)
    return dataclasses.replace(d, values=transform_values(d.values, yaw, pivot, shift), qpos=q, qvel=v)


def sample_segments(source: ClipDirectives, rng: np.random.Generator, cfg: EpisodeConfig) -> list[Directive]:
    """Segments covering L steps (the first alone under one_segment, or by one_segment_prob), each
    rotated at random and placed where the previous one ended."""
    segments, total, end_xy = [], 0, np.zeros(2)
    lo, hi = cfg.segment_frames
    # Drawn only when asked for, so episodes of configs without it are the same draws as before.
    one = cfg.one_segment or (cfg.one_segment_prob > 0 and rng.random() < cfg.one_segment_prob)
    while total < cfg.length:
        want = min(int(rng.integers(lo, hi + 1)), cfg.length - total)
        seg = source.segment(rng, cfg, max(want, 2))
        yaw = rng.uniform(-np.pi, np.pi) if cfg.random_yaw else 0.0
        seg = place(seg, yaw, end_xy)
        segments.append(seg)
        total += seg.length
        end_xy = seg.values[-1, LAYOUT.slices["root_xy"]]
        if one:  # the episode ends with its first segment: draw no more
            break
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
    while the bank's contents keep changing. The entries' values live in one (size, L, D) table,
    which the environment places rows of as its humanoids reach them."""

    def __init__(self, source: ClipDirectives, cfg: EpisodeConfig, rng: np.random.Generator, size: int = 512):
        self.source, self.cfg, self.rng = source, cfg, rng
        # Each entry is a pure function of its own seed, so the bank is saved as its seeds.
        self.seeds = [int(s) for s in rng.integers(2**63, size=size)]
        self.table = np.empty((size, cfg.length, LAYOUT.size), np.float32)
        self.items: list[Directive] = [None] * size  # type: ignore[list-item]
        # Each entry's segments as (clip label, first step, the clip's frame there): which clip an
        # episode was on when it ended, and where in it (a time-indexed teacher's clock)
        self.segments: list[tuple[tuple[str, int, int], ...]] = [()] * size
        self.lengths = np.full(size, cfg.length)  # each entry's steps (shorter under one_segment)
        for slot, seed in enumerate(self.seeds):
            self._fill(slot, seed)

    def _make(self, seed: int) -> tuple[Directive, tuple[tuple[str, int, int], ...]]:
        segments = sample_segments(self.source, np.random.default_rng(seed), self.cfg)
        starts = np.cumsum([0] + [s.length for s in segments[:-1]])
        return concatenate(segments).slice(0, self.cfg.length), tuple(
            (s.label, int(t), s.first_frame) for s, t in zip(segments, starts))

    def _fill(self, slot: int, seed: int) -> None:
        d, self.segments[slot] = self._make(seed)
        n = self.lengths[slot] = d.length
        self.table[slot, :n] = d.values
        self.table[slot, n:] = d.values[-1]  # a shorter entry holds its last step, as an episode's end does
        object.__setattr__(d, "values", self.table[slot])  # its table row: one copy of the bank in memory
        self.seeds[slot], self.items[slot] = seed, d

    def refresh(self, count: int, before_replace: Callable[[int], None] | None = None) -> None:
        """Renew `count` random entries; before_replace(slot) runs before an entry's values change
        (the environment finishes placing the episodes that read it)."""
        for _ in range(count):
            slot, seed = int(self.rng.integers(len(self.items))), int(self.rng.integers(2**63))
            if before_replace is not None:
                before_replace(slot)
            self._fill(slot, seed)

    def restore(self, seeds: list[int]) -> None:
        if len(seeds) != len(self.seeds):
            raise ValueError(f"a bank of {len(self.seeds)} entries cannot restore {len(seeds)} seeds")
        for slot, seed in enumerate(seeds):
            if self.seeds[slot] != seed:
                self._fill(slot, int(seed))

    def draw(self, rng: np.random.Generator, episode_cfg: EpisodeConfig, out: np.ndarray | None = None,
             lazy: bool = False, entry_weights: np.ndarray | None = None) -> EpisodeStart:
        """An entry at a fresh random yaw (about its own first root position) with a fresh mask,
        its values written into `out` (L, D) when given (a reset writes the env's buffer directly).
        With `lazy`, an entry taken as it is leaves its values unwritten (values None; the start's
        slot and placement say what place_rows writes); a joystick episode is always written.

        What place(d, yaw, d's start).with_mask(mask) gives, without building Directive objects:
        a reset needs only the masked values and the first frame's pose (the bank's entries were
        validated when made), and transforming all frames' qpos cost ~1 ms per reset.
        `entry_weights` (size,: probabilities) draws the entry by them, else uniformly."""
        slot = entry = (int(rng.integers(len(self.items))) if entry_weights is None
                        else int(rng.choice(len(self.items), p=entry_weights)))
        d = self.items[slot]
        yaw = rng.uniform(-np.pi, np.pi) if episode_cfg.random_yaw else 0.0
        source = d.values
        js = episode_cfg.joystick
        if js.prob > 0 and rng.random() < js.prob:
            source = np.empty_like(d.values) if out is None else out
            np.copyto(source, d.values)
            start_heading = float(R.heading(R.from_wxyz(d.qpos[0, 3:7])))
            write_commands(source, command_sequence(rng, js, len(source), d.fps, start_heading, episode_cfg.stand_height))
            mask, label = sample_mask(rng, episode_cfg, js.masks)
            label = "joystick:" + label
            lazy = False  # its rows are not the bank entry's
        else:
            mask, label = sample_mask(rng, episode_cfg)
        pivot = d.values[0, LAYOUT.slices["root_xy"]].astype(np.float64)
        mask = d.mask & mask
        place = placement(yaw, pivot)
        values = None
        if not lazy:
            values = place_values(np.empty_like(d.values) if out is None else out, source, place, mask)
            slot = -1
        return EpisodeStart(values, mask, label, transform_qpos(d.qpos[:1], yaw, pivot, np.zeros(2))[0],
                            transform_qvel(d.qvel[:1], yaw)[0], slot, place, self.segments[entry],
                            int(self.lengths[entry]))


@dataclass(frozen=True)
class EpisodeStart:
    """A training episode's directive as the environment stores it, and the pose it starts in."""
    values: np.ndarray | None  # (L, D) float32, world frame, zero where masked; None: placed lazily
    mask: np.ndarray  # (D,) bool
    label: str
    qpos0: np.ndarray  # (38,)
    qvel0: np.ndarray  # (37,)
    slot: int = -1  # the bank entry whose rows place_rows places (lazily), else -1
    placement: np.ndarray | None = None  # (cos, sin, pivot x, pivot y) float32, with slot
    segments: tuple[tuple[str, int, int], ...] = ()  # its clips as (label, first step, the clip's frame there)
    length: int | None = None  # its steps (None: the configured episode length)
