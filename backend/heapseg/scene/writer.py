"""The heap as it is now in a cell, written back as a heapseg-scene/1 file (the workbench's Save heap)."""

from __future__ import annotations

import math
from typing import Any


def scene_document(cell: Any, name: str) -> str:
    """The heap as it is now, as a heapseg-scene/1 file with explicit poses (position + rpy), not settled."""
    import mujoco
    import yaml

    tray = cell.d.xpos[mujoco.mj_name2id(cell.m, mujoco.mjtObj.mjOBJ_BODY, "tray")]
    objects = []
    for entry, state, body in zip(cell.objects, cell.object_states(), cell.body_ids, strict=True):
        if not state.in_tray:
            continue
        r = cell.d.xmat[body].reshape(3, 3)
        roll = math.degrees(math.atan2(r[2, 1], r[2, 2]))
        pitch = math.degrees(-math.asin(max(-1.0, min(1.0, r[2, 0]))))
        yaw = math.degrees(math.atan2(r[1, 0], r[0, 0]))
        spec = entry.spec
        pos = [round(float(a - b), 5) for a, b in zip(state.position, tray, strict=True)]
        obj: dict[str, Any] = {
            "kind": spec.kind,
            "size": [round(float(s), 5) for s in spec.size],
            "position": pos,
            "rpy": [round(roll, 3), round(pitch, 3), round(yaw, 3)],
            "name": spec.name or state.name,
        }
        if spec.mass is not None:
            obj["mass"] = spec.mass
        for flag in ("porous", "hole", "cavity", "flexible"):
            if getattr(spec, flag):
                obj[flag] = True
        objects.append(obj)
    doc = {
        "format": "heapseg-scene/1",
        "name": name,
        "description": f"saved from the workbench ({cell.scene.name}, seed {cell.seed})",
        "tray": {"size": [float(v) for v in cell.config.tray_size]},
        "settle": False,
        "objects": objects,
    }
    return yaml.safe_dump(doc, sort_keys=False)
