"""The runner on the point-mass stand-in: ticks, guards, actions, sub-machines, logs, batches."""
import json
import math
import textwrap

import numpy as np
import pytest
from click.testing import CliRunner

import fsm.cli
from fsm.compiler import Catalog
from fsm.diagnostics import FSMValidationError
from fsm.io import load
from fsm.plot import render_run
from fsm.runner import Runner, RunConfig, run_batch
from test_fsm_standins import CATALOG, REGISTRY, TEST_CLIPS, PointMassExecutor

GO_TO = """\
name: go_to
parameters:
  goal: [3.0, 4.0]
timeout: 20.0
initial: walk
states:
  walk:
    directive: {joystick: {velocity: 1.0, heading: "heading_to(goal)"}}
    transitions:
      - {to: arrived, guard: "distance_to(goal) < 0.45"}
  arrived: {final: true, success: true}
"""


def run(text, seed=0, executor=None, **overrides):
    executor = executor or PointMassExecutor()
    return Runner(load(text, catalog=CATALOG), executor, CATALOG).run_episode(seed, overrides)


def transitions(record):
    return [(round(t.time, 6), t.machine, t.source, t.target, t.guard) for t in record.transitions]


def test_walks_to_the_goal_and_succeeds():
    record = run(GO_TO)
    assert record.success and record.reason == "final" and record.final_state == "arrived"
    # 5 m at 1 m/s, stopping within 0.45 m, checked every 0.1 s
    assert record.end_time == pytest.approx(4.6, abs=1e-6)
    assert transitions(record) == [
        (0.0, "go_to", None, "walk", "initial"),
        (4.6, "go_to", "walk", "arrived", "distance_to(goal) < 0.45")]
    end = np.array(record.trajectory.position[-1][:2])
    assert np.linalg.norm(end - [3, 4]) == pytest.approx(0.4)


def test_timeout_is_a_failure():
    record = run(GO_TO.replace("timeout: 20.0", "timeout: 2.0"))
    assert not record.success and record.reason == "timeout" and record.final_state is None
    assert record.end_time == pytest.approx(2.0)


def test_parameter_overrides_and_their_checks():
    record = run(GO_TO, goal=[-2.0, 0.0])
    assert record.success and record.end_time == pytest.approx(1.6)
    assert record.parameters == {"goal": [-2.0, 0.0]}
    with pytest.raises(ValueError, match="unknown parameter 'gaol'"):
        run(GO_TO, gaol=[1.0, 1.0])
    with pytest.raises(ValueError, match="'goal' is a vec2, got 3.0"):
        run(GO_TO, goal=3.0)


def test_first_listed_transition_wins():
    text = GO_TO.replace(
        '      - {to: arrived, guard: "distance_to(goal) < 0.45"}',
        '      - {to: second, guard: "time_in_state >= 0.3"}\n'
        '      - {to: arrived, guard: "time_in_state >= 0.3"}')
    text += "  second: {final: true}\n"
    record = run(text)
    assert record.final_state == "second" and not record.success


def test_time_in_state_counts_simulation_seconds_at_the_machine_tick():
    text = textwrap.dedent("""\
    tick: 0.2
    initial: a
    states:
      a:
        directive: idle
        transitions: [{to: b, guard: "time_in_state >= 1.0"}]
      b:
        directive: idle
        transitions: [{to: c, guard: "time_in_state >= 0.6 and time >= 1.6"}]
      c: {final: true, success: true}
    """)
    executor = PointMassExecutor()
    record = run(text, executor=executor)
    assert [t[0] for t in transitions(record)] == [0.0, 1.0, 1.6]
    assert len(executor.directives) == 8  # 1.6 s in ticks of 0.2 s
    assert record.trajectory.time == pytest.approx([0.2 * i for i in range(9)])


def test_a_tick_must_be_whole_control_steps():
    with pytest.raises(ValueError, match="not a multiple of the executor's control_dt"):
        Runner(load(GO_TO.replace("timeout: 20.0", "tick: 0.05"), catalog=CATALOG),
               PointMassExecutor(), CATALOG)


def test_step_events_are_visible_in_the_same_tick():
    text = """\
initial: slash
states:
  slash:
    directive: {clip: {name: Atk_SlashRight}}
    transitions: [{to: fall, guard: clip_finished}]
  fall:
    directive: {clip: {name: Fall_Backward}}
    transitions: [{to: down, guard: fallen}]
  down:
    directive: idle
    transitions: [{to: up, guard: got_up}]
  up: {final: true, success: true}
"""
    record = run(text, executor=PointMassExecutor(clip_seconds=1.0, recover_seconds=0.5))
    # slash ends at 1.0; the fall clip puts it down half-way (1.5, seen at the 1.5 tick);
    # it gets up 0.5 s later
    assert [(t[0], t[3]) for t in transitions(record)] == [
        (0.0, "slash"), (1.0, "fall"), (1.5, "down"), (2.0, "up")]


def test_clip_names_reach_the_builder_in_full():
    executor = PointMassExecutor()
    run("initial: s\nstates:\n  s:\n    directive: {clip: {name: Atk_SlashRight}}\n"
        "    transitions: [{to: e, guard: clip_finished}]\n  e: {final: true}\n",
        executor=executor)
    assert executor.directives[0].args["name"] == "RL_Avatar_Atk_SlashRight_Motion"


def test_directive_arguments_are_evaluated_every_tick():
    text = GO_TO.replace('"heading_to(goal)"', '"heading_to(vec2(3, 4 - time))"')
    executor = PointMassExecutor()
    run(text, executor=executor)
    headings = [d.args["heading"] for d in executor.directives[:10]]
    assert len(set(headings)) == 10
    assert headings[0] == pytest.approx(math.atan2(4, 3))


def test_directive_objects_are_reused_while_arguments_hold():
    text = """\
initial: swing
variables: {swings: 0}
states:
  swing:
    directive:
      combine:
        upper: {clip: {name: Atk_SlashRight}}
        lower: {joystick: {velocity: 1.0, heading: "0.1 * time"}}
    on_entry: [{set: {swings: "swings + 1"}}]
    transitions:
      - {to: done, guard: "swings >= 2 and clip_finished"}
      - {to: swing, guard: clip_finished}
  done: {final: true, success: true}
"""
    executor = PointMassExecutor(clip_seconds=0.5)
    record = run(text, executor=executor)
    assert record.success and record.end_time == pytest.approx(1.0)
    first, second = executor.directives[:5], executor.directives[5:]
    assert len({id(d) for d in executor.directives}) == 10  # the lower body changes each tick
    assert len({id(d.args["upper"]) for d in first}) == 1  # ... the clip object does not
    assert len({id(d.args["upper"]) for d in second}) == 1
    assert first[0].args["upper"] is not second[0].args["upper"]  # re-entry restarts it


def test_entry_and_exit_actions():
    text = """\
variables: {count: 0, where: [0.0, 0.0]}
initial: a
states:
  a:
    directive: idle
    on_entry:
      - set: {count: "count + 1"}
      - log: "entered a, count {count}"
    on_exit:
      - set: {where: "vec2(x, y) + vec2(1, 0)", count: "count * 10"}
      - log: "left a at {where}, count {count}"
    transitions:
      - {to: b, guard: "time_in_state >= 0.3"}
  b:
    directive: idle
    transitions: [{to: end, guard: "count == 10 and where[0] == 1"}]
  end: {final: true, success: true}
"""
    record = run(text)
    assert record.success
    assert [(round(m["time"], 6), m["state"], m["message"]) for m in record.messages] == [
        (0.0, "a", "entered a, count 1"), (0.3, "a", "left a at (1, 0), count 10")]


SUB = """\
name: outer
parameters: {far: [4.0, 0.0]}
timeout: 30.0
initial: leg
states:
  leg:
    machine:
      name: inner
      parameters: {goal: [1.0, 0.0]}
      timeout: LEG_TIMEOUT
      initial: walk
      states:
        walk:
          directive: {joystick: {velocity: 1.0, heading: "heading_to(goal)"}}
          on_exit: [{log: "inner walk exits"}]
          transitions: [{to: there, guard: "distance_to(goal) < 0.2"}]
        there: {final: true, success: true}
    with: {goal: far}
    transitions:
      - {to: abandon, guard: "time_in_state >= ABANDON"}
      - {to: done, guard: "sub_done and sub_success"}
      - {to: failed, guard: "sub_done and not sub_success"}
  abandon: {final: true}
  done: {final: true, success: true}
  failed: {final: true}
"""


def sub_machine(leg_timeout=20.0, abandon=25.0):
    return SUB.replace("LEG_TIMEOUT", str(leg_timeout)).replace("ABANDON", str(abandon))


def test_a_sub_machine_runs_with_its_arguments_and_reports_success():
    record = run(sub_machine())
    assert record.success and record.final_state == "done"
    assert transitions(record) == [
        (0.0, "outer", None, "leg", "initial"),
        (0.0, "outer/leg", None, "walk", "initial"),
        (3.9, "outer/leg", "walk", "there", "distance_to(goal) < 0.2"),
        (3.9, "outer", "leg", "done", "sub_done and sub_success")]  # same tick
    assert record.states_entered() == ["done", "leg", "leg/there", "leg/walk"]
    # each point is labelled with the state that was active while moving there
    assert record.trajectory.state[1] == record.trajectory.state[-1] == "leg/walk"


def test_a_parent_guard_preempts_its_sub_machine():
    record = run(sub_machine(abandon=1.0))
    assert record.final_state == "abandon"
    assert [m["message"] for m in record.messages] == ["inner walk exits"]  # exits ran
    assert record.end_time == pytest.approx(1.0)


def test_a_sub_machine_timeout_is_a_failed_sub_machine():
    record = run(sub_machine(leg_timeout=2.0))
    assert record.final_state == "failed" and not record.success
    assert record.end_time == pytest.approx(2.0)
    assert record.messages[0]["message"] == "sub-machine timed out"


def test_a_finished_sub_machine_idles_while_its_parent_waits():
    text = sub_machine().replace('guard: "sub_done and sub_success"',
                                 'guard: "sub_done and sub_success and time_in_state > 4.5"')
    executor = PointMassExecutor()
    record = run(text, executor=executor)
    assert record.success and record.end_time == pytest.approx(4.6)
    assert executor.directives[-1].kind == "idle"
    assert executor.directives[-8].kind == "joystick"


COIN = """\
name: coin
variables: {lucky: false}
start: {position: "vec2(uniform(-1, 1), uniform(-1, 1))", heading: "uniform(-pi, pi)"}
initial: toss
states:
  toss:
    directive: idle
    on_entry: [{set: {lucky: "random() < 0.5"}}]
    transitions:
      - {to: win, guard: lucky}
      - {to: lose, guard: true}
  win: {final: true, success: true}
  lose: {final: true}
"""


def test_runs_are_determined_by_their_seed():
    def outcomes(seeds):
        executor = PointMassExecutor()
        result = run_batch(load(COIN, catalog=CATALOG), executor, CATALOG, RunConfig(seeds=seeds))
        return [r.success for r in result.records], executor.resets
    first, resets = outcomes(range(20))
    again, resets_again = outcomes(range(20))
    assert first == again and resets == resets_again
    assert 0 < sum(first) < 20  # both outcomes occur
    assert outcomes(range(20, 40))[0] != first
    assert [r["seed"] for r in resets] == list(range(20))
    assert len({r["position"] for r in resets}) == 20
    assert all(abs(r["heading"]) <= math.pi for r in resets)


def test_batch_writes_logs_trajectories_and_summary(tmp_path):
    calls = []
    config = RunConfig(seeds=range(3, 9), out_dir=tmp_path,
                       hooks=(lambda record, d: calls.append((record.seed, d.name)), render_run))
    result = run_batch(load(COIN, catalog=CATALOG), PointMassExecutor(), CATALOG, config)
    summary = json.loads((tmp_path / "summary.json").read_text())
    successes = [r.success for r in result.records]
    assert summary["success_rate"] == pytest.approx(sum(successes) / 6)
    assert summary["n_episodes"] == 6 and summary["n_success"] == sum(successes)
    assert summary["computer"]["cpu"] and summary["computer"]["cpus"] >= 1  # which CPU kind made the numbers
    assert [e["seed"] for e in summary["episodes"]] == list(range(3, 9))
    assert [e["success"] for e in summary["episodes"]] == successes
    assert summary["entered_rate"] == {"toss": 1.0, "win": pytest.approx(sum(successes) / 6),
                                       "lose": pytest.approx(1 - sum(successes) / 6)}
    assert summary["episodes"][0]["states_entered"] == sorted(["toss", "win" if successes[0] else "lose"])
    assert calls == [(seed, f"episode_{i:03d}") for i, seed in enumerate(range(3, 9))]
    episode = tmp_path / "episode_000"
    lines = [json.loads(line) for line in (episode / "transitions.jsonl").read_text().splitlines()]
    assert lines[0] == {"time": 0.0, "machine": "coin", "from": None, "to": "toss",
                        "guard": "initial"}
    assert lines[1]["from"] == "toss" and lines[1]["to"] in ("win", "lose")
    assert lines[1]["guard"] == ("lucky" if lines[1]["to"] == "win" else "True")
    trajectory = json.loads((episode / "trajectory.json").read_text())
    assert len(trajectory["time"]) == len(trajectory["position"]) == len(trajectory["state"])
    assert trajectory["seed"] == 3
    assert (episode / "path.png").read_bytes()[:4] == b"\x89PNG"


def test_the_runner_refuses_invalid_machines_and_needs_a_registry():
    machine = load(GO_TO)
    with pytest.raises(ValueError, match="directive registry"):
        Runner(machine, PointMassExecutor(), Catalog())
    with pytest.raises(FSMValidationError, match="unknown directive 'joystick'"):
        Runner(machine, PointMassExecutor(), Catalog(registry={"idle": REGISTRY["idle"]}))


def test_cli_run_with_an_executor(tmp_path, monkeypatch):
    monkeypatch.setattr(fsm.cli, "_make_executor", lambda seed, checkpoint=None: (PointMassExecutor(), REGISTRY))
    monkeypatch.setattr(fsm.cli, "_clips", lambda: TEST_CLIPS)
    path = tmp_path / "go.fsm.yaml"
    path.write_text(GO_TO)
    out = tmp_path / "out"
    result = CliRunner().invoke(fsm.cli.fsm, ["run", str(path), "--set", "goal=-2,0",
                                              "--seed", "5", "--episodes", "2", "--out", str(out),
                                              "--no-video"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["success_rate"] == 1.0 and [e["seed"] for e in summary["episodes"]] == [5, 6]
    assert summary["episodes"][0]["end_time"] == pytest.approx(1.6)  # the override applied
    assert (out / "paths.png").is_file() and (out / "episode_001" / "path.png").is_file()
    bad = CliRunner().invoke(fsm.cli.fsm, ["run", str(path), "--set", "goal=a,b",
                                           "--out", str(out)])
    assert bad.exit_code != 0 and "not a number" in bad.output
    unknown = CliRunner().invoke(fsm.cli.fsm, ["run", str(path), "--set", "gaol=1,2",
                                               "--out", str(out)])
    assert unknown.exit_code != 0 and "unknown parameter 'gaol'" in unknown.output


def test_cli_run_without_the_mhc_executor(tmp_path, monkeypatch):
    import builtins
    real_import = builtins.__import__

    def no_mhc_executor(name, *args, **kwargs):
        if name.startswith(("mhc_core.executor", "mhc_core.directives")) \
                and name != "mhc_core.executor_api":
            raise ImportError(f"No module named '{name}'")
        return real_import(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_mhc_executor)
    path = tmp_path / "go.fsm.yaml"
    path.write_text(GO_TO)
    result = CliRunner().invoke(fsm.cli.fsm, ["run", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 1
    assert "the MHC executor is not available" in result.output


def test_cli_random_goals_are_seeded_and_in_range(tmp_path, monkeypatch):
    monkeypatch.setattr(fsm.cli, "_make_executor", lambda seed, checkpoint=None: (PointMassExecutor(), REGISTRY))
    monkeypatch.setattr(fsm.cli, "_clips", lambda: TEST_CLIPS)
    path = tmp_path / "go.fsm.yaml"
    path.write_text(GO_TO)
    goals = []
    for out in (tmp_path / "a", tmp_path / "b"):
        r = CliRunner().invoke(fsm.cli.fsm, ["run", str(path), "--random-goal", "5,10", "--episodes", "3",
                                             "--out", str(out), "--no-video"])
        assert r.exit_code == 0, r.output
        goals.append([json.loads((out / f"episode_{i:03d}" / "trajectory.json").read_text())["parameters"]["goal"]
                      for i in range(3)])
    assert goals[0] == goals[1] and len({tuple(g) for g in goals[0]}) == 3
    assert all(5 <= (g[0] ** 2 + g[1] ** 2) ** 0.5 <= 10 for g in goals[0])


def test_the_batch_plot_marks_every_episodes_own_goal():
    from matplotlib.figure import Figure

    from fsm.plot import _mark_parameters

    records = [run(GO_TO.replace("goal: [3.0, 4.0]", f"goal: [{x}, 1.0]"), seed=i) for i, x in enumerate((2.0, -3.0, 2.0))]
    assert len({tuple(r.parameters["goal"]) for r in records}) == 2
    axes = Figure().add_subplot()
    _mark_parameters(axes, records)
    stars = {(line.get_xdata()[0], line.get_ydata()[0]) for line in axes.lines if line.get_marker() == "*"}
    assert stars == {(2.0, 1.0), (-3.0, 1.0)}  # one star per distinct goal
    misses = [line for line in axes.lines if line.get_linestyle() == ":"]
    assert len(misses) == 3  # each episode's end joined to its own goal
