"""Building a heap: placing declared objects, pouring random ones in waves, letting physics settle them."""

from __future__ import annotations

import time
from dataclasses import dataclass

import mujoco
import numpy as np

from heapseg.cell.build.groups import GROUP_OBJECT, GROUP_TRAY
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.physics import (
    free_qpos_adr,
    is_asleep,
    max_speed,
    object_root,
    rpy_to_quat,
    set_free_pose,
    wake_all,
)
from heapseg.errors import HeapsegError


class SimulationError(HeapsegError):
    """MuJoCo diverged (and reset its state), or the heap ran out of its budget: it is no longer what it was.

    `body` is the body where MuJoCo first found a bad value, if it said (its DOF or qpos index)."""

    def __init__(self, message: str, body: int | None = None) -> None:
        self.body = body
        super().__init__(message)


REST_SPEED = 0.005
"""m/s: below this every object counts as at rest (or MuJoCo has put it to sleep)."""
SETTLE_SECONDS = 6.0
"""Simulated seconds one settle may take before it gives up (the heap is then not at rest)."""
HEAP_SECONDS = 60.0
"""Simulated seconds pouring a whole heap may take: past it no wave is settled or dropped again. A 40-object
heap takes about 13 s; without a bound, objects that keep escaping cost up to 6 settles per wave."""
HEAP_WALL_SECONDS = 300.0
"""Wall-clock seconds building a heap may take, whatever the machine: past it the build fails (a clear
error, not a hang). About 20 times what the largest heap needs on a busy machine."""
_BAD_STATE = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQPOS,
)
"""MuJoCo's warnings that it found NaN or a huge value in the state, and reset it."""


@dataclass(frozen=True)
class SettleReport:
    """How a heap came to rest."""

    sim_seconds: float
    wall_seconds: float
    waves: int
    redropped: int
    """Objects that left the tray and were dropped again (never silently lost)."""
    at_rest: bool


def supporting_height(m: mujoco.MjModel, d: mujoco.MjData, x: float, y: float, radius: float) -> float:
    """The highest tray or object surface under a disc of `radius` around (x, y), by ray casting down."""
    mujoco.mj_forward(m, d)
    groups = np.zeros(6, dtype=np.uint8)
    groups[GROUP_TRAY] = groups[GROUP_OBJECT] = 1
    top = 0.0
    gid = np.zeros(1, dtype=np.int32)
    for dx, dy in (
        (0, 0),
        (radius, 0),
        (-radius, 0),
        (0, radius),
        (0, -radius),
        (0.7 * radius, 0.7 * radius),
        (-0.7 * radius, 0.7 * radius),
        (0.7 * radius, -0.7 * radius),
        (-0.7 * radius, -0.7 * radius),
    ):
        start = np.array([x + dx, y + dy, 2.0])
        dist = mujoco.mj_ray(m, d, start, np.array([0.0, 0.0, -1.0]), groups, 1, -1, gid)
        if dist >= 0 and gid[0] >= 0:
            top = max(top, 2.0 - dist)
    return top


def vertical_half_extent(entry: ObjectEntry, quat: np.ndarray) -> float:
    """Half the height of the object's world-aligned bounding box in the given orientation."""
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, quat)
    r = rot.reshape(3, 3)
    return float(np.abs(r[2]) @ np.array(entry.spec.half_extents))


def drop_pose(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    entry: ObjectEntry,
    x: float,
    y: float,
    rpy_deg: tuple[float, float, float],
    clearance: float = 0.006,
) -> tuple[np.ndarray, np.ndarray]:
    quat = rpy_to_quat(rpy_deg)
    radius = 0.6 * max(entry.spec.half_extents[:2])
    z = supporting_height(m, d, x, y, radius) + vertical_half_extent(entry, quat) + clearance
    return np.array([x, y, z]), quat


def place(m: mujoco.MjModel, d: mujoco.MjData, entry: ObjectEntry) -> None:
    """Put a declared object where its scene file says (or drop it onto whatever is below), unpark it."""
    body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, entry.body)
    spec = entry.spec
    if spec.dropped:
        pos, quat = drop_pose(m, d, entry, spec.position[0], spec.position[1], spec.rpy_deg)
        set_free_pose(m, d, body, pos, quat)
        lift_clear(m, d, body)
    else:
        pos, quat = np.array(spec.position, dtype=float), rpy_to_quat(spec.rpy_deg)
        set_free_pose(m, d, body, pos, quat)
    unpark(m, body)


def unpark(m: mujoco.MjModel, body: int) -> None:
    """Let gravity act on an object parked above the cell (on every part of it: a flexible flat's plates
    floated with it)."""
    m.body_gravcomp[m.body_rootid == body] = 0.0


def deepest_penetration(m: mujoco.MjModel, d: mujoco.MjData, body: int) -> float:
    """The largest penetration (m, >= 0) of the object `body` (any of its parts) into anything, from a fresh
    collision pass."""
    mujoco.mj_forward(m, d)
    deepest = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        if body in (object_root(m, c.geom1), object_root(m, c.geom2)):
            deepest = max(deepest, -float(c.dist))
    return deepest


def lift_clear(m: mujoco.MjModel, d: mujoco.MjData, body: int, clearance: float = 0.003) -> None:
    """Raise a dropped object until it penetrates nothing: the rays that chose its height can miss a thin
    flat between them, and a deep start makes the solver explode."""
    adr = free_qpos_adr(m, body)
    for _ in range(40):
        depth = deepest_penetration(m, d, body)
        if depth <= 0.0005:
            return
        d.qpos[adr + 2] += depth + clearance


def in_tray(pos: np.ndarray, inner_half: tuple[float, float], margin: float = 0.0) -> bool:
    return bool(
        abs(pos[0]) < inner_half[0] - margin and abs(pos[1]) < inner_half[1] - margin and pos[2] > -0.02
    )


def _bad_counts(d: mujoco.MjData) -> list[int]:
    return [int(d.warning[w].number) for w in _BAD_STATE]


def _bad_body(m: mujoco.MjModel, d: mujoco.MjData, before: list[int]) -> int | None:
    """The body whose DOF (or qpos entry) MuJoCo found bad first, among the warnings raised since `before`."""
    for w, count in zip(_BAD_STATE, before, strict=True):
        if int(d.warning[w].number) == count:
            continue
        index = int(d.warning[w].lastinfo)
        if w == mujoco.mjtWarning.mjWARN_BADQPOS:
            joints = np.flatnonzero(m.jnt_qposadr <= index)
            return int(m.jnt_bodyid[joints[-1]]) if len(joints) else None
        return int(m.dof_bodyid[index]) if 0 <= index < m.nv else None
    return None


def settle(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    bodies: list[int],
    max_seconds: float = SETTLE_SECONDS,
    min_seconds: float = 0.3,
    deadline: float | None = None,
) -> tuple[float, bool]:
    """Step until every body is asleep or slower than REST_SPEED, for at most `max_seconds` simulated.
    Returns (sim seconds, at rest).

    Raises `SimulationError` when MuJoCo finds NaN or a diverging value (naming the body), or when the
    wall clock passes `deadline` (`time.perf_counter()` seconds)."""
    wake_all(m, d)
    start = d.time
    check_every = max(1, int(0.05 / m.opt.timestep))
    steps = 0
    bad = _bad_counts(d)
    while d.time - start < max_seconds:
        mujoco.mj_step(m, d)
        steps += 1
        if _bad_counts(d) != bad:
            raise SimulationError(
                f"the simulation became unstable while settling at t={d.time:.3f} s", _bad_body(m, d, bad)
            )
        if steps % check_every:
            continue
        if deadline is not None and time.perf_counter() > deadline:
            raise SimulationError(f"settling took longer than its wall-clock budget (at t={d.time:.3f} s)")
        if d.time - start < min_seconds:
            continue
        if all(is_asleep(m, d, b) for b in bodies) or max_speed(m, d, bodies) < REST_SPEED:
            return d.time - start, True
    return d.time - start, False


def pour(
    m: mujoco.MjModel,
    d: mujoco.MjData,
    entries: list[ObjectEntry],
    inner_half: tuple[float, float],
    spread: float,
    rng: np.random.Generator,
    wave_size: int = 4,
    deadline: float | None = None,
    max_seconds: float = HEAP_SECONDS,
) -> SettleReport:
    """Pour `entries` in waves onto the tray; objects that leave it are dropped again.

    Settling stops once `max_seconds` of simulated time are spent (the rest of the waves are placed but
    not settled, and the report is not at rest); `deadline` bounds the wall clock as in `settle`."""
    wall = time.perf_counter()
    sim = 0.0
    redropped = 0
    at_rest = True
    ids = {e.id: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, e.body) for e in entries}
    poured: list[ObjectEntry] = []
    waves = 0
    for first in range(0, len(entries), wave_size):
        wave = entries[first : first + wave_size]
        waves += 1
        for e in wave:
            place(m, d, e)
            poured.append(e)
        for attempt in range(6):
            if sim >= max_seconds:
                at_rest = False
                break
            budget = min(SETTLE_SECONDS, max_seconds - sim)
            seconds, at_rest = settle(m, d, [ids[e.id] for e in poured], budget, deadline=deadline)
            sim += seconds
            escaped = [e for e in poured if not in_tray(d.xpos[ids[e.id]], inner_half, 0.005)]
            if not escaped or attempt == 5:
                break
            for e in escaped:
                redropped += 1
                hx, hy = inner_half[0] * spread, inner_half[1] * spread
                x, y = rng.uniform(-hx, hx), rng.uniform(-hy, hy)
                if attempt >= 3:  # keeps escaping: drop it on the middle of the heap
                    x, y = 0.0, 0.0
                pos, quat = drop_pose(m, d, e, float(x), float(y), e.spec.rpy_deg)
                set_free_pose(m, d, ids[e.id], pos, quat)
                lift_clear(m, d, ids[e.id])
    mujoco.mj_forward(m, d)
    return SettleReport(sim, time.perf_counter() - wall, waves, redropped, at_rest)
