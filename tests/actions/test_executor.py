"""The runner finds each action kind's automaton through the catalogue, a registered toy kind's too."""

from __future__ import annotations

import pytest
from tests.control import _toy

from heapseg.actions import ActionExecutor
from heapseg.actions.executor import automata, selector, tool_for
from heapseg.control.catalogue import ACTIONS, registered
from heapseg.control.model import ActionRequest, RegionInfo

from ._cells import cell

BOX = RegionInfo(1, "box", (0.0, 0.0, 0.05), (0.1, 0.06, 0.05))
FLAT = RegionInfo(2, "flat", (0.1, 0.0, 0.01), (0.2, 0.15, 0.004))


@pytest.mark.parametrize("kind", list(ACTIONS))
def test_every_catalogued_kind_has_its_automaton(kind: str) -> None:
    auto, handlers = selector(ACTIONS[kind].automaton)(ActionRequest(kind, tool="suction"), "suction")
    assert auto.name in automata()
    assert set(auto.states) <= set(handlers)


def test_the_automata_for_diagrams() -> None:
    assert set(automata()) == {
        "park",
        "shake",
        "stop",
        "pick(gripper)",
        "pick(suction)",
        "place",
        "push",
        "get_tool",
        "release_tool",
    }


def test_without_a_tool_rules_9_and_10_choose_by_shape() -> None:
    """One implementation of rules 9 and 10: a box is pushed with the push tool (the runner used to push it
    with the gripper), picked with the gripper; a flat is taken and pushed by suction."""
    assert tool_for(ActionRequest("push"), BOX) == "push_tool"
    assert tool_for(ActionRequest("pick"), BOX) == "gripper"
    assert tool_for(ActionRequest("push", tool="auto"), FLAT) == "suction"
    assert tool_for(ActionRequest("pick"), FLAT) == "suction"
    assert tool_for(ActionRequest("pick"), None) == "gripper"
    assert tool_for(ActionRequest("get_tool"), None) == "gripper"  # i.e. put the held tool away
    assert tool_for(ActionRequest("push", tool="gripper"), BOX) == "gripper"


def test_an_unknown_kind_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown action kind 'wiggle'"):
        ActionExecutor(cell()).execute(ActionRequest("wiggle"))


def test_a_registered_kind_runs_its_automaton() -> None:
    with registered(_toy.SPEC):
        out = ActionExecutor(cell()).execute(ActionRequest("wiggle", target_region=1), BOX)
    assert (out.kind, out.event, out.pathological, out.final_state) == ("wiggle", "wiggled", None, "WIGGLED")
    assert [(s.primitive, s.result) for s in out.steps] == [("wiggle", "done")]
