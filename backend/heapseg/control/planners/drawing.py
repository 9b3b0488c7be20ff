"""A plan as drawable geometry and as a trace record: what the page shows before the action runs.

Shapes are tray-frame points with a kind and a label (the page projects them into the range image and the
3D view without knowing what made them): the chosen grasp's finger footprints, the seal point and the cup's
rim, the pusher where it comes down and where it stops, the push path and the object's outline after it;
and one representative of each reason candidates were rejected for, labelled with it.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, Literal, TypeVar

from heapseg.control.planners.plans import (
    Grasp,
    GraspPlan,
    Polygon,
    Push,
    PushPlan,
    Rejection,
    Seal,
    SuctionPlan,
    Vec3,
)

ShapeKind = Literal["point", "points", "polygon", "path"]
C = TypeVar("C", Grasp, Seal, Push)
CUP_RIM_POINTS = 16
"""Corners of the polygon that draws the cup's rim."""


@dataclass(frozen=True)
class PlanShape:
    """One drawable part of a plan: tray-frame points (metres), a kind and a label."""

    kind: ShapeKind
    label: str
    points: tuple[Vec3, ...]
    chosen: bool = True
    """Part of the chosen plan (False: a rejected candidate, drawn faintly)."""

    def to_json(self) -> dict[str, Any]:
        return {
            "kind": self.kind,
            "label": self.label,
            "points": [[round(v, 4) for v in p] for p in self.points],
            "chosen": self.chosen,
        }


def _at(polygon: Polygon, z: float) -> tuple[Vec3, ...]:
    return tuple((float(x), float(y), float(z)) for x, y in polygon)


def _first_of_each_reason(candidates: Iterable[C]) -> list[C]:
    """The first rejected candidate of each reason (the planners list the natural one first)."""
    seen: set[Rejection] = set()
    out = []
    for c in candidates:
        if c.rejection is not None and c.rejection not in seen:
            seen.add(c.rejection)
            out.append(c)
    return out


def grasp_shapes(plan: GraspPlan) -> tuple[PlanShape, ...]:
    shapes: list[PlanShape] = []
    if (g := plan.best) is not None:
        label = f"finger (grasp {g.yaw_deg:.0f} deg, open {g.opening * 100:.1f} cm, score {g.score:.2f})"
        shapes += [PlanShape("polygon", label, _at(f, g.tip_z)) for f in g.fingers]
        shapes.append(PlanShape("point", "grasp centre", ((g.centre[0], g.centre[1], g.tip_z),)))
    for c in _first_of_each_reason(plan.candidates):
        shapes += [
            PlanShape("polygon", f"rejected: {c.rejection}", _at(f, c.tip_z), False) for f in c.fingers
        ]
    return tuple(shapes)


def _rim(centre: Vec3, radius: float) -> tuple[Vec3, ...]:
    x, y, z = centre
    return tuple(
        (x + radius * math.cos(a), y + radius * math.sin(a), z)
        for a in (2 * math.pi * k / CUP_RIM_POINTS for k in range(CUP_RIM_POINTS))
    )


def seal_shapes(plan: SuctionPlan) -> tuple[PlanShape, ...]:
    shapes: list[PlanShape] = []
    if (s := plan.best) is not None:
        shapes.append(PlanShape("point", f"seal point (seal {s.seal:.2f}, score {s.score:.2f})", (s.point,)))
        shapes.append(PlanShape("polygon", "cup rim", _rim(s.point, s.cup_radius)))
    for c in _first_of_each_reason(plan.candidates):
        shapes.append(PlanShape("point", f"rejected: {c.rejection}", (c.point,), False))
    return tuple(shapes)


def push_shapes(plan: PushPlan) -> tuple[PlanShape, ...]:
    shapes: list[PlanShape] = []
    if (p := plan.best) is not None:
        z = p.descent[2]
        shapes += [
            PlanShape("polygon", f"{plan.tool} comes down", _at(p.blade[0], z)),
            PlanShape("polygon", f"{plan.tool} stops", _at(p.blade[1], z)),
            PlanShape("path", f"push path {p.length * 100:.1f} cm (score {p.score:.2f})", (p.descent, p.end)),
            PlanShape("point", "contact", (p.contact,)),
            PlanShape("polygon", "object after the push", _at(p.moved, p.contact[2])),
        ]
    for c in _first_of_each_reason(plan.candidates):
        shapes.append(PlanShape("polygon", f"rejected: {c.rejection}", _at(c.blade[0], c.descent[2]), False))
    return tuple(shapes)


def shapes_of(plan: GraspPlan | SuctionPlan | PushPlan) -> tuple[PlanShape, ...]:
    """What to draw of `plan`: the chosen candidate's parts and one rejected candidate of each reason."""
    if isinstance(plan, GraspPlan):
        return grasp_shapes(plan)
    if isinstance(plan, SuctionPlan):
        return seal_shapes(plan)
    return push_shapes(plan)


def plan_record(plan: GraspPlan | SuctionPlan | PushPlan) -> dict[str, Any]:
    """`plan` for the trace: its JSON with the shapes to draw."""
    return {**plan.to_json(), "shapes": [s.to_json() for s in shapes_of(plan)]}
