"""A small graph model of a strategy's automaton, for a browser to render (the active state is a flag)."""

from __future__ import annotations

from dataclasses import dataclass

from heapseg.control.model import Strategy


@dataclass(frozen=True)
class DiagramState:
    """A state of the automaton (`declared`: in the file's `states`, not one the loader adds)."""

    name: str
    kind: str
    active: bool
    declared: bool
    note: str


@dataclass(frozen=True)
class DiagramEdge:
    """One (transition, outcome) pair; `transition` is the index shared by a transition's edges."""

    transition: int
    source: str
    target: str
    action: str
    label: str
    guard: str
    priority: float
    name: str
    """What the page calls the transition: the file's ``name``, else its ``note``, else `label`."""
    entry: str
    """The file entry it was expanded from (``transitions[3]``): the copies of one ``from: "@any"`` entry
    share it, and one breakpoint on it catches them all."""
    line: int | None


@dataclass(frozen=True)
class Diagram:
    """A strategy's automaton: its states and one edge per (transition, outcome)."""

    name: str
    initial: str
    goal: str
    states: tuple[DiagramState, ...]
    edges: tuple[DiagramEdge, ...]


def diagram(strategy: Strategy, active: str | None = None) -> Diagram:
    """The automaton of `strategy`, with `active` marked."""
    states = tuple(
        DiagramState(s.name, s.kind, s.name == active, s.declared, s.note) for s in strategy.states.values()
    )
    edges = tuple(
        DiagramEdge(
            t.index,
            t.source,
            target,
            t.action,
            t.label,
            t.when.text if t.when else "",
            t.priority,
            t.title,
            t.field,
            t.line,
        )
        for t in strategy.transitions
        for target in t.targets
    )
    return Diagram(strategy.name, strategy.initial, strategy.goal, states, edges)
