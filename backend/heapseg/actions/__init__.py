"""Manipulation actions built hierarchically from primitives under contact-sensor supervision."""

from heapseg.actions.automaton import ActionAutomaton, ActionError, FinalState
from heapseg.actions.executor import ActionExecutor, automata
from heapseg.actions.outcome import ActionOutcome, PrimitiveRecord
from heapseg.actions.params import STRATEGY_1, ActionParams

__all__ = [
    "STRATEGY_1",
    "ActionAutomaton",
    "ActionError",
    "ActionExecutor",
    "ActionOutcome",
    "ActionParams",
    "FinalState",
    "PrimitiveRecord",
    "automata",
]
