from bench.clip_check_snapshots import snapshot_iterations


def test_snapshots_are_picked_by_iteration_step_and_range(tmp_path):
    for k in (0, 25, 50, 75, 100, 125):
        (tmp_path / f"policy_{k:06d}.pt").write_bytes(b"")
    (tmp_path / "policy.pt").write_bytes(b"")  # the run's latest, not a snapshot
    assert [k for k, _ in snapshot_iterations(tmp_path, 50, 25, None)] == [25, 75, 125]
    assert [k for k, _ in snapshot_iterations(tmp_path, 25, 0, 75)] == [0, 25, 50, 75]
    assert snapshot_iterations(tmp_path, 25, 200, None) == []


def test_the_raster_reads_passes_in_iteration_order_and_measures_how_often_a_pass_is_kept():
    import numpy as np
    import pytest

    from bench.clip_check_raster import block_passes, pass_table, persistence

    def row(k, a, b):
        return {"iteration": k, "clips": {"A": [90, a], "B": [300, b]}}

    checks = {"rows": [row(3, True, False), row(1, True, True), row(2, True, False), row(4, False, True)]}
    clips, iterations, passed = pass_table(checks)
    assert clips == ["A", "B"] and iterations.tolist() == [1, 2, 3, 4]
    assert passed.tolist() == [[True, True], [True, False], [True, False], [False, True]]
    stats = persistence(passed)
    np.testing.assert_allclose(stats["pass_rate"], [0.75, 0.5])
    # A passes at 1, 2, 3 and is kept at 2 and 3 (2 of 3); B passes at 1 and is lost at 2 (0 of 1)
    np.testing.assert_allclose(stats["pass_after_pass"], [2 / 3, 0.0])
    never = persistence(np.array([[False], [False]]))["pass_after_pass"]
    assert np.isnan(never).all()
    assert block_passes(passed, 3).tolist() == [[3, 1], [0, 1]]  # the last block shorter
    with pytest.raises(ValueError, match="at least 1"):
        block_passes(passed, 0)
    with pytest.raises(ValueError, match="no snapshots"):
        pass_table({"snapshots": "runs/x", "rows": []})


def test_the_suite_bench_takes_files_as_given_and_directories_as_their_snapshots(tmp_path):
    import pytest

    from bench.suite_snapshots import checkpoints

    run = tmp_path / "snapshots"
    run.mkdir()
    for k in (25, 50, 75, 100):
        (run / f"policy_{k:06d}.pt").write_bytes(b"")
    single = tmp_path / "best.pt"
    single.write_bytes(b"")
    picked = checkpoints([str(single), str(run)], every=50, first=50)
    assert [p.name for p in picked] == ["best.pt", "policy_000050.pt", "policy_000100.pt"]
    with pytest.raises(SystemExit, match="no such checkpoint"):
        checkpoints([str(tmp_path / "missing.pt")])
