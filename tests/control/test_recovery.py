"""Recovery that ends: the failure memory forgets an object that was moved, every strategy either acts or
stops saying which object and which rule stopped it, and strategy 2 does not stop while an object can be
taken or moved."""

from __future__ import annotations

from pathlib import Path

from heapseg.control import Engine, Observation, load_strategy
from heapseg.vocabulary import ActionKind, Pathological

from ._world import box, obs, run, strategy

ROOT = Path(__file__).resolve().parents[2]
TINY = (0.06, 0.04)
"""A workspace the regions below overhang already: no push has room in it (the walls are the point)."""


def test_a_push_that_moved_an_object_clears_the_failed_pick_on_it() -> None:
    """Pick -> push -> pick: the gripper failed on the box, the push moved it; the next pick of the box is
    made as on any other object, not as one the gripper failed on (before, the memory of the failure
    outlived the push, and rule 10 kept the gripper off it and the recovery put it last)."""
    engine = Engine(load_strategy(ROOT / "strategies/strategy-3.yaml"))
    heap = obs("OVERLAPPED", [box(1), box(2, 0.2, topmost=False)], [(1, 2)])
    run(engine, [("OVERLAPPED", heap)])
    pick = engine.decide(heap)
    assert pick.request.kind == ActionKind.PICK and pick.request.tool == "gripper"
    engine.advance(pick, Pathological.UNABLE_TO_PICK, heap)
    assert engine.snapshot().failed_picks
    push = engine.decide(heap)
    assert push.request.kind == ActionKind.PUSH and push.request.target_region == 1
    moved = obs("OVERLAPPED", [box(1, 0.05), box(2, 0.2, topmost=False)], [(1, 2)])
    engine.advance(push, "OVERLAPPED", moved)
    assert engine.snapshot().failed_picks == ()
    again = engine.decide(moved)
    assert again.request.target_region == 1 and again.request.tool == "gripper"


def test_strategy_2_picks_another_object_when_rule_1_forbids_the_only_top_most_one() -> None:
    """The top-most box fell back onto the heap three picks in a row and nothing has room to be pushed:
    rule 1 forbids a fourth pick of it. Strategy 2 used to stop there with two graspable objects left; it
    picks the other one."""
    engine = Engine(load_strategy(ROOT / "strategies/strategy-2.yaml"))
    heap = Observation("OVERLAPPED", (box(1), box(2, 0.12, topmost=False)), ((1, 2),), "ok", workspace=TINY)
    run(engine, [("OVERLAPPED", heap)])
    for _ in range(3):
        pick = engine.decide(heap)
        assert pick.request.kind == ActionKind.PICK and pick.request.target_region == 1
        engine.advance(pick, Pathological.LOST_OBJECT_ABOVE_WORKSPACE, heap)
        engine.advance(engine.decide(heap), "OVERLAPPED", heap)  # the look after the drop
    decision = engine.decide(heap)
    assert decision.request.kind == ActionKind.PICK and decision.request.target_region == 2
    blocked = [a for a in decision.alternatives if not a.enabled]
    assert any("rule 1 (no_repeat)" in a.reason and "region 1" in a.reason for a in blocked)


ONLY_PICKS = """
rules: {no_repeat: {enabled: true, x: 3, tolerance: 0.08}}
transitions:
  - {from: START, action: look}
  - {from: OVERLAPPED, action: pick, args: {target: topmost}}
  - {from: lost_object_above_workspace, action: look}
"""


def test_a_stop_says_which_object_and_which_rule_disabled_each_transition() -> None:
    """No transition enabled: the stop's why names each disabled transition with what disabled it (the
    object and the rule); it used to say only that none was enabled."""
    engine = Engine(strategy(ONLY_PICKS))
    heap = obs("OVERLAPPED", [box(1), box(2, 0.12, topmost=False)], [(1, 2)])
    run(engine, [("OVERLAPPED", heap)])
    for _ in range(3):
        engine.advance(engine.decide(heap), Pathological.LOST_OBJECT_ABOVE_WORKSPACE, heap)
        engine.advance(engine.decide(heap), "OVERLAPPED", heap)
    decision = engine.decide(heap)
    assert decision.transition is None and decision.request.kind == ActionKind.STOP
    assert (
        "rule 1 (no_repeat): pick already repeated 3 times on region 1 at (0.000, 0.000)" in decision.reason
    )
    assert decision.reason.startswith(
        "no transition out of OVERLAPPED is enabled: stop (pick(target=topmost): "
    )
