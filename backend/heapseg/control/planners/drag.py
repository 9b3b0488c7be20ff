"""The suction drag: a flat pushed by the suction tool sealed on it at its seal point (rule 9), planned.

The cup seals where the suction planner would (`plan_suction`); the flat then slides along a direction near
the asked one for as long as it takes to come off what it lies on and leave `separation` free around it,
short of running into anything and inside the walls: the push planner's path (`slide.slide_path`), without a
blade (nothing comes down beside the flat). Score: the seal's, times the push's separation, clean path and
turn factors.
"""

from __future__ import annotations

import numpy as np

from heapseg.control.planners.clearance import unit_axes
from heapseg.control.planners.params import PlannerParams
from heapseg.control.planners.plans import Push, PushPlan, Rejection, SuctionPlan, Vec2
from heapseg.control.planners.push import SHOVE_FACTOR, directions_around
from heapseg.control.planners.scene import PlanningScene, Target
from heapseg.control.planners.slide import slide_path
from heapseg.control.planners.suction import plan_suction
from heapseg.vocabulary import Tool


def plan_drag(
    scene: PlanningScene, region_id: int, direction: Vec2 | None = None, seals: SuctionPlan | None = None
) -> PushPlan:
    """The best suction drag of region `region_id` along `direction` or near it (any way when None);
    `seals`: the suction planner's answer for the region, if made already."""
    p: PlannerParams = scene.params
    seals = seals if seals is not None else plan_suction(scene, region_id)
    seal = seals.best
    no_seal = _rejection(seals.why_not)
    target = drag_target(scene, region_id)
    angles, turns = directions_around(direction, p.push_turns_deg, p.push_directions)
    u_ax, _ = unit_axes(angles)
    length, separation, room, clean, _free = slide_path(scene, target, u_ax)
    f_sep = 0.3 + 0.7 * np.clip(separation / p.separation, 0.0, 1.0)
    f_clean = np.where(clean, 1.0, SHOVE_FACTOR)
    f_turn = 0.3 + 0.35 * (1.0 + np.cos(np.radians(turns)))
    seal_score = seal.score if seal is not None else 0.0
    score = np.where(room, f_sep * f_clean * f_turn * seal_score, 0.0)
    r = scene.hand.cup_radius
    point = seal.point if seal is not None else tuple(float(v) for v in target.region.centroid)
    square = ((-r, -r), (r, -r), (r, r), (-r, r))
    candidates = []
    for d in range(len(u_ax)):
        u = (float(u_ax[d, 0]), float(u_ax[d, 1]))
        go = float(length[d])
        end = (point[0] + u[0] * go, point[1] + u[1] * go)
        why = None
        if seal is None:
            why = no_seal
        elif not room[d]:
            why = Rejection.NO_ROOM
        candidates.append(
            Push(
                direction=u,
                contact=(point[0], point[1], point[2]),
                descent=(point[0], point[1], point[2]),
                length=go,
                travel=go,
                separation=float(separation[d]),
                clean=bool(clean[d]),
                blade=(
                    tuple((point[0] + a, point[1] + b) for a, b in square),
                    tuple((end[0] + a, end[1] + b) for a, b in square),
                ),
                moved=(),
                score=float(score[d]) if why is None else 0.0,
                rejection=why,
            )
        )
    candidates.sort(key=lambda c: (c.rejection is not None, -c.score))
    best = candidates[0] if candidates and candidates[0].feasible else None
    return PushPlan(region_id, best, tuple(candidates), Tool.SUCTION)


def drag_target(scene: PlanningScene, region_id: int) -> Target:
    """Region `region_id` as a drag moves it: the height map as far round it as its longest path reaches,
    with the free space at its end (the cup is sealed on it: no approach)."""
    p = scene.params
    return scene.target(region_id, p.max_push + p.separation + 0.01)


def _rejection(why: str) -> Rejection:
    """The suction planner's reason as a `Rejection` (the cup overhanging when it gave none)."""
    try:
        return Rejection(why)
    except ValueError:
        return Rejection.CUP_OVERHANGS
