from bench.clip_check_snapshots import snapshot_iterations


def test_snapshots_are_picked_by_iteration_step_and_range(tmp_path):
    for k in (0, 25, 50, 75, 100, 125):
        (tmp_path / f"policy_{k:06d}.pt").write_bytes(b"")
    (tmp_path / "policy.pt").write_bytes(b"")  # the run's latest, not a snapshot
    assert [k for k, _ in snapshot_iterations(tmp_path, 50, 25, None)] == [25, 75, 125]
    assert [k for k, _ in snapshot_iterations(tmp_path, 25, 0, 75)] == [0, 25, 50, 75]
    assert snapshot_iterations(tmp_path, 25, 200, None) == []
