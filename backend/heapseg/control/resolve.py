"""Turning a transition's arguments into a concrete `ActionRequest` (rules 1, 2, 4, 7, 8, 9, 10 act here).

Target selection: the selector (`topmost`, `partially_visible`, `outermost`, `largest`, `any`, `another`,
`last`) picks a pool of regions, the rules filter and order it, and rule 1 skips candidates that would
repeat the same action on the same object once too often. The first remaining candidate is the target.

Geometry: the heap centroid is the mean of the region centroids; ``outward`` pushes go radially away from it
(from the tray centre when the region sits on it), ``inward`` pushes go toward the tray centre. An edge push
(rule 10) touches the region on its far side opposite the push direction, at mid-height of the object.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import networkx as nx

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
    failed_pick: LastAction | None
    """The pick that led to unable_to_pick most recently (cleared by a successful pick)."""
    last_tool: str | None


def same_target(region: RegionInfo, last: LastAction | None, tolerance: float) -> bool:
    """Whether `region` is the object `last` acted on (by centroid within `tolerance`, else by id)."""
    if last is None or last.target is None:
        return False
    if last.centroid is not None:
        return math.dist(region.centroid, last.centroid) <= tolerance
    return region.id == last.target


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


def _unit(dx: float, dy: float) -> tuple[float, float] | None:
    norm = math.hypot(dx, dy)
    return (dx / norm, dy / norm) if norm > 1e-9 else None


def push_direction(region: RegionInfo, regions: Sequence[RegionInfo], how: str) -> tuple[float, float]:
    x, y = region.centroid[0], region.centroid[1]
    if how == "inward":
        return _unit(-x, -y) or (1.0, 0.0)
    cx, cy = heap_centroid(regions)
    return _unit(x - cx, y - cy) or _unit(x, y) or (1.0, 0.0)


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
    if t.action == "push" and ctx.state == "unable_to_pick" and ctx.failed_pick is not None:
        failed = [r for r in ordered if same_target(r, ctx.failed_pick, tolerance)]
        if failed:
            ordered = failed + [r for r in ordered if r not in failed]
            notes.append("rule 4: displacing the region the pick failed on")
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
        failed = ctx.failed_pick
        tolerance = float(strategy.rules["no_repeat"].params["tolerance"])
        if failed is not None and failed.tool == "gripper" and same_target(region, failed, tolerance):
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
        return ActionRequest("get_tool", tool=(ctx.last_tool or "gripper") if tool == "auto" else tool)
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
    direction = push_direction(region, obs.regions, str(args.get("direction", "outward")))
    at_centroid = tool == "suction" or not strategy.rule("boxes_tubes_gripper_edges")
    point = region.centroid if at_centroid else edge_point(region, direction)
    return ActionRequest(
        "push",
        tool=tool,
        target_region=region.id,
        target_centroid=region.centroid,
        point=point,
        direction=direction,
        distance=_number(args, strategy, "distance", "push_distance", DEFAULT_PUSH_DISTANCE),
        notes=tuple(notes),
    )
