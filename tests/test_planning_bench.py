"""`mhc bench solver` (planning/bench_solver.py): its rows, their errors, the CLI. No timings."""
import json

import pytest
from click.testing import CliRunner

from planning.bench_solver import BenchConfig, run_bench

KEYS = {"world", "n_states", "n_actions", "k", "gamma", "method", "seconds", "cpu_seconds",
        "build_seconds", "build_cpu_seconds", "sweeps", "max_value_error", "residual",
        "toolbox_error", "capped", "converged"}


def test_rows_cover_every_size_gamma_and_method():
    config = BenchConfig(sizes=(150, 400), n_actions=3, wide_actions=5, dim=2,
                         gammas=(0.9, 0.99), eps=1e-4)
    rows = list(run_bench(config))
    plan = {(row["world"], row["n_actions"], row["gamma"], row["method"]) for row in rows}
    assert len(rows) == 2 * 3 * 2 * 2  # worlds x (two sizes + the wide MDP) x gammas x methods
    assert plan == {(w, a, g, m) for w in ("goal", "stay") for a in (3, 5) for g in (0.9, 0.99)
                    for m in ("policy_iteration", "value_iteration")}
    for row in rows:
        assert KEYS <= set(row)
        assert row["converged"] and not row["capped"]
        # both are eps-accurate against the exact reference and the independent toolbox
        assert row["max_value_error"] <= 1e-4 and row["toolbox_error"] <= 1e-4
        assert row["residual"] <= 1e-4 * (1 - row["gamma"]) or row["method"] != "policy_iteration"
    assert {row["n_states"] for row in rows if row["n_actions"] == 5} == {
        row["n_states"] for row in rows if row["n_actions"] == 3 and row["n_states"] > 300}


def test_value_iteration_over_its_cap_is_reported_as_capped():
    config = BenchConfig(sizes=(300,), worlds=("stay",), n_actions=2, wide_actions=0, dim=2,
                         gammas=(0.999,), eps=1e-9, vi_max_seconds=1e-6)
    pi, vi = run_bench(config)
    assert vi["method"] == "value_iteration" and vi["capped"] and not vi["converged"]
    assert vi["max_value_error"] > 1e-3  # a capped run is far from V*, and says so
    assert pi["method"] == "policy_iteration" and not pi["capped"] and pi["converged"]


def test_bad_configurations_are_refused():
    for bad in ({"sizes": ()}, {"sizes": (5,)}, {"gammas": (1.0,)}, {"eps": 0.0},
                {"worlds": ()}, {"worlds": ("maze",)},
                {"k": 0}, {"vi_max_seconds": -1.0}):
        with pytest.raises(ValueError):
            BenchConfig(**bad)


def test_cli_prints_one_json_row_per_measurement():
    from mhc_core.cli import main

    result = CliRunner().invoke(main, ["bench", "solver", "--sizes", "200", "--dim", "2",
                                       "--json"])
    assert result.exit_code == 0, result.output
    rows = [json.loads(line) for line in result.output.splitlines()]
    assert len(rows) == 2 * 2 * 2 * 2  # worlds x (size + wide MDP) x two gammas x two methods
    assert {row["n_actions"] for row in rows} == {8, 16} and all(KEYS <= set(r) for r in rows)
    text = CliRunner().invoke(main, ["bench", "solver", "--sizes", "200", "--dim", "2",
                                     "--worlds", "stay"])
    assert text.exit_code == 0 and "policy_iteration" in text.output
    assert "goal" not in text.output and text.output.count("stay") == 8
    for option, value, message in (("--sizes", "10,x", "comma-separated numbers"),
                                   ("--sizes", "5", "in [10, inf)"),
                                   ("--gammas", "0.9,1", "in [1e-09, 1.0)"),
                                   ("--worlds", "maze", "worlds must be some of")):
        bad = CliRunner().invoke(main, ["bench", "solver", option, value])
        assert bad.exit_code == 2 and message in bad.output, (option, value, bad.output)
    one = CliRunner().invoke(main, ["bench", "solver", "--sizes", "200", "--dim", "2", "--json",
                                    "--gammas", "0.95", "--wide-actions", "0", "--worlds", "goal"])
    assert one.exit_code == 0, one.output
    assert [json.loads(line)["gamma"] for line in one.output.splitlines()] == [0.95, 0.95]
