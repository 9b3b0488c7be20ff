"""A toy action kind, ``wiggle``, registered the way a new kind would be: a catalogue entry (arguments,
outcomes, role, the rules it consults, its request builder) and a trivial action automaton."""

from __future__ import annotations

from collections.abc import Sequence

from heapseg.actions.automaton import ActionAutomaton, FinalState
from heapseg.actions.context import ActionContext, Selection
from heapseg.control.catalogue import ActionSpec
from heapseg.control.model import ActionRequest, RegionInfo
from heapseg.control.requests import Args, number
from heapseg.control.rules.spec import Situation
from heapseg.vocabulary import Role

WIGGLE = "wiggle"

AUTOMATON = ActionAutomaton(
    name=WIGGLE,
    initial="WIGGLE",
    states={"WIGGLE": "wait"},
    transitions=(("WIGGLE", "done", "WIGGLED"),),
    finals={"WIGGLED": FinalState("wiggled")},
)


def wiggle_request(
    args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]
) -> ActionRequest:
    assert region is not None
    cycles = args.get("cycles", 1)
    return ActionRequest(
        sit.kind,
        target_region=region.id,
        target_centroid=region.centroid,
        point=region.centroid,
        amplitude=number(args, sit.params, "amplitude", "wiggle_amplitude", 0.01),
        notes=(*notes, f"{cycles} cycles"),
    )


def select_wiggle(request: ActionRequest, tool: str) -> Selection:
    def wiggle(ctx: ActionContext) -> str:
        return ctx.record("wiggle", "done")

    return AUTOMATON, {"WIGGLE": wiggle}


SPEC = ActionSpec(
    WIGGLE,
    Role.LOCAL_DISPLACEMENT,
    ("target", "amplitude", "cycles"),
    ("unable_to_push",),
    True,
    True,
    "Wiggle one object in place.",
    wiggle_request,
    f"{__name__}:select_wiggle",
    rules=frozenset({"no_repeat"}),
    arg_schemas={"cycles": {"type": "integer", "minimum": 1, "description": "wiggles"}},
)
