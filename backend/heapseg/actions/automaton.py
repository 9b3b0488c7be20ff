"""Action automata as data: states, the primitive each state runs, transitions on primitive results.

Each action is a small deterministic automaton (Tsikos & Bajcsy: an action at one level is an automaton of
simpler actions at the next lower level). States and transitions are plain data (`to_dict` for a browser);
the code of a state (a handler) runs one primitive and returns its result, which picks the transition.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, TypeVar

from heapseg.errors import HeapsegError

ANY = "*"
"""A transition source or result that matches anything (e.g. ``(*, damaged) -> DAMAGED``)."""


class ActionError(HeapsegError):
    """An action automaton is malformed or reached a result it has no transition for."""


@dataclass(frozen=True)
class FinalState:
    """A final state: the action's outcome event and the pathological state it signals (or None)."""

    event: str
    pathological: str | None = None

    def __post_init__(self) -> None:
        # A plain string, as traces and strategy files spell the state (callers may pass the enum).
        if self.pathological is not None:
            object.__setattr__(self, "pathological", str(self.pathological))


@dataclass(frozen=True)
class ActionAutomaton:
    name: str
    initial: str
    states: Mapping[str, str]
    """Non-final state -> the primitive (or sub-action) it runs."""
    transitions: tuple[tuple[str, str, str], ...]
    """(source, result, target); source or result may be `ANY`."""
    finals: Mapping[str, FinalState]

    def __post_init__(self) -> None:
        names = set(self.states) | set(self.finals)
        if self.initial not in self.states:
            raise ActionError(f"{self.name}: initial state {self.initial!r} is not a state")
        for src, _, dst in self.transitions:
            if (src != ANY and src not in self.states) or dst not in names:
                raise ActionError(f"{self.name}: bad transition {src} -> {dst}")

    def next(self, state: str, result: str) -> str:
        """The target on `result` in `state`. The most specific transition wins, the result before the
        source: (state, result), then (ANY, result), then (state, ANY), then (ANY, ANY); file order among
        equals. So ``(ANY, damaged) -> DAMAGED`` holds in a state whose other results all go one way."""
        for wanted in ((state, result), (ANY, result), (state, ANY), (ANY, ANY)):
            for src, res, dst in self.transitions:
                if (src, res) == wanted:
                    return dst
        raise ActionError(f"{self.name}: no transition from {state!r} on {result!r}")

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "initial": self.initial,
            "states": [{"name": s, "primitive": p} for s, p in self.states.items()],
            "finals": [
                {"name": s, "event": f.event, "pathological": f.pathological} for s, f in self.finals.items()
            ],
            "transitions": [{"from": s, "on": r, "to": t} for s, r, t in self.transitions],
        }


C = TypeVar("C")


def run(
    auto: ActionAutomaton, handlers: Mapping[str, Callable[[C], str]], ctx: C, max_steps: int = 64
) -> str:
    """Run from the initial state to a final one; return the final state's name."""
    state = auto.initial
    for _ in range(max_steps):
        if state in auto.finals:
            return state
        handler = handlers.get(state)
        if handler is None:
            raise ActionError(f"{auto.name}: no handler for state {state!r}")
        setattr(ctx, "state", state)  # noqa: B010 (handlers record the state their primitives ran in)
        result = handler(ctx)
        state = auto.next(state, result)
    raise ActionError(f"{auto.name}: no final state after {max_steps} steps")
