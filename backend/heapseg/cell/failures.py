"""A cell that cannot be built from a user's scene fails as the scene file would: a `SceneError` naming the
file, the line and the object (``objects[2] (box-1)``, or the random block for a poured one) and why.

Two failures come from MuJoCo rather than from the loader's checks: the compiler refusing a body (it names
the element, e.g. ``Element name 'obj:3:box-1:geom'``), and a heap that diverges while it settles (MuJoCo
finds NaN in a DOF, resets the state and says which DOF).
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from pathlib import Path

import mujoco

from heapseg.cell.build.convex import DecompositionError
from heapseg.cell.build.objects import ObjectEntry
from heapseg.cell.heap import HEAP_WALL_SECONDS, SimulationError
from heapseg.errors import SceneError
from heapseg.scene.spec import SceneSpec

_ELEMENT = re.compile(r"Element name 'obj:(\d+):")


def object_place(scene: SceneSpec, entry: ObjectEntry) -> str:
    """Where the scene file declares `entry`: its line and index, or the random block that drew it."""
    declared = len(scene.objects)
    index = entry.id - 1
    name = entry.spec.name or entry.body
    if index < declared:
        line = scene.objects[index].line
        return (f"line {line}, " if line else "") + f"objects[{index}] ({name})"
    line = scene.random.line if scene.random is not None else None
    return (f"line {line}, " if line else "") + f"field 'random' (object {name})"


def _source(scene: SceneSpec) -> str:
    return scene.source or f"scene {scene.name}"


def _entry(entries: Sequence[ObjectEntry], object_id: int) -> ObjectEntry | None:
    return entries[object_id - 1] if 1 <= object_id <= len(entries) else None


def mesh_failure(exc: DecompositionError, scene: SceneSpec) -> SceneError:
    """A mesh the cell could not split into convex parts, at the first object that names the file."""
    for index, obj in enumerate(scene.objects):
        if obj.mesh is not None and obj.mesh.path == exc.path:
            name = obj.name or Path(obj.mesh.path).name
            place = (f"line {obj.line}, " if obj.line else "") + f"objects[{index}] ({name})"
            return SceneError(_source(scene), place, str(exc))
    return SceneError(_source(scene), "", str(exc))


def compile_cell(spec: mujoco.MjSpec, scene: SceneSpec, entries: Sequence[ObjectEntry]) -> mujoco.MjModel:
    """`spec.compile()`, with MuJoCo's refusal as a `SceneError` at the object it names."""
    try:
        return spec.compile()
    except ValueError as exc:  # MuJoCo's compiler errors: "Error: <why>\nElement name '<name>', id <n>"
        text = str(exc)
        why = text.splitlines()[0].removeprefix("Error: ").strip() if text else "no reason given"
        found = _ELEMENT.search(text)
        entry = _entry(entries, int(found.group(1))) if found else None
        if entry is None:
            raise SceneError(_source(scene), "", f"MuJoCo cannot build the cell: {why}") from None
        raise SceneError(
            _source(scene), object_place(scene, entry), f"MuJoCo cannot build it: {why}"
        ) from None


def heap_deadline() -> float:
    """The wall-clock time (`time.perf_counter()`) by which a heap starting now must be built."""
    return time.perf_counter() + HEAP_WALL_SECONDS


def heap_failure(
    exc: SimulationError, scene: SceneSpec, entries: Sequence[ObjectEntry], body_ids: list[int]
) -> SceneError:
    """A failure while building the heap, at the object MuJoCo found diverging when it says."""
    entry = None
    if exc.body is not None and exc.body in body_ids:
        entry = entries[body_ids.index(exc.body)]
    if entry is None:
        return SceneError(_source(scene), "", f"{exc}; the heap cannot be built")
    return SceneError(
        _source(scene),
        object_place(scene, entry),
        f"{exc}, first at this object (too light, too thin or overlapping another?)",
    )
