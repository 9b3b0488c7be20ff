"""The request builders: an action kind's arguments (a transition's or a user's) made concrete for the runner.

Each builder takes the arguments, the `Situation` (observation, the engine's memory, the strategy's parameters
and the rules the kind consults), the target region of a targeted kind, and the notes so far; what the
arguments leave out comes from the strategy's ``params``, then from the defaults of
`heapseg.control.vocabulary`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from heapseg.control.geometry import edge_point, push_direction, push_plan
from heapseg.control.observation import ActionRequest, RegionInfo
from heapseg.control.rules.spec import Situation
from heapseg.control.rules.tools import at_edge, choose_tool
from heapseg.control.vocabulary import (
    AUTO,
    DEFAULT_PUSH_DISTANCE,
    DEFAULT_SHAKE_DURATION,
    OUTWARD,
)
from heapseg.vocabulary import Tool

Args = Mapping[str, object]
RequestBuilder = Callable[[Args, Situation, RegionInfo | None, Sequence[str]], ActionRequest]
"""(arguments, situation, target region or None, notes) -> the request."""


def number(args: Args, params: Mapping[str, object], arg: str, param: str, default: float) -> float:
    """The argument `arg`, else the strategy parameter `param`, else `default`."""
    value = args.get(arg, params.get(param, default))
    return float(value) if isinstance(value, int | float) else default


def optional_number(args: Args, params: Mapping[str, object], arg: str, param: str) -> float | None:
    """The argument `arg`, else the strategy parameter `param`, else None (the runner's own choice)."""
    value = args.get(arg, params.get(param))
    return float(value) if isinstance(value, int | float) else None


def push_distance(args: Args, sit: Situation) -> float:
    return number(args, sit.params, "distance", "push_distance", DEFAULT_PUSH_DISTANCE)


def plain(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    """An action without arguments (look, release_tool, stop)."""
    return ActionRequest(sit.kind, notes=tuple(notes))


def shake(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    p = sit.params
    return ActionRequest(
        sit.kind,
        amplitude=optional_number(args, p, "amplitude", "shake_amplitude"),
        frequency=optional_number(args, p, "frequency", "shake_frequency"),
        duration=number(args, p, "duration", "shake_duration", DEFAULT_SHAKE_DURATION),
        notes=tuple(notes),
    )


def get_tool(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    """``tool: auto`` fetches the last tool used from the rack again, the suction tool if none was."""
    tool = str(args.get("tool", AUTO))
    if tool == AUTO:
        tool = sit.memory.last_tool or Tool.SUCTION
    return ActionRequest(sit.kind, tool=tool, notes=tuple(notes))


def _target(region: RegionInfo | None, sit: Situation) -> RegionInfo:
    if region is None:
        raise ValueError(f"{sit.kind} needs a target region")
    return region


def pick(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    """Acquire `region` at its visible centroid, the gripper turned to its yaw (close across W)."""
    region = _target(region, sit)
    out = list(notes)
    tool = choose_tool(args, sit, region, out)
    return ActionRequest(
        sit.kind,
        tool=tool,
        target_region=region.id,
        target_centroid=region.centroid,
        point=region.centroid,
        yaw_deg=region.yaw_deg if tool == Tool.GRIPPER else None,
        notes=tuple(out),
    )


def push(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    """Displace `region` outward or inward, by `distance`, at its edge (rule 10) or its centroid (rule 9)."""
    region = _target(region, sit)
    out = list(notes)
    tool = choose_tool(args, sit, region, out)
    how = str(args.get("direction", OUTWARD))
    distance = push_distance(args, sit)
    edge = at_edge(tool, sit)
    plan = push_plan(region, sit.obs, how, distance, edge)
    if plan is None:  # a user's push at a wall: as asked (the action reports it cannot be made)
        direction = push_direction(region, sit.obs.regions, how)
    else:
        direction, note = plan
        if note:
            out.append(note)
    return ActionRequest(
        sit.kind,
        tool=tool,
        target_region=region.id,
        target_centroid=region.centroid,
        point=edge_point(region, direction) if edge else region.centroid,
        direction=direction,
        distance=distance,
        notes=tuple(out),
    )
