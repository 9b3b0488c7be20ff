"""Heaps stacked like the paper's: "created by stacking these objects at random to an average of five object
layers per heap".

The heap is built layer by layer, a pyramid (more objects low than high, at least one on every layer):
each object of a layer is dropped where rays cast down its plan find the layer below and nothing higher (on
the first layer, the bare tray), the layer settles, and the true support graph says which layer everything
came to rest on. A layer lost to sliding is built again on the highest one that held, with an object kept
back for every layer still to come; once the depth is made, the objects left fill the layers below the top.
The depth is the support graph's longest chain (`heapseg.cell.support.depth`).
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

import mujoco
import networkx as nx
import numpy as np

from heapseg.cell.build.groups import GROUP_OBJECT, GROUP_TRAY
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.heap import SettleReport, drop_pose, in_tray, lift_clear, settle, unpark
from heapseg.cell.physics import set_free_pose
from heapseg.cell.support import levels

CANDIDATES = 48
"""Drop positions tried per object; half of them over objects of the layer below."""
FOOTPRINT = 5
"""Rays per side of an object's plan (5 x 5) that find what it would land on."""
FOOTPRINT_MARGIN = 0.005
"""m: the plan the rays cover reaches this far beyond the object's sides, so that it does not land with
an edge on a neighbour of its own layer."""


def layer_sizes(count: int, layers: int, rng: np.random.Generator) -> list[int]:
    """Objects per layer, bottom first: one on each (the chain that makes the depth), the rest drawn with
    weights falling linearly from the bottom layer to the top, a pyramid."""
    layers = max(1, min(layers, count))
    weights = np.arange(layers, 0, -1, dtype=float)
    extra = rng.multinomial(count - layers, weights / weights.sum())
    return [1 + int(n) for n in extra]


def stack(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    entries: list[ObjectEntry],
    inner_half: tuple[float, float],
    spread: float,
    layers: int,
    rng: np.random.Generator,
    support: Callable[[], nx.DiGraph],
    geom_object: np.ndarray,
    deadline: float | None = None,
) -> SettleReport:
    """Stack `entries` to `layers` object layers; `support` reads the true support graph of the objects in
    the tray, `geom_object` maps a geom to its object id (0 for none); `deadline` bounds the wall clock
    as in `settle`."""
    wall = time.perf_counter()
    sizes = layer_sizes(len(entries), layers, rng)
    layers = len(sizes)
    ids = {e.id: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, e.body) for e in entries}
    queue = list(entries)
    reached: dict[int, int] = {}
    sim, waves, redropped, at_rest = 0.0, 0, 0, True
    while queue:
        depth = max(reached.values(), default=0)
        if depth < layers:
            # The next layer up, keeping an object back for each layer still above it.
            aim = depth + 1
            take = max(1, min(sizes[aim - 1], len(queue) - (layers - aim)))
            wave, queue = queue[:take], queue[take:]
            aims = [aim] * len(wave)
        else:
            # The depth is made: the rest fill the layers below the top (one that slips a layer up on
            # landing does not make the heap deeper).
            wave, queue = queue, []
            below = max(1, layers - 1)
            weights = np.arange(below, 0, -1, dtype=float)
            aims = (rng.choice(below, size=len(wave), p=weights / weights.sum()) + 1).tolist()
        planned = dict(reached)
        for e, aim in zip(wave, aims, strict=True):
            x, y = _drop_xy(m, d, e, aim, planned, inner_half, spread, rng, geom_object)
            pos, quat = drop_pose(m, d, e, x, y, e.spec.rpy_deg)
            set_free_pose(m, d, ids[e.id], pos, quat)
            lift_clear(m, d, ids[e.id])
            unpark(m, ids[e.id])
            planned[e.id] = aim
        waves += 1
        poured = [e for e in entries if e.id in planned]
        for attempt in range(6):
            seconds, at_rest = settle(m, d, [ids[e.id] for e in poured], deadline=deadline)
            sim += seconds
            escaped = [e for e in poured if not in_tray(d.xpos[ids[e.id]], inner_half, 0.005)]
            if not escaped or attempt == 5:
                break
            for e in escaped:
                redropped += 1
                x, y = _drop_xy(m, d, e, 1, {}, inner_half, spread, rng, geom_object)
                pos, quat = drop_pose(m, d, e, x, y, e.spec.rpy_deg)
                set_free_pose(m, d, ids[e.id], pos, quat)
                lift_clear(m, d, ids[e.id])
        reached = {n: lv for n, lv in levels(support()).items() if n in planned}
    mujoco.mj_forward(m, d)
    return SettleReport(sim, time.perf_counter() - wall, waves, redropped, at_rest)


def _drop_xy(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    e: ObjectEntry,
    aim: int,
    level: dict[int, int],
    inner_half: tuple[float, float],
    spread: float,
    rng: np.random.Generator,
    geom_object: np.ndarray,
) -> tuple[float, float]:
    """A drop position over the central `spread` of the tray where `e` would land on layer `aim - 1` and on
    nothing higher; failing that, the position that comes closest (from below)."""
    hx, hy = inner_half[0] * spread, inner_half[1] * spread
    below = [n for n, lv in level.items() if lv == aim - 1]
    best: tuple[float, float, float] | None = None
    for i in range(CANDIDATES):
        if below and i % 2 == 0:
            x, y = _over(d, m, below[int(rng.integers(len(below)))], rng, geom_object)
        else:
            x, y = float(rng.uniform(-hx, hx)), float(rng.uniform(-hy, hy))
        x, y = float(np.clip(x, -hx, hx)), float(np.clip(y, -hy, hy))
        lands = 1 + max((level.get(o, 1) for o in _under(m, d, e, x, y, geom_object)), default=0)
        if lands == aim:
            return x, y
        miss = float(aim - lands) if lands < aim else 10.0 + lands - aim
        if best is None or miss < best[0]:
            best = (miss, x, y)
    assert best is not None
    return best[1], best[2]


def _over(
    d: mujoco.MjData, m: mujoco.MjModel, obj: int, rng: np.random.Generator, geom_object: np.ndarray
) -> tuple[float, float]:
    """A random point over the plan of object `obj` (its geoms' centres, jittered by half their size)."""
    geoms = np.flatnonzero(geom_object == obj)
    g = int(geoms[int(rng.integers(len(geoms)))])
    reach = 0.5 * float(max(m.geom_size[g][:2]))
    x, y = d.geom_xpos[g][:2] + rng.uniform(-reach, reach, 2)
    return float(x), float(y)


def _under(
    m: mujoco.MjModel, d: mujoco.MjData, e: ObjectEntry, x: float, y: float, geom_object: np.ndarray
) -> set[int]:
    """The objects straight below the plan of `e` dropped at (x, y) with its yaw."""
    hx, hy, _ = e.spec.half_extents
    yaw = math.radians(e.spec.rpy_deg[2])
    c, s = math.cos(yaw), math.sin(yaw)
    groups = np.zeros(6, dtype=np.uint8)
    groups[GROUP_TRAY] = groups[GROUP_OBJECT] = 1
    gid = np.zeros(1, dtype=np.int32)
    hit: set[int] = set()
    for u in np.linspace(-hx - FOOTPRINT_MARGIN, hx + FOOTPRINT_MARGIN, FOOTPRINT):
        for v in np.linspace(-hy - FOOTPRINT_MARGIN, hy + FOOTPRINT_MARGIN, FOOTPRINT):
            start = np.array([x + c * u - s * v, y + s * u + c * v, 2.0])
            mujoco.mj_ray(m, d, start, np.array([0.0, 0.0, -1.0]), groups, 1, -1, gid)
            if gid[0] >= 0 and geom_object[gid[0]] > 0 and geom_object[gid[0]] != e.id:
                hit.add(int(geom_object[gid[0]]))
    return hit
