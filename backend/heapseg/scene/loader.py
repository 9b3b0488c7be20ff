"""The one loader of scene files: YAML -> checks with file, object and field in every message -> SceneSpec."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from heapseg.errors import SceneError
from heapseg.scene.meshes import MeshFileError, mesh_extents
from heapseg.scene.spec import (
    CLASSES,
    FLAT_THICKNESS,
    KINDS,
    MAX_MASS,
    Kind,
    MailClass,
    MeshRef,
    ObjectSpec,
    RandomSpec,
    SceneSpec,
)
from heapseg.yamlfile import PathKey, line_of, read_yaml

FORMAT = "heapseg-scene/1"
TOP_FIELDS = {"format", "name", "description", "tray", "settle", "objects", "random"}
OBJECT_FIELDS = {
    "kind",
    "size",
    "position",
    "rpy",
    "yaw",
    "mass",
    "porous",
    "hole",
    "cavity",
    "flexible",
    "name",
    "file",
    "scale",
    "class",
}
MESH_ONLY = {"file", "scale", "class"}
RANDOM_FIELDS = {"count", "mix", "porous", "hole", "cavity", "seed", "spread"}
FLAGS = ("porous", "hole", "cavity", "flexible")


class _Checker:
    """Turns a failed check into a SceneError that names the file, the line, the object and the field."""

    def __init__(self, path: str, lines: dict[PathKey, int]) -> None:
        self.path = path
        self.lines = lines
        self.labels: dict[int, str] = {}

    def fail(self, key: PathKey, message: str) -> SceneError:
        parts: list[str] = []
        line = line_of(self.lines, key)
        if line is not None:
            parts.append(f"line {line}")
        if len(key) >= 2 and key[0] == "objects" and isinstance(key[1], int):
            label = self.labels.get(key[1])
            parts.append(f"objects[{key[1]}]" + (f" ({label})" if label else ""))
            rest = key[2:]
        else:
            rest = key
        if rest:
            parts.append("field '" + ".".join(str(k) for k in rest) + "'")
        return SceneError(self.path, ", ".join(parts), message)

    def mapping(self, value: Any, key: PathKey, allowed: set[str]) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"expected a mapping, got {_kind(value)}")
        for name in value:
            if name not in allowed:
                raise self.fail((*key, str(name)), f"unknown field (allowed: {', '.join(sorted(allowed))})")
        return value

    def number(self, value: Any, key: PathKey) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail(key, f"expected a number, got {_kind(value)}")
        return float(value)

    def integer(self, value: Any, key: PathKey) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(key, f"expected an integer, got {_kind(value)}")
        return value

    def boolean(self, value: Any, key: PathKey) -> bool:
        if not isinstance(value, bool):
            raise self.fail(key, f"expected true or false, got {_kind(value)}")
        return value

    def text(self, value: Any, key: PathKey) -> str:
        if not isinstance(value, str):
            raise self.fail(key, f"expected a string, got {_kind(value)}")
        return value

    def vector(self, value: Any, key: PathKey, lengths: tuple[int, ...]) -> tuple[float, ...]:
        if not isinstance(value, list) or len(value) not in lengths:
            want = " or ".join(str(n) for n in lengths)
            raise self.fail(key, f"expected a list of {want} numbers, got {_kind(value)}")
        return tuple(self.number(v, (*key, i)) for i, v in enumerate(value))

    def fraction(self, value: Any, key: PathKey) -> float:
        f = self.number(value, key)
        if not 0.0 <= f <= 1.0:
            raise self.fail(key, f"must be between 0 and 1, got {f}")
        return f


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean"}.get(
        type(value), type(value).__name__ + f" {value!r}"
    )


def load_scene(path: str | Path) -> SceneSpec:
    """Read and check a scene file. Raises SceneError with file, line, object and field."""
    data, lines = read_yaml(path, SceneError)
    return parse_scene(data, str(path), lines)


def parse_scene(data: Any, path: str = "<scene>", lines: dict[PathKey, int] | None = None) -> SceneSpec:
    """Check already-parsed scene data (from a file, or from the browser) and build the SceneSpec."""
    c = _Checker(path, lines or {})
    top = c.mapping(data, (), TOP_FIELDS)
    if top.get("format") != FORMAT:
        raise c.fail(("format",), f"must be '{FORMAT}', got {top.get('format')!r}")
    name = c.text(top.get("name", Path(path).stem), ("name",))
    description = c.text(top.get("description", ""), ("description",))
    tray_size = (0.60, 0.45)
    if "tray" in top:
        tray = c.mapping(top["tray"], ("tray",), {"size"})
        if "size" in tray:
            sx, sy = c.vector(tray["size"], ("tray", "size"), (2,))
            if sx <= 0.1 or sy <= 0.1 or sx > 2.0 or sy > 2.0:
                raise c.fail(("tray", "size"), f"each side must be between 0.1 and 2.0 m, got {[sx, sy]}")
            tray_size = (sx, sy)
    settle = c.boolean(top.get("settle", True), ("settle",))
    raw_objects = top.get("objects", [])
    if raw_objects is None:
        raw_objects = []
    if not isinstance(raw_objects, list):
        raise c.fail(("objects",), f"expected a list of objects, got {_kind(raw_objects)}")
    for i, raw in enumerate(raw_objects):
        if isinstance(raw, dict) and isinstance(raw.get("name"), str):
            c.labels[i] = raw["name"]
    objects = tuple(_object(c, raw, i, tray_size) for i, raw in enumerate(raw_objects))
    seen: dict[str, int] = {}
    for i, obj in enumerate(objects):
        if obj.name is None:
            continue
        if obj.name in seen:
            raise c.fail(("objects", i, "name"), f"duplicate name (also objects[{seen[obj.name]}])")
        seen[obj.name] = i
    random = _random(c, top["random"]) if top.get("random") is not None else None
    return SceneSpec(name, description, tray_size, settle, objects, random, source=path)


def _object(c: _Checker, raw: Any, i: int, tray_size: tuple[float, float]) -> ObjectSpec:
    key: PathKey = ("objects", i)
    obj = c.mapping(raw, key, OBJECT_FIELDS)
    if "kind" not in obj:
        raise c.fail((*key, "kind"), f"missing (one of {', '.join(KINDS)})")
    kind = obj["kind"]
    if kind not in KINDS:
        raise c.fail((*key, "kind"), f"unknown kind {kind!r} (one of {', '.join(KINDS)})")
    mesh: MeshRef | None = None
    if kind == "mesh":
        mesh, size = _mesh(c, obj, key)
    else:
        for name in MESH_ONLY & obj.keys():
            raise c.fail((*key, name), f"only objects of kind mesh have a {name}")
        if "size" not in obj:
            raise c.fail((*key, "size"), "missing")
        size = c.vector(obj["size"], (*key, "size"), (2,) if kind == "tube" else (3,))
    if any(s <= 0 for s in size):
        raise c.fail((*key, "size"), f"every size must be > 0, got {list(size)}")
    if kind == "flat" and not FLAT_THICKNESS[0] <= size[2] <= FLAT_THICKNESS[1]:
        lo, hi = FLAT_THICKNESS
        raise c.fail(
            (*key, "size"), f"a flat is {lo * 1000:.0f}-{hi * 1000:.0f} mm thick, got {size[2] * 1000:g} mm"
        )
    if "position" not in obj:
        raise c.fail((*key, "position"), "missing ([x, y] to drop it, or [x, y, z])")
    position = c.vector(obj["position"], (*key, "position"), (2, 3))
    hx, hy = tray_size[0] / 2, tray_size[1] / 2
    if abs(position[0]) > hx or abs(position[1]) > hy:
        raise c.fail(
            (*key, "position"), f"outside the tray (|x| <= {hx:g}, |y| <= {hy:g}), got {list(position)}"
        )
    if len(position) == 3 and position[2] < 0:
        raise c.fail((*key, "position"), f"below the tray surface (z < 0), got {list(position)}")
    if "rpy" in obj and "yaw" in obj:
        raise c.fail((*key, "yaw"), "give either rpy or yaw, not both")
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    if "rpy" in obj:
        r = c.vector(obj["rpy"], (*key, "rpy"), (3,))
        rpy = (r[0], r[1], r[2])
    elif "yaw" in obj:
        rpy = (0.0, 0.0, c.number(obj["yaw"], (*key, "yaw")))
    mass = None
    if "mass" in obj:
        mass = c.number(obj["mass"], (*key, "mass"))
        if not 0 < mass < MAX_MASS:
            raise c.fail((*key, "mass"), f"must be > 0 and < {MAX_MASS} kg (one pound), got {mass:g}")
    flags = {f: c.boolean(obj.get(f, False), (*key, f)) for f in FLAGS}
    if flags["flexible"] and kind != "flat":
        raise c.fail((*key, "flexible"), f"only flats can be flexible, this is a {kind}")
    label = c.text(obj["name"], (*key, "name")) if "name" in obj else None
    kind_typed: Kind = kind
    return ObjectSpec(kind_typed, size, position, rpy, mass, name=label, mesh=mesh, **flags)


def _mesh(c: _Checker, obj: dict[str, Any], key: PathKey) -> tuple[MeshRef, tuple[float, ...]]:
    """A mesh object: its file (relative to the scene file), scale, class and mass are required or checked."""
    if "size" in obj:
        raise c.fail((*key, "size"), "a mesh takes its size from the file; use scale")
    for name in ("file", "class", "mass"):
        if name not in obj:
            raise c.fail((*key, name), "missing (a mesh object needs file, class and mass)")
    file = c.text(obj["file"], (*key, "file"))
    path = Path(file) if Path(file).is_absolute() else Path(c.path).parent / file
    cls = obj["class"]
    if cls not in CLASSES:
        raise c.fail((*key, "class"), f"unknown class {cls!r} (one of {', '.join(CLASSES)})")
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)
    if "scale" in obj:
        raw = obj["scale"]
        if isinstance(raw, list):
            sx, sy, sz = c.vector(raw, (*key, "scale"), (3,))
            scale = (sx, sy, sz)
        else:
            f = c.number(raw, (*key, "scale"))
            scale = (f, f, f)
        if min(scale) <= 0:
            raise c.fail((*key, "scale"), f"must be > 0, got {raw}")
    try:
        extents = mesh_extents(path, scale)
    except MeshFileError as exc:
        raise c.fail((*key, "file"), str(exc)) from None
    cls_typed: MailClass = cls
    return MeshRef(str(path.resolve()), scale, cls_typed), extents


def _random(c: _Checker, raw: Any) -> RandomSpec:
    key: PathKey = ("random",)
    r = c.mapping(raw, key, RANDOM_FIELDS)
    if "count" not in r:
        raise c.fail((*key, "count"), "missing")
    count = c.integer(r["count"], (*key, "count"))
    if not 0 <= count <= 60:
        raise c.fail((*key, "count"), f"must be between 0 and 60, got {count}")
    mix = RandomSpec(count).mix
    if "mix" in r:
        m = c.mapping(r["mix"], (*key, "mix"), set(CLASSES))
        weights: tuple[tuple[MailClass, float], ...] = tuple(
            (cls, c.number(m[cls], (*key, "mix", cls))) for cls in CLASSES if cls in m
        )
        if any(w < 0 for _, w in weights) or sum(w for _, w in weights) <= 0:
            raise c.fail((*key, "mix"), "weights must be >= 0 and not all zero")
        mix = weights
    seed = c.integer(r.get("seed", 0), (*key, "seed"))
    spread = c.fraction(r.get("spread", RandomSpec(count).spread), (*key, "spread"))
    if spread < 0.1:
        raise c.fail((*key, "spread"), f"must be at least 0.1, got {spread}")
    return RandomSpec(
        count,
        mix,
        porous=c.fraction(r.get("porous", 0.0), (*key, "porous")),
        hole=c.fraction(r.get("hole", 0.0), (*key, "hole")),
        cavity=c.fraction(r.get("cavity", 0.0), (*key, "cavity")),
        seed=seed,
        spread=spread,
    )
