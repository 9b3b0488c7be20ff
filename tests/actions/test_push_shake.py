"""Push separates two touching boxes; shake moves a tube; look parks the arm out of view."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from heapseg.actions import ActionExecutor
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.control.model import ActionRequest
from heapseg.scene.spec import SceneSpec

from ._cells import ObjectSpec, cell


@pytest.mark.parametrize("tool", ["gripper", "push_tool"])
def test_push_separates_two_touching_boxes(tool: str) -> None:
    c = cell(
        ObjectSpec("parcel", (0.10, 0.06, 0.04), (-0.05, 0.0, 0.02), mass=0.15),
        ObjectSpec("parcel", (0.10, 0.06, 0.04), (0.05, 0.0, 0.02), mass=0.15),
    )
    a0, b0 = c.d.xpos[c.body_ids[0]].copy(), c.d.xpos[c.body_ids[1]].copy()
    req = ActionRequest("push", tool=tool, point=(0.08, -0.03, 0.04), direction=(0.0, 1.0), distance=0.06)
    out = ActionExecutor(c, {}).execute(req)
    assert out.event == "pushed", (out.final_state, out.steps[-2:])
    a1, b1 = c.d.xpos[c.body_ids[0]], c.d.xpos[c.body_ids[1]]
    assert b1[1] - b0[1] > 0.035
    assert np.linalg.norm(a1[:2] - a0[:2]) < 0.02
    assert out.measured["pushed"] > 0.035
    assert out.tool == tool if tool != "gripper" else out.tool == "gripper"


def test_push_a_flat_by_suction_at_its_centroid() -> None:
    c = cell(ObjectSpec("flat", (0.20, 0.14, 0.004), (0.0, 0.0)))
    x0 = c.d.xpos[c.body_ids[0]].copy()
    req = ActionRequest("push", tool="suction", point=(0.0, 0.0, 0.004), direction=(-1.0, 0.0), distance=0.05)
    out = ActionExecutor(c, {}).execute(req)
    assert out.event == "pushed", out.final_state
    assert x0[0] - c.d.xpos[c.body_ids[0]][0] > 0.035


def test_a_suction_push_blocked_by_a_heavy_box_keeps_the_tool() -> None:
    """Dragged into a heavy box, the sealed cup is pressed onto the flat and the wrist carries less than the
    tool's weight: no loss, the coupling held. The robot still holds the suction tool and believes so."""
    c = cell(
        ObjectSpec("flat", (0.16, 0.12, 0.004), (0.0, 0.0)),
        ObjectSpec("parcel", (0.10, 0.16, 0.06), (-0.135, 0.0), mass=0.44),
    )
    runner = ActionExecutor(c, {})
    req = ActionRequest("push", tool="suction", point=(0.0, 0.0, 0.004), direction=(-1.0, 0.0), distance=0.06)
    out = runner.execute(req)
    assert out.event != "tool_lost", out.steps[-3:]
    assert out.tool == "suction" and c.robot.tools.coupled() == "suction"
    assert runner.execute(ActionRequest("get_tool", tool="suction")).event == "has_tool"


@pytest.mark.parametrize(("accel", "speed"), [(None, None), (10.0, 0.5)])
def test_a_shake_moves_the_heap_only_if_the_stage_beats_friction(
    accel: float | None, speed: float | None
) -> None:
    """The stage vibrates along x at its limits. At a quarter g (the cell's stage) a box and a tube lying
    along the stroke ride along and a tube across it rolls back and forth (measured: 0, 0, 0.8 mm); a
    stage of 1 g beats friction (0.6 g) and the box slides (measured: 14 mm)."""
    objects = (
        ObjectSpec("tube", (0.2, 0.05), (0.0, 0.1), (0.0, 0.0, 90.0)),
        ObjectSpec("tube", (0.2, 0.05), (0.0, -0.1)),
        ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.15, 0.0), mass=0.3),
    )
    config = CellConfig(sensor=SensorConfig(backend="raycast"))
    if accel is not None and speed is not None:
        config = replace(config, stage_max_accel=accel, stage_max_speed=speed)
    c = Cell(SceneSpec("shake", objects=objects), config, seed=0)
    p0 = c.d.xpos[c.body_ids].copy()
    out = ActionExecutor(c, {}).execute(ActionRequest("shake", duration=1.5))
    assert out.event == "shaken"
    assert out.measured["peak_acceleration"] == pytest.approx(c.config.stage_max_accel)
    across, along, box = np.linalg.norm(c.d.xpos[c.body_ids][:, :2] - p0[:, :2], axis=1)
    if accel is None:
        assert across < 0.003 and along < 0.001 and box < 0.001
    else:
        assert box > 0.005


def test_look_parks_the_arm_out_of_view() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.0, 0.0)))
    runner = ActionExecutor(c, {})
    runner.execute(ActionRequest("push", tool="gripper", point=(0.05, 0.0, 0.05), direction=(1.0, 0.0)))
    out = runner.execute(ActionRequest("look"))
    assert out.event == "parked"
    from heapseg.actions.context import ActionContext
    from heapseg.actions.params import ActionParams
    from heapseg.actions.park import in_view

    assert not in_view(ActionContext(c, ActionParams()))


def test_a_light_box_pushed_with_the_push_tool_moves_by_most_of_the_distance() -> None:
    """A box light enough to slide at less than the contact force is still felt (the mean resistance)."""
    c = cell(ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.0, 0.0), mass=0.05))
    y0 = c.d.xpos[c.body_ids[0]][1]
    req = ActionRequest(
        "push", tool="push_tool", point=(0.0, -0.04, 0.025), direction=(0.0, 1.0), distance=0.06
    )
    out = ActionExecutor(c, {}).execute(req)
    assert out.event == "pushed", (out.final_state, out.steps[-3:])
    assert c.d.xpos[c.body_ids[0]][1] - y0 > 0.045
    assert out.measured["resistance"] > 0.04


def test_a_push_through_air_is_not_pushed() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.08, 0.05), (0.0, 0.15)))
    req = ActionRequest(
        "push", tool="push_tool", point=(0.0, -0.04, 0.025), direction=(0.0, 1.0), distance=0.06
    )
    out = ActionExecutor(c, {}).execute(req)
    assert (out.event, out.pathological) == ("blocked", "unable_to_push")
