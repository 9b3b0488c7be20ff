"""The robot in the cell: parked out of the way, invisible to the range sensor, sensors reading at rest."""

from __future__ import annotations

from dataclasses import fields

import mujoco
import numpy as np
import pytest

from heapseg.cell.build.robot import FINGER_TIP
from heapseg.cell.build.tools import HANDLE_WIDTH, TOOL_MASS, TOOLS, rack_pose
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.cell.physics import set_free_pose
from heapseg.cell.robot import RobotState
from heapseg.scene.spec import ObjectSpec, RandomSpec, SceneSpec
from heapseg.vocabulary import Tool

RAYCAST = CellConfig(sensor=SensorConfig(backend="raycast"))


def test_parked_robot_reads_its_own_weight_and_is_open() -> None:
    c = Cell(SceneSpec("t", objects=(ObjectSpec("parcel", (0.1, 0.06, 0.05), (0.0, 0.0)),)), RAYCAST)
    r = c.robot.readings()
    assert r["wrist_force"] == pytest.approx(c.robot.bare_force[2], rel=0.01)
    assert r["opening"] == pytest.approx(c.config.robot.max_opening, abs=1e-3)
    assert np.allclose(c.robot.wrist_pos(), c.config.robot.home, atol=2e-3)
    for tool in TOOLS:
        assert np.allclose(c.d.xpos[c.robot.tools.body[tool]], rack_pose(c.config, tool), atol=2e-3)


def test_range_sensor_does_not_see_the_robot_over_the_tray() -> None:
    c = Cell(SceneSpec("t"), RAYCAST)
    before = c.sensor.clean(c.d)
    c.robot.set_target(np.array([0.0, 0.0, FINGER_TIP + 0.05]), 0.0)
    for _ in range(300):
        mujoco.mj_step(c.m, c.d)
    assert abs(c.robot.wrist_pos()[2] - (FINGER_TIP + 0.05)) < 0.01
    assert np.allclose(c.sensor.clean(c.d), before, atol=1e-4)


def test_random_heap_settles_with_the_robot_parked() -> None:
    c = Cell(SceneSpec("t", random=RandomSpec(count=8, seed=3)), RAYCAST)
    assert c.settle_report.at_rest
    assert len(c.objects_in_tray()) == 8
    assert np.allclose(c.robot.wrist_pos(), c.config.robot.home, atol=2e-3)


def _steps(c: Cell, seconds: float) -> None:
    for _ in range(round(seconds / c.m.opt.timestep)):
        mujoco.mj_step(c.m, c.d)


@pytest.mark.parametrize("tool", TOOLS)
def test_jaws_opened_off_the_handle_let_the_tool_fall(tool: str) -> None:
    """The jaws closed on its handle are what hold a tool: opened, they let it go, whatever the robot believes
    it holds (a tool that stayed on the hand unseen would ride along into the next moves)."""
    c = Cell(SceneSpec("t"), RAYCAST)
    r = c.robot
    body = r.tools.body[tool]
    set_free_pose(c.m, c.d, body, r.wrist_pos(), np.array([1.0, 0.0, 0.0, 0.0]))
    r.set_jaws(HANDLE_WIDTH)
    mujoco.mj_forward(c.m, c.d)
    assert r.tools.couple(tool)
    r.tools.unlock(tool)
    _steps(c, 0.3)
    assert r.wrench()[0][2] - r.bare_force[2] == pytest.approx(TOOL_MASS * 9.81, rel=0.05)
    assert r.handle_held()

    r.set_jaws(c.config.robot.max_opening)
    _steps(c, 0.3)
    assert r.tools.coupled() is None
    assert r.wrist_pos()[2] - c.d.xpos[body][2] > 0.1  # fallen off the hand
    assert r.wrench()[0][2] == pytest.approx(r.bare_force[2], abs=0.05)  # the bare hand's weight again


MODEL_INDICES = {"m", "d", "config", "rc", "mocap", "wrist", "hand", "site", "jaw_act", "_adr", "bare_force"}
"""What the robot looks up or calibrates once, at construction: nothing to snapshot."""


def test_restore_returns_the_robots_beliefs_and_counts() -> None:
    c = Cell(SceneSpec("t"), RAYCAST)
    r = c.robot
    snap = r.snapshot()
    r.tool, r.tool_weight, r.damaged, r.vacuum, r.placed = Tool.SUCTION, 1.2, True, 70.0, 3
    r.set_target(r.target, 45.0)
    r.tools.set_vacuum(True)
    assert r.snapshot() != snap
    r.restore(snap)
    assert r.snapshot() == snap
    assert (r.tool, r.damaged, r.yaw, r.placed, r.tools.vacuum_on) == (Tool.GRIPPER, False, 0.0, 0, False)


def test_the_snapshot_covers_every_attribute_the_robot_changes() -> None:
    """An attribute added to the robot is either a model lookup or part of its snapshot (else a restore
    would silently keep its changed value)."""
    r = Cell(SceneSpec("t"), RAYCAST).robot
    assert set(vars(r)) == MODEL_INDICES | {f.name for f in fields(RobotState)}
