"""The runner's hands: executes the automaton's ActionRequests in the cell through the action automata."""

from __future__ import annotations

import copy
from collections.abc import Mapping
from typing import Any

import numpy as np

from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import ActionOutcome
from heapseg.actions.runner import ActionRunner
from heapseg.cell.cell import Cell
from heapseg.control.model import ActionRequest, RegionInfo
from heapseg.episode.observe import region_infos
from heapseg.perception.look import LookResult
from heapseg.vocabulary import ActionKind

_PLAIN = (bool, int, float, str, type(None), dict, list, tuple, set, frozenset, np.ndarray, np.generic)


def _plain_state(obj: object) -> dict[str, Any]:
    """The Python-side state of a robot or tool rack: its plain attributes (not the MuJoCo model/data)."""
    return {
        k: copy.deepcopy(v)
        for k, v in vars(obj).items()
        if isinstance(v, _PLAIN) or hasattr(v, "__dataclass_fields__")
    }


class Executor:
    """Binds one cell to one strategy's thresholds; remembers what the robot holds between actions."""

    def __init__(self, cell: Cell, params: Mapping[str, Any]) -> None:
        self.cell = cell
        self.runner = ActionRunner(cell, params)
        self.last_park: ActionOutcome | None = None

    def set_params(self, params: Mapping[str, Any]) -> None:
        holding = self.runner.holding
        self.runner = ActionRunner(self.cell, params, self.runner.observer)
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

    def snapshot(self) -> dict[str, Any]:
        robot = self.cell.robot
        snap: dict[str, Any] = {"holding": self.runner.holding, "robot": _plain_state(robot)}
        rack = getattr(robot, "rack", None)
        if rack is not None:
            snap["rack"] = _plain_state(rack)
        return snap

    def restore(self, snap: dict[str, Any]) -> None:
        robot = self.cell.robot
        self.runner.holding = snap["holding"]
        for k, v in snap["robot"].items():
            setattr(robot, k, copy.deepcopy(v))
        rack = getattr(robot, "rack", None)
        if rack is not None and "rack" in snap:
            for k, v in snap["rack"].items():
                setattr(rack, k, copy.deepcopy(v))

    @staticmethod
    def _region(request: ActionRequest, look: LookResult | None) -> RegionInfo | None:
        if look is None or request.target_region is None:
            return None
        for info in region_infos(look):
            if info.id == request.target_region:
                return info
        return None
