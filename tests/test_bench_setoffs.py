"""bench/fsm_setoffs.py counts set-offs by what preceded them and falls within the window."""
import json

from bench.fsm_setoffs import setoffs, top_level


def _row(time, frm, to, machine="a2"):
    return {"time": time, "machine": machine, "from": frm, "to": to, "guard": "g"}


def test_setoffs_split_by_what_came_before_and_the_window(tmp_path):
    rows = [_row(0.0, None, "turn_away"), _row(1.0, "turn_away", "crouch_swing"),   # from the start, no fall
            _row(9.0, "crouch_swing", "get_up"), _row(9.0, None, "get_off_the_ground", "a2/get_up"),
            _row(12.0, "get_up", "turn_away"), _row(12.5, "turn_away", "crouch_swing"),  # after a get-up ...
            _row(13.5, "crouch_swing", "get_up"),                                        # ... down 1 s later
            _row(15.0, "get_up", "turn_away"), _row(15.5, "turn_away", "crouch_swing"),  # ... down 3 s later
            _row(18.5, "crouch_swing", "get_up")]
    path = tmp_path / "transitions.jsonl"
    path.write_text("".join(json.dumps(r) + "\n" for r in rows))
    top = top_level(path)
    assert all("/" not in r["machine"] for r in top) and len(top) == len(rows) - 1
    assert list(setoffs(top, "turn_away", "crouch_swing", "get_up", 2.0)) == [
        ("start", False), ("get_up", True), ("get_up", False)]
    assert [f for _, f in setoffs(top, "turn_away", "crouch_swing", "get_up", 5.0)] == [False, True, True]


def test_a_fall_after_the_next_set_off_is_that_ones():
    rows = [_row(0.0, None, "turn_away"), _row(1.0, "turn_away", "crouch_swing"),
            _row(1.5, "crouch_swing", "turn_away"), _row(2.0, "turn_away", "crouch_swing"),  # off course: again
            _row(2.5, "crouch_swing", "get_up")]
    assert list(setoffs(rows, "turn_away", "crouch_swing", "get_up", 2.0)) == [("start", False), ("crouch_swing", True)]
