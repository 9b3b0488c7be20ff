"""The geometry the rules and the request builders share: the heap's centroid, the topological generations of
the On-Top-Of digraph, push directions and contact points.

The heap centroid is the mean of the region centroids; ``outward`` pushes go radially away from it (from
the tray centre when the region sits on it), ``inward`` pushes go toward the tray centre. When the
observation knows the tray's walls, a push direction without room (the region lies against a wall) slides
along the wall or turns away from it, and a region with room in no direction is not a push target
(`heapseg.control.walls`). An edge push (rule 10) touches the region on its far side opposite the push
direction, at mid-height of the object.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import networkx as nx

from heapseg.control import walls
from heapseg.control.observation import Observation, RegionInfo, Vec3
from heapseg.control.vocabulary import INWARD


def heap_centroid(regions: Sequence[RegionInfo]) -> tuple[float, float]:
    n = max(len(regions), 1)
    return (sum(r.centroid[0] for r in regions) / n, sum(r.centroid[1] for r in regions) / n)


def outermost_first(pool: list[RegionInfo], obs: Observation) -> list[RegionInfo]:
    """`pool` farthest from the heap centroid first (then by id)."""
    hx, hy = heap_centroid(obs.regions)
    return sorted(pool, key=lambda r: (-math.hypot(r.centroid[0] - hx, r.centroid[1] - hy), r.id))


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


def push_direction(region: RegionInfo, regions: Sequence[RegionInfo], how: str) -> tuple[float, float]:
    x, y = region.centroid[0], region.centroid[1]
    if how == INWARD:
        return walls.unit(-x, -y) or (1.0, 0.0)
    cx, cy = heap_centroid(regions)
    return walls.unit(x - cx, y - cy) or walls.unit(x, y) or (1.0, 0.0)


def edge_point(region: RegionInfo, direction: tuple[float, float]) -> Vec3:
    """Contact point on the far edge opposite `direction`, at the object's mid-height."""
    yaw = math.radians(region.yaw_deg)
    # direction in the region frame (L along yaw, W across)
    along = direction[0] * math.cos(yaw) + direction[1] * math.sin(yaw)
    across = -direction[0] * math.sin(yaw) + direction[1] * math.cos(yaw)
    half = abs(along) * region.size[0] / 2 + abs(across) * region.size[1] / 2
    x, y, z = region.centroid
    return (x - direction[0] * half, y - direction[1] * half, z - region.size[2] / 2)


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
