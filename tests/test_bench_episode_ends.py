"""bench/episode_ends.py: how a configuration's episodes end, per clip and cause."""
import dataclasses

from bench.episode_ends import collect_ends, summarise
from mhc_core.sim.env import EnvConfig, MHCEnv
from mhc_core.training.checkpoint import load_policy
from mhc_core.paths import REPO_ROOT


def _end(clip, length, since, terminated, drifted):
    return {"clip": clip, "length": length, "since_jump": since, "terminated": terminated, "drifted": drifted}


def test_summarise_counts_causes_and_terminations_at_a_jump():
    ends = [_end("a", 50, 2, True, True),    # drifted 2 steps after a jump
            _end("a", 2, 2, True, False),    # fell 2 steps in, no jump before: not at a jump
            _end("a", 120, 60, False, False),  # ran to its end
            _end("b", 30, 30, True, True)]
    s = summarise(ends, jump_steps=5)
    assert s["a"] == {"episodes": 3, "drift": 1, "fall": 1, "ran_to_end": 1, "median_length": 50.0,
                      "median_since_jump": 2.0, "terminated_at_jump": 1}
    assert (s["all"]["episodes"], s["all"]["drift"], s["b"]["terminated_at_jump"]) == (4, 2, 0)
    assert list(s)[0] == "all"


def test_collect_ends_reports_clips_of_the_library(lib):
    model, _, _ = load_policy(REPO_ROOT / "checkpoints" / "mhc_policy.pt")
    cfg = EnvConfig(n_envs=8, bank_size=8, nthread=1, fallen_init_prob=0.0,
                    clips=("Atk_SlashLeft", "Fall_Right"),
                    episode=dataclasses.replace(EnvConfig().episode, length=40, mask_presets=("full",), joint_mask_prob=0.0,
                                                mplus_prob=0.0))
    env = MHCEnv(cfg)
    ends = collect_ends(env, model, steps=45)
    env.close()
    assert len(ends) >= 8  # every episode is at most 40 steps
    assert {e["clip"] for e in ends} <= {"RL_Avatar_Atk_SlashLeft_Motion", "RL_Avatar_Fall_Right_Motion"}
    assert all(0 <= e["since_jump"] <= e["length"] <= 40 for e in ends)
    assert all(e["terminated"] or e["length"] == 40 for e in ends)


def test_mean_actions_do_not_depend_on_the_seed_and_sampled_ones_do(lib):
    """`sample=False` acts by act_mean (the checkpoint's mean, or the PD baseline's zeros)."""
    from mhc_core.evaluation.baselines import ZeroPolicy

    model, _, _ = load_policy(REPO_ROOT / "checkpoints" / "mhc_policy.pt")
    model.log_std.fill_(-1.0)
    cfg = EnvConfig(n_envs=4, bank_size=4, nthread=1, fallen_init_prob=0.0, clips=("Fall_Right",),
                    episode=dataclasses.replace(EnvConfig().episode, length=30, mask_presets=("full",),
                                                joint_mask_prob=0.0, mplus_prob=0.0))

    def ends(policy, seed, sample):
        env = MHCEnv(cfg)
        out = collect_ends(env, policy, steps=40, seed=seed, sample=sample)
        env.close()
        return out

    assert ends(model, 0, False) == ends(model, 1, False)
    assert ends(model, 0, True) != ends(model, 1, True)
    zero = ends(ZeroPolicy(), 0, False)
    assert zero and zero == ends(ZeroPolicy(), 1, False)


def test_reward_gates_count_a_term_only_where_the_cascade_reaches_it(lib):
    """bench/reward_gates.py: shares in [0, 1], never rising along the cascade under a full directive
    (every term is given, so each counts only where the one before does), and means where given."""
    from bench.reward_gates import TERMS, gate_rates

    model, _, _ = load_policy(REPO_ROOT / "checkpoints" / "mhc_policy.pt")
    cfg = EnvConfig(n_envs=4, bank_size=4, nthread=1, fallen_init_prob=0.0, clips=("Atk_SlashLeft",),
                    episode=dataclasses.replace(EnvConfig().episode, length=30, mask_presets=("full",),
                                                joint_mask_prob=0.0, mplus_prob=0.0))
    env = MHCEnv(cfg)
    rates = gate_rates(env, model, steps=20)
    env.close()
    counts = [rates[t]["counts"] for t in TERMS]
    assert list(rates) == list(TERMS) and all(0.0 <= c <= 1.0 for c in counts)
    assert all(a >= b for a, b in zip(counts, counts[1:])) and counts[0] > 0.0
    assert all(0.0 < rates[t]["mean"] <= 1.0 for t in TERMS)
