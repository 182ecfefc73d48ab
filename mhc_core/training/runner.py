"""The training loop, top to bottom: collect -> GAE -> PPO update -> log -> evaluate -> save (or,
distilling from teachers, collect labels -> regress on them: DistillTrainer).

Resumable bit-for-bit: `resume.pt` holds the model, optimiser, environment state (physics,
directives, the directive bank as seeds), and every RNG; it is written at iteration boundaries.
"""
from __future__ import annotations

import csv
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from mhc_core.evaluation.quick import QuickEval
from mhc_core.directives.episodes import scaled_weights
from mhc_core.motion.library import load_library
from mhc_core.sim.env import MHCEnv
from mhc_core.training.checkpoint import CheckpointError, atomic_save, load_policy, save_policy
from mhc_core.training.config import TrainConfig
from mhc_core.training.distill import LabelBuffer, Teachers, distill_update, full_teacher_view, teacher_view
from mhc_core.training.networks import ActorCritic
from mhc_core.training.ppo import ppo_update
from mhc_core.training.storage import RolloutStorage
from mhc_core.training.style import StyleReward

CSV_FIELDS = ("iteration", "samples", "wall_s", "samples_per_s", "reward", "track", "style", "episode_length",
              "fall_rate", "drift_rate", "getup_rate", "approx_kl", "clip_frac", "lr", "value_loss", "eval_success", "eval_mpjpe_mm",
              "blowups", "distill_loss", "distill_loss_down", "down_frac", "own_teacher_frac", "raised_frac",
              "distill_loss_raised", "distill_loss_weighted", "full_view_frac")


class EpisodeTally:
    """The episodes that ended during a rollout: lengths, terminations (`fall_rate`: by the fall
    rule, the drift rule or a blow-up; `drift_rate`: by the drift rule), fallen starts up again."""

    def __init__(self):
        self.lengths, self.falls, self.drifts, self.fallen_starts, self.got_up = [], 0, 0, 0, 0

    def add(self, info: dict) -> None:
        if "episode_length" in info:
            self.lengths += list(info["episode_length"])
            self.falls += int(info["episode_terminated"].sum())
            self.drifts += int(info["episode_drifted"].sum())
            self.fallen_starts += int(info["episode_fallen_start"].sum())
            self.got_up += int(info["episode_got_up"].sum())

    def row(self) -> dict:
        return {"episode_length": float(np.mean(self.lengths)) if self.lengths else "",
                "fall_rate": self.falls / max(len(self.lengths), 1),
                "drift_rate": self.drifts / max(len(self.lengths), 1),
                "getup_rate": self.got_up / self.fallen_starts if self.fallen_starts else ""}


class Trainer:
    def __init__(self, cfg: TrainConfig, run_dir: str | Path, resume: bool = False):
        self.cfg, self.run_dir = cfg, Path(run_dir)
        self.run_dir.mkdir(parents=True, exist_ok=True)
        torch.set_num_threads(cfg.run.torch_threads)
        torch.manual_seed(cfg.run.seed)
        self.env = MHCEnv(dataclasses.replace(cfg.env, seed=cfg.run.seed), full_view=cfg.distill.full_view)
        self.model = ActorCritic(cfg.env.obs_size, self.env.model.nu, cfg.network)
        self.opt = self._optimizer()
        self.generator = torch.Generator().manual_seed(cfg.run.seed)
        self.obs = self.env.reset()
        self._setup_learning()
        self.quick_eval = QuickEval(cfg.env, cfg.run.eval_clips, cfg.run.eval_steps)
        self.iteration, self.samples, self.wall = 0, 0, 0.0
        self.best_success = -1.0
        self._tb = None
        if resume and (self.run_dir / "resume.pt").is_file():
            self._load_resume()
        elif cfg.run.init_from:
            self._init_from(cfg.run.init_from)
        # The exploration noise is configuration: a warm start or a resumed run with a changed
        # network.log_std explores with the new value (a no-op when it is unchanged).
        self.model.log_std.fill_(cfg.network.log_std)
        (self.run_dir / "config.json").write_text(json.dumps(dataclasses.asdict(cfg), indent=2))

    def _optimizer(self) -> torch.optim.Optimizer:
        return torch.optim.Adam(self.model.parameters(), lr=self.cfg.ppo.lr)

    def _setup_learning(self) -> None:
        """What the algorithm keeps besides the model (PPO: the rollout storage and the style
        reward's discriminators), after the env's first reset."""
        cfg = self.cfg
        self.style = StyleReward(cfg.style, self.env.lib, self.env.n, seed=cfg.run.seed)
        self.storage = RolloutStorage(cfg.ppo.steps_per_env, self.env.n, cfg.env.obs_size, self.env.model.nu)
        self.style.reset(self.env.state)

    # -- persistence -----------------------------------------------------------------------
    def _save_resume(self) -> None:
        atomic_save({"model": self.model.state_dict(), "opt": self.opt.state_dict(), "env": self.env.get_state(),
                     "torch_rng": torch.get_rng_state(), "generator": self.generator.get_state(),
                     "iteration": self.iteration, "samples": self.samples, "wall": self.wall,
                     "best_success": self.best_success, **self._learning_state()},
                    self.run_dir / "resume.pt")

    def _learning_state(self) -> dict:
        return {"style": self.style.state_dict()}

    def _load_learning_state(self, ck: dict) -> None:
        if "style" in ck:
            self.style.load_state_dict(ck["style"])

    def _load_resume(self) -> None:
        ck = torch.load(self.run_dir / "resume.pt", map_location="cpu", weights_only=False)
        self.model.load_state_dict(ck["model"])
        self.opt.load_state_dict(ck["opt"])
        self.env.set_state(ck["env"])
        torch.set_rng_state(ck["torch_rng"])
        self.generator.set_state(ck["generator"])
        self.iteration, self.samples, self.wall = ck["iteration"], ck["samples"], ck["wall"]
        self.best_success = ck["best_success"]
        self._load_learning_state(ck)
        self.obs = self.env.observe()
        self._truncate_log()

    def _truncate_log(self) -> None:
        """Drop learning-curve rows logged after the resume point (an interrupted run's last
        iterations are redone), so the CSV has each iteration once."""
        path = self.run_dir / "progress.csv"
        if not path.is_file():
            return
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, CSV_FIELDS, extrasaction="ignore")
            w.writeheader()
            w.writerows(r for r in rows if int(r["iteration"]) <= self.iteration)

    def _init_from(self, path: str) -> None:
        src, _, _ = load_policy(path)
        if (src.obs_size, src.n_actions) != (self.model.obs_size, self.model.n_actions):
            raise CheckpointError(f"{path}: run.init_from has obs/action sizes {src.obs_size}/{src.n_actions}, "
                                  f"this run needs {self.model.obs_size}/{self.model.n_actions}")
        try:
            self.model.load_state_dict(src.state_dict())
        except RuntimeError as exc:
            raise CheckpointError(f"{path}: run.init_from weights do not fit this run's network: {exc}") from None

    def _log(self, row: dict) -> None:
        if self.cfg.run.tensorboard:
            if self._tb is None:
                from torch.utils.tensorboard import SummaryWriter

                self._tb = SummaryWriter(str(self.run_dir / "tb"))
            for k, v in row.items():
                if isinstance(v, (int, float)) and k not in ("iteration", "samples"):
                    self._tb.add_scalar(k, v, self.samples)
        path = self.run_dir / "progress.csv"
        new = not path.is_file()
        # a run resumed from before a column was added keeps its file's columns
        if new:
            fields = CSV_FIELDS
        else:
            with open(path) as f:
                fields = f.readline().strip().split(",")
        with open(path, "a", newline="") as f:
            w = csv.DictWriter(f, fields)
            if new:
                w.writeheader()
            w.writerow({k: row.get(k, "") for k in fields})

    # -- one iteration ---------------------------------------------------------------------
    def collect(self) -> dict:
        cfg, env, model = self.cfg, self.env, self.model
        tally, track, style = EpisodeTally(), [], []
        obs = torch.from_numpy(self.obs)
        bootstrap = []  # (step, humanoids, final observations) of directives that ended
        for t in range(cfg.ppo.steps_per_env):
            action, logp = model.act(obs)
            out = env.step(action.numpy())
            reward = torch.from_numpy(out.reward)
            if self.style.enabled:  # r = w_track r_track - energy (the env's) + w_style r_style
                r_style = self.style.step(env.state, out.done, out.info.get("pre_reset_state"))
                reward = reward + env.cfg.rewards.w_style * torch.from_numpy(r_style)
                style.append(r_style.mean())
            if out.truncated.any():  # the directive ended, not the task: bootstrap its value (below)
                ids = torch.from_numpy(np.flatnonzero(out.truncated))
                bootstrap.append((t, ids, torch.from_numpy(out.final_obs[out.truncated[out.done]])))
            done = torch.from_numpy(out.done).float()
            self.storage.add(obs, action, logp, reward, done)
            obs = torch.from_numpy(out.obs)
            track.append(out.info["track"].mean())
            tally.add(out.info)
        self.obs = obs.numpy()
        with torch.no_grad():
            self.storage.set_values(model.value)
            if bootstrap:
                final_v = model.value(torch.cat([f for _, _, f in bootstrap]))
                k = 0
                for t, ids, f in bootstrap:
                    self.storage.rewards[t, ids] += cfg.ppo.gamma * final_v[k:k + len(ids)]
                    k += len(ids)
            last_v = model.value(obs)
        model.norm.update(self.storage.obs.reshape(-1, self.storage.obs.shape[-1]))
        self.storage.compute_gae(last_v, cfg.ppo.gamma, cfg.ppo.lam)
        return {"reward": float(self.storage.rewards.mean()), "track": float(np.mean(track)),
                "style": float(np.mean(style)) if style else "", **tally.row()}

    def update(self) -> dict:
        row = ppo_update(self.model, self.opt, self.storage, self.cfg.ppo, self.generator)
        row.update(self.style.update())
        return row

    def train(self, progress: bool = True) -> Path:
        cfg = self.cfg
        per_iter = cfg.ppo.steps_per_env * self.env.n
        bar = tqdm(total=cfg.run.max_samples, initial=self.samples, unit="samples", disable=not progress,
                   dynamic_ncols=True)
        while self.samples < cfg.run.max_samples and self.wall < cfg.run.max_wall_s:
            t0 = time.time()
            torch.set_num_threads(cfg.run.rollout_torch_threads)
            row = self.collect()
            torch.set_num_threads(cfg.run.torch_threads)
            row.update(self.update())
            self.iteration += 1
            self.samples += per_iter
            self.wall += time.time() - t0
            row.update(iteration=self.iteration, samples=self.samples, wall_s=round(self.wall, 1),
                       samples_per_s=round(per_iter / (time.time() - t0)), blowups=self.env.blowups)
            if self.iteration % cfg.run.eval_every == 0:
                ev = self.quick_eval(self.model)
                row.update(eval_success=ev["success"], eval_mpjpe_mm=round(ev["mpjpe_mm"], 1))
                save_policy(self.model, cfg.env, self.run_dir / "policy.pt", {"iteration": self.iteration,
                            "samples": self.samples, "wall_s": self.wall, **ev})
                if ev["success"] > self.best_success:
                    self.best_success = ev["success"]
                    save_policy(self.model, cfg.env, self.run_dir / "best.pt", {"iteration": self.iteration,
                                "samples": self.samples, "wall_s": self.wall, **ev})
            if cfg.run.snapshot_every and self.iteration % cfg.run.snapshot_every == 0:
                save_policy(self.model, cfg.env, self.run_dir / "snapshots" / f"policy_{self.iteration:06d}.pt",
                            {"iteration": self.iteration, "samples": self.samples, "wall_s": self.wall})
            self._log(row)
            bar.update(per_iter)
            bar.set_postfix(sps=row["samples_per_s"], rew=f"{row['reward']:.3f}", track=f"{row['track']:.3f}",
                            ev=row.get("eval_success", "-"))
            if self.iteration % cfg.run.save_every == 0:
                self._save_resume()
        self._save_resume()
        save_policy(self.model, cfg.env, self.run_dir / "policy.pt", {"iteration": self.iteration, "samples": self.samples})
        bar.close()
        return self.run_dir


class DistillTrainer(Trainer):
    """The same loop with DAgger in place of PPO (training/distill.py): the student's rollout states,
    labelled by its teachers, train its actor; the critic and the normaliser stay as initialised."""

    def __init__(self, cfg: TrainConfig, run_dir: str | Path, resume: bool = False):
        if not cfg.distill.enabled:
            raise ValueError("DistillTrainer needs distill.walk_teacher")
        self.teachers = Teachers(cfg.distill, cfg.env)
        lib = load_library(cfg.env.clips)  # the env's library (cached), checked before the env is built
        self.teachers.check_clips(lib, scaled_weights(lib, cfg.env.clip_weight_scale))
        super().__init__(cfg, run_dir, resume)

    def _setup_learning(self) -> None:
        """The teachers' labels of the student's states (no rollout storage, no style reward)."""
        self.buffer = LabelBuffer(self.cfg.distill.buffer, self.cfg.env.obs_size, self.teachers.walk.n_actions)

    def _optimizer(self) -> torch.optim.Optimizer:
        return torch.optim.Adam(self.model.actor.parameters(), lr=self.cfg.distill.lr)

    def _learning_state(self) -> dict:
        return {"labels": self.buffer.state_dict()}

    def _load_learning_state(self, ck: dict) -> None:
        self.buffer.load_state_dict(ck["labels"])

    def collect(self) -> dict:
        env, tally, track, reward, down_steps, own_steps, raised, full_steps = self.env, EpisodeTally(), [], [], 0, 0, 0, 0
        obs = torch.from_numpy(self.obs)
        for _ in range(self.cfg.ppo.steps_per_env):
            down = env.down  # on the ground, or a fallen start not up yet: the get-up teacher's
            clips = env.clip_segments(np.arange(env.n))[0] if self.teachers.needs_clips else None
            frames = env.clip_frames(np.arange(env.n)) if self.teachers.needs_frames else None
            viewable = env.has_full if self.cfg.distill.full_view else None
            route = self.teachers.route(down, env.labels, clips, frames, env.fallen_start & ~env.got_up, viewable)
            down_steps += int(down.sum())
            own_steps += int((route >= 2).sum())
            seen, rows, masks = teacher_view(obs, route, env, self.cfg.distill.rise_height, self.cfg.distill.down_view)
            whole = None
            if self.cfg.distill.full_view:
                seen, masks, whole = full_teacher_view(seen, masks, route, self.teachers, env)
                full_steps += int(whole.sum())
            raised += int(rows.sum())
            weight = self.teachers.weights(route, clips)
            self.buffer.add(obs, self.teachers.label(seen, route, env, masks, frames, whole), torch.from_numpy(down),
                            torch.from_numpy(rows), None if weight is None else torch.from_numpy(weight))
            action, _ = self.model.act(obs)
            out = env.step(action.numpy())
            obs = torch.from_numpy(out.obs)
            reward.append(out.reward.mean())
            track.append(out.info["track"].mean())
            tally.add(out.info)
        self.obs = obs.numpy()
        return {"reward": float(np.mean(reward)), "track": float(np.mean(track)), "style": "",
                "down_frac": down_steps / (self.cfg.ppo.steps_per_env * env.n),
                # labelled by a label or clip teacher (an episode's own), not the walking or get-up one
                "own_teacher_frac": own_steps / (self.cfg.ppo.steps_per_env * env.n),
                # labelled for a directive raised to distill.rise_height
                "raised_frac": raised / (self.cfg.ppo.steps_per_env * env.n),
                # labelled by a clip teacher that saw the row's directive through the env's full view
                "full_view_frac": full_steps / (self.cfg.ppo.steps_per_env * env.n), **tally.row()}

    def update(self) -> dict:
        return distill_update(self.model, self.opt, self.buffer, self.cfg.distill, self.generator)


def trainer_for(cfg: TrainConfig, run_dir: str | Path, resume: bool = False) -> Trainer:
    """The PPO trainer, or the distilling one where the config names a teacher."""
    return (DistillTrainer if cfg.distill.enabled else Trainer)(cfg, run_dir, resume)
