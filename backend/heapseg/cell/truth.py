"""Ground truth, for evaluation only: the true object-level On-Top-Of relation and scene state.

Computed from MuJoCo contacts with the heap woken up (sleeping bodies report no new contacts), on a copy
of the state so that the evaluation does not disturb the simulation.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import networkx as nx
import numpy as np

from heapseg.cell.cell import Cell
from heapseg.cell.model import GROUP_OBJECT, GROUP_TRAY, ObjectEntry
from heapseg.perception.state import SceneState, scene_state

SHAPE_OF_KIND = {"parcel": "box", "flat": "flat", "tube": "tube"}
"""The vision class each kind of object should be seen as."""
SUPPORT_NORMAL_Z = 0.4
"""A contact whose normal is this close to vertical (|n_z|) is support, not side-by-side touching."""
MIN_VISIBLE_PIXELS = 30


@dataclass(frozen=True)
class Truth:
    """What is really in the tray."""

    graph: nx.DiGraph
    """Vertices: object ids in the tray (attributes name, kind, shape, visible_pixels); u -> v: u rests on v."""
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
            g.add_node(e.id, name=e.spec.name or e.body, kind=e.spec.mail_class,
                       shape=SHAPE_OF_KIND[e.spec.mail_class])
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


def lies_over(cell: Cell, samples: int = 6, layers: int = 6) -> set[tuple[int, int]]:
    """Pairs (u, v): v is somewhere straight below u (u rests on v, or overhangs it, maybe with others between).

    That is what a border between two regions in a range image can show: the higher side covers part of the
    lower one. Samples a grid on each object's lowest face (boxes, flats) or bottom line (tubes) and casts
    rays down from just inside it, through every object below in turn.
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
        for start in _underside_points(d.xpos[b], d.xmat[b].reshape(3, 3), e, samples):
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
        out |= {(e.id, v) for v, n in hits.items() if n >= 2}
    return out


def _underside_points(pos: np.ndarray, rot: np.ndarray, e: ObjectEntry, samples: int) -> list[np.ndarray]:
    """World points just inside the lowest face of a box or flat, or the bottom line of a tube."""
    grid = np.linspace(-0.9, 0.9, samples)
    hx, hy, hz = e.spec.half_extents
    if e.spec.kind == "tube":
        radial = rot.T @ np.array([0.0, 0.0, -1.0])
        radial[0] = 0.0
        radial = radial / (np.linalg.norm(radial) or 1.0)
        local = [np.array([gx * hx, 0.0, 0.0]) + radial * hy * 0.97 for gx in grid]
    else:
        axis = int(np.argmax(np.abs(rot[2])))
        half = np.array([hx, hy, hz])
        a, b = [i for i in range(3) if i != axis]
        local = []
        for ga in grid:
            for gb in grid:
                p = np.zeros(3)
                p[axis] = -np.sign(rot[2, axis]) * half[axis] * 0.97
                p[a], p[b] = ga * half[a], gb * half[b]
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
