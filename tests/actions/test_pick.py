"""Picks: a box by the gripper into the bin, weighed; a flat by suction; a porous flat leaks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heapseg.actions import ActionExecutor
from heapseg.control.model import ActionRequest, RegionInfo

from ._cells import ObjectSpec, cell, in_bin, pick, settle, top


def test_gripper_pick_box_weighs_it_and_drops_it_in_the_bin() -> None:
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.05, 0.02), mass=0.3))
    runner = ActionExecutor(c, {})
    out = pick(runner, c)
    assert out.event == "picked" and out.pathological is None
    assert out.measured["mass"] == pytest.approx(0.3, abs=0.03)
    assert out.measured["width"] == pytest.approx(0.06, abs=0.005)
    assert [s.primitive for s in out.steps][:3] == ["open", "move_to", "descend_until_contact"]
    settle(c)
    assert in_bin(c)


@pytest.mark.parametrize("tool", ["gripper", "suction"])
def test_after_letting_go_over_the_bin_the_hand_rises_clear_of_it(tool: str) -> None:
    """What lies in the bin reaches up to its rim: a hand left down there opens its jaws among it (and
    wedges) at the next action, or weighs its tool on it."""
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.05, 0.02), mass=0.3))
    out = pick(ActionExecutor(c, {}), c, tool=tool)
    assert out.event == "picked"
    w = c.robot.wrist_pos()
    assert c.config.in_bin_plan(float(w[0]), float(w[1]))
    assert w[2] == pytest.approx(c.config.robot.travel_z, abs=0.01)


def test_suction_picks_a_flat() -> None:
    c = cell(ObjectSpec("flat", (0.20, 0.14, 0.004), (0.0, 0.05)))
    runner = ActionExecutor(c, {})
    out = pick(runner, c, tool="suction", shape="flat")
    assert out.event == "picked", out.final_state
    assert out.measured["vacuum"] == c.config.robot.vacuum_sealed
    assert out.measured["mass"] == pytest.approx(c.objects[0].mass, rel=0.15)
    assert out.tool == "suction"
    settle(c)
    x, _y, _ = c.d.xpos[c.body_ids[0]]
    assert abs(x - c.config.bin_centre[0]) < 0.13 and not c.objects_in_tray()


def test_suction_on_a_porous_flat_leaks() -> None:
    c = cell(ObjectSpec("flat", (0.20, 0.14, 0.004), (0.0, 0.05), porous=True))
    out = pick(ActionExecutor(c, {}), c, tool="suction", shape="flat")
    assert (out.event, out.pathological) == ("leak", "unable_to_pick")
    seal = next(s for s in out.steps if s.primitive == "vacuum_on")
    assert seal.result == "leak" and 0 < seal.readings["vacuum"] < c.config.robot.vacuum_hold
    assert c.objects_in_tray()


def test_cavity_reads_an_intermediate_vacuum_and_holds() -> None:
    c = cell(ObjectSpec("parcel", (0.12, 0.08, 0.05), (0.0, 0.0), cavity=True, mass=0.2))
    out = pick(ActionExecutor(c, {}), c, tool="suction")
    assert out.event == "picked"
    assert out.measured["vacuum"] == c.config.robot.vacuum_cavity


def test_tool_change_back_to_the_gripper() -> None:
    c = cell(
        ObjectSpec("flat", (0.20, 0.14, 0.004), (-0.1, 0.05)),
        ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.12, -0.05), mass=0.2),
    )
    runner = ActionExecutor(c, {})
    assert pick(runner, c, 0, "suction", shape="flat").event == "picked"
    out = pick(runner, c, 1, "gripper")
    assert out.event == "picked" and out.tool == "gripper"
    assert "release_tool" not in [s.primitive for s in out.steps]  # steps are primitives
    settle(c)
    assert not c.objects_in_tray()


@pytest.mark.parametrize("on_flat", [True, False])
def test_gripper_picks_a_tube_lying_off_the_hand_centre(on_flat: bool) -> None:
    """Vision's height of a tube undershoots its diameter and the tube rolled 15 mm since the Look: the
    fingers still go below its axis, the first jaw to touch holds, and the tube is gripped across it."""
    objs = [ObjectSpec("flat", (0.24, 0.17, 0.005), (-0.05, 0.02))] if on_flat else []
    c = cell(*objs, ObjectSpec("tube", (0.22, 0.05), (-0.05, 0.03), (0.0, 0.0, 70.0)))
    i = len(objs)
    yaw = math.radians(70.0)
    x, y, z = top(c, i) + 0.015 * np.array([math.sin(yaw), -math.cos(yaw), 0.0])
    p = (float(x), float(y), float(z))
    req = ActionRequest("pick", tool="gripper", target_region=1, point=p, yaw_deg=70.0)
    out = ActionExecutor(c, {}).execute(req, RegionInfo(1, "tube", p, (0.22, 0.05, 0.031), yaw_deg=70.0))
    assert out.event == "picked", [(s.primitive, s.result) for s in out.steps]
    assert out.measured["width"] == pytest.approx(0.05, abs=0.005)
    settle(c)
    assert in_bin(c, i)


def test_a_stale_belief_of_holding_ends_as_a_loss_not_a_crash() -> None:
    """The robot believes it still holds an object (an earlier action did not let go); the move above the
    target finds the hand empty: a lost object, classified from the sensors."""
    c = cell(ObjectSpec("parcel", (0.10, 0.06, 0.05), (0.05, 0.02), mass=0.3))
    runner = ActionExecutor(c, {})
    runner.holding = "gripper"
    out = pick(runner, c)
    assert out.event == "dropped"
    assert out.pathological in ("lost_object_above_workspace", "lost_object_away_from_workspace")
    assert runner.holding is None
