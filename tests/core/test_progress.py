import pytest

from sar_optical_stereo.core.errors import Cancelled
from sar_optical_stereo.core.progress import (
    CallbackProgress,
    NullProgress,
    Progress,
    SubProgress,
    check_cancelled,
    ensure_progress,
    track,
)


def test_null_progress_satisfies_protocol():
    p = ensure_progress(None)
    assert isinstance(p, NullProgress)
    assert isinstance(p, Progress)
    p(0.5)
    p.log("x")
    assert not p.cancelled()


def test_callback_progress_clamps_and_logs():
    seen, lines = [], []
    p = CallbackProgress(seen.append, lambda: False, lines.append)
    p(-1.0)
    p(0.25)
    p(7.0)
    p.log("hello")
    assert seen == [0.0, 0.25, 1.0]
    assert lines == ["hello"]


def test_sub_progress_maps_into_parent_range():
    seen = []
    parent = CallbackProgress(seen.append)
    sub = SubProgress(parent, 0.2, 0.6)
    for f in (0.0, 0.5, 1.0):
        sub(f)
    assert seen == pytest.approx([0.2, 0.4, 0.6], abs=1e-15)  # measured 0 (a few ulp allowed)
    nested = SubProgress(sub, 0.5, 1.0)
    nested(0.5)
    assert seen[-1] == pytest.approx(0.2 + 0.4 * 0.75, abs=1e-15)  # measured 0


def test_sub_progress_rejects_bad_range():
    with pytest.raises(ValueError):
        SubProgress(None, 0.6, 0.2)


def test_track_reports_each_item_and_stops_on_cancel():
    seen = []
    state = {"stop": False}
    p = CallbackProgress(seen.append, lambda: state["stop"])
    done = []
    with pytest.raises(Cancelled):
        for item in track(range(10), p):
            done.append(item)
            if item == 3:
                state["stop"] = True
    assert done == [0, 1, 2, 3]
    # (k + 1) / n is one correctly rounded IEEE division, the same double as the literal: exact on any
    # processor; 1e-15 only allows another formula such as k * (1 / n) (one more rounding, 5.6e-17)
    assert seen == pytest.approx([0.1, 0.2, 0.3, 0.4], abs=1e-15)


def test_check_cancelled():
    check_cancelled(None)
    check_cancelled(NullProgress())
    with pytest.raises(Cancelled, match="no output"):
        check_cancelled(CallbackProgress(is_cancelled=lambda: True))
