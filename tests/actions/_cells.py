"""Tiny staged scenes for action tests and helpers to aim at their objects as vision would."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np

from heapseg.actions import ActionExecutor
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, RobotConfig, SensorConfig
from heapseg.control.model import ActionRequest, RegionInfo
from heapseg.scene.spec import ObjectSpec, SceneSpec


def cell(*objects: ObjectSpec, robot: RobotConfig | None = None) -> Cell:
    config = CellConfig(sensor=SensorConfig(backend="raycast"))
    if robot is not None:
        config = replace(config, robot=robot)
    return Cell(SceneSpec("test", objects=tuple(objects)), config, seed=0)


def top(c: Cell, i: int = 0) -> np.ndarray:
    """The object's top-centre (what vision would report as the region centroid)."""
    b = c.body_ids[i]
    e = c.objects[i]
    mujoco.mj_forward(c.m, c.d)
    aabb_top = c.d.xpos[b][2] + e.spec.half_extents[2]
    return np.array([c.d.xpos[b][0], c.d.xpos[b][1], aabb_top])


def region(c: Cell, i: int = 0, shape: str = "box") -> RegionInfo:
    e = c.objects[i]
    hx, hy, hz = e.spec.half_extents
    return RegionInfo(i + 1, shape, tuple(top(c, i)), (2 * hx, 2 * hy, 2 * hz))


def pick(
    runner: ActionExecutor,
    c: Cell,
    i: int = 0,
    tool: str = "gripper",
    point: np.ndarray | None = None,
    shape: str = "box",
):
    p = top(c, i) if point is None else point
    aim = (float(p[0]), float(p[1]), float(p[2]))
    req = ActionRequest("pick", tool=tool, target_region=i + 1, point=aim, yaw_deg=0.0)
    return runner.execute(req, region(c, i, shape))


def settle(c: Cell, seconds: float = 0.5) -> None:
    for _ in range(round(seconds / c.m.opt.timestep)):
        mujoco.mj_step(c.m, c.d)


def in_bin(c: Cell, i: int = 0) -> bool:
    x, y, z = c.d.xpos[c.body_ids[i]]
    bx, by = c.config.bin_centre
    sx, sy, _ = c.config.bin_size
    return abs(x - bx) < sx / 2 and abs(y - by) < sy / 2 and z < -0.03
