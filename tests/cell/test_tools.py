"""The tool rack's handle: its snapshot holds every count and flag it keeps outside MuJoCo."""

from __future__ import annotations

from dataclasses import fields

from heapseg.cell.cell import Cell
from heapseg.cell.config import CellConfig, SensorConfig
from heapseg.cell.tools import ToolRackState
from heapseg.scene.spec import SceneSpec
from heapseg.vocabulary import Tool

RAYCAST = CellConfig(sensor=SensorConfig(backend="raycast"))
MODEL_INDICES = {"m", "d", "config", "rc", "body", "lock", "couple_eq", "hand", "cup_geom", "suction_act"}
"""What the rack looks up in the model once, at construction: nothing to snapshot."""


def test_restore_returns_the_spares_the_couplings_and_the_vacuum() -> None:
    c = Cell(SceneSpec("t"), RAYCAST)
    rack = c.robot.tools
    snap = rack.snapshot()
    rack.unlock(Tool.SUCTION)
    assert rack.restock(Tool.SUCTION)  # a spare replaces the tool that fell out
    rack.unlock(Tool.PUSH_TOOL)
    rack.set_vacuum(True)
    assert snap.tools[Tool.SUCTION].spares == c.config.robot.tool_spares  # a value: not changed since
    assert rack.snapshot() != snap
    rack.restore(snap)
    assert rack.snapshot() == snap
    assert rack.state[Tool.PUSH_TOOL].racked and not rack.vacuum_on


def test_the_snapshot_covers_every_attribute_the_rack_changes() -> None:
    """An attribute added to the rack is either a model lookup or part of its snapshot (else a restore would
    silently keep its changed value, the bug this snapshot replaced)."""
    rack = Cell(SceneSpec("t"), RAYCAST).robot.tools
    snapshotted = {"state", "vacuum_on"}
    assert {f.name for f in fields(ToolRackState)} == {"tools", "vacuum_on"}
    assert set(vars(rack)) == MODEL_INDICES | snapshotted | {"material"}
