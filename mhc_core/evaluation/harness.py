"""Running a suite: batched deterministic rollouts, per-case metrics, the JSON file.

One MHCEnv with n_envs = batch (no auto-reset, no fall termination, no fallen starts, a one-entry
directive bank); cases are sorted by length and run `batch` at a time (the last batch padded with
repeats that are not scored), each humanoid following its own directive with the policy's mean
action (`rollout.run_directives`). Physics runs on the env's rollout threads (both cores).
Metrics count frames 1..L-1: the frames the controller produced (frame 0 is the start state).
Same controller, suite, episodes, seed and batch -> the same numbers.
"""
from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from mhc_core import paths
from mhc_core.evaluation import suites as S
from mhc_core.evaluation.baselines import baseline
from mhc_core.evaluation.metrics import episode_metrics, jitter, summarize
from mhc_core.evaluation.rollout import run_directives
from mhc_core.machine import describe
from mhc_core.motion.library import MotionLibrary, load_library
from mhc_core.sim.env import EnvConfig, MHCEnv

RESULTS_FORMAT = 1
DEFAULT_DIR = paths.REPO_ROOT / "results" / "eval"
DT = 1.0 / 30.0


@dataclass
class Controller:
    model: object  # anything with act_mean(torch obs) -> torch actions
    env_cfg: EnvConfig
    kind: str  # "policy" or "baseline"
    name: str  # checkpoint path or baseline name
    meta: dict

    @property
    def tag(self) -> str:
        """File-name suffix: '' for our policy, '-pd' for the PD baseline."""
        return "" if self.kind == "policy" else f"-{self.name}"

    def describe(self) -> dict:
        d = {"kind": self.kind, "name": self.name}
        d.update({k: self.meta[k] for k in ("samples", "iteration", "wall_s") if k in self.meta})
        if self.kind == "policy":
            d["action_mode"] = self.env_cfg.actions.mode
        return d


def load_controller(checkpoint: str | Path | None = None, baseline_name: str | None = None) -> Controller:
    """Our policy from a checkpoint, or a baseline (which takes the checkpoint's env config if given)."""
    from mhc_core.training.checkpoint import load_policy

    if baseline_name:
        env_cfg = load_policy(checkpoint)[1] if checkpoint else None
        model, env_cfg = baseline(baseline_name, env_cfg)
        return Controller(model, env_cfg, "baseline", baseline_name, {})
    if checkpoint is None:
        raise ValueError("a checkpoint is needed unless a baseline is named")
    model, env_cfg, meta = load_policy(checkpoint)
    return Controller(model, env_cfg, "policy", str(checkpoint), dict(meta))


def eval_env_config(cfg: EnvConfig, batch: int, max_len: int, seed: int, threads: int) -> EnvConfig:
    """The controller's own physics, actions and window; evaluation's episode handling."""
    return cfg.driven(n_envs=batch, compute_rewards=False, clips=None, nthread=threads, seed=seed,
                      episode=dataclasses.replace(cfg.episode, length=max(max_len, 2)))


def _case_row(case: S.Case, m, fallen: float) -> dict:
    row = {"case": case.name, "label": case.directive.label, "group": case.group, "frames": case.length - 1,
           "joints": len(case.joints), "fail_threshold": case.fail_threshold}
    row.update({k: (round(v, 4) if isinstance(v, float) else v) for k, v in dataclasses.asdict(m).items()})
    row["fallen_fraction"] = round(fallen, 4)
    row["ref_jitter"] = round(jitter(case.ref_pos, DT), 4)
    row.update(case.info)
    return row


def run_cases(controller: Controller, cases: list[S.Case], batch: int = 64, seed: int = 0, threads: int = 2,
              progress: bool = True, desc: str = "eval", library: MotionLibrary | None = None):
    """Roll every case out; returns (rows, metrics, qpos): per case, in the given order."""
    lib = library or load_library()
    batch = max(1, min(batch, len(cases)))
    order = sorted(range(len(cases)), key=lambda i: (-cases[i].length, i))
    cfg = eval_env_config(controller.env_cfg, batch, max(c.length for c in cases), seed, threads)
    env = MHCEnv(cfg, library=lib)
    rows, metrics, qpos = [None] * len(cases), [None] * len(cases), [None] * len(cases)
    chunks = [order[k:k + batch] for k in range(0, len(order), batch)]
    total = sum(cases[c[0]].length - 1 for c in chunks)
    torch_threads = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        with tqdm(total=total, desc=desc, unit="step", disable=not progress, leave=False) as bar:
            for chunk in chunks:
                ids = chunk + [chunk[0]] * (batch - len(chunk))  # pad: repeats, not scored
                steps = max(cases[i].length for i in ids) - 1
                rec = run_directives(env, controller.model, [cases[i].directive for i in ids], steps,
                                     [cases[i].init if cases[i].init is not None else
                                      (cases[i].directive.qpos[0], cases[i].directive.qvel[0]) for i in ids],
                                     on_step=lambda k: bar.update(1))
                for j, i in enumerate(chunk):
                    c = cases[i]
                    fr = slice(1, c.length)
                    m = episode_metrics(rec.body_pos[fr, j], c.ref_pos[fr], DT, joints=c.joints,
                                        fail_threshold=c.fail_threshold, sim_root_vel=rec.root_vel[fr, j],
                                        ref_root_vel=c.ref_root_vel[fr])
                    metrics[i] = m
                    rows[i] = _case_row(c, m, float(rec.fallen[fr, j].mean()))
                    qpos[i] = rec.qpos[: c.length, j].astype(np.float32)
    finally:
        torch.set_num_threads(torch_threads)
        env.close()
    return rows, metrics, qpos


def best_and_worst(metrics) -> tuple[int, int]:
    """Best: a success with the lowest MPJPE (else the lowest); worst: a failure with the highest."""
    key = [(not m.success, m.mpjpe_mm) for m in metrics]
    return int(min(range(len(key)), key=key.__getitem__)), int(max(range(len(key)), key=key.__getitem__))


def run_suite(suite: str, controller: Controller, episodes: int | None = None, seed: int = 0, batch: int = 64,
              threads: int = 2, progress: bool = True, out_dir: str | Path | None = DEFAULT_DIR) -> dict:
    """Build, run and score one suite; write <out_dir>/<suite><tag>.json (and .episodes.npz with the
    best and worst episodes, for the report's videos) unless out_dir is None."""
    lib = load_library()
    t0 = time.time()
    cases = S.build(suite, lib, episodes, seed, physics=controller.env_cfg.physics)
    rows, metrics, qpos = run_cases(controller, cases, batch, seed, threads, progress, desc=suite, library=lib)
    wall = time.time() - t0
    groups = {}
    for g in dict.fromkeys(c.group for c in cases):
        groups[g] = summarize([m for c, m in zip(cases, metrics) if c.group == g])
    best, worst = best_and_worst(metrics)
    result = {
        "format": RESULTS_FORMAT,
        "suite": suite,
        "controller": controller.describe(),
        "seed": seed,
        "batch": batch,
        "episodes_arg": episodes,
        **summarize(metrics),
        "fallen_fraction": float(np.mean([r["fallen_fraction"] for r in rows])),
        "ref_jitter": float(np.mean([r["ref_jitter"] for r in rows])),
        "groups": groups,
        "best": rows[best]["case"],
        "worst": rows[worst]["case"],
        "wall_s": round(wall, 2),
        "machine": describe(),
        "cases": rows,
    }
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        stem = f"{suite}{controller.tag}"
        (out / f"{stem}.json").write_text(json.dumps(result, indent=1))
        np.savez_compressed(out / f"{stem}.episodes.npz", **_episode_arrays(cases, rows, qpos, best, worst))
    return result


def _episode_arrays(cases, rows, qpos, best, worst) -> dict:
    out = {}
    for tag, i in (("best", best), ("worst", worst)):
        c = cases[i]
        out.update({f"{tag}_qpos": qpos[i], f"{tag}_ref_qpos": c.ref_qpos.astype(np.float32),
                    f"{tag}_ref_pos": c.ref_pos.astype(np.float32), f"{tag}_joints": c.joints,
                    f"{tag}_row": np.array(json.dumps(rows[i]))})
    return out
