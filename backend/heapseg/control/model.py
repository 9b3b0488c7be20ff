"""Neutral data of the control layer: the strategy, what the runner observes, what the engine asks for.

All frozen dataclasses; mappings inside them are read-only views. The observation side (`RegionInfo`,
`Observation`, `ActionRequest`) lives in `heapseg.control.observation` and is re-exported here.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from heapseg.control.guards import Guard, Value
from heapseg.control.observation import ActionRequest, Observation, RegionInfo, Vec3, frozen_map
from heapseg.control.rules import RuleConfig
from heapseg.control.vocabulary import StateKind

__all__ = [
    "ActionRequest",
    "Alternative",
    "Decision",
    "Observation",
    "RegionInfo",
    "StateSpec",
    "Strategy",
    "Transition",
    "Vec3",
    "frozen_map",
]


@dataclass(frozen=True)
class StateSpec:
    """One automaton state."""

    name: str
    kind: str
    """start | scene | pathological | goal | stopped."""
    note: str = ""
    declared: bool = True
    """False for states the loader added (scene states, pathological states an action can produce)."""
    line: int | None = None


@dataclass(frozen=True)
class Transition:
    """From a state, perform an action, lead to one of `targets`."""

    index: int
    """Position among the expanded transitions (the decision's id for it)."""
    source: str
    action: str
    args: Mapping[str, Value]
    when: Guard | None
    priority: float
    targets: tuple[str, ...]
    explicit_to: bool
    """Whether the file narrowed ``to:``; else the action's default outcomes."""
    note: str = ""
    line: int | None = None
    field: str = ""
    """Where in the file, e.g. ``transitions[3]`` (the entry it was expanded from)."""
    name: str = ""
    """The file's optional ``name:`` for the entry (unique in the file)."""

    @property
    def title(self) -> str:
        """What the page calls it: its ``name``, else its ``note``, else its label. Every copy of an entry
        expanded from a group or a list of states has the same title."""
        return self.name or self.note or self.label

    @property
    def label(self) -> str:
        """Short text for diagrams and traces: ``pick(target=topmost) [guard]``."""
        args = ", ".join(f"{k}={v}" for k, v in self.args.items())
        text = f"{self.action}({args})" if args else self.action
        if self.when is not None:
            text += f" [{self.when.text}]"
        return text


@dataclass(frozen=True)
class Strategy:
    """A loaded ``heapseg-strategy/1`` file."""

    path: str
    name: str
    description: str
    initial: str
    goal: str
    choice: str
    """priority | random."""
    seed: int
    params: Mapping[str, Value]
    rules: Mapping[str, RuleConfig]
    """Every registered rule, enabled or not, with defaults filled in."""
    states: Mapping[str, StateSpec]
    transitions: tuple[Transition, ...]
    source: str = field(default="", repr=False, compare=False)
    """The file's text as loaded ('' for a strategy built in code): what the workbench's editor shows."""

    def rule(self, name: str) -> RuleConfig | None:
        """The rule's configuration when it is enabled, else None."""
        cfg = self.rules.get(name)
        return cfg if cfg is not None and cfg.enabled else None

    def copies(self, transition: int) -> tuple[int, ...]:
        """The indices of every transition expanded from the same file entry as `transition` (itself
        included): one ``from: "@any"`` entry is a transition per state."""
        entry = next((t.field for t in self.transitions if t.index == transition), None)
        if not entry:
            return (transition,)
        return tuple(t.index for t in self.transitions if t.field == entry)

    def outgoing(self, state: str) -> tuple[Transition, ...]:
        return tuple(t for t in self.transitions if t.source == state)

    def is_terminal(self, state: str) -> bool:
        """Stopped states end a run; the goal ends it too when it has no outgoing transition."""
        spec = self.states[state]
        return spec.kind == StateKind.STOPPED or (spec.kind == StateKind.GOAL and not self.outgoing(state))


@dataclass(frozen=True)
class Alternative:
    """One outgoing transition of the current state at a decision, enabled or not."""

    transition: int
    label: str
    enabled: bool
    reason: str
    """Why it is disabled ('' when enabled)."""
    guard_values: Mapping[str, Value]
    request: ActionRequest | None
    weighed: bool = True
    """False: a priority choice took a transition before this one, whose request was never resolved (so
    whether it was enabled is not known; `enabled` is False)."""


@dataclass(frozen=True)
class Decision:
    """The engine's choice in one state."""

    step: int
    state: str
    transition: Transition | None
    """None when nothing was enabled: the request is then a (fatal) stop; the runner ends the run (advance
    into a stopped state if the strategy has one)."""
    request: ActionRequest
    guard_values: Mapping[str, Value]
    """The values the chosen transition's guard read: why it fired."""
    alternatives: tuple[Alternative, ...]
    choice: str
    """priority | random | none."""
    reason: str

    @property
    def targets(self) -> tuple[str, ...]:
        return self.transition.targets if self.transition is not None else ()
