"""Manipulation actions built hierarchically from primitives under contact-sensor supervision."""

from heapseg.actions.automaton import ActionAutomaton, ActionError, Final
from heapseg.actions.outcome import ActionOutcome, StepRecord
from heapseg.actions.params import STRATEGY_1, ActionParams
from heapseg.actions.runner import ActionRunner, automata

__all__ = [
    "STRATEGY_1",
    "ActionAutomaton",
    "ActionError",
    "ActionOutcome",
    "ActionParams",
    "ActionRunner",
    "Final",
    "StepRecord",
    "automata",
]
