"""The cell's snapshot: restored, the simulation goes on exactly as it went on from the snapshot."""

from __future__ import annotations

import mujoco
import numpy as np

from heapseg.cell.build.robot import FINGER_TIP
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.scene.spec import ObjectSpec, SceneSpec

RAYCAST = CellConfig(sensor=SensorConfig(backend="raycast"))
STACK = SceneSpec(
    "stack",
    objects=(
        ObjectSpec("parcel", (0.12, 0.10, 0.06), (0.05, 0.0, 0.03)),
        ObjectSpec("flat", (0.16, 0.12, 0.004), (0.05, 0.0)),
    ),
)


def go_on(c: Cell) -> tuple[object, ...]:
    """Read the sensors (as an action starts: its tare), bring the hand down beside the heap for half a
    second, then take a range image."""
    readings = c.robot.readings()
    c.robot.set_target(np.array([-0.1, 0.0, FINGER_TIP + 0.02]), 30.0)
    for _ in range(250):
        mujoco.mj_step(c.m, c.d)
    image = c.sense()
    d = c.d
    return (
        readings,
        d.qpos.tobytes(),
        d.qvel.tobytes(),
        d.tree_asleep.tobytes(),
        d.sensordata.tobytes(),
        image.depth.tobytes(),
    )


def test_restored_cell_repeats_what_followed_the_snapshot() -> None:
    """Bit for bit, with the heap asleep and the arm moving at the snapshot. MuJoCo's integration state
    leaves out which trees sleep and what the last step computed (the sensors' readings): restored from it,
    with or without the sleep state put back, the readings and the run differ."""
    with Cell(STACK, RAYCAST, seed=0) as c:
        for _ in range(500):  # long enough for the heap to fall asleep
            mujoco.mj_step(c.m, c.d)
        c.robot.set_target(np.array([-0.3, 0.1, 0.3]), 0.0)
        for _ in range(40):  # the snapshot catches the arm moving
            mujoco.mj_step(c.m, c.d)
        assert (c.d.tree_asleep >= 0).any()
        snap = c.snapshot()
        first = go_on(c)
        c.restore(snap)
        assert go_on(c) == first


def test_a_snapshot_is_not_changed_by_what_follows() -> None:
    with Cell(STACK, RAYCAST, seed=0) as c:
        snap = c.snapshot()
        qpos, draw = c.d.qpos.copy(), c.rng.random()
        go_on(c)
        c.restore(snap)
        assert np.array_equal(c.d.qpos, qpos) and c.rng.random() == draw
