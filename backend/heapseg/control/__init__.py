"""Control: the NDFSA engine, strategy files (``heapseg-strategy/1``) and their verifier. No MuJoCo here.

Public API::

    load_strategy(path) -> Strategy           # the one loader; StrategyError on any problem
    parse_strategy(text, path) -> Strategy
    Engine(strategy, seed).decide(obs) -> Decision; .advance(decision, next_state, obs)
    Engine.snapshot() / .restore(snap) / .diagram()
    verify(strategy) -> VerifyReport; verify_command(path) -> int
    ACTIONS, register(ActionSpec(...))        # the action catalogue (`heapseg.control.catalogue`)
    RULES                                     # the paper's rules with their behaviour
"""

from heapseg.control.catalogue import ACTIONS, ActionSpec, register
from heapseg.control.diagram import Diagram, DiagramEdge, DiagramState, diagram
from heapseg.control.engine import Engine, EngineError
from heapseg.control.guards import Guard, GuardError, Namespace, parse_guard
from heapseg.control.loader import load_strategy, parse_strategy
from heapseg.control.model import (
    ActionRequest,
    Alternative,
    Decision,
    Observation,
    RegionInfo,
    StateSpec,
    Strategy,
    Transition,
)
from heapseg.control.rules import RULES, RuleConfig, RuleSpec
from heapseg.control.verify import Check, VerifyReport, verify, verify_command

__all__ = [
    "ACTIONS",
    "RULES",
    "ActionRequest",
    "ActionSpec",
    "Alternative",
    "Check",
    "Decision",
    "Diagram",
    "DiagramEdge",
    "DiagramState",
    "Engine",
    "EngineError",
    "Guard",
    "GuardError",
    "Namespace",
    "Observation",
    "RegionInfo",
    "RuleConfig",
    "RuleSpec",
    "StateSpec",
    "Strategy",
    "Transition",
    "VerifyReport",
    "diagram",
    "load_strategy",
    "parse_guard",
    "parse_strategy",
    "register",
    "verify",
    "verify_command",
]
