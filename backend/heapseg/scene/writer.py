"""The heap as it is now in a cell, written back as a heapseg-scene/1 file (the workbench's Save heap).

What is written loads again as the same objects (`load_scene`), in the poses they have now: a mesh object
as its file, scale and class (its size comes from the file), every other kind with its size.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING, Any

from heapseg.scene.schema import FLAGS, FORMAT
from heapseg.scene.spec import MESH, ObjectSpec

if TYPE_CHECKING:
    from heapseg.cell.cell import Cell


def _shape_fields(spec: ObjectSpec, folder: Path | None) -> dict[str, Any]:
    """What the loader takes for the object's kind and extent."""
    if spec.mesh is None:
        return {"kind": str(spec.kind), "size": [round(float(s), 5) for s in spec.size]}
    file = spec.mesh.path
    if folder is not None:  # relative to the file's folder, as the loader reads it
        file = Path(os.path.relpath(file, folder.resolve())).as_posix()
    sx, sy, sz = spec.mesh.scale
    scale: float | list[float] = sx if sx == sy == sz else [sx, sy, sz]
    return {"kind": MESH, "file": file, "scale": scale, "class": str(spec.mesh.cls)}


def _unique(name: str, taken: set[str]) -> str:
    """`name`, or `name-2`, `name-3`...: the first not yet written (an explicit object may already be called
    what the cell calls an unnamed one)."""
    out, n = name, 1
    while out in taken:
        n += 1
        out = f"{name}-{n}"
    taken.add(out)
    return out


def scene_document(cell: Cell, name: str, folder: Path | None = None) -> str:
    """The heap as it is now, as a heapseg-scene/1 file with explicit poses (position + rpy), not settled.

    Objects that left the tray are not written. Mesh files are named relative to `folder` (where the file
    will be saved), or by their absolute path without one.
    """
    import mujoco
    import yaml

    tray = cell.d.xpos[mujoco.mj_name2id(cell.m, mujoco.mjtObj.mjOBJ_BODY, "tray")]
    objects = []
    taken: set[str] = set()
    for entry, state, body in zip(cell.objects, cell.object_states(), cell.body_ids, strict=True):
        if not state.in_tray:
            continue
        r = cell.d.xmat[body].reshape(3, 3)
        roll = math.degrees(math.atan2(r[2, 1], r[2, 2]))
        pitch = math.degrees(-math.asin(max(-1.0, min(1.0, r[2, 0]))))
        yaw = math.degrees(math.atan2(r[1, 0], r[0, 0]))
        spec = entry.spec
        obj: dict[str, Any] = {
            **_shape_fields(spec, folder),
            "position": [round(float(a - b), 5) for a, b in zip(state.position, tray, strict=True)],
            "rpy": [round(roll, 3), round(pitch, 3), round(yaw, 3)],
            "name": _unique(spec.name or f"{spec.kind}-{entry.id}", taken),
        }
        if spec.mass is not None:
            obj["mass"] = spec.mass
        for flag in FLAGS:
            if getattr(spec, flag):
                obj[flag] = True
        objects.append(obj)
    doc = {
        "format": FORMAT,
        "name": name,
        "description": f"saved from the workbench ({cell.scene.name}, seed {cell.seed})",
        "tray": {"size": [float(v) for v in cell.config.tray_size]},
        "settle": False,
        "objects": objects,
    }
    return yaml.safe_dump(doc, sort_keys=False)
