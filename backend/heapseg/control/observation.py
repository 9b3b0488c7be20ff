"""What the runner observes and what the engine asks it for: the regions of a Look, the observation after an
action, the concrete action request.

Frozen dataclasses with read-only mappings; no strategy or guard in them, so that the rules and the request
builders read them without the strategy model. Coordinates are in the tray frame (metres, origin at the
centre of the tray surface, z up).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from heapseg.control.planners.planner import Plan, Planner

Vec3 = tuple[float, float, float]


def frozen_map(data: Mapping[str, Any] | None = None) -> Mapping[str, Any]:
    """A read-only copy of a mapping."""
    return MappingProxyType(dict(data or {}))


@dataclass(frozen=True)
class RegionInfo:
    """One visible surface region of the current Look."""

    id: int
    shape: str
    """A `heapseg.vocabulary.Shape`: flat | box | tube."""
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
    planner: Planner | None = field(default=None, compare=False, repr=False)
    """The planners on this Look's range image (None: no image, e.g. a scripted world: requests are aimed
    at the regions' centroids and boxes, as the Look measured them)."""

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
    """Grasp yaw for the gripper (the fingers' length; the jaws close across it)."""
    opening: float | None = None
    """A planned grasp: how far the jaws open before the descent (None: the region's W and a margin)."""
    tip_z: float | None = None
    """A planned grasp: the fingertips' height at the bottom of the descent."""
    normal: Vec3 | None = None
    """A planned seal: the surface's normal at `point`."""
    descent: Vec3 | None = None
    """A planned edge push: where the blade's centre comes down (z: its lower edge at the bottom)."""
    travel: float | None = None
    """A planned edge push: how far the blade translates from `descent` (to the object, then `distance`)."""
    rolls: bool = False
    """A planned roll (`control.planners.roll`): the pusher comes down on a tube's top, not behind it."""
    notes: tuple[str, ...] = ()
    """Which rules shaped the request, for the trace."""
    plan: Plan | None = field(default=None, compare=False, repr=False)
    """The plan the request follows, with the candidates weighed (for the trace and the page)."""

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
            "opening",
            "tip_z",
            "normal",
            "descent",
            "travel",
        ):
            value = getattr(self, key)
            if value is not None:
                out[key] = list(value) if isinstance(value, tuple) else value
        if self.rolls:
            out["rolls"] = True
        out["notes"] = list(self.notes)
        return out
