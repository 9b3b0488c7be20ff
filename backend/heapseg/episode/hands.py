"""The runner's hands: executes the automaton's ActionRequests in the cell through the action automata."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from heapseg.actions.executor import ActionExecutor
from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import ActionOutcome
from heapseg.cell.cell import Cell
from heapseg.control.model import ActionRequest, RegionInfo
from heapseg.episode.observe import region_infos
from heapseg.perception.look import LookResult
from heapseg.vocabulary import ActionKind


@dataclass(frozen=True)
class HandsState:
    """A snapshot of what the hands remember between actions (the cell keeps its own snapshot)."""

    holding: str | None
    """What the robot believes it holds an object with: 'gripper', 'suction' or nothing."""


class Hands:
    """Binds one cell to one strategy's thresholds; remembers what the robot holds between actions."""

    def __init__(self, cell: Cell, params: Mapping[str, Any]) -> None:
        self.cell = cell
        self.runner = ActionExecutor(cell, params)
        self.last_park: ActionOutcome | None = None

    def set_params(self, params: Mapping[str, Any]) -> None:
        holding = self.runner.holding
        self.runner = ActionExecutor(self.cell, params, self.runner.observer)
        self.runner.holding = holding

    def observe(self, observer: ActionObserver | None) -> None:
        """Let `observer` watch every action from now on (None: nobody)."""
        self.runner.observer = observer

    def execute(self, request: ActionRequest, look: LookResult | None) -> ActionOutcome:
        region = self._region(request, look)
        return self.runner.execute(request, region)

    def park(self) -> ActionOutcome:
        """Move the arm out of the sensor's view (the first half of every Look)."""
        self.last_park = self.runner.execute(ActionRequest(ActionKind.LOOK))
        return self.last_park

    @property
    def tool(self) -> str:
        return str(self.cell.robot.tool)

    def readings(self) -> dict[str, float]:
        robot = self.cell.robot
        return {k: float(v) for k, v in robot.readings(robot.base_force()).items()}

    def binned_objects(self) -> list[int]:
        """Simulation truth, for the summary only: ids of the objects lying in the release bin."""
        out = []
        for e, b in zip(self.cell.objects, self.cell.body_ids, strict=True):
            x, y, z = self.cell.d.xpos[b]
            if self.cell.config.in_bin_plan(float(x), float(y)) and z < 0.0:
                out.append(e.id)
        return out

    def snapshot(self) -> HandsState:
        return HandsState(self.runner.holding)

    def restore(self, state: HandsState) -> None:
        self.runner.holding = state.holding

    @staticmethod
    def _region(request: ActionRequest, look: LookResult | None) -> RegionInfo | None:
        if look is None or request.target_region is None:
            return None
        for info in region_infos(look):
            if info.id == request.target_region:
                return info
        return None
