"""Adds the cell's fixed parts to the model: the shaking stage with the tray on it, and the release bin."""

from __future__ import annotations

import mujoco

from heapseg.cell.build.groups import GROUP_FIXTURE, GROUP_TRAY
from heapseg.cell.config import CellConfig


def add_stage_and_tray(spec: mujoco.MjSpec, config: CellConfig) -> None:
    """A two-axis linear stage (slide joints, stiff position actuators) carrying the tray."""
    hx, hy = config.inner_half
    t, h = config.wall_thickness, config.wall_height
    world = spec.worldbody
    world.add_geom(
        name="stage_base",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[hx + 0.04, hy + 0.04, 0.04],
        pos=[0, 0, -0.09],
        rgba=[0.25, 0.25, 0.28, 1],
        group=GROUP_FIXTURE,
        contype=0,
        conaffinity=0,
    )
    tray = world.add_body(name="tray", pos=[0, 0, 0])
    travel = config.stage_travel
    for axis, name in (([1, 0, 0], "stage_x"), ([0, 1, 0], "stage_y")):
        tray.add_joint(
            name=name,
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=axis,
            range=[-travel, travel],
            limited=True,
            damping=config.stage_damping,
        )
    grey = [0.55, 0.57, 0.6, 1]
    tray.add_geom(
        name="tray_floor",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[hx + t, hy + t, 0.01],
        pos=[0, 0, -0.01],
        rgba=grey,
        group=GROUP_TRAY,
        friction=[config.friction, 0.005, 0.0001],
        mass=config.tray_mass,
    )
    walls = (
        ("wall_px", [hx + t / 2, 0, h / 2], [t / 2, hy + t, h / 2]),
        ("wall_nx", [-hx - t / 2, 0, h / 2], [t / 2, hy + t, h / 2]),
        ("wall_py", [0, hy + t / 2, h / 2], [hx, t / 2, h / 2]),
        ("wall_ny", [0, -hy - t / 2, h / 2], [hx, t / 2, h / 2]),
    )
    for name, pos, size in walls:
        tray.add_geom(
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=size,
            pos=pos,
            rgba=grey,
            group=GROUP_TRAY,
            mass=0.2,
        )
    for name in ("stage_x", "stage_y"):
        act = spec.add_actuator(name=name, target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=config.stage_kp)
        act.ctrlrange = [-travel, travel]
        act.ctrllimited = True


BIN_FLOOR_HALF = 0.03
"""Half thickness of the release bin's floor, metres."""
BIN_FLOOR_Z = -0.25
BIN_RIM_Z = -0.03
"""The bin's floor and rim heights: deep enough that a heap's worth of mail does not pile above the rim
(`CellConfig.bin_size` gives its plan; its depth is this)."""


def add_bin(spec: mujoco.MjSpec, config: CellConfig) -> None:
    """The release bin beside the tray: a picked object dropped in it counts as removed."""
    cx, cy = config.bin_centre
    sx, sy, _ = (s / 2 for s in config.bin_size)
    rim_z = BIN_RIM_Z
    floor_z = BIN_FLOOR_Z
    wall_half = (rim_z - floor_z) / 2
    world = spec.worldbody
    colour = [0.35, 0.45, 0.35, 1]
    # A thick floor: a 3 mm flat dropped from the rim arrives at ~2 m/s, several millimetres per step, and
    # passes through a thin box (its contact normal flips once it is past the middle).
    world.add_geom(
        name="bin_floor",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[sx, sy, BIN_FLOOR_HALF],
        pos=[cx, cy, floor_z - BIN_FLOOR_HALF],
        rgba=colour,
        group=GROUP_FIXTURE,
    )
    t = 0.005
    for name, pos, size in (
        ("bin_px", [cx + sx, cy, floor_z + wall_half], [t, sy, wall_half]),
        ("bin_nx", [cx - sx, cy, floor_z + wall_half], [t, sy, wall_half]),
        ("bin_py", [cx, cy + sy, floor_z + wall_half], [sx, t, wall_half]),
        ("bin_ny", [cx, cy - sy, floor_z + wall_half], [sx, t, wall_half]),
    ):
        world.add_geom(
            name=name, type=mujoco.mjtGeom.mjGEOM_BOX, size=size, pos=pos, rgba=colour, group=GROUP_FIXTURE
        )
    world.add_site(name="bin", pos=[cx, cy, floor_z + 0.05], size=[0.02, 0, 0])
