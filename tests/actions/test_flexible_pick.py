"""Picking flexible flats: the suction cup lifts one by its middle or by one end (and the flat bends, hanging
from the cup), and the jaws grip a tube lying on one."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from heapseg.actions import ActionExecutor
from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import PrimitiveRecord
from heapseg.cell.cell import Cell
from heapseg.cell.physics import inner_joints
from heapseg.control.model import ActionRequest, RegionInfo

from ._cells import ObjectSpec, cell, in_bin, pick, settle, top


class Bend(ActionObserver):
    """The flat's largest bend (summed hinge angles, radians) while all of it is clear of the tray."""

    def __init__(self, c: Cell, object_index: int = 0) -> None:
        m = c.m
        self.c = c
        self.adr = m.jnt_qposadr[inner_joints(m, c.body_ids[object_index])]
        self.geoms = np.flatnonzero(c.geom_to_object == object_index + 1)
        self.largest = 0.0

    def stepped(self, d: mujoco.MjData) -> None:
        if d.geom_xpos[self.geoms][:, 2].min() > 0.05:
            self.largest = max(self.largest, float(np.abs(d.qpos[self.adr]).sum()))

    def primitive_done(self, action: str, record: PrimitiveRecord) -> None:
        pass


@pytest.mark.parametrize("where", ["middle", "end"])
def test_suction_lifts_a_flexible_flat_and_it_bends(where: str) -> None:
    """Held by its middle the flat's two ends droop; held by one end the rest of it hangs from the cup."""
    c = cell(ObjectSpec("flat", (0.22, 0.14, 0.004), (0.0, 0.05), flexible=True))
    point = top(c) + (np.array([0.085, 0.0, 0.0]) if where == "end" else 0.0)
    bend = Bend(c)
    out = pick(ActionExecutor(c, {}, observer=bend), c, tool="suction", point=point, shape="flat")
    assert out.event == "picked", out.final_state
    assert out.measured["vacuum"] == c.config.robot.vacuum_sealed
    if where == "end":
        assert bend.largest > 0.6  # measured 0.86 rad (49 degrees): it hangs from the cup
    else:
        assert 0.2 < bend.largest < 0.7  # measured 0.45 rad: each end droops 13 degrees
    settle(c)
    assert in_bin(c) and not c.objects_in_tray()


def test_the_jaws_grip_a_tube_lying_on_a_flexible_flat() -> None:
    flat = ObjectSpec("flat", (0.24, 0.17, 0.005), (-0.05, 0.02), flexible=True)
    c = cell(flat, ObjectSpec("tube", (0.22, 0.05), (-0.05, 0.03), (0.0, 0.0, 70.0)))
    x, y, z = top(c, 1)
    p = (float(x), float(y), float(z))
    req = ActionRequest("pick", tool="gripper", target_region=2, point=p, yaw_deg=70.0)
    out = ActionExecutor(c, {}).execute(req, RegionInfo(2, "tube", p, (0.22, 0.05, 0.031), yaw_deg=70.0))
    assert out.event == "picked", [(s.primitive, s.result) for s in out.steps]
    assert out.measured["width"] == pytest.approx(0.05, abs=0.005)
    settle(c)
    assert in_bin(c, 1) and [e.id for e in c.objects_in_tray()] == [1]
    assert math.isfinite(float(c.d.qpos.sum()))
