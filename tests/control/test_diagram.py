"""The automaton's graph model: every (transition, outcome) edge with the name the page shows for it and the
file entry it came from."""

from __future__ import annotations

from heapseg.control.diagram import diagram

from ._world import strategy


def test_edges_carry_the_transitions_name_and_the_entry_every_copy_shares() -> None:
    s = strategy(
        """
        transitions:
          - {from: START, action: look, name: first look}
          - from: "@any"
            action: stop
            when: counters.actions >= 3
            note: budget spent
          - {from: EMPTY, action: stop}
        """
    )
    d = diagram(s, active="START")
    first = [e for e in d.edges if e.transition == 0]
    assert {e.name for e in first} == {"first look"} and {e.entry for e in first} == {"transitions[0]"}
    assert first[0].line == 6  # the header (3 lines), a blank line, "transitions:"
    budget = [e for e in d.edges if e.entry == "transitions[1]"]
    assert len({e.transition for e in budget}) == len({e.source for e in budget}) == 4
    assert {e.name for e in budget} == {"budget spent"}
    assert {e.name for e in d.edges if e.source == "EMPTY"} == {"stop"}
    assert d.edges[0].name == "first look"
