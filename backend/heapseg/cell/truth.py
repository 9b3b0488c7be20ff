"""Ground truth, for evaluation only: the true object-level On-Top-Of relation and scene state.

Computed from MuJoCo contacts with the heap woken up (sleeping bodies report no new contacts), on a copy
of the state so that the evaluation does not disturb the simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import networkx as nx
import numpy as np

from heapseg.cell.build.groups import GROUP_OBJECT, GROUP_TRAY
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.cell import Cell
from heapseg.perception.state import SceneState, scene_state
from heapseg.vocabulary import MailClass

SUPPORT_NORMAL_Z = 0.4
"""A contact whose normal is this close to vertical (|n_z|) is support, not side-by-side touching."""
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


def true_graph(cell: Cell) -> nx.DiGraph:
    m, d0 = cell.m, cell.d
    d = mujoco.MjData(m)
    d.qpos[:] = d0.qpos
    d.qvel[:] = 0.0
    d.mocap_pos[:] = d0.mocap_pos
    d.mocap_quat[:] = d0.mocap_quat
    flags = m.opt.enableflags
    m.opt.enableflags = flags & ~int(mujoco.mjtEnableBit.mjENBL_SLEEP)
    try:
        mujoco.mj_forward(m, d)
    finally:
        m.opt.enableflags = flags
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
    for i in range(d.ncon):
        c = d.contact[i]
        if c.dist > 0.001:
            continue
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        o1, o2 = body_to_obj.get(b1), body_to_obj.get(b2)
        if o1 is None or o2 is None or o1 == o2 or o1 not in in_tray or o2 not in in_tray:
            continue
        nz = float(c.frame[2])  # contact normal points from geom1 to geom2
        if abs(nz) < SUPPORT_NORMAL_Z:
            continue
        top, bottom = (o1, o2) if nz < 0 else (o2, o1)
        g.add_edge(top, bottom)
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
        for start in _underside_points(d.xpos[b], d.xmat[b].reshape(3, 3), e, spacing):
            exclude = b
            for _ in range(layers):
                dist = mujoco.mj_ray(m, d, start, down, groups, 1, exclude, gid)
                if dist < 0 or gid[0] < 0:
                    break
                body = int(m.geom_bodyid[gid[0]])
                other = body_to_obj.get(body)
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


def _underside_points(pos: np.ndarray, rot: np.ndarray, e: ObjectEntry, spacing: float) -> list[np.ndarray]:
    """World points just inside every downward-facing face of a box or flat, or a tube's lower barrel."""
    hx, hy, hz = e.spec.half_extents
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
