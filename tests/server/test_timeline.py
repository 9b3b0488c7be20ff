"""The timeline: points by step, a cursor, forks that drop the future, the log kept per point."""

from __future__ import annotations

import itertools
import tracemalloc
from dataclasses import replace
from typing import cast

import pytest
from tests.server._points import point

from heapseg.episode.episode import Snapshot
from heapseg.server import frames
from heapseg.server.errors import SessionError
from heapseg.server.timeline import OLDER, RECENT, Point, Timeline


def _timeline(n: int) -> Timeline:
    t = Timeline()
    for i in range(n):
        t.append(point(i))
    return t


def test_appending_shows_the_new_point_and_seeking_is_checked() -> None:
    t = _timeline(3)
    assert len(t) == 3 and t.cursor == 2 and t.at_end and t.current.step == 2
    assert t.checked(1).step == 1
    with pytest.raises(SessionError, match=r"step 3 is not on the timeline \(0..2\)"):
        t.checked(3)
    with pytest.raises(SessionError):
        t.checked(-1)


def test_a_fork_drops_the_points_after_the_cursor() -> None:
    t = _timeline(4)
    assert not t.fork()  # at the end: nothing to drop
    t.cursor = 1
    assert t.fork()
    assert [p.step for p in t.points] == [0, 1] and t.at_end
    t.append(point(2))
    assert t.cursor == 2 and t.previous(t.current) is t.points[1]
    assert t.previous(t.points[0]) is None


def test_the_episode_needs_restoring_unless_it_is_at_the_shown_point() -> None:
    t = _timeline(3)
    assert t.needs_restore()  # never restored
    t.restored = 2
    assert not t.needs_restore()
    t.cursor = 1
    assert t.needs_restore()  # scrubbed back


def test_notes_go_to_the_shown_point_and_the_log_reads_in_order() -> None:
    t = _timeline(3)
    t.cursor = 1
    t.note(frames.info(1, "here"))
    t.cursor = 2
    t.note(frames.info(2, "later"))
    assert [e.text for e in t.entries()] == ["here", "later"]
    assert [e.text for e in t.points[1].log] == ["here"]
    Timeline().note(frames.info(0, "nowhere"))  # an empty timeline keeps nothing, and does not fail


def _heavy(step: int, size: int) -> Point:
    """A point whose snapshot weighs `size` bytes, as a real one weighs megabytes."""
    return replace(point(step), snapshot=cast(Snapshot, bytes(size)))


def test_the_snapshots_kept_stay_bounded_however_long_the_episode() -> None:
    """It kept every snapshot: 400 steps of a 30-object heap held 2 GB."""
    size = 256 * 1024
    t = Timeline()
    tracemalloc.start()
    try:
        for i in range(400):
            t.append(_heavy(i, size))
        held, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    kept = [p.step for p in t.points if p.snapshot is not None]
    assert len(t) == 400 and len(kept) <= RECENT + OLDER
    assert held < (RECENT + OLDER + 8) * size, f"{held / 1e6:.1f} MB held"
    assert kept[0] == 0 and kept[-RECENT:] == list(range(400 - RECENT, 400))
    gaps = [b - a for a, b in itertools.pairwise(kept[:-RECENT])]
    assert len(set(gaps)) == 1, kept  # the older ones evenly spread
    assert all(p.image == b"" and p.frame.step == p.step for p in t.points)  # every step still shown


def test_a_step_without_its_snapshot_is_refused_with_the_nearest_that_can() -> None:
    t = Timeline()
    for i in range(40):
        t.append(_heavy(i, 8))
    kept = [p.step for p in t.points if p.snapshot is not None]
    dropped = next(s for s in range(40) if s not in kept)
    with pytest.raises(SessionError, match=rf"step {dropped} .* cannot be resumed from.*step {kept[0]}"):
        t.restorable(dropped)
    assert t.restorable(39) is t.points[39].snapshot
    t.cursor = kept[1]
    t.fork()  # resuming from a kept step: the snapshots kept before it stay
    assert [p.step for p in t.points if p.snapshot is not None] == kept[:2]
