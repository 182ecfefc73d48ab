import csv

from mhc_core.training.curves import panels_with_data, plot_curves, read_curve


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
