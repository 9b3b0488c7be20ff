"""What the 3D view's overlays draw: the simulation's contact points and the forces at them."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

NEWTONS_TO_METRES = 0.02
"""Drawn length of a force: 2 cm per newton (a segment starts at its contact and runs into the body it acts
on, so under a box only the longer ones show)."""
MAX_LENGTH = 0.15
MIN_FORCE = 0.05
"""Newtons: contacts carrying less are not drawn as forces (resting contacts in a settled heap carry more)."""


@dataclass(frozen=True)
class Contacts:
    points: NDArray[np.float32]
    """(N, 3) contact positions, world frame."""
    forces: NDArray[np.float32]
    """(N, 3) force on the second geom of each contact (its normal points from geom 1 to geom 2), world
    frame, newtons: on a resting object, the floor's push up."""

    @property
    def segments(self) -> NDArray[np.float32]:
        """(M, 2, 3) line segments from each point along its force, for the forces above MIN_FORCE."""
        norm = np.linalg.norm(self.forces, axis=1)
        keep = norm > MIN_FORCE
        length = np.minimum(norm[keep] * NEWTONS_TO_METRES, MAX_LENGTH)
        direction = self.forces[keep] / norm[keep, None]
        start = self.points[keep]
        return np.stack([start, start + direction * length[:, None]], axis=1).astype(np.float32)


def contacts(m: mujoco.MjModel, d: mujoco.MjData, limit: int = 500) -> Contacts:
    """The active contacts of `d` (positions and forces from its last forward pass), at most `limit`."""
    n = min(int(d.ncon), limit)
    points = np.zeros((n, 3), np.float32)
    forces = np.zeros((n, 3), np.float32)
    f6 = np.zeros(6)
    for i in range(n):
        c = d.contact[i]
        points[i] = c.pos
        mujoco.mj_contactForce(m, d, i, f6)
        # f6[:3] is in the contact frame, whose rows (c.frame) are its axes in world coordinates.
        forces[i] = c.frame.reshape(3, 3).T @ f6[:3]
    return Contacts(points, forces)
