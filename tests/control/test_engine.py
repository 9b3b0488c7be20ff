"""The engine against a scripted fake world: choice, alternatives, counters, rules 1-10, timeline."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest

from heapseg.control import Engine, EngineError, Observation, load_strategy
from heapseg.control import engine as engine_module
from heapseg.control.model import Transition
from heapseg.control.vocabulary import DEFAULT_PUSH_DISTANCE

from ._world import box, flat, obs, run, strategy

ROOT = Path(__file__).resolve().parents[2]


def at(engine: Engine, state: str, observation: Observation) -> None:
    """Put the engine in `state` as if a look had led there."""
    engine.state = state
    engine.scene = observation.scene


def test_priority_choice_and_alternatives() -> None:
    s = strategy(
        """
        params: {limit: 2}
        transitions:
          - {from: START, action: look}
          - {from: OVERLAPPED, action: shake, when: "counters.shakes >= params.limit", priority: 9}
          - {from: OVERLAPPED, action: pick, args: {target: any}, priority: 5}
          - {from: OVERLAPPED, action: push, args: {target: any}, priority: 5}
          - {from: OVERLAPPED, action: stop}
        """
    )
    e = Engine(s)
    world = obs("OVERLAPPED", [box(1)])
    run(e, [("OVERLAPPED", world)])
    d = e.decide(world)
    assert d.transition is not None and d.transition.action == "pick"  # equal priority: file order
    assert d.choice == "priority" and "highest priority (5)" in d.reason
    alts = {a.label.split("(")[0].split(" ")[0]: a for a in d.alternatives}
    assert [a.enabled for a in d.alternatives] == [False, True, False, False]
    assert [a.weighed for a in d.alternatives] == [True, True, False, False]
    assert alts["shake"].reason == "guard is false"
    assert dict(alts["shake"].guard_values) == {"counters.shakes": 0, "params.limit": 2}
    # Below the pick, nothing was resolved: a push's plans cost milliseconds and could not change the choice.
    assert alts["push"].request is None and alts["push"].reason.startswith("not weighed: ")
    assert "2 below it not weighed" in d.reason


def test_only_what_the_choice_needs_is_resolved(monkeypatch: pytest.MonkeyPatch) -> None:
    """A priority choice resolves transitions from the highest priority down to the first enabled one, and
    a gate disables without resolving (rule 3: a push while a pick is enabled)."""
    s = strategy(
        """
        rules: {acquisition_priority: true}
        transitions:
          - {from: START, action: look}
          - {from: OVERLAPPED, action: push, args: {target: any}, priority: 9}
          - {from: OVERLAPPED, action: pick, args: {target: any}, priority: 5}
          - {from: OVERLAPPED, action: shake, priority: 1}
        """
    )
    resolved: list[str] = []
    real = engine_module.resolve

    def counting(t: Transition, *args: object) -> object:
        resolved.append(t.action)
        return real(t, *args)  # type: ignore[arg-type]

    monkeypatch.setattr(engine_module, "resolve", counting)
    e = Engine(s)
    world = obs("OVERLAPPED", [box(1)])
    run(e, [("OVERLAPPED", world)])
    resolved.clear()
    d = e.decide(world)
    assert d.request.kind == "pick" and resolved == ["pick"]
    push, _, shake = d.alternatives
    assert push.weighed and not push.enabled and "rule 3" in push.reason
    assert not shake.weighed


def test_guard_values_of_the_chosen_transition() -> None:
    s = strategy(
        """
        transitions:
          - {from: START, action: look}
          - {from: AMBIGUOUS, action: shake, when: "scene == 'AMBIGUOUS' and topmost() == 0"}
        """
    )
    e = Engine(s)
    world = obs("AMBIGUOUS", [box(1, topmost=False), box(2, 0.1, topmost=False)], [(1, 2), (2, 1)])
    run(e, [("AMBIGUOUS", world)])
    d = e.decide(world)
    assert d.request.kind == "shake"
    assert dict(d.guard_values) == {"scene": "AMBIGUOUS", "topmost()": 0}


RANDOM = """
choice: random
transitions:
  - {from: START, action: look}
  - {from: DISPERSED, action: shake}
  - {from: DISPERSED, action: look}
  - {from: DISPERSED, action: pick, args: {target: any}}
"""


def random_run(seed: int, steps: int = 30) -> list[str]:
    e = Engine(strategy(RANDOM), seed)
    world = obs("DISPERSED", [box(1), box(2, 0.2)])
    run(e, [("DISPERSED", world)])
    out = []
    for _ in range(steps):
        d = e.decide(world)
        assert len(d.alternatives) == 3 and all(a.enabled for a in d.alternatives)
        out.append(d.request.kind)
        e.advance(d, "DISPERSED", world)
    return out


def test_seeded_random_choice_is_reproducible() -> None:
    a, b = random_run(7), random_run(7)
    assert a == b
    assert len(set(a)) == 3
    assert random_run(8) != a


def test_no_enabled_transition_is_a_stop_without_transition() -> None:
    s = strategy("transitions:\n  - {from: START, action: look}\n  - {from: DISPERSED, action: pick}\n")
    e = Engine(s)
    run(e, [("DISPERSED", obs("DISPERSED"))])
    d = e.decide(obs("DISPERSED"))  # no regions: nothing to pick
    assert d.transition is None and d.request.kind == "stop" and d.choice == "none"
    assert d.alternatives[0].reason == "no regions in the scene"


def test_rule_1_stops_a_fourth_repeat_and_moves_to_another_target() -> None:
    s = strategy(
        """
        rules: {no_repeat: {x: 3}}
        transitions:
          - {from: START, action: look}
          - {from: OVERLAPPED, action: push, args: {target: outermost}, priority: 1}
          - {from: OVERLAPPED, action: stop}
        """
    )
    e = Engine(s)
    one = obs("OVERLAPPED", [box(1, 0.1), box(2, 0.0)], [(2, 1)])
    decisions = run(e, [("OVERLAPPED", one)] + [("OVERLAPPED", one)] * 3)
    assert [d.request.target_region for d in decisions[1:]] == [1, 1, 1]
    assert e.counters["repeats"] == 3
    d = e.decide(one)
    assert d.request.kind == "push" and d.request.target_region == 2  # the 4th push on 1 is refused
    assert any("rule 1" in n for n in d.request.notes)
    single = obs("OVERLAPPED", [box(1, 0.1)])
    e2 = Engine(s)
    run(e2, [("OVERLAPPED", single)] * 4)
    d = e2.decide(single)
    assert d.request.kind == "stop"
    assert "rule 1 (no_repeat)" in d.alternatives[0].reason


def test_shake_counter_limits_shakes_rule_5() -> None:
    s = strategy(
        """
        rules: {ambiguous_global_then_local: {max_shakes: 2}}
        transitions:
          - {from: START, action: look}
          - {from: AMBIGUOUS, action: shake, priority: 1}
          - {from: AMBIGUOUS, action: pick, args: {target: topmost}, priority: 5}
        """
    )
    e = Engine(s)
    heap = obs("AMBIGUOUS", [box(1, topmost=False), box(2, 0.1, topmost=False)], [(1, 2), (2, 1)])
    run(e, [("AMBIGUOUS", heap)])
    kinds = []
    for _ in range(3):
        d = e.decide(heap)
        kinds.append(d.request.kind)
        e.advance(d, "AMBIGUOUS", heap)
    assert kinds == ["shake", "shake", "pick"]  # global first although the pick has the higher priority
    assert e.counters["shakes"] == 0  # the pick reset it
    first = Engine(s)
    run(first, [("AMBIGUOUS", heap)])
    d = first.decide(heap)
    assert "displace globally (shake) first" in d.alternatives[1].reason


def test_shake_counter_in_a_guard_strategy_1() -> None:
    e = Engine(load_strategy(ROOT / "strategies/strategy-1.yaml"))
    heap = obs(
        "UNSTABLE", [box(1, topmost=False, shape="tube"), box(2, 0.1, topmost=False)], [(1, 2), (2, 1)]
    )
    run(e, [("UNSTABLE", heap)])
    kinds = []
    for _ in range(3):
        d = e.decide(heap)
        kinds.append(d.request.kind)
        e.advance(d, "UNSTABLE", heap)
    assert kinds == ["shake", "shake", "pick"]


def test_once_shaking_failed_the_picks_go_on_until_the_scene_changes() -> None:
    """until_changed (rules 5 and 6): two shakes left the heap UNSTABLE, so after a pick that leaves it
    UNSTABLE the next is a pick again, not a shake; a pick that changes the scene state (OVERLAPPED) lets the
    next instability be shaken again. Without until_changed, every pick is followed by two more shakes."""

    def kinds_after(until_changed: bool, states: list[str]) -> list[str]:
        s = strategy(
            f"""
            rules: {{unstable_global: {{max_shakes: 2, until_changed: {str(until_changed).lower()}}}}}
            transitions:
              - {{from: START, action: look}}
              - {{from: UNSTABLE, action: shake, priority: 20}}
              - {{from: "@scene", action: pick, args: {{target: topmost}}, priority: 10}}
            """
        )
        e = Engine(s)
        heap = obs("UNSTABLE", [box(1, shape="tube"), box(2, 0.1, topmost=False)], [(1, 2)])
        run(e, [("UNSTABLE", heap)])
        kinds = []
        for after in states:
            d = e.decide(dataclasses.replace(heap, scene=e.state))
            kinds.append(d.request.kind)
            e.advance(d, after, dataclasses.replace(heap, scene=after))
        return kinds

    states = ["UNSTABLE"] * 4 + ["OVERLAPPED", "UNSTABLE", "UNSTABLE", "UNSTABLE"]
    shaken_again = ["shake", "shake", "pick", "pick", "pick", "pick", "shake", "shake"]
    assert kinds_after(True, states) == shaken_again
    assert kinds_after(False, states[:5]) == ["shake", "shake", "pick", "shake", "shake"]


def test_rule_2_topological_order() -> None:
    s = strategy(
        """
        rules: {topological_acquisition: true}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {target: any, tool: gripper}}
        """
    )
    e = Engine(s)
    # 3 on top of 2 on top of 1; 1 is highest in z but at the bottom of the digraph (z is only a tie-break)
    heap = obs("OVERLAPPED", [box(1, z=0.3), box(2, 0.1, z=0.1), box(3, 0.2, z=0.05)], [(3, 2), (2, 1)])
    run(e, [("OVERLAPPED", heap)])
    assert e.decide(heap).request.target_region == 3
    # a cycle 1 <-> 2 on top of 3: the top component {1, 2}, higher first
    cyc = obs(
        "AMBIGUOUS",
        [box(1, z=0.1, topmost=False), box(2, 0.1, z=0.2, topmost=False), box(3, 0.2)],
        [(1, 2), (2, 1), (2, 3)],
    )
    assert e.decide(cyc).request.target_region == 2


def test_topmost_target_falls_back_to_the_top_component() -> None:
    s = strategy("transitions:\n  - {from: START, action: look}\n  - {from: '@scene', action: pick}\n")
    e = Engine(s)
    cyc = obs(
        "AMBIGUOUS",
        [box(1, topmost=False), box(2, 0.1, topmost=False), box(3, 0.2, topmost=False)],
        [(1, 2), (2, 1), (2, 3)],
    )
    run(e, [("AMBIGUOUS", cyc)])
    d = e.decide(cyc)
    assert d.request.target_region == 1
    assert any("top component" in n for n in d.request.notes)


def test_rule_3_pick_beats_push_and_rule_4_skips_non_graspable() -> None:
    s = strategy(
        """
        rules: {acquisition_priority: true, displace_non_graspable: true}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: push, args: {target: any}, priority: 10}
          - {from: "@scene", action: pick, args: {target: any}, priority: 1}
          - {from: unable_to_pick, action: push, args: {target: any}}
        """
    )
    e = Engine(s)
    world = obs("DISPERSED", [box(1, graspable=False), box(2, 0.2)])
    run(e, [("DISPERSED", world)])
    d = e.decide(world)
    assert d.request.kind == "pick" and d.request.target_region == 2
    assert "rule 3" in d.alternatives[0].reason
    e.advance(d, "unable_to_pick", world)
    d = e.decide(world)
    assert d.request.kind == "push" and d.request.target_region == 2  # the one the pick failed on
    only = obs("DISPERSED", [box(1, graspable=False)])
    e2 = Engine(s)
    run(e2, [("DISPERSED", only)])
    assert e2.decide(only).request.kind == "push"


def test_rule_8_outermost_first_radially_outward_and_rule_10_edge() -> None:
    s = strategy(
        """
        rules: {outermost_first: true, boxes_tubes_gripper_edges: true, flats_by_suction: true}
        params: {push_distance: 0.07}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: push, args: {tool: auto, target: any}}
        """
    )
    e = Engine(s)
    world = obs("OVERLAPPED", [box(1, 0.0, 0.0), box(2, 0.05, 0.0), box(3, 0.0, -0.25, z=0.02)], [(1, 2)])
    run(e, [("OVERLAPPED", world)])
    req = e.decide(world).request
    assert req.target_region == 3 and req.tool == "push_tool" and req.distance == 0.07
    assert req.direction is not None
    cx, cy = (0.05 / 3, -0.25 / 3)
    expected = (0.0 - cx, -0.25 - cy)
    norm = math.hypot(*expected)
    assert req.direction == pytest.approx((expected[0] / norm, expected[1] / norm))
    # contact on the far edge opposite the push direction, at mid height (box 0.1 x 0.06 x 0.04, yaw 0)
    half = abs(req.direction[0]) * 0.05 + abs(req.direction[1]) * 0.03
    assert req.point == pytest.approx((0.0 - req.direction[0] * half, -0.25 - req.direction[1] * half, 0.0))


def test_rule_9_flats_by_suction_and_rule_10_tool_choice() -> None:
    s = strategy(
        """
        rules: {flats_by_suction: true, boxes_tubes_gripper_edges: {max_opening: 0.08}}
        transitions:
          - {from: START, action: look}
          - {from: "@scene", action: pick, args: {target: largest}}
          - {from: unable_to_pick, action: pick, args: {target: largest}}
          - {from: "@scene", action: push, args: {target: largest}, priority: -1}
        """
    )
    e = Engine(s)
    sheet = obs("DISPERSED", [flat(1, 0.1, 0.1, 0.01)])
    run(e, [("DISPERSED", sheet)])
    d = e.decide(sheet)
    assert (d.request.tool, d.request.point) == ("suction", (0.1, 0.1, 0.01))
    push = e.manual_request("push", sheet, sheet.regions[0])  # as the push transition would make it
    assert push.tool == "suction" and push.point == (0.1, 0.1, 0.01)
    parcel = obs("DISPERSED", [box(2, 0.0, 0.1, yaw_deg=30.0)])
    assert e.decide(parcel).request.tool == "gripper"
    assert e.decide(parcel).request.yaw_deg == 30.0
    wide = obs("DISPERSED", [box(3, size=(0.3, 0.2, 0.1))])
    assert e.decide(wide).request.tool == "suction"
    # the gripper failed on the parcel: suction is the fallback
    e2 = Engine(s)
    run(e2, [("DISPERSED", parcel)])
    d = e2.decide(parcel)
    e2.advance(d, "unable_to_pick", parcel)
    assert e2.decide(parcel).request.tool == "suction"


def test_counters_and_advance() -> None:
    s = load_strategy(ROOT / "strategies/strategy-3.yaml")
    e = Engine(s)
    heap = obs("OVERLAPPED", [box(1), box(2, 0.1, topmost=False)], [(1, 2)])
    run(e, [("OVERLAPPED", heap)])
    d = e.decide(heap)
    assert e.advance(d, "unable_to_pick", heap) is True
    assert e.counters["failures"] == 1 and e.visits["unable_to_pick"] == 1
    d = e.decide(heap)
    assert d.request.kind == "push"
    assert e.advance(d, "lost_object_away_from_workspace", heap) is False  # push cannot lose an object
    assert e.counters["lost"] == 1 and e.counters["failures"] == 2 and e.counters["pushes"] == 1
    with pytest.raises(EngineError):
        e.advance(d, "OVERLAPPED", heap)  # stale decision
    with pytest.raises(EngineError):
        e.advance(e.decide(heap), "NOWHERE", heap)


def test_snapshot_restore_roundtrip() -> None:
    e = Engine(strategy(RANDOM), 3)
    world = obs("DISPERSED", [box(1), box(2, 0.2)])
    run(e, [("DISPERSED", world)] * 5)
    snap = e.snapshot()
    after = []
    for _ in range(10):
        d = e.decide(world)
        after.append((d.request.kind, d.request.target_region))
        e.advance(d, "DISPERSED", world)
    e.restore(snap)
    assert e.snapshot() == snap
    again = []
    for _ in range(10):
        d = e.decide(world)
        again.append((d.request.kind, d.request.target_region))
        e.advance(d, "DISPERSED", world)
    assert again == after


def test_diagram_marks_the_active_state() -> None:
    e = Engine(load_strategy(ROOT / "strategies/strategy-2.yaml"))
    dia = e.diagram()
    kinds = {s.name: s.kind for s in dia.states}
    assert (
        kinds["START"] == "start" and kinds["EMPTY"] == "goal" and kinds["unable_to_push"] == "pathological"
    )
    assert [s.name for s in dia.states if s.active] == ["START"]
    assert {(x.source, x.target, x.action) for x in dia.edges} >= {
        ("START", "EMPTY", "look"),
        ("EMPTY", "STOPPED", "stop"),
    }
    json.dumps(dataclasses.asdict(dia))  # what the server sends


@pytest.mark.parametrize("name", [f"strategy-{i}" for i in range(1, 5)])
def test_each_strategy_clears_a_scripted_heap(name: str) -> None:
    """A fake world that removes whatever is picked and lets a push separate what it touched."""
    e = Engine(load_strategy(ROOT / f"strategies/{name}.yaml"))
    regions = {
        1: box(1, 0.0, 0.0, 0.1),
        2: flat(2, 0.05, 0.02, 0.06),
        3: box(3, -0.1, 0.05, 0.03, shape="tube"),
    }
    edges = {(1, 2), (2, 3)}

    def look() -> Observation:
        es = {(u, v) for u, v in edges if u in regions and v in regions}
        regs = [
            r.__class__(**{**r.__dict__, "topmost": not any(v == r.id for _, v in es)})
            for r in regions.values()
        ]
        if not regs:
            return obs("EMPTY")
        return obs("OVERLAPPED" if es else "DISPERSED", regs, sorted(es))

    current = Observation.initial()
    for _ in range(60):
        if e.strategy.is_terminal(e.state):
            break
        d = e.decide(current)
        r = d.request
        if r.kind == "stop":
            e.advance(d, "STOPPED", current)
            break
        if r.kind == "pick" and r.target_region is not None:
            regions.pop(r.target_region)
        if r.kind == "push" and r.target_region is not None:
            edges.difference_update({x for x in edges if r.target_region in x})
        current = look()
        e.advance(d, current.scene or "EMPTY", current)
    assert e.state == "STOPPED" and e.scene == "EMPTY"
    assert e.previous_scene in ("DISPERSED", "OVERLAPPED")


def test_manual_requests_are_made_as_the_strategy_makes_its_own() -> None:
    s = load_strategy(ROOT / "strategies/strategy-1.yaml")
    e = Engine(s)
    world = obs("OVERLAPPED", [flat(1, 0.1, 0.1, 0.01), box(2, 0.0, -0.1, yaw_deg=20.0)], [(1, 2)])
    sheet, parcel = world.regions
    pick_flat = e.manual_request("pick", world, sheet)
    assert (pick_flat.tool, pick_flat.point, pick_flat.target_region) == ("suction", (0.1, 0.1, 0.01), 1)
    pick_box = e.manual_request("pick", world, parcel)
    assert (pick_box.tool, pick_box.yaw_deg) == ("gripper", 20.0)
    push_box = e.manual_request("push", world, parcel)
    assert push_box.tool == "push_tool" and push_box.point != parcel.centroid  # rule 10: at the edge
    assert push_box.distance == s.params.get("push_distance", DEFAULT_PUSH_DISTANCE)
    shake = e.manual_request("shake", world, None)
    assert shake.duration == s.params["shake_duration"]
    assert shake.amplitude is None and shake.frequency is None  # the stage's vibration mode
    assert all("manual" in r.notes for r in (pick_flat, pick_box, push_box, shake))
    with pytest.raises(ValueError, match="target region"):
        e.manual_request("pick", world, None)


def test_rule_1_does_not_count_picks_that_removed_their_object() -> None:
    # A stack seen from above: each pick takes the top block, and the next one lies at the same place. The
    # paper's rule 1 is about the same object; a removed object is not picked again.
    s = strategy(
        """
        rules: {no_repeat: {x: 3}}
        transitions:
          - {from: START, action: look}
          - {from: OVERLAPPED, action: pick, args: {target: any}, priority: 1}
          - {from: OVERLAPPED, action: stop}
          - {from: unable_to_pick, action: look}
        """
    )
    e = Engine(s)
    stack = obs("OVERLAPPED", [box(1, 0.1)])
    run(e, [("OVERLAPPED", stack)] * 5)
    d = e.decide(stack)
    assert d.request.kind == "pick" and d.request.target_region == 1
    assert e.counters["repeats"] == 0  # the last pick removed its object
    e2 = Engine(s)
    run(e2, [("OVERLAPPED", stack)] + [("unable_to_pick", stack), ("OVERLAPPED", stack)] * 3)
    assert e2.counters["repeats"] == 3  # three failed picks on the same block still count
    assert e2.decide(stack).request.kind == "stop"
