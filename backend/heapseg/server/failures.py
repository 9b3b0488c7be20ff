"""Failures explained afterwards: which primitive sent a failed action down its failing branch, and what
the sensors read when it did, so the log says more than "(unable_to_push)".

The decisive primitive is found in the action automaton: the first one after which no success is reachable
any more (in a pick: the grasp that closed empty, not the retreat that followed it)."""

from __future__ import annotations

from collections.abc import Sequence
from functools import cache

from heapseg.actions.automaton import ANY, ActionAutomaton, ActionError
from heapseg.actions.executor import automata
from heapseg.actions.outcome import ActionOutcome, PrimitiveRecord

UNITS = {
    "wrist_force": "N",
    "wrist_torque": "N m",
    "jaw_force_left": "N",
    "jaw_force_right": "N",
    "opening": "m",
    "vacuum": "kPa",
    "weight": "N",
}
"""The unit of each reading, as the log writes it."""


@cache
def _automata() -> tuple[ActionAutomaton, ...]:
    return tuple(automata().values())


def automaton_of(outcome: ActionOutcome) -> ActionAutomaton | None:
    """The action automaton that produced `outcome`: it has its final state and every state it ran, and
    (where several do: a pick with the gripper and one with suction share their states) it takes most of
    the results the primitives gave."""
    ran = {r.state for r in outcome.steps}
    candidates = [a for a in _automata() if outcome.final_state in a.finals and ran <= set(a.states)]
    if not candidates:
        return None
    # A state that runs several primitives answers only its last result: count the results each takes.
    return max(candidates, key=lambda a: sum(_takes(a, r) for r in outcome.steps))


def _takes(a: ActionAutomaton, r: PrimitiveRecord) -> bool:
    try:
        a.next(r.state, r.result)
    except ActionError:
        return False
    return True


def can_succeed(a: ActionAutomaton) -> set[str]:
    """The states from which a final state without a pathological outcome can still be reached."""
    good = {s for s, f in a.finals.items() if f.pathological is None}
    edges = [(s, t) for src, _, t in a.transitions for s in (a.states if src == ANY else (src,))]
    grew = True
    while grew:
        grew = False
        for s, t in edges:
            if t in good and s not in good:
                good.add(s)
                grew = True
    return good


def decisive(outcome: ActionOutcome) -> PrimitiveRecord | None:
    """The primitive whose result left no way to succeed (the last one when the automaton is unknown)."""
    steps: Sequence[PrimitiveRecord] = outcome.steps
    if not steps:
        return None
    a = automaton_of(outcome)
    if a is not None:
        good = can_succeed(a)
        for r in steps:
            try:
                after = a.next(r.state, r.result)
            except ActionError:
                continue
            if r.state in good and after not in good:
                return r
    return steps[-1]


def reading(name: str, value: float) -> str:
    unit = UNITS.get(name, "")
    return f"{name} {value:.3g}{' ' + unit if unit else ''}"


def explain(outcome: ActionOutcome | None) -> str:
    """Why an action failed, in its own terms: how it ended, the primitive that decided it and what the
    sensors read then ("" for an action that did not fail)."""
    if outcome is None or outcome.pathological is None:
        return ""
    text = f"{outcome.kind} ended {outcome.event} (final state {outcome.final_state or '?'})"
    r = decisive(outcome)
    if r is None:
        return text + ": no primitive ran"
    readings = ", ".join(reading(k, v) for k, v in r.readings.items() if abs(v) >= 5e-4)
    return (
        f"{text}: primitive {r.primitive} in state {r.state} gave {r.result!r} at {r.time:.2f} s; "
        f"read {readings or 'nothing'}"
    )
