"""Flexible flats bend: they drape over an edge and sag between two supports (rigid ones do neither), and the
range sensor, the labels and the truth see a bent flat as one object."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from heapseg.cell.build.spec import build_spec
from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.cell.heap import unpark
from heapseg.cell.physics import inner_joints, set_free_pose, wake_all
from heapseg.cell.truth import truth
from heapseg.perception.state import SceneState
from heapseg.scene.spec import ObjectSpec, SceneSpec

RAYCAST = CellConfig(sensor=SensorConfig(backend="raycast"))
FLAT = (0.22, 0.12, 0.004)
"""A catalogue-sized flat: 0.22 m long, 4 mm thick, 69 g."""


def flat_ends(cell: Cell, object_id: int) -> tuple[np.ndarray, np.ndarray]:
    """World positions of the flat's two ends (the mid-points of its short edges), lowest x first."""
    m, d = cell.m, cell.d
    ends = []
    for g in np.flatnonzero(cell.geom_to_object == object_id):
        axis = d.geom_xmat[g].reshape(3, 3)[:, 0] * m.geom_size[g][0]
        ends += [d.geom_xpos[g] - axis, d.geom_xpos[g] + axis]
    ends.sort(key=lambda p: float(p[0]))
    return ends[0], ends[-1]


def settled(cell: Cell, seconds: float = 1.0) -> Cell:
    for _ in range(round(seconds / cell.m.opt.timestep)):
        mujoco.mj_step(cell.m, cell.d)
    return cell


def drape(flexible: bool) -> Cell:
    """A 0.10 m box and, resting on it, a flat whose far end overhangs the box's +x edge by 0.09 m."""
    box = ObjectSpec("parcel", (0.10, 0.10, 0.06), (0.0, 0.0, 0.0305), name="box")
    flat = ObjectSpec("flat", FLAT, (0.03, 0.0, 0.0625), flexible=flexible, name="flat")
    return settled(Cell(SceneSpec("drape", objects=(box, flat)), RAYCAST))


@pytest.mark.parametrize("flexible", [False, True])
def test_a_flexible_flat_drapes_over_a_box_edge(flexible: bool) -> None:
    """Measured: the far end hangs 15 mm below the near end (a continuous plate as stiff as the flat's stack
    of sheets bends q a^4 / 8 D = 16 mm over the 0.09 m overhang); the rigid flat stays level."""
    with drape(flexible) as cell:
        near, far = flat_ends(cell, 2)
        drop = float(near[2] - far[2])
        if flexible:
            assert 0.010 < drop < 0.020
            assert far[2] > 0.0  # it hangs, it does not fall: the box still holds it
        else:
            assert abs(drop) < 0.001


@pytest.mark.parametrize("flexible", [False, True])
def test_a_flexible_flat_sags_between_two_supports(flexible: bool) -> None:
    """Two boxes 0.14 m apart hold the flat near its ends: the flexible one's middle sinks 5 mm below its ends
    (measured; a continuous plate sinks 2 mm clamped on the boxes, 10 mm merely resting on their edges)."""
    supports = tuple(
        ObjectSpec("parcel", (0.04, 0.10, 0.06), (x, 0.0, 0.0305), name=f"support-{i}")
        for i, x in enumerate((-0.09, 0.09))
    )
    flat = ObjectSpec("flat", FLAT, (0.0, 0.0, 0.0625), flexible=flexible, name="flat")
    with settled(Cell(SceneSpec("sag", objects=(*supports, flat)), RAYCAST)) as cell:
        m, d = cell.m, cell.d
        plates = sorted(np.flatnonzero(cell.geom_to_object == 3), key=lambda g: float(d.geom_xpos[g][0]))
        middle = float(d.geom_xpos[plates[len(plates) // 2]][2])
        near, far = flat_ends(cell, 3)
        sag = float(min(near[2], far[2])) - middle if flexible else 0.0
        if flexible:
            assert len(plates) == cell.config.flex.plates
            assert 0.003 < sag < 0.010
            assert middle > 0.03  # still held up by the boxes, not on the tray
        else:
            assert len(plates) == 1 and m.geom_size[plates[0]][0] == pytest.approx(FLAT[0] / 2)


def test_the_sensor_labels_and_truth_see_a_draped_flat_as_one_object() -> None:
    with drape(True) as cell:
        d = cell.d
        plates = sorted(np.flatnonzero(cell.geom_to_object == 2), key=lambda g: float(d.geom_xpos[g][0]))
        assert len(plates) == 3
        labels = cell.label_image()
        assert set(np.unique(labels).tolist()) == {0, 2}  # it covers the box top, and every plate reads 2
        # The hanging plate is seen farther from the sensor than the plate on the box.
        depth = cell.sensor.clean(d)
        near, far = (float(depth[pixel(cell, d.geom_xpos[g])]) for g in (plates[1], plates[-1]))
        assert far - near > 0.003
        t = truth(cell, labels)
        assert t.state is SceneState.OVERLAPPED and list(t.graph.edges) == [(2, 1)] and (2, 1) in t.over
        assert t.layers == 2


def pixel(cell: Cell, point: np.ndarray) -> tuple[int, int]:
    """The (row, column) where the range sensor sees a world point."""
    cam = cell.sensor.camera
    u, v = cam.project(np.asarray(point, float))
    return round(float(v)), round(float(u))


def test_moving_a_flexible_flat_straightens_it() -> None:
    with drape(True) as cell:
        m, d = cell.m, cell.d
        joints = inner_joints(m, cell.body_ids[1])
        assert len(joints) == 2 and np.abs(d.qpos[m.jnt_qposadr[joints]]).max() > 0.05
        set_free_pose(m, d, cell.body_ids[1], np.array([0.1, 0.1, 0.2]), np.array([1.0, 0, 0, 0]))
        assert np.abs(d.qpos[m.jnt_qposadr[joints]]).max() == 0.0


def test_a_parked_flexible_flat_floats_until_it_is_poured() -> None:
    """Parked objects float gravity-compensated above the cell; a flexible flat's plates must too, or it
    sinks while the waves before it settle and falls onto the heap unplaced (it did: a heap stacked to 5
    layers measured 3 and 7)."""
    flat = ObjectSpec("flat", FLAT, (0.0, 0.0), flexible=True, name="flat")
    spec, _ = build_spec(RAYCAST, [flat])
    m = spec.compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    root = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "obj:1:flat")
    z0 = float(d.xpos[root][2])
    for _ in range(500):
        mujoco.mj_step(m, d)
    assert float(d.xpos[root][2]) == pytest.approx(z0, abs=1e-4)
    unpark(m, root)
    wake_all(m, d)
    for _ in range(100):
        mujoco.mj_step(m, d)
    assert float(d.xpos[root][2]) < z0 - 0.01
