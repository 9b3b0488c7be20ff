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
            g.add_node(e.id, name=e.spec.name or e.body, kind=e.spec.kind, shape=SHAPE_OF_KIND[e.spec.kind])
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
    return Truth(g, scene_state(g), hidden)
