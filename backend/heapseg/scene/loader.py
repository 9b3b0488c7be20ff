"""The one loader of scene files: YAML with line marks -> the published JSON Schema -> the checks no schema
can state -> `SceneSpec`.

Every problem is a `SceneError` naming the file, the line, the object and the field, e.g.
``scenes/x.yaml: line 4, objects[0] (box-1), field 'size': item 1 must be > 0, got 0 (metres)``. The first
problem in the file is reported (a wrong `format` before anything else: the rest means nothing then).
"""

from __future__ import annotations

import difflib
from functools import lru_cache
from pathlib import Path
from typing import Any

import jsonschema

from heapseg.errors import SceneError
from heapseg.names import BadNameError, check_name
from heapseg.scene.meshes import MeshFileError, mesh_extents
from heapseg.scene.schema import FLAGS, FORMAT, load_published_schema
from heapseg.scene.spec import (
    CLASSES,
    DEFAULT_TRAY,
    MAX_OBJECTS,
    MESH,
    MIN_SIDE,
    MeshRef,
    ObjectSpec,
    RandomSpec,
    SceneSpec,
)
from heapseg.schemacheck import validator_for
from heapseg.vocabulary import MailClass
from heapseg.yamlfile import Lines, PathKey, line_of, read_yaml

Problem = tuple[PathKey, str]
"""Where in the document (a key path) and what is wrong there."""


class _Places:
    """Names a place in the document: its line, the object (index and name) and the field."""

    def __init__(self, path: str, lines: Lines, labels: dict[int, str] | None = None) -> None:
        self.path = path
        self.lines = lines
        self.labels = labels or {}

    def where(self, key: PathKey, line: int | None = None) -> str:
        parts: list[str] = []
        line = line if line is not None else line_of(self.lines, key)
        if line is not None:
            parts.append(f"line {line}")
        rest = key
        if len(key) >= 2 and key[0] == "objects" and isinstance(key[1], int):
            label = self.labels.get(key[1])
            parts.append(f"objects[{key[1]}]" + (f" ({label})" if label else ""))
            rest = key[2:]
        if rest:
            parts.append("field '" + ".".join(str(k) for k in rest) + "'")
        return ", ".join(parts)

    def error(self, key: PathKey, message: str) -> SceneError:
        return SceneError(self.path, self.where(key), message)


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    return {dict: "a mapping", list: "a list", str: "a string", bool: "a boolean"}.get(
        type(value), type(value).__name__ + f" {value!r}"
    )


@lru_cache(maxsize=1)
def _validator() -> Any:
    return validator_for(load_published_schema())


_TYPE_WORDS = {
    "number": "a number",
    "integer": "an integer",
    "boolean": "true or false",
    "string": "a string",
    "object": "a mapping",
    "array": "a list",
    "null": "nothing",
}
_RANGE_WORDS = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}


def _with_reason(message: str, schema: Any) -> str:
    reason = schema.get("description") if isinstance(schema, dict) else None
    return f"{message} ({reason})" if reason else message


def _problem(err: jsonschema.ValidationError) -> Problem:
    """A schema violation as a place and a message in the file's words."""
    at: PathKey = tuple(err.absolute_path)
    schema, value, rule = err.schema, err.instance, err.validator
    if rule == "additionalProperties":
        allowed = sorted(schema.get("properties", {}))
        extra = str(next(k for k in value if k not in allowed))
        close = difflib.get_close_matches(extra, allowed, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        return (*at, extra), f"unknown field (allowed: {', '.join(allowed)}){hint}"
    if rule == "required":
        name = next(n for n in err.validator_value if n not in value)
        field = schema.get("properties", {}).get(name)
        return (*at, name), _with_reason("missing", field if field and "description" in field else schema)
    if rule == "const" and at == ("format",):
        return at, f"must be '{FORMAT}', got {value!r}"
    if rule == "enum":
        return at, f"unknown {at[-1]} {value!r} (one of {', '.join(map(str, err.validator_value))})"
    if rule == "type":
        types = err.validator_value if isinstance(err.validator_value, list) else [err.validator_value]
        return at, f"expected {' or '.join(_TYPE_WORDS[t] for t in types)}, got {_kind(value)}"
    if rule in _RANGE_WORDS:
        message = f"must be {_RANGE_WORDS[rule]} {err.validator_value:g}, got {value:g}"
        if at and isinstance(at[-1], int):  # an item of a vector: name the vector, as a person would
            at, message = at[:-1], f"item {at[-1]} {message}"
        return at, _with_reason(message, schema)
    if rule in ("minItems", "maxItems"):
        lo, hi = schema.get("minItems", 0), schema.get("maxItems")
        count = str(lo) if lo == hi else (f"{lo} or {hi}" if hi == lo + 1 else f"{lo} to {hi}")
        return at, _with_reason(f"expected a list of {count} items, got {len(value)}", schema)
    if rule in ("not", "const"):
        return at, str(schema.get("description") or err.message)
    if rule == "minLength":
        return at, "must not be empty"
    if rule in ("pattern", "maxLength") and isinstance(value, str):
        return at, _name_problem(value, schema)
    return at, err.message


def _name_problem(value: str, schema: Any) -> str:
    try:
        check_name(value)
    except BadNameError as exc:
        return str(exc.reason)
    return _with_reason("too long", schema)


def _first_problem(data: Any, places: _Places) -> Problem | None:
    """The problem a reader meets first: a wrong format, else the earliest line, the shallowest place, and
    there an unknown field before a missing one (a misspelt field is both: "did you mean" says more)."""
    ranked: list[tuple[tuple[bool, int, int, bool], Problem]] = []
    for err in _validator().iter_errors(data):
        key, message = _problem(err)
        line = line_of(places.lines, key) or 0
        ranked.append(((key != ("format",), line, len(key), err.validator == "required"), (key, message)))
    return min(ranked, key=lambda r: r[0])[1] if ranked else None


def load_scene(path: str | Path) -> SceneSpec:
    """Read and check a scene file. Raises SceneError with file, line, object and field."""
    name = str(path)
    data, lines = read_yaml(path, SceneError, lambda key, line: _Places(name, {}).where(key, line))
    return parse_scene(data, name, lines)


def parse_scene(data: Any, path: str = "<scene>", lines: Lines | None = None) -> SceneSpec:
    """Check already-parsed scene data (from a file, or from the browser) and build the SceneSpec."""
    raw_objects = data.get("objects") if isinstance(data, dict) else None
    labels = {
        i: raw["name"]
        for i, raw in enumerate(raw_objects if isinstance(raw_objects, list) else [])
        if isinstance(raw, dict) and isinstance(raw.get("name"), str)
    }
    places = _Places(path, lines or {}, labels)
    problem = _first_problem(data, places)
    if problem is not None:
        raise places.error(*problem)
    tray_size = _floats(data.get("tray", {}).get("size", DEFAULT_TRAY))
    tray = (tray_size[0], tray_size[1])
    objects = tuple(_object(places, raw, i, tray) for i, raw in enumerate(raw_objects or []))
    seen: dict[str, int] = {}
    for i, obj in enumerate(objects):
        if obj.name is None:
            continue
        if obj.name in seen:
            raise places.error(("objects", i, "name"), f"duplicate name (also objects[{seen[obj.name]}])")
        seen[obj.name] = i
    random = _random(places, data["random"]) if data.get("random") is not None else None
    if random is not None and len(objects) + random.count > MAX_OBJECTS:
        raise places.error(
            ("random", "count"),
            f"at most {MAX_OBJECTS} objects in a cell: {len(objects)} explicit and {random.count} random",
        )
    names: list[tuple[PathKey, str | None]] = [(("name",), data.get("name"))]
    names += [(("objects", i, "name"), obj.name) for i, obj in enumerate(objects)]
    for key, value in names:
        if value is not None:
            try:
                check_name(value)
            except BadNameError as exc:  # what a schema pattern lets through ("a\n"; `$` takes a newline)
                raise places.error(key, exc.reason) from None
    return SceneSpec(
        name=data.get("name", Path(path).stem),
        description=data.get("description", ""),
        tray_size=tray,
        settle=data.get("settle", True),
        objects=objects,
        random=random,
        source=path,
    )


def _floats(values: list[Any]) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def _object(places: _Places, obj: dict[str, Any], i: int, tray: tuple[float, float]) -> ObjectSpec:
    """One schema-valid object, checked against its tray (and its mesh file)."""
    key: PathKey = ("objects", i)
    kind = obj["kind"]
    mesh: MeshRef | None = None
    if kind == MESH:
        mesh, size = _mesh(places, obj, key)
    else:
        size = _floats(obj["size"])
    longest = max(tray)
    field = "scale" if mesh is not None else "size"
    if max(size) > longest:
        raise places.error(
            (*key, field),
            f"larger than the tray: no side may be longer than {longest:g} m, got {_metres(size)}",
        )
    if min(size) < MIN_SIDE:  # only a scaled mesh can be: the schema bounds every size
        raise places.error(
            (*key, field), f"too thin: every side at least {MIN_SIDE * 1000:g} mm, got {_metres(size)}"
        )
    position = _floats(obj["position"])
    hx, hy = tray[0] / 2, tray[1] / 2
    if abs(position[0]) > hx or abs(position[1]) > hy:
        raise places.error(
            (*key, "position"), f"outside the tray (|x| <= {hx:g}, |y| <= {hy:g}), got {list(position)}"
        )
    r = _floats(obj.get("rpy", (0.0, 0.0, obj.get("yaw", 0.0))))
    mass = float(obj["mass"]) if "mass" in obj else None
    flags = {f: bool(obj.get(f, False)) for f in FLAGS}
    return ObjectSpec(
        kind,
        size,
        position,
        (r[0], r[1], r[2]),
        mass,
        name=obj.get("name"),
        mesh=mesh,
        line=line_of(places.lines, key),
        **flags,
    )


def _metres(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "] m"


def _mesh(places: _Places, obj: dict[str, Any], key: PathKey) -> tuple[MeshRef, tuple[float, ...]]:
    """A mesh object's file (relative to the scene file), read for its scaled extents."""
    file = obj["file"]
    path = Path(file) if Path(file).is_absolute() else Path(places.path).parent / file
    raw = obj.get("scale", 1.0)
    sx, sy, sz = _floats(raw) if isinstance(raw, list) else (float(raw),) * 3
    try:
        extents = mesh_extents(path, (sx, sy, sz))
    except MeshFileError as exc:
        raise places.error((*key, "file"), str(exc)) from None
    return MeshRef(str(path.resolve()), (sx, sy, sz), MailClass(obj["class"])), extents


def _random(places: _Places, r: dict[str, Any]) -> RandomSpec:
    default = RandomSpec(r["count"])
    mix = default.mix
    if "mix" in r:
        mix = tuple((cls, float(r["mix"][cls])) for cls in CLASSES if cls in r["mix"])
        if sum(w for _, w in mix) <= 0:
            raise places.error(("random", "mix"), "weights must be >= 0 and not all zero")
    layers = r.get("layers")
    if layers is not None and layers > default.count:
        raise places.error(
            ("random", "layers"), f"{layers} layers need at least as many objects, got count {default.count}"
        )
    return RandomSpec(
        default.count,
        mix,
        porous=float(r.get("porous", 0.0)),
        hole=float(r.get("hole", 0.0)),
        cavity=float(r.get("cavity", 0.0)),
        seed=r.get("seed", 0),
        spread=float(r.get("spread", default.spread)),
        flexible=bool(r.get("flexible", False)),
        layers=layers,
        line=line_of(places.lines, ("random",)),
    )
