import json

import pytest
from click.testing import CliRunner

from mhc_core.cli import main
from mhc_core.evaluation.stage1 import CHECKS, TARGETS, stage1_checks


def test_only_runs_the_named_checks_and_their_targets():
    result = stage1_checks(only=("turn",))
    assert set(result) == {"joystick_height_m", "turn", "targets"}
    assert set(result["targets"]) == {"turn_within_2s"}
    assert result["targets"]["turn_within_2s"] == (result["turn"]["within_2s"] >= 0.95)


def test_every_target_reads_a_check():
    assert {check for check, _ in TARGETS.values()} <= set(CHECKS)


def test_unknown_check_is_refused_before_anything_runs():
    with pytest.raises(ValueError, match=r"unknown Stage-1 check\(s\) \['clip'\]; known: .*'clips'"):
        stage1_checks(only=("clip",))


def test_cli_only_writes_its_own_file_and_names_a_bad_check(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    bad = CliRunner().invoke(main, ["eval", "stage1", "--only", "clip"])
    assert bad.exit_code != 0 and "--only" in bad.output and "'clips'" in bad.output
    ok = CliRunner().invoke(main, ["eval", "stage1", "--only", "crouch_walk"])
    assert ok.exit_code == 0, ok.output
    assert not (tmp_path / "results/eval/stage1.json").exists()  # the full results file is left alone
    written = json.loads((tmp_path / "results/eval/stage1_crouch_walk.json").read_text())
    assert "crouch_walk" in written and "clips" not in written


def test_the_stay_up_check_names_each_fall_once_with_its_commands():
    from mhc_core.evaluation.stage1 import stay_up_check
    from mhc_core.executor import MHCExecutor

    # the shipped checkpoint, 20 episodes as `mhc eval stage1` runs them (3 of them fall, session 19)
    r = stay_up_check(MHCExecutor(n=20, seed=0), seed=0)
    assert len({f["episode"] for f in r["falls"]}) == len(r["falls"]) == round(20 * (1 - r["stay_up_rate"]))
    for f in r["falls"]:
        assert 0 <= f["command"] < 10 and 0 <= f["at"][0] <= 1.5
        assert (f["before"] is None) == (f["command"] == 0)
        assert f["before"] is None or abs(f["before"][1]) <= 3.15


def test_the_getup_check_times_each_trials_first_stand():
    from mhc_core.evaluation.stage1 import _getup
    from mhc_core.executor import MHCExecutor
    ex = MHCExecutor(n=4, seed=0)
    result = _getup(ex, seed=0, seconds=2.0)
    assert result["seconds"] == 2.0 and len(ex.trajectories[0].qpos) == 61  # 2 s at 30 Hz, and the start
    for case in result["cases"]:
        assert (case["first_up_s"] is None) == (not case["got_up"])
        if case["got_up"]:
            assert 0.0 < case["first_up_s"] <= 2.0  # every trial starts down
    assert result["got_up_rate"] == sum(c["got_up"] for c in result["cases"]) / 4


def test_the_getup_trials_can_ask_to_rise_to_another_directive():
    """bench/getup_trials.py --clip: the same trials under a clip's directive; the standing joystick
    by default."""
    from mhc_core.directives.builders import clip
    from mhc_core.evaluation.stage1 import _getup
    from mhc_core.executor import MHCExecutor
    ex = MHCExecutor(n=2, seed=0)
    _getup(ex, seed=0, seconds=0.5)
    assert ex.trajectories[0].labels[-1].startswith("joystick")
    result = _getup(ex, seed=0, seconds=0.5, directive=clip("Idle_Ready", mask="proprio"))
    assert "Idle_Ready" in ex.trajectories[0].labels[-1] and len(result["cases"]) == 2
    ex.close()
