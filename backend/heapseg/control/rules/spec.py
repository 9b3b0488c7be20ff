"""A rule of the paper as data and behaviour: its name, number, parameters and texts, and the hooks through
which the resolver, the engine, the loader and the verifier apply it.

Every hook is optional and acts at one point; a rule acts only on the action kinds that consult it
(`heapseg.control.catalogue.ActionSpec.rules`), and only when the strategy switches it on:

``candidates``
    Narrow the regions an action may target (rules 4, 7).
``order``
    Order them; the first rule that orders wins (rules 2, 8).
``prefer``
    Move some regions first (rule 4: push what the pick failed on).
``exclude``
    Drop the regions the rule forbids, with the reason when none is left (rule 1).
``tool``
    Choose the tool of ``tool: auto``; the first rule that chooses wins (rules 9, 10).
``edge_contact``
    Whether a push with a tool touches the region at its edge, not at its centroid (rule 10).
``allow``
    Disable the alternatives the scene state does not allow yet (rules 5, 6).
``prioritise``
    Among the allowed, disable those another one beats (rule 3).
``bounds``
    For the verifier: whether the rule bounds how often a transition fires in a row (rules 1, 5, 6).
``required_for``
    For the loader: whether a transition makes sense only with the rule on (rule 4).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from heapseg.control.memory import Context
from heapseg.control.observation import Observation, RegionInfo
from heapseg.vocabulary import Role

ParamValue = int | float | bool


@dataclass(frozen=True)
class RuleConfig:
    """A rule as a strategy file configures it (defaults filled in)."""

    name: str
    number: int
    enabled: bool
    params: Mapping[str, ParamValue]


@dataclass(frozen=True)
class Situation:
    """One action kind about to be resolved on one observation: what the target and tool rules see."""

    kind: str
    role: Role
    obs: Observation
    memory: Context
    params: Mapping[str, object]
    """The strategy's parameters."""
    tolerance: float
    """Metres within which two centroids are the same object (rule 1's ``tolerance``)."""
    active: tuple[tuple[RuleSpec, RuleConfig], ...]
    """The enabled rules this kind consults, in the paper's order."""
    args: Mapping[str, object] = field(default_factory=dict)
    """The action's arguments (a transition's, or a user's): what a push asks of its direction."""


class Candidate(Protocol):
    """An alternative at a decision, as the gates see it."""

    @property
    def kind(self) -> str: ...

    @property
    def role(self) -> Role: ...

    @property
    def enabled(self) -> bool:
        """Whether it can fire (its request is resolved to know: a pick's or a push's costs planning)."""
        ...

    @property
    def possible(self) -> bool:
        """Not known to be disabled: what a gate disables, without resolving its request."""
        ...

    def disable(self, reason: str) -> None: ...


Regions = list[RegionInfo]
Narrow = Callable[[RuleConfig, Regions, Situation, list[str]], Regions]
"""(rule, regions, situation, notes to append to) -> the regions kept or reordered."""
Order = Callable[[RuleConfig, Regions, Situation, list[str]], Regions | None]
"""Like `Narrow`; None when the rule does not order for this action."""
Exclude = Callable[[RuleConfig, Regions, Situation, list[str]], tuple[Regions, str]]
"""Like `Narrow`, with the reason the action cannot be made when no region is left."""
ChooseTool = Callable[[RuleConfig, RegionInfo, Situation, list[str]], str | None]
"""(rule, target region, situation, notes) -> the tool, or None when the rule does not choose."""
Gate = Callable[[RuleConfig, str, Mapping[str, int], Sequence[Candidate]], None]
"""(rule, automaton state, counters, the alternatives of the kinds consulting the rule)."""
Bounds = Callable[[str, Role, bool], bool]
"""(source state, role of the action, whether it is targeted) -> whether the rule bounds the transition."""
Requirement = Callable[[str, Role], bool]
"""(source state, role of the action) -> whether the transition needs the rule switched on."""


@dataclass(frozen=True)
class RuleSpec:
    """One rule of the paper, with its behaviour."""

    name: str
    number: int
    params: Mapping[str, ParamValue]
    """Parameter names with their defaults (the type of the default is the parameter's type)."""
    paper: str
    """The rule as the paper states it."""
    effect: str
    """What it does in Heapseg."""
    candidates: Narrow | None = None
    order: Order | None = None
    prefer: Narrow | None = None
    exclude: Exclude | None = None
    tool: ChooseTool | None = None
    edge_contact: Callable[[str], bool] | None = None
    """(tool) -> whether a push with it touches the region's edge."""
    allow: Gate | None = None
    prioritise: Gate | None = None
    bounds: Bounds | None = None
    required_for: Requirement | None = None
