"""Flexible flats: a flat built as a few plates along its length, joined by stiff damped hinges.

Tsikos & Bajcsy explain their ambiguity results by flats being "rather lightweight and flexible": a flat
drapes over what is under it, sags between two supports and bends when lifted by one end. MuJoCo offers two
ways to build that, a flex shell (`flexcomp`: a grid of vertices with plate elasticity) or rigid plates on
hinges. Measured on a 15-object mail heap (`bench/flexible_flats.py`), a 5 x 4 shell per flat settles about
20 times slower than the rigid heap, and its contacts, rays and segmentation are the flex's own; three
plates on two hinges keep every flat an ordinary tree of bodies with box geoms, which the range sensor, the
truth, the 3D view, the suction cup and the jaws handle as they are.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco

from heapseg.cell.config import FlexConfig

HINGE_FACTOR = 2.0
"""A hinge's spring is k = HINGE_FACTOR D w / length (D the bending stiffness, w the width, length a plate's).

The discrete elastic rod's hinge between two segments is 1 (the moment D w kappa, the curvature theta /
length over the length each hinge stands for); with three plates that is coarse. Measured on a 0.22 m flat
(4 mm, 69 g) overhanging a box edge by 0.09 m, whose continuous plate droops q a^4 / 8 D = 16 mm: factor 1
droops 27 mm, 2 droops 15 mm, 4 droops 8 mm (tests/cell/test_flexible.py)."""


def plate_body(body: str, index: int) -> str:
    return f"{body}:plate{index}"


def hinge_name(body: str, index: int) -> str:
    return f"{body}:hinge{index}"


def add_plates(
    root: Any,
    body_name: str,
    half_extents: tuple[float, float, float],
    mass: float,
    flex: FlexConfig,
    geom: dict[str, Any],
) -> None:
    """Add a flat's plates to its free root body `root` (an `MjsBody`): the middle plate in the root, the
    others chained out to each end on hinges about the flat's width (local y), parked as the root is
    (gravity-compensated until the heap is built).

    `geom` holds what every plate shares with a rigid object's geom (colour, group, friction, contact
    parameters); the mass is shared equally among the plates.
    """
    hx, hy, hz = half_extents
    n = max(1, flex.plates)
    length = 2 * hx / n
    plate_mass = mass / n
    centres = [-hx + length / 2 + i * length for i in range(n)]
    middle = (n - 1) // 2
    stiffness = HINGE_FACTOR * flex.bending_stiffness(2 * hz) * (2 * hy) / length
    inertia = plate_mass * length**2 / 3.0  # a plate about its hinge edge
    armature = flex.armature * inertia
    damping = flex.damping_ratio * 2.0 * math.sqrt(stiffness * (inertia + armature))
    attrs = dict(geom, mass=plate_mass)

    def add_plate(body: Any, index: int, x: float) -> None:
        body.add_geom(
            name=f"{body_name}:geom{index}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[length / 2, hy, hz],
            pos=[x, 0.0, 0.0],
            **attrs,
        )

    add_plate(root, middle, centres[middle])
    for direction, indices in ((1.0, range(middle + 1, n)), (-1.0, range(middle - 1, -1, -1))):
        parent, parent_x = root, 0.0
        for i in indices:
            hinge_x = centres[i] - direction * length / 2
            child = parent.add_body(
                name=plate_body(body_name, i), pos=[hinge_x - parent_x, 0.0, 0.0], gravcomp=root.gravcomp
            )
            child.add_joint(
                name=hinge_name(body_name, i),
                type=mujoco.mjtJoint.mjJNT_HINGE,
                axis=[0.0, 1.0, 0.0],
                stiffness=stiffness,
                damping=damping,
                armature=armature,
            )
            add_plate(child, i, direction * length / 2)
            parent, parent_x = child, hinge_x
