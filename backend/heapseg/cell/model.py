"""Builds the cell as a MuJoCo model with `mujoco.MjSpec`: stage, tray, walls, bin, rack, camera, objects."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from heapseg.cell.config import CellConfig
from heapseg.cell.convex import convex_parts
from heapseg.cell.objects import colour_of, mass_of
from heapseg.scene.spec import ObjectSpec

GROUP_TRAY = 0
GROUP_OBJECT = 1
GROUP_ROBOT = 2
GROUP_FIXTURE = 3
"""Geom groups: the range sensor sees the tray and the objects, not the robot or the fixtures beside it."""

CAMERA = "range_sensor"
PARK_Z = 3.0
"""Objects waiting to be poured float (gravity-compensated) above the cell, out of the sensor's view."""


@dataclass(frozen=True)
class ObjectEntry:
    """An object of the heap as the model holds it. `id` (1-based) is its label in ground-truth images."""

    id: int
    spec: ObjectSpec
    body: str
    mass: float


def rpy_to_quat(rpy_deg: tuple[float, float, float]) -> np.ndarray:
    """Quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees."""
    r, p, y = (math.radians(a) for a in rpy_deg)
    q = np.zeros(4)
    mujoco.mju_euler2Quat(q, np.array([r, p, y]), "XYZ")
    return q


def build_spec(config: CellConfig, objects: list[ObjectSpec]) -> tuple[mujoco.MjSpec, list[ObjectEntry]]:
    """The cell with `objects` parked above it; pouring and placing them is the heap's job."""
    spec = mujoco.MjSpec()
    spec.modelname = "heapseg_cell"
    spec.option.timestep = config.timestep
    spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
    spec.option.sleep_tolerance = config.sleep_tolerance
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 5.0
    spec.stat.extent = 2.0
    spec.visual.map.znear = 0.05
    spec.visual.map.zfar = 2.0
    spec.visual.quality.offsamples = 0
    spec.visual.global_.offwidth = max(640, config.sensor.width)
    spec.visual.global_.offheight = max(480, config.sensor.height_px)
    world = spec.worldbody
    world.add_light(pos=[0, 0, 2.5], dir=[0, 0, -1], type=mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
    world.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[2, 2, 0.1],
        pos=[0, 0, -0.3],
        rgba=[0.3, 0.3, 0.32, 1],
        group=GROUP_FIXTURE,
    )
    _add_stage_and_tray(spec, config)
    _add_bin(spec, config)
    for tool, place in config.rack_places:
        world.add_site(name=f"rack_{tool}", pos=list(place), size=[0.02, 0, 0], rgba=[0.2, 0.6, 0.9, 1])
    sensor = config.sensor
    world.add_camera(
        name=CAMERA,
        pos=[0, 0, sensor.height],
        fovy=sensor.fov_y_deg(config.tray_size),
        resolution=[sensor.width, sensor.height_px],
    )
    entries = [_add_object(spec, config, obj, i + 1) for i, obj in enumerate(objects)]
    from heapseg.cell.robot import add_robot  # the robot module builds on this one's constants

    add_robot(spec, config)
    return spec, entries


def _add_stage_and_tray(spec: mujoco.MjSpec, config: CellConfig) -> None:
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


def _add_bin(spec: mujoco.MjSpec, config: CellConfig) -> None:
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


def _hull_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Volume of a closed triangle mesh (divergence theorem), for sharing an object's mass among its parts."""
    tri = vertices[faces]
    return float(abs(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0)


def _add_object(spec: mujoco.MjSpec, config: CellConfig, obj: ObjectSpec, index: int) -> ObjectEntry:
    name = obj.name or f"{obj.kind}-{index}"
    body_name = f"obj:{index}:{name}"
    # Parked objects float, gravity-compensated, until poured. Set in the spec, not only at run time: MuJoCo
    # skips gravity compensation entirely unless some body had it when the model was compiled.
    body = spec.worldbody.add_body(name=body_name, pos=[0.0, 0.0, PARK_Z + 0.5 * index], gravcomp=1.0)
    body.add_freejoint(name=f"{body_name}:free")
    mass = mass_of(obj)
    hx, hy, hz = obj.half_extents
    common = dict(
        rgba=list(colour_of(obj)),
        group=GROUP_OBJECT,
        friction=[config.friction, 0.005, 0.0001],
        mass=mass,
        condim=4,
        solref=[config.contact_timeconst, 1.0],
    )
    if obj.mesh is not None:
        parts = convex_parts(obj.mesh)
        volumes = [max(_hull_volume(v, f), 1e-9) for v, f in parts]
        for i, ((verts, faces), vol) in enumerate(zip(parts, volumes, strict=True)):
            mesh_name = f"{body_name}:mesh{i}"
            spec.add_mesh(name=mesh_name, uservert=verts.ravel().tolist(), userface=faces.ravel().tolist())
            part = dict(common, mass=mass * vol / sum(volumes))
            body.add_geom(
                name=f"{body_name}:geom{i}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh_name, **part
            )
    elif obj.kind == "tube":
        # A cylinder's axis is its local z: turn it onto the body's x axis.
        # Card tubes and rolls do not roll freely: rolling friction (condim 6) stops a pushed or nudged roll
        # within centimetres instead of across the tray.
        rolling = dict(common, condim=6, friction=[config.friction, 0.005, config.tube_rolling_friction])
        body.add_geom(
            name=f"{body_name}:geom",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[hy, hx, 0],
            quat=[math.sqrt(0.5), 0, math.sqrt(0.5), 0],
            **rolling,
        )
    else:
        body.add_geom(name=f"{body_name}:geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, hz], **common)
    return ObjectEntry(index, obj, body_name, mass)
