"""Action automata as data: the most specific transition wins, and damage always ends an action."""

from __future__ import annotations

import pytest

from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.executor import automata

DAMAGEABLE = sorted(
    name
    for name, auto in automata().items()
    if any(f.pathological == "sensor_damaged" for f in auto.finals.values())
)


def test_the_result_is_more_specific_than_the_source() -> None:
    auto = ActionAutomaton(
        name="t",
        initial="A",
        states={"A": "p"},
        transitions=(("A", ANY, "OTHER"), ("A", "ok", "OK"), (ANY, "damaged", "DAMAGED"), (ANY, ANY, "LAST")),
        finals={
            "OK": FinalState("ok"),
            "OTHER": FinalState("other"),
            "DAMAGED": FinalState("d"),
            "LAST": FinalState("l"),
        },
    )
    assert auto.next("A", "ok") == "OK"
    assert auto.next("A", "damaged") == "DAMAGED"  # not swallowed by (A, *)
    assert auto.next("A", "whatever") == "OTHER"


@pytest.mark.parametrize("name", DAMAGEABLE)
def test_a_damaged_sensor_ends_the_action_in_sensor_damaged_from_every_state(name: str) -> None:
    auto = automata()[name]
    for state in auto.states:
        final = auto.finals.get(auto.next(state, "damaged"))
        assert final is not None and final.pathological == "sensor_damaged", (name, state)


def test_the_damageable_actions() -> None:
    assert {"get_tool", "release_tool", "push", "shake", "pick(gripper)", "pick(suction)"} <= set(DAMAGEABLE)
