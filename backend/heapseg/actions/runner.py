"""Executes an `ActionRequest` in a cell: picks the action automaton, runs it, returns an `ActionOutcome`."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from heapseg.actions import pick, place, push, scene, toolchange
from heapseg.actions.automaton import ActionAutomaton, Final, run
from heapseg.actions.context import ActionContext
from heapseg.actions.observer import ActionObserver
from heapseg.actions.outcome import ActionOutcome
from heapseg.actions.params import ActionParams
from heapseg.cell.cell import Cell
from heapseg.control.model import ActionRequest, RegionInfo, frozen_map

Handlers = Mapping[str, Callable[[ActionContext], str]]

TOOL_FOR_SHAPE = {"flat": "suction", "box": "gripper", "tube": "gripper"}
"""Rules 9 and 10 for a request whose tool is 'auto' or None."""


def automata() -> dict[str, ActionAutomaton]:
    """Every action automaton, by name (for diagrams)."""
    return {
        a.name: a
        for a in (
            pick.PICK_GRIPPER,
            pick.PICK_SUCTION,
            push.PUSH,
            scene.LOOK,
            scene.SHAKE,
            scene.STOP,
            toolchange.GET_TOOL,
            toolchange.RELEASE_TOOL,
            place.PLACE,
        )
    }


class ActionRunner:
    """Runs actions in one cell with one strategy's thresholds.

    >>> runner = ActionRunner(cell, strategy.params)
    >>> outcome = runner.execute(request, region)   # region: the target's RegionInfo, if any
    """

    def __init__(
        self,
        cell: Cell,
        params: Mapping[str, Any] | ActionParams | None = None,
        observer: ActionObserver | None = None,
    ) -> None:
        self.cell = cell
        self.params = params if isinstance(params, ActionParams) else ActionParams.from_params(params)
        self.holding: str | None = None
        self.observer = observer

    def execute(self, request: ActionRequest, region: RegionInfo | None = None) -> ActionOutcome:
        ctx = ActionContext(self.cell, self.params, request, self.observer)
        ctx.holding = self.holding
        if region is not None:
            ctx.plan.update(
                width=region.size[1], length=region.size[0], height=region.size[2], yaw=region.yaw_deg
            )
            if region.shape == "tube":
                ctx.plan["tube"] = 1.0
        auto, handlers = self._select(request, region)
        if self.cell.robot.damaged and request.kind != "stop":
            final_name, final = "DAMAGED", Final("damaged", "sensor_damaged")
        else:
            final_name = run(auto, handlers, ctx)
            final = auto.finals[final_name]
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

    def _select(self, request: ActionRequest, region: RegionInfo | None) -> tuple[ActionAutomaton, Handlers]:
        kind = request.kind
        tool = request.tool
        if tool in (None, "auto"):
            tool = TOOL_FOR_SHAPE.get(region.shape, "gripper") if region is not None else "gripper"
        if kind == "pick":
            auto = pick.PICK_SUCTION if tool == "suction" else pick.PICK_GRIPPER
            return auto, pick.handlers("suction" if tool == "suction" else "gripper")
        if kind == "push":
            return push.PUSH, push.handlers(tool)
        if kind == "look":
            return scene.LOOK, scene.look_handlers()
        if kind == "shake":
            return scene.SHAKE, scene.shake_handlers()
        if kind == "stop":
            return scene.STOP, scene.stop_handlers()
        if kind == "place":
            return place.PLACE, place.handlers()
        if kind == "get_tool" and tool == "gripper":  # the bare gripper is had by putting the tool away
            return toolchange.RELEASE_TOOL, toolchange._release_handlers()
        if kind == "get_tool":
            wanted = (
                request.tool
                if request.tool not in (None, "auto")
                else (self.cell.robot.tool if self.cell.robot.tool != "gripper" else "suction")
            )
            return toolchange.GET_TOOL, toolchange._get_handlers(str(wanted))
        if kind == "release_tool":
            return toolchange.RELEASE_TOOL, toolchange._release_handlers()
        raise ValueError(f"unknown action kind {kind!r}")
