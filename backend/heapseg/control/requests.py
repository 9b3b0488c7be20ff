"""The request builders: an action kind's arguments (a transition's or a user's) made concrete for the runner.

Each builder takes the arguments, the `Situation` (observation, the engine's memory, the strategy's parameters
and the rules the kind consults), the target region of a targeted kind, and the notes so far; what the
arguments leave out comes from the strategy's ``params``, then from the defaults of
`heapseg.control.vocabulary`.

With the Look's range image (`Observation.planner`), a pick follows the plan of the tool rules 9 and 10 chose
(the grasp's centre, yaw, opening and fingertip height; the seal point), and an edge push follows the push
planner's (contact on the object's seen outline, a descent the image shows free, a length that leaves the
object clear of its neighbours inside the walls). Without one, or with no feasible plan, the request aims
at the region as the Look measured it (centroid, yaw, box extent).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace

from heapseg.control.geometry import edge_point, push_direction, push_plan
from heapseg.control.observation import ActionRequest, RegionInfo
from heapseg.control.planners.plans import Grasp, Seal
from heapseg.control.rules.spec import Situation
from heapseg.control.rules.tools import at_edge, choose_tool, edge_push, planned_pick, planned_push
from heapseg.control.vocabulary import (
    AUTO,
    DEFAULT_PUSH_DISTANCE,
    DEFAULT_SHAKE_DURATION,
    OUTWARD,
)
from heapseg.vocabulary import ActionKind, Tool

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
    """Acquire `region` as planned (see the module), else at its visible centroid, the gripper turned to
    its yaw (close across W)."""
    region = _target(region, sit)
    out = list(notes)
    tool = choose_tool(args, sit, region, out)
    request = ActionRequest(sit.kind, tool=tool, target_region=region.id, target_centroid=region.centroid)
    planner = sit.obs.planner
    planned = planned_pick(region, sit, tool)
    if isinstance(planned, Grasp) and planner is not None and (plan := planner.grasp(region.id)):
        out.append(f"planned grasp: yaw {planned.yaw_deg:.0f} deg, open {planned.opening * 100:.1f} cm")
        return replace(
            request,
            point=planned.centre,
            yaw_deg=planned.yaw_deg,
            opening=planned.opening,
            tip_z=planned.tip_z,
            notes=tuple(out),
            plan=plan,
        )
    if isinstance(planned, Seal) and planner is not None and (seals := planner.suction(region.id)):
        off = math.dist(planned.point[:2], region.centroid[:2])
        out.append(f"planned seal {off * 100:.1f} cm from the centroid")
        return replace(request, point=planned.point, normal=planned.normal, notes=tuple(out), plan=seals)
    if planner is not None:
        out.append(f"no feasible {tool} plan ({_why_not(region, sit, tool)}): aimed at the centroid")
    return replace(
        request,
        point=region.centroid,
        yaw_deg=region.yaw_deg if tool == Tool.GRIPPER else None,
        notes=tuple(out),
    )


def _why_not(region: RegionInfo, sit: Situation, tool: str) -> str:
    planner = sit.obs.planner
    plan = None
    if planner is not None:
        plan = planner.suction(region.id) if tool == Tool.SUCTION else planner.grasp(region.id)
    if plan is None:
        return "no plan"
    return plan.why_not or "wider than the strategy grips (rule 10)"


def push(args: Args, sit: Situation, region: RegionInfo | None, notes: Sequence[str]) -> ActionRequest:
    """Displace `region` outward or inward, by `distance`, at its edge (rule 10) or its centroid (rule 9)."""
    region = _target(region, sit)
    out = list(notes)
    tool = choose_tool(args, sit, region, out)
    plan = planned_push(region, sit, tool)
    if plan is not None and (best := plan.best) is not None:
        heading = math.degrees(math.atan2(best.direction[1], best.direction[0]))
        clean = "clear of its neighbours" if best.clean else "shoving what is ahead"
        edge = edge_push(region, tool, sit)
        how = ("roll" if best.rolls else str(ActionKind.PUSH)) if edge else "drag, sealed"
        out.append(f"planned {how}: {heading:.0f} deg, {best.length * 100:.1f} cm, {clean}")
        return ActionRequest(
            sit.kind,
            tool=tool,
            target_region=region.id,
            target_centroid=region.centroid,
            point=best.contact,
            direction=best.direction,
            distance=best.length,
            descent=best.descent if edge else None,
            travel=best.travel if edge else None,
            rolls=best.rolls and edge,
            notes=tuple(out),
            plan=plan,
        )
    if plan is not None:
        out.append(f"no feasible push plan ({plan.why_not}): as the Look measured it")
    how = str(args.get("direction", OUTWARD))
    distance = push_distance(args, sit)
    edge = at_edge(tool, sit)
    walled = push_plan(region, sit.obs, how, distance, edge)
    if walled is None:  # a user's push at a wall: as asked (the action reports it cannot be made)
        direction = push_direction(region, sit.obs.regions, how)
    else:
        direction, note = walled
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
