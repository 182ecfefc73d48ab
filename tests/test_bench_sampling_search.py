"""bench/sampling_search.py's settings: KEY=VALUE over SearchConfig, and noisy rollouts seeded apart
from the noise a robust search ranked against."""
import sys

import pytest

from bench import sampling_search as bench


def test_settings_parse_into_the_search_config_and_name_a_bad_pair():
    cfg = bench.parse_settings(["sigma=0.6", "elites=8", "replicates=4", "noise=0.02"])
    assert (cfg.sigma, cfg.elites, cfg.replicates, cfg.noise) == (0.6, 8, 4, 0.02)
    for bad, says in ((["sigmas=1"], "KEY one of"), (["elites"], "KEY=VALUE"), (["elites=many"], "needs a number"),
                      (["elites=0"], "elites")):
        with pytest.raises(SystemExit, match=says):
            bench.parse_settings(bad)


def test_noisy_rollouts_refuse_the_search_seed(monkeypatch):
    monkeypatch.setattr(sys, "argv", ["sampling_search.py", "Fall_Backward", "--set", "noise=0.02", "seed=7",
                                      "--noise-seed", "7"])
    with pytest.raises(SystemExit, match="must differ from the search's seed"):
        bench.main()
