"""Ground truth, for evaluation only: the true object-level On-Top-Of relation and scene state.

Computed from MuJoCo contacts with the heap woken up (sleeping bodies report no new contacts), on a copy
of the state so that the evaluation does not disturb the simulation (`heapseg.cell.support`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import networkx as nx
import numpy as np

from heapseg.cell.build.groups import GROUP_OBJECT, GROUP_TRAY
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.cell import Cell
from heapseg.cell.physics import object_geoms
from heapseg.cell.support import awake_copy, depth, support_edges
from heapseg.perception.state import SceneState, scene_state
from heapseg.vocabulary import MailClass

MIN_VISIBLE_PIXELS = 30


@dataclass(frozen=True)
class Truth:
    """What is really in the tray."""

    graph: nx.DiGraph
    """Vertices: object ids in the tray (name, kind, shape, visible_pixels); u -> v: u rests on v."""
    state: SceneState
    hidden: tuple[int, ...]
    """Objects in the tray that the range sensor cannot see at all: vision alone cannot get them right."""
    over: frozenset[tuple[int, int]] = frozenset()
    """u -> v where u lies over v (rests on it, or covers part of it from above): the spatial relation a
    range image can show, against which the perceived edges are scored."""

    @property
    def layers(self) -> int:
        """Object layers of the heap: the longest chain of `graph` (objects resting on one another in a
        cycle count as one layer)."""
        return depth(self.graph)


def true_graph(cell: Cell) -> nx.DiGraph:
    """Object ids in the tray (name, kind, shape); u -> v where u rests on v."""
    body_to_obj = {b: e.id for e, b in zip(cell.objects, cell.body_ids, strict=True)}
    in_tray = {e.id for e in cell.objects_in_tray()}
    g = nx.DiGraph()
    for e in cell.objects:
        if e.id in in_tray:
            g.add_node(
                e.id,
                name=e.spec.name or e.body,
                kind=e.spec.mail_class,
                shape=e.spec.mail_class.shape,
            )
    g.add_edges_from(support_edges(cell.m, awake_copy(cell.m, cell.d), body_to_obj, in_tray))
    return g


SAMPLE_SPACING_M = 0.004
"""Spacing of the rays cast down from an object's underside by `lies_over`: two pixels of the 320x240
sensor, so an overhang a range image can show (a strip a few pixels wide) is hit by several rays."""
SAMPLE_INSET_M = 0.0015
"""The rays start this far inside the underside's rim (not a share of the size, which left the outer
centimetre of a large flat unsampled)."""
MIN_OVER_HITS = 2
"""u lies over v when at least this many of u's rays meet v: an overlap of about 0.3 cm^2 or more."""


def lies_over(cell: Cell, spacing: float = SAMPLE_SPACING_M, layers: int = 6) -> set[tuple[int, int]]:
    """Pairs (u, v): v is somewhere straight below u (u rests on or overhangs v, maybe with others between).

    That is what a border between two regions in a range image can show: the higher side covers part of the
    lower one. Samples a regular grid, `spacing` apart, on every downward-facing face of each box or flat and
    on the lower half of each tube's barrel, and casts rays down from just inside it, through every object
    below in turn. (Sampling only a 6 x 6 grid at 90 % of the lowest face, or a tube's bottom line, missed
    the narrow overhangs a range image shows plainly: a tube's flank over the box beside it, the rim of a
    large flat over its neighbour.)
    """
    m, d = cell.m, cell.d
    mujoco.mj_forward(m, d)
    body_to_obj = {b: e.id for e, b in zip(cell.objects, cell.body_ids, strict=True)}
    in_tray = {e.id for e in cell.objects_in_tray()}
    groups = np.zeros(6, dtype=np.uint8)
    groups[GROUP_TRAY] = groups[GROUP_OBJECT] = 1
    down = np.array([0.0, 0.0, -1.0])
    gid = np.zeros(1, dtype=np.int32)
    out: set[tuple[int, int]] = set()
    for e, b in zip(cell.objects, cell.body_ids, strict=True):
        if e.id not in in_tray:
            continue
        hits: dict[int, int] = {}
        for part, start in _underside(cell, e, b, spacing):
            exclude = part
            for _ in range(layers):
                dist = mujoco.mj_ray(m, d, start, down, groups, 1, exclude, gid)
                if dist < 0 or gid[0] < 0:
                    break
                body = int(m.geom_bodyid[gid[0]])
                other = body_to_obj.get(int(m.body_rootid[body]))
                if other is None:
                    break  # the tray
                if other in in_tray and other != e.id:
                    hits[other] = hits.get(other, 0) + 1
                start = start + down * (dist + 0.001)
                exclude = body
        out |= {(e.id, v) for v, n in hits.items() if n >= MIN_OVER_HITS}
    return out


def _grid(half: float, spacing: float) -> np.ndarray:
    """Points from -half to +half (less the inset), at most `spacing` apart."""
    reach = max(half - SAMPLE_INSET_M, 0.0)
    return np.linspace(-reach, reach, max(2, int(np.ceil(2 * reach / spacing)) + 1))


def _underside(cell: Cell, e: ObjectEntry, body: int, spacing: float) -> list[tuple[int, np.ndarray]]:
    """(body, world point) just inside the underside of each rigid part of an object: the object itself, or
    each plate of a flexible flat (the body its rays must not hit first)."""
    m, d = cell.m, cell.d
    if not (e.spec.flexible and e.spec.mesh is None):
        return [(body, p) for p in _underside_points(d.xpos[body], d.xmat[body].reshape(3, 3), e, spacing)]
    out: list[tuple[int, np.ndarray]] = []
    for g in object_geoms(m, body):
        half = (float(m.geom_size[g][0]), float(m.geom_size[g][1]), float(m.geom_size[g][2]))
        points = _underside_points(d.geom_xpos[g], d.geom_xmat[g].reshape(3, 3), e, spacing, half)
        out += [(int(m.geom_bodyid[g]), p) for p in points]
    return out


def _underside_points(
    pos: np.ndarray,
    rot: np.ndarray,
    e: ObjectEntry,
    spacing: float,
    half_extents: tuple[float, float, float] | None = None,
) -> list[np.ndarray]:
    """World points just inside every downward-facing face of a box or flat (or of a box of
    `half_extents`: one plate of a flexible flat), or a tube's lower barrel."""
    hx, hy, hz = half_extents or e.spec.half_extents
    local: list[np.ndarray] = []
    if e.spec.kind == MailClass.TUBE:
        r = hy
        # Directions around the axis (local x) whose outward normal points down in the world.
        n_arc = max(3, int(np.ceil(np.pi * r / spacing)) + 1)
        for phi in np.linspace(0.0, 2 * np.pi, 2 * n_arc, endpoint=False):
            radial = np.array([0.0, np.cos(phi), np.sin(phi)])
            if (rot @ radial)[2] >= -0.05:
                continue
            local += [np.array([gx, 0.0, 0.0]) + radial * (r - SAMPLE_INSET_M) for gx in _grid(hx, spacing)]
    else:
        half = np.array([hx, hy, hz])
        for axis in range(3):
            for sign in (-1.0, 1.0):
                if sign * rot[2, axis] >= -0.05:
                    continue  # this face does not look down
                a, b = [i for i in range(3) if i != axis]
                for ga in _grid(half[a], spacing):
                    for gb in _grid(half[b], spacing):
                        p = np.zeros(3)
                        p[axis] = sign * max(half[axis] - SAMPLE_INSET_M, 0.0)
                        p[a], p[b] = ga, gb
                        local.append(p)
    return [pos + rot @ p for p in local]


def truth(cell: Cell, labels: np.ndarray | None = None) -> Truth:
    """The true relation and state; `labels` (the ground-truth label image) marks which objects are seen."""
    g = true_graph(cell)
    if labels is None:
        labels = cell.label_image()
    ids, counts = np.unique(labels[labels > 0], return_counts=True)
    seen = dict(zip(ids.tolist(), counts.tolist(), strict=True))
    for n in g.nodes:
        g.nodes[n]["visible_pixels"] = int(seen.get(n, 0))
    hidden = tuple(sorted(n for n in g.nodes if g.nodes[n]["visible_pixels"] < MIN_VISIBLE_PIXELS))
    return Truth(g, scene_state(g), hidden, frozenset(lies_over(cell) | set(g.edges)))
