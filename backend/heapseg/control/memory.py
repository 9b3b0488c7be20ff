"""What the engine remembers between decisions, as the rules and the request builders read it: the previous
action, the tool last fetched from the rack, and the acquisitions and displacements that failed since the last
one that did not."""

from __future__ import annotations

import math
from dataclasses import dataclass

from heapseg.control.observation import RegionInfo, Vec3
from heapseg.vocabulary import Role


@dataclass(frozen=True)
class LastAction:
    """What the engine remembers of the previous targeted action."""

    kind: str
    target: int | None
    centroid: Vec3 | None
    tool: str | None


@dataclass(frozen=True)
class Context:
    """The engine's memory at a decision."""

    state: str
    repeats: int
    last: LastAction | None
    """The previous action other than look and stop."""
    last_tool: str | None
    """The last tool from the rack (suction, push_tool) a pick, push or get_tool asked for."""
    failed_picks: tuple[LastAction, ...] = ()
    """Every pick that led to unable_to_pick (or dropped its object back onto the heap) since the last pick
    that did not (oldest first)."""
    failed_pushes: tuple[LastAction, ...] = ()
    """Every push that led to unable_to_push since the last push that did not (oldest first)."""

    @property
    def failed_pick(self) -> LastAction | None:
        """The most recent of `failed_picks` (the pick that led to unable_to_pick, in that state)."""
        return self.failed_picks[-1] if self.failed_picks else None

    def failures(self, role: Role) -> tuple[LastAction, ...]:
        """The failed actions an action of `role` recovers from: acquisitions after failed picks,
        displacements after failed pushes (none for the others)."""
        if role is Role.ACQUISITION:
            return self.failed_picks
        if role is Role.LOCAL_DISPLACEMENT:
            return self.failed_pushes
        return ()


def same_target(region: RegionInfo, last: LastAction | None, tolerance: float) -> bool:
    """Whether `region` is the object `last` acted on (by centroid within `tolerance`, else by id)."""
    if last is None or last.target is None:
        return False
    if last.centroid is not None:
        return math.dist(region.centroid, last.centroid) <= tolerance
    return region.id == last.target


def nearest_first(regions: list[RegionInfo], last: LastAction | None) -> list[RegionInfo]:
    """`regions` nearest to where `last` acted first (stable): of several regions within the tolerance of a
    remembered target, the nearest is that object."""
    if last is None or last.centroid is None:
        return regions
    where = last.centroid
    return sorted(regions, key=lambda r: math.dist(r.centroid, where))
