"""Turning a transition's arguments into a concrete `ActionRequest` (rules 1, 2, 4, 7, 8, 9, 10 act here).

Target selection: the selector (`topmost`, `partially_visible`, `outermost`, `largest`, `any`, `another`,
`last`) picks a pool of regions, the rules filter and order it, and rule 1 skips candidates that would
repeat the same action on the same object once too often. The first remaining candidate is the target.
After failures the recovery tries another target first: a region on which a pick with the tool it would
get again, or a push, failed since the last pick (push) that did not goes after the others. ``last`` is
the region nearest where the previous action aimed.

Geometry: the heap centroid is the mean of the region centroids; ``outward`` pushes go radially away from it
(from the tray centre when the region sits on it), ``inward`` pushes go toward the tray centre. When the
observation knows the tray's walls, a push direction without room (the region lies against a wall) slides
along the wall or turns away from it, and a region with room in no direction is not a push target
(`heapseg.control.walls`). An edge push (rule 10) touches the region on its far side opposite the push
direction, at mid-height of the object.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import networkx as nx

from heapseg.control import walls
from heapseg.control.model import ActionRequest, Observation, RegionInfo, Strategy, Transition, Vec3
from heapseg.control.vocabulary import ACTIONS, DEFAULT_PUSH_DISTANCE, DEFAULT_SHAKE


@dataclass(frozen=True)
class LastAction:
    """What the engine remembers of the previous targeted action."""

    kind: str
    target: int | None
    centroid: Vec3 | None
    tool: str | None


@dataclass(frozen=True)
class Context:
    """Engine memory the resolver needs."""

    state: str
    repeats: int
    last: LastAction | None
    """The previous action other than look and stop."""
    last_tool: str | None
    """The last tool from the rack (suction, push_tool) a pick, push or get_tool asked for."""
    failed_picks: tuple[LastAction, ...] = ()
    """Every pick that led to unable_to_pick (or dropped its object back onto the heap) since the last pick
    that did not (oldest first)."""
    failed_pushes: tuple[LastAction, ...] = ()
    """Every push that led to unable_to_push since the last push that did not (oldest first)."""

    @property
    def failed_pick(self) -> LastAction | None:
        """The most recent of `failed_picks` (the pick that led to unable_to_pick, in that state)."""
        return self.failed_picks[-1] if self.failed_picks else None


def same_target(region: RegionInfo, last: LastAction | None, tolerance: float) -> bool:
    """Whether `region` is the object `last` acted on (by centroid within `tolerance`, else by id)."""
    if last is None or last.target is None:
        return False
    if last.centroid is not None:
        return math.dist(region.centroid, last.centroid) <= tolerance
    return region.id == last.target


def nearest_first(regions: list[RegionInfo], last: LastAction | None) -> list[RegionInfo]:
    """`regions` nearest to where `last` acted first (stable): of several regions within the tolerance of a
    remembered target, the nearest is that object."""
    if last is None or last.centroid is None:
        return regions
    where = last.centroid
    return sorted(regions, key=lambda r: math.dist(r.centroid, where))


def others_first(
    regions: list[RegionInfo], failed: Callable[[RegionInfo], bool], notes: list[str], why: str
) -> list[RegionInfo]:
    """`regions` with those that `failed` after the others (stable), unless all failed: after a failure the
    recovery tries another target first instead of repeating what just failed the same way."""
    tried = [r for r in regions if failed(r)]
    if not tried or len(tried) == len(regions):
        return regions
    notes.append(f"{why}: other regions first")
    return [r for r in regions if r not in tried] + tried


def topological_generations(obs: Observation) -> dict[int, int]:
    """Region id -> generation in the condensation of the on-top-of digraph (0: top-most component)."""
    graph: nx.DiGraph = nx.DiGraph()
    graph.add_nodes_from(r.id for r in obs.regions)
    graph.add_edges_from((u, v) for u, v in obs.edges if u in graph and v in graph)
    cond = nx.condensation(graph)
    out: dict[int, int] = {}
    for gen, comps in enumerate(nx.topological_generations(cond)):
        for comp in comps:
            for node in cond.nodes[comp]["members"]:
                out[node] = gen
    return out


def heap_centroid(regions: Sequence[RegionInfo]) -> tuple[float, float]:
    n = max(len(regions), 1)
    return (sum(r.centroid[0] for r in regions) / n, sum(r.centroid[1] for r in regions) / n)


def push_direction(region: RegionInfo, regions: Sequence[RegionInfo], how: str) -> tuple[float, float]:
    x, y = region.centroid[0], region.centroid[1]
    if how == "inward":
        return walls.unit(-x, -y) or (1.0, 0.0)
    cx, cy = heap_centroid(regions)
    return walls.unit(x - cx, y - cy) or walls.unit(x, y) or (1.0, 0.0)


def push_plan(
    region: RegionInfo, obs: Observation, how: str, distance: float, at_edge: bool
) -> tuple[tuple[float, float], str] | None:
    """The push direction for `region` (``how``: outward or inward) and a note when the walls changed it; None
    when the region lies against the walls with no room to be pushed (at least half `distance`) any way, or
    (`at_edge`: an edge push) no room for the blade to come down behind it inside the tray."""
    u = push_direction(region, obs.regions, how)
    workspace = obs.workspace
    if workspace is None:
        return u, ""

    def blade_inside(d: tuple[float, float]) -> bool:
        return walls.blade_inside(edge_point(region, d), d, workspace)

    need = max(walls.MIN_PUSH, distance / 2)
    return walls.free_direction(
        region.centroid,
        region.size[0],
        region.size[1],
        region.yaw_deg,
        u,
        workspace,
        need,
        blade_inside if at_edge else None,
    )


def at_edge(tool: str, strategy: Strategy) -> bool:
    """Whether a push with `tool` touches the region at its edge (rule 10), not at its centroid (rule 9)."""
    return tool != "suction" and strategy.rule("boxes_tubes_gripper_edges") is not None


def edge_point(region: RegionInfo, direction: tuple[float, float]) -> Vec3:
    """Contact point on the far edge opposite `direction`, at the object's mid-height."""
    yaw = math.radians(region.yaw_deg)
    # direction in the region frame (L along yaw, W across)
    along = direction[0] * math.cos(yaw) + direction[1] * math.sin(yaw)
    across = -direction[0] * math.sin(yaw) + direction[1] * math.cos(yaw)
    half = abs(along) * region.size[0] / 2 + abs(across) * region.size[1] / 2
    x, y, z = region.centroid
    return (x - direction[0] * half, y - direction[1] * half, z - region.size[2] / 2)


def _order(
    kind: str, selector: str, pool: list[RegionInfo], obs: Observation, strategy: Strategy, notes: list[str]
) -> list[RegionInfo]:
    hx, hy = heap_centroid(obs.regions)

    def outer(r: RegionInfo) -> float:
        return -math.hypot(r.centroid[0] - hx, r.centroid[1] - hy)

    if selector == "largest":
        return sorted(pool, key=lambda r: (-r.size[0] * r.size[1], r.id))
    if selector == "outermost" or (kind == "push" and strategy.rule("outermost_first")):
        if selector != "outermost":
            notes.append("rule 8: outermost first")
        return sorted(pool, key=lambda r: (outer(r), r.id))
    if kind == "pick" and strategy.rule("topological_acquisition"):
        gens = topological_generations(obs)
        notes.append("rule 2: topological order")
        return sorted(pool, key=lambda r: (gens.get(r.id, 0), -r.centroid[2], r.id))
    return sorted(pool, key=lambda r: r.id)


def choose_target(
    t: Transition, strategy: Strategy, obs: Observation, ctx: Context
) -> tuple[RegionInfo | None, list[str], str]:
    """(target, notes, reason when there is none)."""
    notes: list[str] = []
    selector = str(t.args.get("target", "topmost" if t.action == "pick" else "any"))
    regions = list(obs.regions)
    if not regions:
        return None, notes, "no regions in the scene"
    no_repeat = strategy.rule("no_repeat")
    tolerance = float(no_repeat.params["tolerance"]) if no_repeat else 0.02
    if selector == "topmost":
        pool = [r for r in regions if r.topmost]
        if not pool:
            gens = topological_generations(obs)
            pool = [r for r in regions if gens.get(r.id) == 0]
            notes.append("no region is top-most: using the top component of the condensation")
    elif selector == "partially_visible":
        pool = [r for r in regions if r.partially_visible]
    elif selector == "another":
        pool = [r for r in regions if not same_target(r, ctx.last, tolerance)]
    elif selector == "last":
        pool = [r for r in regions if same_target(r, ctx.last, tolerance)]
    else:
        pool = regions
    if t.action == "pick" and strategy.rule("displace_non_graspable"):
        graspable = [r for r in pool if r.graspable]
        if len(graspable) < len(pool):
            notes.append("rule 4: non-graspable regions are not picked")
        pool = graspable
    if t.action == "push" and (rule7 := strategy.rule("displace_partially_visible")):
        partial = [r for r in pool if r.partially_visible]
        if partial or rule7.params["strict"]:
            pool = partial
            notes.append("rule 7: partially visible regions")
    if not pool:
        return None, notes, f"no {selector.replace('_', ' ')} region to {t.action}"
    ordered = _order(t.action, selector, pool, obs, strategy, notes)
    if selector == "last":
        ordered = nearest_first(ordered, ctx.last)
    if t.action == "push" and ctx.state == "unable_to_pick" and ctx.failed_pick is not None:
        failed = nearest_first(
            [r for r in ordered if same_target(r, ctx.failed_pick, tolerance)], ctx.failed_pick
        )
        if failed:
            ordered = failed + [r for r in ordered if r not in failed]
            notes.append("rule 4: displacing the region the pick failed on")
    if t.action == "pick" and ctx.failed_picks:

        def failed_alike(r: RegionInfo) -> bool:
            tool = _tool("pick", t.args, strategy, r, ctx, [])
            return any(f.tool == tool and same_target(r, f, tolerance) for f in ctx.failed_picks)

        ordered = others_first(ordered, failed_alike, notes, "a pick with this tool failed on it")
    if t.action == "push" and ctx.failed_pushes:
        ordered = others_first(
            ordered,
            lambda r: any(same_target(r, f, tolerance) for f in ctx.failed_pushes),
            notes,
            "a push failed on it",
        )
    if t.action == "push" and obs.workspace is not None:
        how = str(t.args.get("direction", "outward"))
        distance = _number(t.args, strategy, "distance", "push_distance", DEFAULT_PUSH_DISTANCE)
        roomy = [
            r
            for r in ordered
            if push_plan(
                r, obs, how, distance, at_edge(_tool("push", t.args, strategy, r, ctx, []), strategy)
            )
            is not None
        ]
        if len(roomy) < len(ordered):
            notes.append("no room to push a region against the tray walls")
            if not roomy:
                return None, notes, f"no {selector.replace('_', ' ')} region has room to be pushed"
        ordered = roomy
    if no_repeat and ACTIONS[t.action].targeted:
        x = int(no_repeat.params["x"])
        kept = [
            r
            for r in ordered
            if not (
                ctx.last is not None
                and ctx.last.kind == t.action
                and ctx.repeats >= x
                and same_target(r, ctx.last, tolerance)
            )
        ]
        if len(kept) < len(ordered):
            notes.append(
                f"rule 1: not a {x + 1}th {t.action} on region {ctx.last.target if ctx.last else '?'}"
            )
            if not kept:
                return (
                    None,
                    notes,
                    f"rule 1 (no_repeat): {t.action} already repeated {x} times on that target",
                )
        ordered = kept
    return ordered[0], notes, ""


def _tool(
    action: str,
    args: Mapping[str, Any],
    strategy: Strategy,
    region: RegionInfo,
    ctx: Context,
    notes: list[str],
) -> str:
    tool = str(args.get("tool", "auto"))
    if tool != "auto":
        return tool
    flat = region.shape == "flat"
    if flat and strategy.rule("flats_by_suction"):
        notes.append("rule 9: flat by suction at the visible centroid")
        return "suction"
    if not flat and (rule10 := strategy.rule("boxes_tubes_gripper_edges")):
        if action == "push":
            notes.append("rule 10: pushed at the edge")
            return "push_tool"
        if min(region.size[0], region.size[1]) > float(rule10.params["max_opening"]):
            notes.append("rule 10: wider than the gripper opens, suction")
            return "suction"
        tolerance = float(strategy.rules["no_repeat"].params["tolerance"])
        if any(f.tool == "gripper" and same_target(region, f, tolerance) for f in ctx.failed_picks):
            notes.append("rule 10: the gripper failed on it, suction")
            return "suction"
        notes.append("rule 10: box/tube by the gripper")
        return "gripper"
    return "push_tool" if action == "push" else "gripper"


def _number(args: Mapping[str, Any], strategy: Strategy, arg: str, param: str, default: float) -> float:
    value = args.get(arg, strategy.params.get(param, default))
    return float(value) if isinstance(value, int | float) else default


def resolve(
    t: Transition, strategy: Strategy, obs: Observation, ctx: Context
) -> tuple[ActionRequest | None, str]:
    """The request for `t` in this situation, or (None, why it cannot be done)."""
    if t.action in ("pick", "push"):
        region, notes, why = choose_target(t, strategy, obs, ctx)
        if region is None:
            return None, why
        return request_for(t.action, t.args, strategy, obs, ctx, region, notes), ""
    return request_for(t.action, t.args, strategy, obs, ctx), ""


def request_for(
    action: str,
    args: Mapping[str, Any],
    strategy: Strategy,
    obs: Observation,
    ctx: Context,
    region: RegionInfo | None = None,
    notes: Sequence[str] = (),
) -> ActionRequest:
    """The request for `action` with `args` (a transition's, or a user's), on `region` for pick and push:
    the tool by rules 9 and 10, the contact point, the strategy's defaults for what `args` leaves out."""
    if action in ("look", "stop", "release_tool"):
        return ActionRequest(action, notes=tuple(notes))
    if action == "shake":
        return ActionRequest(
            "shake",
            amplitude=_number(args, strategy, "amplitude", "shake_amplitude", DEFAULT_SHAKE["amplitude"]),
            frequency=_number(args, strategy, "frequency", "shake_frequency", DEFAULT_SHAKE["frequency"]),
            duration=_number(args, strategy, "duration", "shake_duration", DEFAULT_SHAKE["duration"]),
            notes=tuple(notes),
        )
    if action == "get_tool":
        tool = str(args.get("tool", "auto"))
        return ActionRequest("get_tool", tool=(ctx.last_tool or "suction") if tool == "auto" else tool)
    if region is None:
        raise ValueError(f"{action} needs a target region")
    notes = list(notes)
    tool = _tool(action, args, strategy, region, ctx, notes)
    if action == "pick":
        return ActionRequest(
            "pick",
            tool=tool,
            target_region=region.id,
            target_centroid=region.centroid,
            point=region.centroid,
            yaw_deg=region.yaw_deg if tool == "gripper" else None,
            notes=tuple(notes),
        )
    how = str(args.get("direction", "outward"))
    distance = _number(args, strategy, "distance", "push_distance", DEFAULT_PUSH_DISTANCE)
    edge = at_edge(tool, strategy)
    plan = push_plan(region, obs, how, distance, edge)
    if plan is None:  # a user's push at a wall: as asked (the action reports it cannot be made)
        direction = push_direction(region, obs.regions, how)
    else:
        direction, note = plan
        if note:
            notes.append(note)
    point = edge_point(region, direction) if edge else region.centroid
    return ActionRequest(
        "push",
        tool=tool,
        target_region=region.id,
        target_centroid=region.centroid,
        point=point,
        direction=direction,
        distance=distance,
        notes=tuple(notes),
    )
