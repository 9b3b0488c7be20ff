"""What one step of an episode did, and why: a line of the trace."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from heapseg.actions.outcome import ActionOutcome
from heapseg.control.model import ActionRequest, Decision
from heapseg.control.planners.drawing import plan_record, shapes_of
from heapseg.perception.look import LookResult


@dataclass(frozen=True, eq=False)
class StepRecord:
    """One automaton transition: the decision, the action and its primitives, the Look after it."""

    index: int
    state_before: str
    decision: Decision
    request: ActionRequest
    outcome: ActionOutcome | None
    """None for a look or a stop (no manipulation)."""
    look: LookResult | None
    """The Look after the action (None after a stop)."""
    state_after: str
    pathological: str | None
    expected: bool
    """Whether the automaton declared `state_after` as a possible outcome of the transition."""
    sensors: dict[str, float]
    sim_time: float
    wall_ms: float
    look_ms: float = 0.0
    """Wall time of the Look after the action (park, sense, perceive), included in `wall_ms`."""

    def to_json(self) -> dict[str, Any]:
        d = self.decision
        return {
            "step": self.index,
            "state": self.state_before,
            "transition": None
            if d.transition is None
            else {"index": d.transition.index, "label": d.transition.label, "note": d.transition.note},
            "why": d.reason,
            "guard_values": {k: _plain(v) for k, v in d.guard_values.items()},
            "alternatives": [
                {
                    "index": a.transition,
                    "label": a.label,
                    "enabled": a.enabled,
                    "reason": a.reason,
                    "weighed": a.weighed,
                }
                for a in d.alternatives
            ],
            "action": self.request.to_dict(),
            "plan": None if self.request.plan is None else plan_record(self.request.plan),
            "outcome": None if self.outcome is None else self.outcome.to_dict(),
            "pathological": self.pathological,
            "next_state": self.state_after,
            "expected": self.expected,
            "sensors": self.sensors,
            "scene_state": None if self.look is None else self.look.state.value,
            "digraph": None
            if self.look is None
            else {
                "vertices": [{"id": r.id, "shape": str(r.shape)} for r in self.look.regions],
                "edges": [[int(u), int(v)] for u, v in sorted(self.look.graph.edges)],
            },
            "sim_time": round(self.sim_time, 4),
            "wall_ms": round(self.wall_ms, 2),
            "look_ms": round(self.look_ms, 2),
        }


def _plain(v: object) -> object:
    if isinstance(v, float | int | str | bool) or v is None:
        return v
    return str(v)


def plan_shapes(request: ActionRequest) -> list[dict[str, Any]]:
    """What to draw of the plan `request` follows, before it runs: tray-frame shapes (metres) with a kind
    (point, points, polygon, path), a label and whether they are the chosen plan's or a rejected
    candidate's (its reason in the label); [] for an action with no plan (a look, a shake, no range image)."""
    return [] if request.plan is None else [s.to_json() for s in shapes_of(request.plan)]
