"""Adds the heap's objects to the model, parked above the cell: boxes, cylinders, a mesh's convex parts, or
a flexible flat's plates."""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from heapseg.cell.build.convex import convex_parts
from heapseg.cell.build.flexible import add_plates
from heapseg.cell.build.groups import GROUP_OBJECT
from heapseg.cell.config import CellConfig
from heapseg.cell.objects import colour_of, mass_of
from heapseg.scene.spec import ObjectSpec
from heapseg.vocabulary import MailClass

PARK_Z = 3.0
"""Objects waiting to be poured float (gravity-compensated) above the cell, out of the sensor's view."""


@dataclass(frozen=True)
class ObjectEntry:
    """An object of the heap as the model holds it. `id` (1-based) is its label in ground-truth images."""

    id: int
    spec: ObjectSpec
    body: str
    mass: float


def _hull_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Volume of a closed triangle mesh (divergence theorem), for sharing an object's mass among its parts."""
    tri = vertices[faces]
    return float(abs(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum()) / 6.0)


def add_object(spec: mujoco.MjSpec, config: CellConfig, obj: ObjectSpec, index: int) -> ObjectEntry:
    """Add `obj` as the free body `obj:<index>:<name>`, parked above the cell until the heap is built."""
    name = obj.name or f"{obj.kind}-{index}"
    body_name = f"obj:{index}:{name}"
    # Parked objects float, gravity-compensated, until poured. Set in the spec, not only at run time: MuJoCo
    # skips gravity compensation entirely unless some body had it when the model was compiled.
    body = spec.worldbody.add_body(name=body_name, pos=[0.0, 0.0, PARK_Z + 0.5 * index], gravcomp=1.0)
    body.add_freejoint(name=f"{body_name}:free")
    mass = mass_of(obj)
    hx, hy, hz = obj.half_extents
    common = dict(
        rgba=list(colour_of(obj)),
        group=GROUP_OBJECT,
        friction=[config.friction, 0.005, 0.0001],
        mass=mass,
        condim=4,
        solref=[config.contact_timeconst, 1.0],
    )
    if obj.mesh is not None:
        parts = convex_parts(obj.mesh)
        volumes = [max(_hull_volume(v, f), 1e-9) for v, f in parts]
        for i, ((verts, faces), vol) in enumerate(zip(parts, volumes, strict=True)):
            mesh_name = f"{body_name}:mesh{i}"
            spec.add_mesh(name=mesh_name, uservert=verts.ravel().tolist(), userface=faces.ravel().tolist())
            part = dict(common, mass=mass * vol / sum(volumes))
            body.add_geom(
                name=f"{body_name}:geom{i}", type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh_name, **part
            )
    elif obj.kind == MailClass.TUBE:
        # A cylinder's axis is its local z: turn it onto the body's x axis.
        # Card tubes and rolls do not roll freely: rolling friction (condim 6) stops a pushed or nudged roll
        # within centimetres instead of across the tray.
        rolling = dict(common, condim=6, friction=[config.friction, 0.005, config.tube_rolling_friction])
        body.add_geom(
            name=f"{body_name}:geom",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            size=[hy, hx, 0],
            quat=[math.sqrt(0.5), 0, math.sqrt(0.5), 0],
            **rolling,
        )
    elif obj.kind == MailClass.FLAT and obj.flexible:
        add_plates(body, body_name, obj.half_extents, mass, config.flex, common)
    else:
        body.add_geom(name=f"{body_name}:geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[hx, hy, hz], **common)
    return ObjectEntry(index, obj, body_name, mass)
