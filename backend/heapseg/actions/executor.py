"""Executes an `ActionRequest` in a cell: the action automaton its kind's catalogue entry names, run to an
`ActionOutcome`."""

from __future__ import annotations

import importlib
import threading
from collections.abc import Callable, Mapping
from functools import cache
from typing import Any

from heapseg.actions.automaton import ActionAutomaton, FinalState, run
from heapseg.actions.budget import REFUSED, ActionBudget, ActionClock, ActionInterrupted, request_problem
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import ActionOutcome
from heapseg.actions.params import ActionParams
from heapseg.cell.cell import Cell
from heapseg.control.catalogue import ACTIONS, ActionSpec
from heapseg.control.model import ActionRequest, RegionInfo, frozen_map
from heapseg.control.rules.tools import by_shape
from heapseg.control.vocabulary import AUTO
from heapseg.vocabulary import Pathological, Role, Shape

Selector = Callable[[ActionRequest, str], Selection]
"""(request, the tool to act with) -> the action automaton and the handlers of its states. An action kind's
catalogue entry names its selector (`heapseg.control.catalogue.ActionSpec.automaton`)."""


@cache
def selector(entry: str) -> Selector:
    """The selector an entry ``module:function`` names."""
    module, _, name = entry.partition(":")
    found: Selector = getattr(importlib.import_module(module), name)
    return found


def automata() -> dict[str, ActionAutomaton]:
    """Every action automaton, by name (for diagrams): each catalogued kind's module lists its own in
    ``AUTOMATA`` (a pick's with its place sub-action)."""
    modules = dict.fromkeys(spec.automaton.partition(":")[0] for spec in ACTIONS.values())
    return {a.name: a for m in modules for a in getattr(importlib.import_module(m), "AUTOMATA", ())}


def tool_for(request: ActionRequest, region: RegionInfo | None) -> str:
    """The request's tool; without one (a request made by hand), what rules 9 and 10 choose by the target's
    shape."""
    if request.tool not in (None, AUTO):
        return str(request.tool)
    return by_shape(ACTIONS[request.kind].role, region.shape if region is not None else None)


class ActionExecutor:
    """Runs actions in one cell with one strategy's thresholds.

    >>> runner = ActionExecutor(cell, strategy.params)
    >>> outcome = runner.execute(request, region)   # region: the target's RegionInfo, if any
    """

    def __init__(
        self,
        cell: Cell,
        params: Mapping[str, Any] | ActionParams | None = None,
        observer: ActionObserver | None = None,
        budget: ActionBudget | None = None,
    ) -> None:
        self.cell = cell
        self.params = params if isinstance(params, ActionParams) else ActionParams.from_params(params)
        self.holding: str | None = None
        self.observer = observer
        self.budget = budget or ActionBudget()
        self.cancel = threading.Event()
        """Set from any thread to end the running action at its next physics step (outcome `interrupted`),
        and every later one at its first, until the owner clears it."""

    def execute(self, request: ActionRequest, region: RegionInfo | None = None) -> ActionOutcome:
        clock = ActionClock(self.cell.d, self.budget, self.cancel)
        ctx = ActionContext(self.cell, self.params, request, self.observer, clock)
        ctx.holding = self.holding
        if region is not None:
            ctx.plan.update(
                width=region.size[1], length=region.size[0], height=region.size[2], yaw=region.yaw_deg
            )
            if region.shape == Shape.TUBE:
                ctx.plan[Shape.TUBE] = 1.0
        spec = self._spec(request)
        auto, handlers = selector(spec.automaton)(request, tool_for(request, region))
        problem = request_problem(request)
        if self.cell.robot.damaged and spec.role is not Role.END:
            final_name, final = "DAMAGED", FinalState("damaged", Pathological.SENSOR_DAMAGED)
        elif problem is not None:  # nothing moves: a request from the workbench can hold anything
            final_name, final = "REFUSED", FinalState(REFUSED)
            ctx.measured["refused"] = 1.0
            ctx.record(REFUSED, problem)
        else:
            try:
                clock.check(self.cell.d)  # a cancelled executor starts nothing, even an action without steps
                final_name = run(auto, handlers, ctx)
                final = auto.finals[final_name]
            except ActionInterrupted as stop:
                final_name, final = stop.event.upper(), FinalState(stop.event)
                ctx.record(stop.event, stop.why)
        self.holding = ctx.holding
        robot = self.cell.robot
        return ActionOutcome(
            kind=request.kind,
            event=final.event,
            pathological=final.pathological,
            readings=frozen_map(robot.readings(ctx.base_force())),
            measured=frozen_map(ctx.measured),
            steps=tuple(ctx.steps),
            sim_seconds=float(self.cell.d.time - ctx.t0),
            tool=robot.tool,
            final_state=final_name,
        )

    @staticmethod
    def _spec(request: ActionRequest) -> ActionSpec:
        spec = ACTIONS.get(request.kind)
        if spec is None:
            raise ValueError(f"unknown action kind {request.kind!r}")
        return spec
