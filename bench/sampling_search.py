"""Can the humanoid follow a fully specified clip by the paper's failed-frame rule at all? A
sampling search around a controller (mhc_core/training/sampling_search.py, SAMCON-style) for action
offsets that track the clip from its first pose. One JSON line per clip; with --out, a trajectory
teacher file per clip (distill.trajectory_teachers). Not a test.

    python bench/sampling_search.py Fall_Backward Fall_Left [--checkpoint CK] [--n 128] [--set sigma=0.6 ...] [--out DIR]
    python bench/sampling_search.py --evaluate checkpoints/trajectory_fall_backward.npz  # judge a file's offsets again

`failed_frames` is the search's own rollout (its batch of humanoids); `replay_failed_frames` the
same offsets replayed as the clip check runs (one humanoid: its fp32 actor takes another code path
than a batch's, and a fall amplifies the difference); `noisy_failed_frames` the batch's humanoids
replaying them with noise on the action means, seeded apart from the noise a robust search ranked
against (`--noise-seed`; session 29's first figures shared it and read 2-10 frames low). The check
passes a clip under 10% failed (`pass_limit` frames at most).
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import time

import numpy as np
from tqdm import tqdm

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

from mhc_core.executor import SHIPPED_CHECKPOINT, MHCExecutor  # noqa: E402
from mhc_core.training.sampling_search import SearchConfig, failed_counts, replay, search  # noqa: E402
from mhc_core.evaluation.suites import SUCCESS_THRESHOLD  # noqa: E402
from mhc_core.paths import repo_relative  # noqa: E402
from mhc_core.training.trajectory_teacher import TrajectoryTeacher, file_sha256  # noqa: E402


def parse_settings(pairs: list[str]) -> SearchConfig:
    """KEY=VALUE pairs over SearchConfig's fields (numbers), with an error naming the bad one."""
    fields = {f.name: f.type for f in dataclasses.fields(SearchConfig)}
    kw = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or key not in fields:
            raise SystemExit(f"--set {pair!r}: expected KEY=VALUE with KEY one of {sorted(fields)}")
        try:
            kw[key] = int(value) if fields[key] in (int, "int") else float(value)
        except ValueError:
            raise SystemExit(f"--set {pair!r}: {key} needs a number") from None
    try:
        return SearchConfig(**kw)
    except ValueError as exc:
        raise SystemExit(f"--set: {exc}") from None


def judge(ex: MHCExecutor, one: MHCExecutor, name: str, offsets: np.ndarray, noise: float, noise_seed: int) -> dict:
    """How the offsets do as the clip check runs them (one humanoid) and under noise on the action
    means (each of ex's humanoids its own draw, seeded apart from any search's)."""
    again = failed_counts(replay(one, name, offsets))[0]
    ex.perturb_actions(noise, seed=noise_seed)
    noisy = failed_counts(replay(ex, name, offsets))
    ex.perturb_actions(0.0)
    limit = int(np.ceil(SUCCESS_THRESHOLD * len(offsets))) - 1  # the most failed frames a pass allows
    return {"replay_failed_frames": int(again), "pass_limit": limit,
            "noisy_failed_frames": {"sigma": noise, "seed": noise_seed, "rollouts": len(noisy),
                                    "quartiles": [int(q) for q in np.percentile(noisy, [25, 50, 75])],
                                    "passing": int((noisy <= limit).sum())}}


def executors(checkpoint: str, n: int) -> tuple[MHCExecutor, MHCExecutor]:
    ex = MHCExecutor(checkpoint, n=n, seed=0, record=False)
    ex.model.actor.bf16 = False  # the clip check's one humanoid runs its actor in fp32
    return ex, MHCExecutor(checkpoint, n=1, seed=0, record=False)


def evaluate(paths: list[str], n: int, noise: float, noise_seed: int) -> None:
    """One line per trajectory teacher file: its offsets judged again around its own controller."""
    for path in paths:
        t = TrajectoryTeacher.load(path)
        t.check_controller(path)
        ex, one = executors(t.checkpoint, n)
        print(json.dumps({"file": path, "clip": t.clip, "checkpoint": t.checkpoint, "n": n,
                          **judge(ex, one, t.clip, t.offsets, noise, noise_seed)}), flush=True)
        ex.close()
        one.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("clips", nargs="+", help="clip names (with --evaluate: trajectory teacher files)")
    ap.add_argument("--checkpoint", default=None, help="the controller searched around (default: the shipped one)")
    ap.add_argument("--n", type=int, default=128, help="humanoids sampled per window, and noisy rollouts")
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE", help="SearchConfig fields")
    ap.add_argument("--out", default=None, help="a folder for the trajectory teacher files (CLIP.npz)")
    ap.add_argument("--noise", type=float, default=0.02,
                    help="std of the noise on the action means in the robustness rollouts (one per humanoid)")
    ap.add_argument("--noise-seed", type=int, default=1000,
                    help="their noise's seed: not the search's (`seed`), whose noise it ranked against")
    ap.add_argument("--evaluate", action="store_true", help="judge trajectory teacher files instead of searching")
    args = ap.parse_args()
    if args.evaluate:
        return evaluate(args.clips, args.n, args.noise, args.noise_seed)
    cfg = parse_settings(args.set)
    if cfg.noise > 0 and args.noise_seed == cfg.seed:
        raise SystemExit("--noise-seed must differ from the search's seed: its noise is what the search ranked against")
    checkpoint = args.checkpoint or str(SHIPPED_CHECKPOINT)
    ex, one = executors(checkpoint, args.n)
    for name in args.clips:
        t0 = time.perf_counter()
        bar = tqdm(desc=name, unit="step", leave=False)

        def progress(pass_no, done, total, row, bar=bar):
            bar.total = total * cfg.passes
            bar.n = pass_no * total + done
            bar.set_postfix(failed=row["failed_in_window"], cost=round(row["best_cost"], 1))
            bar.refresh()

        result = search(ex, name, cfg, progress)
        bar.close()
        row = {"clip": name, "checkpoint": checkpoint, "n": args.n, "search": dataclasses.asdict(cfg),
               "frames": len(result.body_error), "failed_frames": result.failed_frames,
               "failed_runs": result.failed_runs, **judge(ex, one, name, result.offsets, args.noise, args.noise_seed),
               "mean_body_error_mm": round(1000 * float(result.body_error.mean()), 1),
               "wall_s": round(time.perf_counter() - t0, 1)}
        if args.out:
            path = os.path.join(args.out, f"{name}.npz")
            TrajectoryTeacher(name, repo_relative(checkpoint) or os.path.abspath(checkpoint), result.offsets, row, file_sha256(checkpoint)).save(path)
            row["out"] = path
        print(json.dumps(row), flush=True)
    ex.close()
    one.close()


if __name__ == "__main__":
    main()
