"""Slow motion: the physics of a recorded step again, paced to a fraction of real time and shown through
the live pump (the 3D view's poses, live range images, the sensor charts), from the snapshot of the step
before. Nothing is recorded: the episode is returned to the step's own snapshot afterwards, so the timeline
and the run go on exactly as before."""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from contextlib import AbstractContextManager

from heapseg.episode import Episode
from heapseg.server.errors import SessionError
from heapseg.server.frames import MANUAL
from heapseg.server.narrator import Narrator, Pacer
from heapseg.server.timeline import Point, Timeline

MIN_RATE, MAX_RATE = 0.02, 1.0


def replay(
    ep: Episode,
    timeline: Timeline,
    live: Callable[[], AbstractContextManager[None]],
    narrator: Narrator,
    rate: float,
) -> Point:
    """Replay the step the timeline's cursor shows at `rate` times real time; the point it showed."""
    if not MIN_RATE <= rate <= MAX_RATE:
        raise SessionError(f"replay rate {rate}: between {MIN_RATE} and {MAX_RATE} times real time")
    point = timeline.current
    if point.step == 0:
        raise SessionError("step 0 has no action to replay: step first, or scrub to a later step")
    shown, before = timeline.restorable(point.step), timeline.restorable(point.step - 1)
    if point.step > len(ep.history):
        ep.restore(shown)
    record = ep.history[point.step - 1]
    ep.restore(before)
    narrator.begin(point.step)
    narrator.pacer = Pacer(rate, float(ep.cell.d.time))
    try:
        with live():
            if record.decision.choice == MANUAL:
                ep.manual(record.request)
            else:
                ep.step()
    finally:
        narrator.pacer = None
        with contextlib.suppress(Exception):
            narrator.finish()
        narrator.idle(point.step)
        ep.restore(shown)
        timeline.restored = point.step
    return point
