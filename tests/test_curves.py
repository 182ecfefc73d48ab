import csv

import pytest

from mhc_core.training.curves import (chain_offsets, panels_with_data, plot_curves, plot_suite_curves, read_curve,
                                     run_of)


def _write(path, fields, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fields)
        w.writeheader()
        w.writerows(rows)
    return path


def test_a_panel_is_drawn_only_where_some_file_has_its_column(tmp_path):
    ppo = _write(tmp_path / "ppo.csv", ["samples", "wall_s", "track", "episode_length"],
                 [{"samples": 1, "wall_s": 1, "track": 0.3, "episode_length": 90}])
    distil = _write(tmp_path / "distil.csv", ["samples", "wall_s", "track", "distill_loss", "getup_rate"],
                    [{"samples": 1, "wall_s": 1, "track": 0.2, "distill_loss": 0.3, "getup_rate": ""}])
    keys = [k for k, _ in panels_with_data([read_curve(ppo)])]
    assert keys == ["track", "episode_length"]
    keys = [k for k, _ in panels_with_data([read_curve(ppo), read_curve(distil)])]
    assert keys == ["track", "episode_length", "distill_loss"]  # getup_rate has no value in either
    assert plot_curves([ppo, distil], tmp_path / "curves.png").stat().st_size > 1000


def test_chained_runs_each_start_where_the_one_before_ended(tmp_path):
    rows = lambda xs: [{"samples": x, "wall_s": x / 10, "track": 0.1} for x in xs]  # noqa: E731
    a = _write(tmp_path / "a.csv", ["samples", "wall_s", "track"], rows([100, 200, 300]))
    b = _write(tmp_path / "b.csv", ["samples", "wall_s", "track"], rows([50, 150]))
    c = _write(tmp_path / "c.csv", ["samples", "wall_s", "track"], rows([10]))
    curves = [read_curve(p) for p in (a, b, c)]
    assert chain_offsets(curves, "samples") == [0.0, 300.0, 450.0]
    assert chain_offsets(curves, "wall_s") == [0.0, 30.0, 45.0]
    assert plot_curves([a, b, c], tmp_path / "chained.png", "samples", chain=True).stat().st_size > 1000


def test_suite_curves_name_each_point_by_its_run_and_refuse_rows_without_a_suite(tmp_path):
    assert run_of("runs/stage2_tracker_kl/snapshots/policy_000900.pt") == "stage2_tracker_kl"
    assert run_of("checkpoints/clip_teacher.pt") == "clip_teacher"
    row = lambda ck, wall, mm: {"checkpoint": ck, "wall_s": wall, "imitation_mpjpe_mm": mm,  # noqa: E731
                                "imitation_success": 0.1, "imitation_fallen_fraction": 0.4}
    rows = [row("checkpoints/start.pt", 0.0, 370.0), row("runs/a/snapshots/policy_000900.pt", 2700.0, 352.0),
            row("runs/a/snapshots/policy_000675.pt", 2100.0, 363.0), row("runs/b/snapshots/policy_000900.pt", 2700.0, 344.0)]
    assert plot_suite_curves(rows, tmp_path / "suites.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="no row has a suite"):
        plot_suite_curves([{"checkpoint": "c.pt", "wall_s": 1.0}], tmp_path / "none.png")
