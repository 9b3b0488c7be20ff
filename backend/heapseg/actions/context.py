"""What an action's states share while it runs: the cell, the thresholds, the robot's grasp state, records."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heapseg.actions.automaton import ActionAutomaton
from heapseg.actions.budget import ActionBudget, ActionClock
from heapseg.actions.outcome import PrimitiveRecord
from heapseg.actions.params import ActionParams
from heapseg.control.model import ActionRequest, frozen_map

if TYPE_CHECKING:
    from heapseg.actions.observer import ActionObserver
    from heapseg.cell.cell import Cell


class ActionContext:
    """Mutable scratch state of one action. Only sensor readings and the robot's own commands go in it."""

    def __init__(
        self,
        cell: Cell,
        params: ActionParams,
        request: ActionRequest | None = None,
        observer: ActionObserver | None = None,
        clock: ActionClock | None = None,
    ) -> None:
        self.cell = cell
        self.observer = observer
        self.m, self.d = cell.m, cell.d
        self.robot = cell.robot
        self.rc = cell.config.robot
        self.params = params
        self.request = request
        self.steps: list[PrimitiveRecord] = []
        self.t0 = float(self.d.time)
        self.state = ""
        self.measured: dict[str, float] = {}
        self.holding: str | None = None
        """'gripper' or 'suction' while the robot believes it holds an object."""
        self.tare: NDArray[np.float64] = self.robot.wrench()[0]
        self.lost_over_tray = False
        self.peak_force = 0.0
        self.peak_torque = 0.0
        self.overload_steps = 0
        self.lost_checks = 0
        self.plan: dict[str, float] = {}
        """Numbers a state computes for the next ones (target heights, expected width)."""
        self.clock = clock or ActionClock(self.d, ActionBudget())
        """The action's budget, checked at every physics step (`heapseg.actions.budget`)."""

    def record(self, primitive: str, result: str) -> str:
        """Append a step record with the current readings; return `result`."""
        readings = self.robot.readings(self.base_force())
        record = PrimitiveRecord(primitive, self.state, float(self.d.time), result, frozen_map(readings))
        self.steps.append(record)
        if self.observer is not None:
            self.observer.primitive_done(self.request.kind if self.request else "", record)
        return result

    def base_force(self) -> NDArray[np.float64]:
        """The wrist force of the hand and its tool alone (the tare for weighing a held object)."""
        return self.robot.base_force()


Handlers = Mapping[str, Callable[[ActionContext], str]]
"""The code of an action automaton's states: state -> handler (runs a primitive, returns its result)."""
Selection = tuple[ActionAutomaton, Handlers]
"""An action automaton with its handlers, ready to run."""
