"""Graph outputs: DOT and Mermaid text with guards on edges, a PNG, the CLI command."""
import re
from pathlib import Path

from click.testing import CliRunner

from fsm.cli import fsm as fsm_cli
from fsm.graph import state_graph, to_dot, to_mermaid, write_png
from fsm.io import load, load_file
from test_fsm_standins import CATALOG

TASKS = Path(__file__).resolve().parent.parent / "tasks"

MACHINE = """\
name: guarded
initial: walk
states:
  walk:
    directive: {joystick: {velocity: 1.0, heading: "heading_to(vec2(3, 0))"}}
    transitions:
      - {to: done, guard: "distance_to(vec2(3, 0)) < 0.5"}
      - {to: walk, guard: 'clip_finished and not fallen'}
    timeout: 9.0
    on_timeout: failed
  done: {final: true, success: true}
  failed: {final: true}
"""


def test_state_graph_has_guard_and_timeout_edges():
    graph = state_graph(load(MACHINE))
    edges = {(u, v, d["label"], d["kind"]) for u, v, d in graph.edges(data=True)}
    assert edges == {("walk", "done", "distance_to(vec2(3, 0)) < 0.5", "guard"),
                     ("walk", "walk", "clip_finished and not fallen", "guard"),
                     ("walk", "failed", "time_in_state >= 9 (timeout)", "timeout")}


def test_dot_has_every_edge_with_its_guard():
    dot = to_dot(load(MACHINE))
    assert dot.startswith('digraph "guarded" {') and dot.rstrip().endswith("}")
    assert '"__start" -> "walk";' in dot
    assert '"walk" -> "done" [label="distance_to(vec2(3, 0)) < 0.5"];' in dot
    assert '"walk" -> "walk" [label="clip_finished and not fallen"];' in dot
    assert '"walk" -> "failed" [label="time_in_state >= 9 (timeout)", style=dashed];' in dot
    assert re.search(r'"done" \[label="done", shape=doublecircle, color=darkgreen\]', dot)
    assert dot.count("{") == dot.count("}")


def test_dot_escapes_quotes_and_nests_sub_machines():
    machine = load_file(TASKS / "patrol_taunt.fsm.yaml", CATALOG)
    dot = to_dot(machine)
    assert 'subgraph "cluster_leg_a/" {' in dot
    assert '"leg_a/walk" -> "leg_a/arrived" [label="distance_to(goal) < arrive_radius"];' in dot
    assert '"leg_a" -> "leg_a/__start" [style=dotted' in dot
    quoted = to_dot(load(MACHINE.replace("name: guarded", 'name: say "hi"')))
    assert quoted.startswith('digraph "say \\"hi\\"" {')


def test_mermaid_state_diagram():
    text = to_mermaid(load(MACHINE))
    lines = [line.strip() for line in text.splitlines()]
    assert lines[0] == "stateDiagram-v2"
    assert "[*] --> walk" in lines
    assert "walk --> done : distance_to(vec2(3, 0)) #lt; 0.5" in lines
    assert "walk --> walk : clip_finished and not fallen" in lines
    assert "walk --> failed : time_in_state #gt;= 9 (timeout)" in lines
    assert "done --> [*]" in lines and "failed --> [*]" in lines
    assert "class done success" in lines and "class failed failure" in lines
    # every transition line has the form `a --> b : label`, syntax characters only as codes
    for line in lines:
        if "-->" in line and "[*]" not in line:
            match = re.fullmatch(r"\w+ --> \w+ : (.+)", line)
            assert match and not set(re.sub(r"#\w+;", "", match.group(1))) & set("<>;{}#"), line


def test_mermaid_nests_sub_machines_with_unique_ids():
    text = to_mermaid(load_file(TASKS / "patrol_taunt.fsm.yaml", CATALOG))
    assert "state leg_a {" in text and "state leg_b {" in text
    assert 'state "walk" as leg_a__walk' in text and 'state "walk" as leg_b__walk' in text
    assert "leg_a__walk --> leg_a__arrived : distance_to(goal) #lt; arrive_radius" in text
    assert text.count("{") == text.count("}")


def test_png_is_written(tmp_path):
    path = write_png(load_file(TASKS / "a1_slash_walk_fall.fsm.yaml", CATALOG),
                     tmp_path / "a1.png")
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_cli_graph_formats(tmp_path):
    task = str(TASKS / "go_to_location.fsm.yaml")
    runner = CliRunner()
    dot = runner.invoke(fsm_cli, ["graph", task, "--format", "dot"])
    assert dot.exit_code == 0
    assert '"walk" -> "arrived" [label="distance_to(goal) < arrive_radius"];' in dot.output
    mermaid = runner.invoke(fsm_cli, ["graph", task, "--format", "mermaid",
                                      "--out", str(tmp_path / "g.mmd")])
    assert mermaid.exit_code == 0
    assert (tmp_path / "g.mmd").read_text().startswith("stateDiagram-v2")
    png = runner.invoke(fsm_cli, ["graph", task, "--format", "png",
                                  "--out", str(tmp_path / "g.png")])
    assert png.exit_code == 0 and (tmp_path / "g.png").stat().st_size > 0
    bad = runner.invoke(fsm_cli, ["graph", task, "--format", "svg"])
    assert bad.exit_code != 0
