"""Which object rests on which, from MuJoCo contacts, and how many layers deep that makes a heap.

The support relation is the ground truth's On-Top-Of (see `heapseg.cell.truth`); the heap builder reads it
too, to stack a heap to a requested depth.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

import mujoco
import networkx as nx

SUPPORT_NORMAL_Z = 0.4
"""A contact whose normal is this close to vertical (|n_z|) is support, not side-by-side touching."""
TOUCH_DIST = 0.001
"""Metres: contacts farther apart than this (within the margin, not touching) do not support."""


def awake_copy(m: mujoco.MjModel, d0: mujoco.MjData) -> mujoco.MjData:
    """A copy of the state at rest with every contact computed: sleeping bodies report no new contacts, so
    the collision pass runs with sleep switched off, on a copy, leaving the simulation undisturbed."""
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
    return d


def support_edges(
    m: mujoco.MjModel, d: mujoco.MjData, object_of_root: Mapping[int, int], present: Collection[int]
) -> list[tuple[int, int]]:
    """(u, v): object u rests on object v, among the objects in `present`, once each in contact order.

    `object_of_root` maps an object's root body (the free body, child of the world) to its id: the contacts
    of every body below it (a flexible flat's plates) are the object's.
    """
    root = m.body_rootid
    edges: dict[tuple[int, int], None] = {}
    for i in range(d.ncon):
        c = d.contact[i]
        if c.dist > TOUCH_DIST:
            continue
        o1 = object_of_root.get(int(root[m.geom_bodyid[c.geom1]]))
        o2 = object_of_root.get(int(root[m.geom_bodyid[c.geom2]]))
        if o1 is None or o2 is None or o1 == o2 or o1 not in present or o2 not in present:
            continue
        nz = float(c.frame[2])  # contact normal points from geom1 to geom2
        if abs(nz) < SUPPORT_NORMAL_Z:
            continue
        edges[(o1, o2) if nz < 0 else (o2, o1)] = None
    return list(edges)


def levels(graph: nx.DiGraph) -> dict[int, int]:
    """Each object's layer: 1 on the tray, else one more than the highest layer it rests on.

    Objects resting on one another in a cycle (a ring of shingled flats) share one layer: the layers are
    those of the graph's condensation, each strongly connected part counted once.
    """
    parts = nx.condensation(graph)
    level: dict[int, int] = {}
    for part in reversed(list(nx.topological_sort(parts))):
        below = [level[v] for v in parts.successors(part)]
        level[part] = 1 + max(below, default=0)
    return {n: level[parts.graph["mapping"][n]] for n in graph.nodes}


def depth(graph: nx.DiGraph) -> int:
    """Object layers of a heap: the support graph's longest chain (0 for an empty tray)."""
    return max(levels(graph).values(), default=0)
