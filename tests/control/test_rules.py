"""The rules carry their behaviour: every rule has hooks, and the hooks are what the engine applies."""

from __future__ import annotations

from dataclasses import fields

import pytest

from heapseg.control import Engine, Observation
from heapseg.control.rules import RULES, RuleSpec
from heapseg.control.rules.targets import same_object_tolerance

from ._world import box, obs, run, strategy

HOOKS = [f.name for f in fields(RuleSpec) if f.default is None]


@pytest.mark.parametrize("name", list(RULES))
def test_every_rule_is_implemented(name: str) -> None:
    """No rule is only declared: each has at least one hook, and its number is its place in the paper."""
    spec = RULES[name]
    assert any(getattr(spec, hook) is not None for hook in HOOKS), name
    assert list(RULES).index(name) + 1 == spec.number


ANOTHER = """
rules: {no_repeat: {enabled: false, tolerance: 0.08}}
transitions:
  - {from: START, action: look}
  - {from: OVERLAPPED, action: push, args: {target: another, tool: push_tool}}
  - {from: "@scene", action: stop, priority: -1}
  - {from: unable_to_push, action: stop}
"""


def test_one_tolerance_for_the_same_object_whether_rule_1_is_on_or_not() -> None:
    """Rule 1's tolerance says when two centroids are one object. The engine's repeat count and rule 10 read
    it with the rule switched off too; target selection used to fall back to 2 cm then, so a box nudged
    5 cm was "another" object for it and the same for the rest of the engine."""
    s = strategy(ANOTHER)
    assert same_object_tolerance(s.rules) == 0.08
    e = Engine(s)
    before = obs("OVERLAPPED", [box(1), box(2, 0.3)], [(2, 1)])
    run(e, [("OVERLAPPED", before)])
    first = e.decide(before)
    assert first.request.target_region == 1
    nudged = obs("OVERLAPPED", [box(1, 0.05), box(2, 0.3)], [(2, 1)])
    e.advance(first, "OVERLAPPED", nudged)
    assert e.counters["repeats"] == 1
    assert e.decide(nudged).request.target_region == 2


def test_a_disabled_rule_does_nothing() -> None:
    on = strategy(ANOTHER.replace("rules: {no_repeat: {enabled: false, tolerance: 0.08}}", "rules: {}"))
    e = Engine(on)
    world = obs("OVERLAPPED", [box(1, topmost=False, partially_visible=True)], [(1, 1)])
    run(e, [("OVERLAPPED", world)])
    d = e.decide(world)
    assert not any(note.startswith("rule") for note in d.request.notes)
    assert Observation.initial().scene is None
