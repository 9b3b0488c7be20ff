"""The suction planner on staged range images: flattest and farthest from the border, not the centroid."""

from __future__ import annotations

import math
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.control.planners import DEFAULT_HAND, PlanningScene, Rejection, plan_suction
from heapseg.perception.look import perceive
from perception.synthetic import Box, Cylinder, plate, render, rotation

from ._staging import region_at, stage

CUP = DEFAULT_HAND.cup_radius


def holed_plate(hole: tuple[float, float], side: float = 0.025) -> list[Box]:
    """A 20 x 14 cm flat, 4 mm thick, on the tray, with a square hole of `side` centred at `hole` (four
    strips around it): the floor shows through the hole."""
    x0, x1, y0, y1 = -0.10, 0.10, -0.07, 0.07
    hx, hy, h = hole[0], hole[1], side / 2
    t = 0.004
    parts = [
        ((x0, hx - h), (y0, y1)),
        ((hx + h, x1), (y0, y1)),
        ((hx - h, hx + h), (y0, hy - h)),
        ((hx - h, hx + h), (hy + h, y1)),
    ]
    return [plate((a + b) / 2, (c + d) / 2, (b - a, d - c, t)) for (a, b), (c, d) in parts]


def test_the_seal_avoids_a_hole_near_the_centroid() -> None:
    hole = (0.012, 0.0)
    scene, look = stage(holed_plate(hole))
    flat = max(look.regions, key=lambda r: r.pixels)
    plan = plan_suction(scene, flat.id)
    best = plan.best
    assert best is not None
    to_hole = math.dist(best.point[:2], hole)
    assert to_hole >= CUP + 0.0125  # the cup's rim clears the hole's edge
    assert best.border_distance >= CUP
    centroid = next(c for c in plan.candidates if math.dist(c.point[:2], flat.centroid[:2]) < 0.003)
    assert centroid.rejection is Rejection.CUP_OVERHANGS
    assert best.seal > 0.8


def test_on_a_box_top_the_seal_is_at_the_centroid() -> None:
    scene, look = stage([Box.resting(0.05, -0.02, (0.12, 0.08, 0.05), yaw_deg=-20.0)])
    best = plan_suction(scene, look.regions[0].id).best
    assert best is not None
    assert math.dist(best.point[:2], (0.05, -0.02)) < 0.006
    assert best.point[2] == pytest.approx(0.05, abs=0.001)
    assert best.normal[2] > 0.999
    assert best.seal > 0.95 and best.score > 0.95
    assert best.flatness < 0.0006


def test_a_tube_seals_worse_than_a_box() -> None:
    scene, look = stage([Cylinder.lying(-0.08, 0.0, 0.03, 0.2), Box.resting(0.1, 0.0, (0.1, 0.08, 0.06))])
    tube = plan_suction(scene, region_at(look, -0.08, 0.0).id)
    box = plan_suction(scene, region_at(look, 0.1, 0.0).id)
    assert box.best is not None
    assert tube.score < 0.6 * box.score
    if tube.best is not None:
        assert tube.best.flatness > 0.0015


def test_a_face_narrower_than_the_cup_is_refused() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.10, 0.035, 0.04))])
    plan = plan_suction(scene, look.regions[0].id)
    assert plan.best is None
    assert plan.why_not == Rejection.CUP_OVERHANGS.value


def test_a_steep_face_is_refused() -> None:
    box = Box.posed((0.0, 0.0, 0.05), (0.12, 0.10, 0.01), rotation(0.0, 40.0, 0.0))
    scene, look = stage([box])
    face = max(look.regions, key=lambda r: r.pixels)
    plan = plan_suction(scene, face.id)
    assert plan.best is None
    assert dict(plan.rejected_counts).get(Rejection.TOO_STEEP, 0) > 0


def test_a_taller_neighbour_against_the_border_blocks_the_cup_rim() -> None:
    """A 7 cm wide box top: the cup fits only near its midline, its rim within the margin of both long
    sides. With a taller box against one side the rim would hit it; against the tray floor it would not."""
    low = Box.resting(0.0, 0.0, (0.14, 0.045, 0.03))
    alone = plan_suction(*_scene_and_region([low]))
    beside = plan_suction(
        *_scene_and_region([low, Box.resting(0.0, 0.0225 + 0.002 + 0.03, (0.14, 0.06, 0.08))])
    )
    assert alone.best is not None
    assert Rejection.CUP_BLOCKED not in dict(alone.rejected_counts)
    assert dict(beside.rejected_counts).get(Rejection.CUP_BLOCKED, 0) > 0


def _scene_and_region(objects: list[Box]) -> tuple[object, int]:
    scene, look = stage(objects)
    return scene, region_at(look, 0.0, 0.0).id


@settings(max_examples=15, deadline=None)
@given(
    x=st.floats(-0.15, 0.15),
    y=st.floats(-0.10, 0.10),
    yaw=st.floats(-90.0, 90.0),
    width=st.floats(0.05, 0.12),
)
def test_the_seal_lies_on_the_region_with_the_whole_cup(x: float, y: float, yaw: float, width: float) -> None:
    scene, look = stage([Box.resting(x, y, (0.13, width, 0.04), yaw_deg=yaw)])
    region = look.regions[0]
    best = plan_suction(scene, region.id).best
    assert best is not None
    # The cup's centre lies inside the box's top, at least a cup radius from its edges.
    c, s = math.cos(math.radians(yaw)), math.sin(math.radians(yaw))
    dx, dy = best.point[0] - x, best.point[1] - y
    along, across = abs(dx * c + dy * s), abs(-dx * s + dy * c)
    assert along <= 0.065 - CUP + 0.003 and across <= width / 2 - CUP + 0.003
    assert best.border_distance >= CUP
    assert 0.0 < best.seal <= 1.0 and 0.0 < best.score <= best.seal + 1e-12
    assert np.isclose(np.linalg.norm(best.normal), 1.0) and best.normal[2] > 0.99


def test_the_rejected_representatives_come_in_the_same_order_in_every_process() -> None:
    """One rejected seal per reason, reasons in the order they first occur: a set of the reasons came out in
    the hash seed's order, so the trace of an episode differed from one process to the next."""
    script = (
        "import numpy as np\n"
        "from heapseg.control.planners.suction import _representatives\n"
        "from heapseg.control.planners.plans import Rejection\n"
        "why = np.array([r.value for r in Rejection] + [''], dtype=object)\n"
        "score = np.zeros(len(why)); score[-1] = 1.0\n"
        "print(_representatives(score, why == '', why))\n"
    )
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    seen = {
        subprocess.run(
            [sys.executable, "-c", script],
            env={**env, "PYTHONHASHSEED": str(seed)},
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        for seed in range(4)
    }
    assert len(seen) == 1


def test_a_flat_whose_creases_the_look_left_unlabelled_still_takes_a_seal() -> None:
    """A 20 x 14 cm flat on a box, its region crossed every 2 cm by lines of pixels the Look left
    unlabelled (as it does along a flexible flat's creases): those pixels lie level with the flat, so they
    are its surface, not holes, and the cup seals on it (it overhung everywhere before)."""
    objects = [Box.resting(0.0, 0.0, (0.22, 0.16, 0.04)), plate(0.0, 0.0, (0.20, 0.14, 0.003), z0=0.04)]
    image = render(objects, noise=0.0003, seed=0)
    look = perceive(image)
    flat = max(look.regions, key=lambda r: r.centroid[2])
    labels = look.labels.copy()
    rows, cols = np.nonzero(labels == flat.id)
    creased = (rows % 10 == 0) | (cols % 10 == 0)
    labels[rows[creased], cols[creased]] = 0
    scene = PlanningScene.from_labels(image, labels, look.regions)
    plan = plan_suction(scene, flat.id)
    assert plan.best is not None, plan.why_not
    assert abs(plan.best.point[2] - 0.043) < 0.002
