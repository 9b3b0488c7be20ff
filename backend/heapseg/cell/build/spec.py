"""Builds the whole cell as a MuJoCo model with `mujoco.MjSpec`: options, floor, fixtures, rack, camera,
objects, robot and tools."""

from __future__ import annotations

import mujoco

from heapseg.cell.build.fixtures import add_bin, add_stage_and_tray
from heapseg.cell.build.groups import CAMERA, GROUP_FIXTURE
from heapseg.cell.build.objects import ObjectEntry, add_object
from heapseg.cell.build.robot import add_robot
from heapseg.cell.config import CellConfig
from heapseg.scene.spec import ObjectSpec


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
    add_stage_and_tray(spec, config)
    add_bin(spec, config)
    for tool, place in config.rack_places:
        world.add_site(name=f"rack_{tool}", pos=list(place), size=[0.02, 0, 0], rgba=[0.2, 0.6, 0.9, 1])
    sensor = config.sensor
    world.add_camera(
        name=CAMERA,
        pos=[0, 0, sensor.height],
        fovy=sensor.fov_y_deg(config.tray_size),
        resolution=[sensor.width, sensor.height_px],
    )
    entries = [add_object(spec, config, obj, i + 1) for i, obj in enumerate(objects)]
    add_robot(spec, config)
    return spec, entries
