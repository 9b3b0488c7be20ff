"""Neutral data of the control layer: the strategy, what the runner observes, what the engine asks for.

All frozen dataclasses; mappings inside them are read-only views. Coordinates are in the tray frame (metres,
origin at the centre of the tray surface, z up).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

from heapseg.control.guards import Guard, Value
from heapseg.control.rules import RuleConfig

Vec3 = tuple[float, float, float]


def frozen_map(data: Mapping[str, Any] | None = None) -> Mapping[str, Any]:
    """A read-only copy of a mapping."""
    return MappingProxyType(dict(data or {}))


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

    def rule(self, name: str) -> RuleConfig | None:
        """The rule's configuration when it is enabled, else None."""
        cfg = self.rules.get(name)
        return cfg if cfg is not None and cfg.enabled else None

    def outgoing(self, state: str) -> tuple[Transition, ...]:
        return tuple(t for t in self.transitions if t.source == state)

    @property
    def stopped_states(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.states.values() if s.kind == "stopped")

    def is_terminal(self, state: str) -> bool:
        """Stopped states end a run; the goal ends it too when it has no outgoing transition."""
        spec = self.states[state]
        return spec.kind == "stopped" or (spec.kind == "goal" and not self.outgoing(state))


@dataclass(frozen=True)
class RegionInfo:
    """One visible surface region of the current Look."""

    id: int
    shape: str
    """flat | box | tube."""
    centroid: Vec3
    """Centre of gravity of the visible surface segment."""
    size: Vec3
    """(L, W, H) of the smallest bounding parallelepiped; L along yaw, H vertical."""
    yaw_deg: float = 0.0
    normal: Vec3 = (0.0, 0.0, 1.0)
    topmost: bool = True
    partially_visible: bool = False
    graspable: bool = True


@dataclass(frozen=True)
class Observation:
    """What the runner tells the engine after a Look (and after the action before it)."""

    scene: str | None
    """The perceived scene state, or None before the first Look."""
    regions: tuple[RegionInfo, ...] = ()
    edges: tuple[tuple[int, int], ...] = ()
    """(u, v): region u is on top of region v."""
    outcome: str = "none"
    sensors: Mapping[str, float] = field(default_factory=lambda: frozen_map())
    tool: str = "none"
    workspace: tuple[float, float] | None = None
    """Half sizes (x, y) of the tray floor inside its walls, m: the cell's geometry, which pushes must respect
    (None: not known, no wall is taken into account)."""

    @staticmethod
    def initial() -> Observation:
        """Before anything was seen or done."""
        return Observation(scene=None)


@dataclass(frozen=True)
class ActionRequest:
    """A concrete action for the runner, with the engine's arguments resolved."""

    kind: str
    tool: str | None = None
    target_region: int | None = None
    target_centroid: Vec3 | None = None
    """The target region's visible centroid (how the engine recognises the same object later)."""
    point: Vec3 | None = None
    """Where to apply the tool (pick: suction point or grasp centre; push: contact point)."""
    direction: tuple[float, float] | None = None
    """Push direction, unit vector in the tray's xy plane."""
    distance: float | None = None
    amplitude: float | None = None
    frequency: float | None = None
    duration: float | None = None
    yaw_deg: float | None = None
    """Grasp yaw for the gripper (the region's yaw: close across W)."""
    notes: tuple[str, ...] = ()
    """Which rules shaped the request, for the trace."""

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind}
        for key in (
            "tool",
            "target_region",
            "target_centroid",
            "point",
            "direction",
            "distance",
            "amplitude",
            "frequency",
            "duration",
            "yaw_deg",
        ):
            value = getattr(self, key)
            if value is not None:
                out[key] = list(value) if isinstance(value, tuple) else value
        out["notes"] = list(self.notes)
        return out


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
