"""The planners on real Looks of shipped scenes (the simulated cell, its sensor and the Look)."""

from __future__ import annotations

import math

import pytest

from heapseg.cell.cell import Cell
from heapseg.control.planners import PlanningScene, Rejection, plan_grasp, plan_push, plan_suction
from heapseg.perception.look import LookResult, perceive
from heapseg.scene import load_scene


def look_at(path: str, seed: int | None = None) -> tuple[PlanningScene, LookResult]:
    with Cell(load_scene(path), seed=seed) as cell:
        image = cell.sense()
    look = perceive(image)
    return PlanningScene.from_look(image, look), look


@pytest.mark.slow
def test_the_box_in_the_tray_corner_is_for_suction_not_the_jaws() -> None:
    """packed-03: a box in the corner, against the far wall and a neighbour, 1.6 cm from the side wall: the
    walls count as obstacles, so there is no grasp at all; its top takes the cup."""
    scene, look = look_at("scenes/families/packed-03.yaml")
    corner = min(look.regions, key=lambda r: math.dist(r.centroid[:2], (0.2435, 0.174)))
    grasp = plan_grasp(scene, corner.id)
    assert grasp.best is None
    # Closing along x, toward the side wall: a finger on (or within the margin of) the wall.
    along_x = [c for c in grasp.candidates if abs(abs(c.yaw_deg) - 90.0) < 1.0]
    assert along_x and all(c.rejection is Rejection.FINGER_ON_WALL for c in along_x)
    assert all(not c.feasible for c in grasp.candidates)
    seal = plan_suction(scene, corner.id)
    assert seal.best is not None and seal.best.seal > 0.8


@pytest.mark.slow
def test_tubes_in_a_raft_are_not_gripped_across_between_their_neighbours() -> None:
    """packed-04: four tubes 1 mm apart; across an inner tube's axis a finger would land on a neighbour."""
    scene, look = look_at("scenes/families/packed-04.yaml")
    inner = min(look.regions, key=lambda r: math.dist(r.centroid[:2], (0.0, 0.0255)))
    plan = plan_grasp(scene, inner.id)
    across = [c for c in plan.candidates if abs((c.yaw_deg - inner.yaw_deg + 90.0) % 180.0 - 90.0) < 1.0]
    assert across and all(c.rejection is Rejection.FINGER_ON_OBJECT for c in across)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_every_region_of_the_paper_heap_gets_an_answer_from_each_planner(seed: int) -> None:
    scene, look = look_at("scenes/paper-heap.yaml", seed)
    ws = scene.heightmap.workspace
    for region in look.regions:
        grasp, seal = plan_grasp(scene, region.id), plan_suction(scene, region.id)
        push = plan_push(scene, region.id, (1.0, 0.0))
        for plan in (grasp, seal, push):
            assert 0.0 <= plan.score <= 1.0
            assert (plan.best is None) == (plan.why_not != "")
        if grasp.best is not None:
            for finger in grasp.best.fingers:
                assert all(ws.x_min <= x <= ws.x_max and ws.y_min <= y <= ws.y_max for x, y in finger)
