"""What an action reports: its outcome event, the pathological state it detected, the sensor readings."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from heapseg.control.model import frozen_map


@dataclass(frozen=True)
class PrimitiveRecord:
    """One primitive executed by an action automaton."""

    primitive: str
    state: str
    """The action automaton's state the primitive ran in."""
    time: float
    """Simulation time when the primitive ended, seconds."""
    result: str
    """The primitive's result: the label of the transition taken."""
    readings: Mapping[str, float] = field(default_factory=lambda: frozen_map())

    def to_dict(self) -> dict[str, Any]:
        return {
            "primitive": self.primitive,
            "state": self.state,
            "time": self.time,
            "result": self.result,
            "readings": dict(self.readings),
        }


@dataclass(frozen=True)
class ActionOutcome:
    """The result of one action, as the runner receives it."""

    kind: str
    """The action: look, pick, push, shake, get_tool, release_tool, place, stop."""
    event: str
    """Outcome event: picked, refused, slipped, no_contact, leak, collision, dropped, pushed, blocked, shaken,
    parked, got_tool, released, unreachable, damaged, tool_lost, ..."""
    pathological: str | None
    """The pathological state detected from sensor readings, or None."""
    readings: Mapping[str, float]
    """The latest sensor readings (wrist_force, wrist_torque, jaw_force_left, jaw_force_right, opening,
    vacuum, weight)."""
    measured: Mapping[str, float]
    """What the action measured: weight (N), mass (kg), width (m, the refined size), pushed (m), ..."""
    steps: tuple[PrimitiveRecord, ...]
    sim_seconds: float
    tool: str
    """The tool held afterwards: gripper (bare), suction, push_tool."""
    final_state: str = ""
    """The action automaton's final state."""

    @property
    def ok(self) -> bool:
        return self.pathological is None

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "event": self.event,
            "pathological": self.pathological,
            "readings": dict(self.readings),
            "measured": dict(self.measured),
            "steps": [s.to_dict() for s in self.steps],
            "sim_seconds": self.sim_seconds,
            "tool": self.tool,
            "final_state": self.final_state,
        }
