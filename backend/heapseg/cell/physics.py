"""Small MuJoCo helpers shared by the cell's parts: poses, waking, rest detection, physics snapshots."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np


@dataclass(frozen=True, eq=False)
class PhysicsState:
    """Everything MuJoCo holds for a cell at one instant, in a private `MjData` that nothing steps.

    A whole copy, not `mj_getState`'s integration state: that leaves out the sleep state (which trees are
    asleep, and their countdowns) and the quantities the last step computed (sensor readings, poses,
    contacts), which the robot reads before the next step; restored without them, a run goes on
    differently. The copy costs about 0.6 MB resident (the arena is allocated but mostly untouched).
    """

    data: mujoco.MjData

    @staticmethod
    def capture(m: mujoco.MjModel, d: mujoco.MjData) -> PhysicsState:
        copy = mujoco.MjData(m)
        mujoco.mj_copyData(copy, m, d)
        return PhysicsState(copy)

    def restore_into(self, m: mujoco.MjModel, d: mujoco.MjData) -> None:
        """Overwrite `d` in place: whatever holds views of its arrays sees the restored values."""
        mujoco.mj_copyData(d, m, self.data)


def rpy_to_quat(rpy_deg: tuple[float, float, float]) -> np.ndarray:
    """Quaternion (w, x, y, z) of R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees."""
    r, p, y = (math.radians(a) for a in rpy_deg)
    q = np.zeros(4)
    mujoco.mju_euler2Quat(q, np.array([r, p, y]), "XYZ")
    return q


def free_qpos_adr(m: mujoco.MjModel, body: int) -> int:
    return int(m.jnt_qposadr[m.body_jntadr[body]])


def free_dof_adr(m: mujoco.MjModel, body: int) -> int:
    return int(m.jnt_dofadr[m.body_jntadr[body]])


def set_free_pose(m: mujoco.MjModel, d: mujoco.MjData, body: int, pos: np.ndarray, quat: np.ndarray) -> None:
    """Teleport a free body and stop it (a flexible flat straightened too)."""
    a = free_qpos_adr(m, body)
    d.qpos[a : a + 3] = pos
    d.qpos[a + 3 : a + 7] = quat
    v = free_dof_adr(m, body)
    d.qvel[v : v + 6] = 0.0
    for j in inner_joints(m, body):
        d.qpos[m.jnt_qposadr[j]] = m.qpos0[m.jnt_qposadr[j]]
        d.qvel[m.jnt_dofadr[j]] = 0.0


def object_root(m: mujoco.MjModel, geom: int) -> int:
    """The root body (the world's child) of a geom's body: for an object, its free body, whichever of its
    parts (a flexible flat's plates) the geom belongs to."""
    return int(m.body_rootid[m.geom_bodyid[geom]])


def object_geoms(m: mujoco.MjModel, root: int) -> np.ndarray:
    """Every geom of the object whose free body is `root`."""
    return np.flatnonzero(m.body_rootid[m.geom_bodyid] == root)


def inner_bodies(m: mujoco.MjModel, root: int) -> np.ndarray:
    """The bodies of an object below its free body (a flexible flat's outer plates); none for a rigid one."""
    bodies = np.flatnonzero(m.body_rootid == root)
    return bodies[bodies != root]


def inner_joints(m: mujoco.MjModel, root: int) -> np.ndarray:
    """The joints of an object below its free joint (a flexible flat's hinges)."""
    joints = np.flatnonzero(m.body_rootid[m.jnt_bodyid] == root)
    return joints[m.jnt_type[joints] != mujoco.mjtJoint.mjJNT_FREE]


def wake_all(m: mujoco.MjModel, d: mujoco.MjData) -> None:
    """Wake every sleeping tree: sleeping bodies ignore `ctrl` and report no new contacts.

    A tiny velocity is MuJoCo's own signal that a tree moves; it is far below the sleep tolerance's scale
    of motion and is damped within a step.
    """
    asleep = np.flatnonzero(d.tree_asleep >= 0)
    for tree in asleep:
        dof = int(m.tree_dofadr[tree])
        d.qvel[dof] += 1e-7


def is_asleep(m: mujoco.MjModel, d: mujoco.MjData, body: int) -> bool:
    tree = int(m.body_treeid[body])
    return tree >= 0 and bool(d.tree_asleep[tree] >= 0)


def max_speed(m: mujoco.MjModel, d: mujoco.MjData, bodies: list[int]) -> float:
    """Largest linear speed among the objects whose free bodies are `bodies` (and their plates), m/s."""
    best = 0.0
    for b in bodies:
        v = free_dof_adr(m, b)
        best = max(best, float(np.linalg.norm(d.qvel[v : v + 3])))
        for part in inner_bodies(m, b):
            best = max(best, body_speed(m, d, int(part)))
    return best


def body_speed(m: mujoco.MjModel, d: mujoco.MjData, body: int) -> float:
    """Linear speed of a body's origin, from its com-based velocity (`cvel` is taken at the subtree centre
    of mass of the body's root, in world axes)."""
    omega, v = d.cvel[body, :3], d.cvel[body, 3:]
    offset = d.xpos[body] - d.subtree_com[m.body_rootid[body]]
    return float(np.linalg.norm(v + np.cross(omega, offset)))
