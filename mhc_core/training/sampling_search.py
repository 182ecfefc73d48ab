"""Sampling-based tracking of one clip around the controller (SAMCON-style: Liu et al. 2010).

The question it answers: can the humanoid, in this simulation, follow a fully specified clip by the
paper's failed-frame rule at all, and by which actions? PPO from a tracker did not find the fall
clips' way down and back up (curriculum step 47), and their drop outruns free fall
(mhc_core/motion/feasibility.py), so whether the rule can be met is open. Here a beam of action
sequences is grown window by window: each humanoid of an executor replays an elite's offsets
(added to the controller's action means) from the clip's first pose, then a window of new
Gaussian offsets, held constant across the window; the rows tracking best (summed body error plus
penalties near and past the 1 m failure distance, over the window and a lookahead) become the next
elites. Replaying from the start, rather than copying states between humanoids, keeps every row's
episode bookkeeping exact; the cost is a prefix per window (quadratic in the clip's length: 2.5-6
minutes for a 6 s fall clip at 128 humanoids on two cores, two passes, session 29).

The offsets are closed-loop: the controller's feedback acts underneath them, so they also label a
student's states near the found trajectory (a time-indexed teacher).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mhc_core.directives.builders import clip
from mhc_core.evaluation.metrics import failing, runs_of
from mhc_core.evaluation.stage1 import clip_reference
from mhc_core.executor import MHCExecutor


@dataclass(frozen=True)
class SearchConfig:
    window: int = 10  # control steps a sampled offset is held
    elites: int = 8  # sequences kept between windows
    sigma: float = 0.2  # std of the offsets, in action units ([-1, 1] spans the mapping)
    lookahead: int = 10  # steps run on with no offset after a window, counted in its ranking only
    margin: float = 0.8  # m: a body farther off than this is penalised (the rule fails a frame at 1 m)
    penalty: float = 5.0  # per metre beyond the margin, against the mean body error's 1
    fail_cost: float = 2.0  # per failed frame (a body beyond the rule's 1 m), what the check counts
    # Passes after the first sample around the best sequence so far (improved SAMCON's refinement),
    # their offsets' std multiplied by `narrowing` each pass; the best of all passes is kept.
    passes: int = 1
    narrowing: float = 0.5
    # A window whose best candidate still fails a frame is drawn again up to this many times, the
    # best candidates of the draws before kept among the rows (more samples where the way is narrow)
    retries: int = 0
    # Robustness: each candidate is rolled out `replicates` times with N(0, noise) on the action
    # means throughout (the same noise per humanoid row in every rollout: common random numbers)
    # and ranked by its mean cost. A way found without noise is a knife's edge: at noise 0.02 it
    # failed more frames than the controller alone (session 29).
    replicates: int = 1
    noise: float = 0.0
    seed: int = 0

    def __post_init__(self):
        for name in ("window", "elites", "passes", "replicates"):
            if getattr(self, name) < 1:
                raise ValueError(f"SearchConfig.{name} must be >= 1, got {getattr(self, name)}")
        if self.retries < 0:
            raise ValueError(f"SearchConfig.retries must be >= 0, got {self.retries}")
        if not np.isfinite(self.noise) or self.noise < 0:
            raise ValueError(f"SearchConfig.noise must be finite and >= 0, got {self.noise}")
        if self.lookahead < 0 or not np.isfinite(self.sigma) or self.sigma < 0:
            raise ValueError(f"SearchConfig: lookahead must be >= 0 and sigma finite and >= 0, got "
                             f"{self.lookahead}, {self.sigma}")


@dataclass
class SearchResult:
    clip: str
    offsets: np.ndarray  # (T, actions): the best sequence, step k's offset at row k
    body_error: np.ndarray  # (T, 17) m: each body's distance from the clip's at step k + 1
    history: list[dict]  # per window: start step, best cost, failed frames so far

    @property
    def failed_frames(self) -> int:
        return int(failing(self.body_error).sum())

    @property
    def failed_runs(self) -> list[list[int]]:
        """[first, last] of each run of failed frames, numbered as bench/clip_errors.py numbers them
        (0 the first frame compared, the clip's frame 1)."""
        return runs_of(failing(self.body_error))


def frame_cost(err: np.ndarray, cfg: SearchConfig) -> np.ndarray:
    """(..., 17) body errors -> (...,) cost: the mean error plus `penalty` per metre a body lies
    beyond `margin` (so the search is pushed off the failure distance before it is crossed) plus
    `fail_cost` where the frame fails."""
    worst = err.max(axis=-1)
    return err.mean(axis=-1) + cfg.penalty * np.clip(worst - cfg.margin, 0.0, None) + cfg.fail_cost * failing(err)


def _roll(ex: MHCExecutor, name: str, offsets: np.ndarray, record_from: int) -> np.ndarray:
    """Every row from the clip's first pose under its own offsets (T, n, actions): the body errors
    (T - record_from, n, 17) of the steps from `record_from` on."""
    ex.reset_batch(poses=[f"{name}@0"] * ex.n)
    d = clip(name)
    ds = [d] * ex.n
    if record_from > 0:
        ex.execute_batch(ds, record_from * ex.control_dt, action_offsets=offsets[:record_from])
    ref, errs = None, []
    for k in range(record_from, len(offsets)):
        ex.execute_batch(ds, ex.control_dt, action_offsets=offsets[k:k + 1])
        if ref is None:  # the clip as the executor placed it, once it has
            ref = clip_reference(ex).copy()  # a view of the env's rows, which the next reset rewrites
        errs.append(np.linalg.norm(ex.env.state.body_pos - ref[k + 1], axis=-1))
    return np.stack(errs)


def clip_steps(ex: MHCExecutor, name: str) -> int:
    """Control steps the clip check compares for `name`: one per frame after the first (its last
    step, past the clip's end, is left out there too)."""
    d = clip(name)
    return min(int(round(d.duration / ex.control_dt)), d.length - 1)


def search(ex: MHCExecutor, name: str, cfg: SearchConfig = SearchConfig(), progress=None) -> SearchResult:
    """The best offset sequence found for clip `name` with `ex`'s humanoids as samples (ex.n //
    cfg.replicates candidates per draw, at least cfg.elites), over cfg.passes passes; its body
    errors are those of a rollout without noise."""
    if ex.n % cfg.replicates or ex.n // cfg.replicates < cfg.elites:
        raise ValueError(f"search: {ex.n} humanoids cannot hold {cfg.elites} elites of {cfg.replicates} "
                         "replicates each (a multiple of replicates, at least elites x replicates)")
    total = clip_steps(ex, name)
    rng = np.random.default_rng(cfg.seed)
    best, best_cost, history, sigma = None, np.inf, [], cfg.sigma
    try:
        for p in range(cfg.passes):
            center = np.zeros((total, ex.env.model.nu), np.float32) if best is None else best
            offsets, cost = _beam(ex, name, cfg, total, center, sigma, rng, history, p, progress)
            if cost < best_cost:
                best, best_cost = offsets, cost
            sigma *= cfg.narrowing
    finally:
        ex.perturb_actions(0.0)
    return SearchResult(name, best, replay(ex, name, best)[:, 0], history)


def _beam(ex: MHCExecutor, name: str, cfg: SearchConfig, total: int, center: np.ndarray, sigma: float,
          rng: np.random.Generator, history: list, pass_no: int, progress) -> tuple[np.ndarray, float]:
    """One pass: window by window, offsets `center` plus noise held over the window; the best
    sequence and its summed cost."""
    k, nu = cfg.replicates, ex.env.model.nu
    c = ex.n // k  # candidates per draw
    elites = np.zeros((1, 0, nu), np.float32)  # (E, t, nu)
    elite_cost = np.zeros(1)
    for start in range(0, total, cfg.window):
        w = min(cfg.window, total - start)
        end = min(total, start + w + cfg.lookahead)
        # the kept candidates: parent elite and window offsets (w, nu)
        kept_parent, kept_window = np.zeros(0, np.int64), np.zeros((0, w, nu), np.float32)
        for attempt in range(1 + cfg.retries):
            m = len(kept_parent)
            fresh = np.arange(c - m) % len(elites)
            draw = rng.normal(0.0, sigma, (c - m, nu)).astype(np.float32)
            if attempt == 0:
                draw[: len(elites)] = 0.0  # each elite's continuation along the centre stays a candidate
            parent = np.concatenate([kept_parent, fresh])
            window = np.concatenate([kept_window, center[None, start:start + w] + draw[:, None]])
            offsets = np.zeros((end, c, nu), np.float32)
            offsets[:start] = elites[parent].transpose(1, 0, 2)
            offsets[start:start + w] = window.transpose(1, 0, 2)
            offsets[start + w:] = center[start + w:end, None]  # the lookahead follows the centre
            if cfg.noise > 0:
                ex.perturb_actions(cfg.noise, seed=cfg.seed)
            err = _roll(ex, name, np.repeat(offsets, k, axis=1), start).reshape(end - start, c, k, -1)
            cost = frame_cost(err, cfg).mean(axis=-1)  # (steps, c): over each candidate's replicates
            kept = elite_cost[parent] + cost[:w].sum(axis=0)
            ranked = np.argsort(kept + cost[w:].sum(axis=0), kind="stable")[: cfg.elites]
            kept_parent, kept_window = parent[ranked], window[ranked]
            failed = float(failing(err[:w, ranked[0]]).sum(axis=0).mean())
            if failed == 0:
                break
        elites = offsets[: start + w, ranked].transpose(1, 0, 2).copy()
        elite_cost = kept[ranked]
        history.append({"pass": pass_no, "start": start, "best_cost": float(elite_cost[0]),
                        "failed_in_window": failed, "draws": attempt + 1})
        if progress is not None:
            progress(pass_no, start + w, total, history[-1])
    return elites[0], float(elite_cost[0])


def replay(ex: MHCExecutor, name: str, offsets: np.ndarray) -> np.ndarray:
    """(T, n, 17) body errors of every humanoid under `offsets` (T, actions) from the clip's first
    pose (they differ only where ex.perturb_actions adds noise)."""
    full = np.repeat(np.asarray(offsets, np.float32)[:, None], ex.n, axis=1)
    return _roll(ex, name, full, 0)


def failed_counts(err: np.ndarray) -> np.ndarray:
    """(T, n, 17) body errors -> (n,) frames failed by the paper's rule."""
    return failing(err).sum(axis=0)


