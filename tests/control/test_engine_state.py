"""The engine's snapshot: a value that running on does not change, that restore returns to exactly."""

from __future__ import annotations

from dataclasses import replace

import pytest

from heapseg.control import Engine, EngineError
from heapseg.vocabulary import ActionKind, Pathological, SceneState

from ._world import box, obs, run, strategy

PICKS = """
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: pick, args: {target: any}}
  - {from: unable_to_pick, action: look}
"""


def test_a_snapshot_does_not_change_as_the_engine_runs_on() -> None:
    e = Engine(strategy(PICKS))
    world = obs(SceneState.DISPERSED, [box(1), box(2, 0.2)])
    run(e, [(SceneState.DISPERSED, world)])
    snap = e.snapshot()
    pick = e.decide(world)
    assert pick.request.kind == ActionKind.PICK
    e.advance(pick, Pathological.UNABLE_TO_PICK, world)  # a failed pick: counters, visits, memory change
    assert snap.counters["picks"] == 0 and snap.failed_picks == ()
    assert e.snapshot() != snap
    e.restore(snap)
    assert e.snapshot() == snap
    assert e.decide(world).request == pick.request


def test_restoring_a_state_the_strategy_lacks_is_refused() -> None:
    e = Engine(strategy(PICKS))
    with pytest.raises(EngineError, match="unknown state 'NOWHERE'"):
        e.restore(replace(e.snapshot(), state="NOWHERE"))
