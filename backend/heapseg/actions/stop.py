"""The end of a run: the vacuum off and the arm parked, whatever the state of the hand."""

from __future__ import annotations

from collections.abc import Callable

from heapseg.actions import primitives as p
from heapseg.actions.automaton import ANY, ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.actions.park import home, in_view
from heapseg.control.model import ActionRequest
from heapseg.vocabulary import ActionKind

STOP = ActionAutomaton(
    name=ActionKind.STOP,
    initial="SAFE",
    states={"SAFE": "vacuum_off", "PARK": "move_to"},
    transitions=(("SAFE", ANY, "PARK"), ("PARK", ANY, "STOPPED")),
    finals={"STOPPED": FinalState("stopped")},
)


def stop_handlers() -> dict[str, Callable[[ActionContext], str]]:
    def safe(ctx: ActionContext) -> str:
        if ctx.robot.tools.vacuum_on:
            return p.vacuum_off(ctx)
        return "safe"

    def park(ctx: ActionContext) -> str:
        if ctx.robot.damaged:
            return "frozen"
        return p.move_to(ctx, home(ctx), 0.0) if in_view(ctx) else "clear"

    return {"SAFE": safe, "PARK": park}


def select_stop(request: ActionRequest, tool: str) -> Selection:
    return STOP, stop_handlers()


AUTOMATA = (STOP,)
