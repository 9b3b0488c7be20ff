"""The planning scene: one Look's height map and regions, each target's cells, body and shadow, bad asks."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heapseg.control.planners import PlanningError, PlanningScene, plan_grasp, plan_push, plan_suction
from heapseg.control.planners.scene import _continued
from heapseg.perception.look import perceive
from perception.synthetic import Box, render

from ._staging import region_at, stage


def test_an_unknown_region_is_a_clear_error() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.06, 0.06, 0.04))])
    known = look.regions[0].id
    for plan in (plan_grasp, plan_suction):
        with pytest.raises(
            PlanningError, match=re.escape(f"region 99 is not in this Look (its regions: {known})")
        ):
            plan(scene, 99)
    with pytest.raises(PlanningError, match="region 99"):
        plan_push(scene, 99, (1.0, 0.0))


def test_labels_of_another_image_are_refused() -> None:
    image = render([Box.resting(0.0, 0.0, (0.06, 0.06, 0.04))])
    small = render([], width=160, height=120)
    look = perceive(small)
    with pytest.raises(PlanningError, match="160x120 but the range image is 320x240"):
        PlanningScene.from_labels(image, look.labels, look.regions)


def test_a_push_needs_a_direction_with_a_length() -> None:
    scene, look = stage([Box.resting(0.0, 0.0, (0.06, 0.06, 0.04))])
    with pytest.raises(PlanningError, match=re.escape("push direction (0.0, 0.0) has no length")):
        plan_push(scene, look.regions[0].id, (0.0, 0.0))


def test_a_direction_along_an_axis_to_the_last_bit_plans_without_warnings() -> None:
    """A heading of 1e-311 degrees once overflowed the wall-room division (pytest makes warnings errors)."""
    scene, look = stage([Box.resting(0.0, 0.0, (0.06, 0.06, 0.04))])
    plan = plan_push(scene, look.regions[0].id, (1.0, 4e-313))
    assert plan.best is not None


def test_the_target_body_holds_the_object_and_stops_at_its_neighbour() -> None:
    """Two blocks 4 mm apart: each target's body covers its block (its unlabelled edges too) and none of
    the other's, though the growth would reach that far."""
    scene, look = stage(
        [Box.resting(-0.032, 0.0, (0.06, 0.06, 0.05)), Box.resting(0.032, 0.0, (0.06, 0.06, 0.05))]
    )
    left = scene.target(region_at(look, -0.032, 0.0).id, 0.05)
    hm = left.window
    centres = hm.centres(*np.nonzero(left.body))
    assert centres[:, 0].max() <= 0.0 + hm.cell  # never past the gap's middle
    assert centres[:, 0].min() <= -0.062 + hm.cell  # out to its own far face
    assert left.cells.sum() <= left.body.sum()
    assert not (left.body & left.shadow).any()


def test_a_tall_box_near_the_corner_casts_its_shadow_on_its_own_target() -> None:
    scene, look = stage([Box.resting(0.18, 0.14, (0.06, 0.06, 0.12))])
    target = scene.target(look.regions[0].id, 0.05)
    hm = target.window
    shadow = hm.centres(*np.nonzero(target.shadow))
    assert len(shadow) > 0
    # Behind the box, away from the camera (which looks down from above the tray's centre).
    assert (shadow[:, 0] + shadow[:, 1] > 0.18 + 0.14).mean() > 0.9


@settings(max_examples=40, deadline=None)
@given(
    angle=st.floats(0.0, 180.0),
    length=st.integers(20, 40),
    width=st.integers(4, 12),
    tube=st.booleans(),
)
def test_a_support_goes_on_under_the_object_in_line_with_its_seen_outline(
    angle: float, length: int, width: int, tube: bool
) -> None:
    """A support seen as a strip of cells at any angle: under the object it goes on along its length, and
    (a box's, not a tube's) across its width within its seen length; nowhere else."""
    a = np.radians(angle)
    along, across = np.array([np.sin(a), np.cos(a)]), np.array([np.cos(a), -np.sin(a)])  # (row, col)
    centre = np.array([100.0, 100.0])
    s, t = np.meshgrid(np.arange(-length / 2, length / 2, 0.5), np.arange(-width / 2, width / 2, 0.5))
    pts = centre + s.reshape(-1, 1) * along + t.reshape(-1, 1) * across
    seen = np.unique(np.round(pts).astype(np.intp), axis=0)
    body = np.ones((200, 200), bool)
    out = _continued(seen, body, 1, along_only=tube)

    def cell(p: np.ndarray) -> bool:
        r, c = np.round(p).astype(int)
        return bool(out[r, c])

    assert cell(centre + 60 * along), "it goes on along its length"
    assert not cell(centre + 60 * across + 60 * along), "not off to the side and beyond its end"
    assert cell(centre + 60 * across) is (not tube), "across: a box's width may go on, a tube's not"
