"""What the planners return: a chosen plan (or none) and every candidate they weighed, each with why not.

A plan carries what the request builder needs (points, yaw, opening, depth, direction, length) and what the
page draws (footprints as polygons in the tray plane, the seal disc, the push path). `score` is an estimate
of the chance of success in [0, 1], built the same way by every planner (a product of factors, each 1 when
that aspect is as good as it gets), so a tool choice can compare a grasp, a seal and a push.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from enum import StrEnum
from functools import cached_property
from typing import Any

from heapseg.errors import HeapsegError
from heapseg.vocabulary import Tool

Vec2 = tuple[float, float]
Vec3 = tuple[float, float, float]
Polygon = tuple[Vec2, ...]
"""Corners in the tray plane, metres, in order around the shape."""


class PlanningError(HeapsegError):
    """A planner was asked about something the Look does not hold (names what and which)."""


MAX_SCORE = 1.0
"""Every planner's score lies in [0, MAX_SCORE]: a product of factors that are each at most 1. What a plan
not made yet can promise (the rules skip a tool whose plan could not change their choice)."""


class Rejection(StrEnum):
    """Why a candidate was not chosen (its value is a short sentence for traces and the page)."""

    TOO_THIN = "too thin: the fingertips cannot get below its top"
    TOO_WIDE = "wider than the jaws open"
    MISSES = "the fingers' span would miss the object"
    CORNER = "the jaws would close on a corner, not on two faces"
    FINGER_ON_OBJECT = "a finger would land on another object"
    FINGER_ON_WALL = "a finger would land on or beyond the tray wall"
    PALM_BLOCKED = "the palm would hit a taller object"
    OUT_OF_REACH = "out of the arm's reach"
    CUP_OVERHANGS = "the cup would overhang the region's border or a hole"
    NOT_PLANAR = "the surface under the cup is not planar enough to seal"
    TOO_STEEP = "the surface is tilted too far for the cup"
    CUP_BLOCKED = "something stands higher than the seal around the cup"
    TOO_LOW = "too low for the blade: it would pass over the object"
    NO_CONTACT = "the blade would miss the object"
    BLADE_ON_OBJECT = "no free floor for the blade behind the object"
    BLADE_ON_WALL = "the blade would come down on or beyond the tray wall"
    HAND_BLOCKED = "the hand above the blade would hit a taller object"
    NO_ROOM = "no room to push it: the tray wall is right ahead"
    NO_LANDING = "the pusher does not fit on the tube's back: a wall or an object is behind it"
    NOT_FREED = "the push would not leave it apart: it shoves what is ahead or stays on what it lies on"
    CARRIES = "something lies on it: a push carries that along and leaves nothing apart"


@dataclass(frozen=True)
class Grasp:
    """One gripper grasp: the jaws at `yaw_deg` (the fingers' length; they close along yaw + 90 degrees)."""

    centre: Vec3
    """Between the jaws, in plan; z is the height the grasp depth is measured from (the region's centroid
    height, as `actions.pick` measures it)."""
    yaw_deg: float
    opening: float
    """How far to open the jaws before descending."""
    width: float
    """The object's width between the jaws, as seen."""
    depth: float
    """How far below `centre` z the fingertips go (before the floor clearance)."""
    tip_z: float
    """Height of the fingertips at the bottom of the descent."""
    clearance: float
    """Free distance around the fingers' footprints (to anything higher than the fingertips), metres."""
    fingers: tuple[Polygon, Polygon]
    score: float
    rejection: Rejection | None = None

    @property
    def feasible(self) -> bool:
        return self.rejection is None


@dataclass(frozen=True)
class Seal:
    """One suction seal: the cup's centre on the surface, and the surface's normal there."""

    point: Vec3
    normal: Vec3
    border_distance: float
    """From the seal point to the region's nearest border or hole, metres."""
    flatness: float | None
    """RMS distance of the surface under the cup from its plane, metres (None: not measured, the cup would
    overhang the region there)."""
    tilt_deg: float | None
    seal: float
    """Expected seal in [0, 1]: from the border distance, the flatness and the tilt alone."""
    score: float
    """Expected success of the pick: the seal, and the distance from the visible centroid (torque)."""
    cup_radius: float
    rejection: Rejection | None = None

    @property
    def feasible(self) -> bool:
        return self.rejection is None


@dataclass(frozen=True)
class Push:
    """One edge push with the push tool's blade."""

    direction: Vec2
    """Unit push direction in the tray plane."""
    contact: Vec3
    """Where the blade first meets the object: a point of its seen outline (a border cell of the region and
    the unlabelled edge the Look leaves around it), at the height `actions.push` aims the blade by (12 mm
    above its edge)."""
    descent: Vec3
    """Where the blade's centre comes down (z: the blade's lower edge at the bottom of the descent)."""
    length: float
    """How far the object is moved."""
    travel: float
    """How far the blade translates from `descent`: the setback to the object, then `length`."""
    separation: float
    """Free distance around the object at the end of the push (to anything it could run into), metres."""
    clean: bool
    """Whether the object gets there without running into anything (else it shoves that along)."""
    blade: tuple[Polygon, Polygon]
    """The blade's footprint where it comes down and where it stops."""
    moved: Polygon
    """The object's outline (convex hull of its region) after the push."""
    score: float
    rejection: Rejection | None = None
    rolls: bool = False
    """A roll (`planners.roll`): the pusher comes down on a tube's top and rolls it, not behind an edge."""

    @property
    def feasible(self) -> bool:
        return self.rejection is None

    @property
    def frees(self) -> bool:
        """Whether the object gets clear of everything: a clean path to a place with free space round it."""
        return self.clean and self.separation > 0.0

    @property
    def end(self) -> Vec3:
        x, y, z = self.descent
        return (x + self.direction[0] * self.travel, y + self.direction[1] * self.travel, z)


class _Chosen:
    """What every plan says of itself: the best candidate's score (0 with none) and why there is none."""

    best: Grasp | Seal | Push | None
    candidates: Sequence[Grasp | Seal | Push]

    @property
    def score(self) -> float:
        return self.best.score if self.best is not None else 0.0

    @property
    def why_not(self) -> str:
        return why_not(self.best, self.candidates)


@dataclass(frozen=True)
class GraspPlan(_Chosen):
    """The gripper planner's answer for one region: the best grasp, or none ("no gripper grasp here")."""

    region: int
    best: Grasp | None
    candidates: tuple[Grasp, ...]
    tool: Tool = Tool.GRIPPER

    def to_json(self) -> dict[str, Any]:
        chosen = None
        if (g := self.best) is not None:
            keep = ("centre", "yaw_deg", "opening", "width", "depth", "tip_z", "clearance", "score")
            chosen = {k: _rounded(getattr(g, k)) for k in keep}
        return _plan_json(self, chosen, self.candidates)


@dataclass(frozen=True)
class SuctionPlan(_Chosen):
    """The suction planner's answer: the best seal, and representative candidates (the centroid's, the best
    of each rejection reason, the runners-up)."""

    region: int
    best: Seal | None
    candidates: tuple[Seal, ...]
    rejected_counts: tuple[tuple[Rejection, int], ...]
    """How many of the sampled seal points each reason rejected."""
    tool: Tool = Tool.SUCTION

    @property
    def why_not(self) -> str:  # the sampled seal points' counts, not only the representatives kept
        return why_not(self.best, self.candidates, dict(self.rejected_counts))

    def to_json(self) -> dict[str, Any]:
        chosen = None
        if (s := self.best) is not None:
            keep = ("point", "normal", "border_distance", "flatness", "tilt_deg", "seal", "score")
            chosen = {k: _rounded(getattr(s, k)) for k in keep}
        out = _plan_json(self, chosen, self.candidates)
        out["rejected"] = {str(why): n for why, n in self.rejected_counts}
        return out


@dataclass(frozen=True)
class PushPlan(_Chosen):
    """The push planner's answer: the best edge push, or none."""

    region: int
    best: Push | None
    candidates: tuple[Push, ...]
    tool: Tool = Tool.PUSH_TOOL
    """What pushes: the push tool's blade, the suction cup's side, the gripper's closed fingers."""
    unplanned: Rejection | None = None
    """Why no candidate was made: what rejects every one, known before (`Planner.push`'s `separating`)."""

    @property
    def why_not(self) -> str:
        return str(self.unplanned) if self.unplanned is not None else super().why_not

    @cached_property
    def separating(self) -> PushPlan:
        """This plan kept to the pushes that leave the object apart (a clean path to free space, off what it
        lies on): the best of those, or none; the other feasible candidates are rejected as `NOT_FREED`.
        Made once per plan (the planner keeps its plans; the rules ask several times a decision)."""
        kept = tuple(
            replace(c, rejection=Rejection.NOT_FREED) if c.feasible and not c.frees else c
            for c in self.candidates
        )
        best = max((c for c in kept if c.feasible), key=lambda c: c.score, default=None)
        return PushPlan(self.region, best, kept, self.tool)

    def to_json(self) -> dict[str, Any]:
        chosen = None
        if (p := self.best) is not None:
            keep = ("direction", "contact", "descent", "length", "travel", "separation", "clean", "score")
            chosen = {k: _rounded(getattr(p, k)) for k in keep}
        return _plan_json(self, chosen, self.candidates)


def _rounded(value: object) -> Any:
    if isinstance(value, float):
        return round(value, 4)
    if isinstance(value, tuple):
        return [_rounded(v) for v in value]
    return value


def _plan_json(
    plan: GraspPlan | SuctionPlan | PushPlan,
    chosen: dict[str, Any] | None,
    candidates: Sequence[Grasp | Seal | Push],
) -> dict[str, Any]:
    """A plan for the trace: its tool, region, score, the chosen candidate, why none (when none) and how
    many candidates each reason rejected (`heapseg.control.planners.drawing.plan_record` adds its shapes)."""
    return {
        "tool": str(plan.tool),
        "region": plan.region,
        "score": round(plan.score, 4),
        "chosen": chosen,
        "why_not": plan.why_not,
        "candidates": len(candidates),
        "rejected": rejected_counts(candidates),
    }


def rejected_counts(candidates: Sequence[Grasp | Seal | Push]) -> dict[str, int]:
    """How many of `candidates` each reason rejected."""
    out: dict[str, int] = {}
    for c in candidates:
        if c.rejection is not None:
            out[str(c.rejection)] = out.get(str(c.rejection), 0) + 1
    return out


def why_not(
    best: Grasp | Seal | Push | None,
    candidates: Sequence[Grasp | Seal | Push],
    counts: dict[Rejection, int] | None = None,
) -> str:
    """'' when there is a plan; else the most frequent of `counts`, or the reason of the first candidate:
    the planners list the natural one first (the grasp across W at the centroid, the push as asked)."""
    if best is not None:
        return ""
    if counts:
        return str(max(counts.items(), key=lambda kv: kv[1])[0])
    first = next((c.rejection for c in candidates if c.rejection is not None), None)
    return str(first) if first is not None else "no candidate"
