"""The JSON Schema of ``heapseg-scene/1``, generated from the limits in `heapseg.scene.spec`.

The published copy lives at ``heapseg/schemas/scene.schema.json`` (beside the strategy's); the loader
validates against it and a test fails when it drifts from `scene_schema()`. Regenerate with
``python -m heapseg.scene.schema > backend/heapseg/schemas/scene.schema.json``.

A `description` on a constraint is its reason, and the loader's message when a file breaks it. Checks a
schema cannot state stay in the loader: positions and sizes against the file's own tray, unique object
names, the mesh file itself, and random mix weights that are not all zero.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from heapseg.names import MAX_NAME_LENGTH, NAME_CHARACTERS, SCHEMA_PATTERN
from heapseg.scene.spec import (
    CLASSES,
    FLAT_THICKNESS,
    KINDS,
    MAX_ANGLE_DEG,
    MAX_COUNT,
    MAX_HEIGHT,
    MAX_LAYERS,
    MAX_MASS,
    MAX_MESH_BYTES,
    MAX_MESH_FACES,
    MAX_OBJECTS,
    MAX_PATH_LENGTH,
    MAX_SCALE,
    MAX_SEED,
    MESH,
    MIN_MASS,
    MIN_SCALE,
    MIN_SIDE,
    MIN_SPREAD,
    TRAY_SIDE,
    RandomSpec,
)
from heapseg.vocabulary import MailClass
from heapseg.yamlfile import LIMITS

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "scene.schema.json"
FORMAT = "heapseg-scene/1"
FLAGS = ("porous", "hole", "cavity", "flexible")
"""The boolean properties of an object."""

_MAX_HALF = TRAY_SIDE[1] / 2
MAX_WEIGHT = 1e6
"""A mix weight's bound: weights are relative, and a sum of huge ones overflows to infinity."""


def _number(description: str, **bounds: float) -> dict[str, Any]:
    return {"type": "number", **bounds, "description": description}


def _name(description: str) -> dict[str, Any]:
    return {
        "type": "string",
        "pattern": SCHEMA_PATTERN,
        "maxLength": MAX_NAME_LENGTH,
        "description": f"{description}; {NAME_CHARACTERS}, at most {MAX_NAME_LENGTH}",
    }


def _fraction(description: str, minimum: float = 0.0) -> dict[str, Any]:
    return _number(description, minimum=minimum, maximum=1.0)


def _angle(description: str) -> dict[str, Any]:
    return _number(description, minimum=-MAX_ANGLE_DEG, maximum=MAX_ANGLE_DEG)


def _when_kind(kinds: tuple[str, ...], then: dict[str, Any], otherwise: dict[str, Any] | None = None) -> Any:
    condition = {"properties": {"kind": {"enum": list(kinds)}}, "required": ["kind"]}
    rule: dict[str, Any] = {"if": condition, "then": then}
    if otherwise is not None:
        rule["else"] = otherwise
    return rule


def _forbidden(description: str) -> dict[str, Any]:
    return {"not": {}, "description": description}


def _object_schema() -> dict[str, Any]:
    size_item = _number(
        f"metres, at least {MIN_SIDE * 1000:g} mm, the thinnest flat", minimum=MIN_SIDE, maximum=TRAY_SIDE[1]
    )
    lo, hi = FLAT_THICKNESS
    thin = f"a flat is {lo * 1000:g} to {hi * 1000:g} mm thick"
    return {
        "type": "object",
        "description": "One object of the mail stream, placed or dropped into the tray.",
        "properties": {
            "kind": {
                "enum": list(KINDS),
                "description": f"one of {', '.join(KINDS)}: a piece of mail, or a user's object from a mesh "
                "file",
            },
            "name": _name("unique within the file; the object's name in traces"),
            "size": {
                "type": "array",
                "minItems": 2,
                "maxItems": 3,
                "items": size_item,
                "description": "metres: [x length, y width, z height], a tube [length, diameter] (axis along "
                "local x); no side longer than the tray",
            },
            "position": {
                "type": "array",
                "minItems": 2,
                "maxItems": 3,
                "prefixItems": [
                    _number("x, metres from the tray centre", minimum=-_MAX_HALF, maximum=_MAX_HALF),
                    _number("y, metres from the tray centre", minimum=-_MAX_HALF, maximum=_MAX_HALF),
                    _number(
                        f"z of the centre, metres above the tray surface, at most {MAX_HEIGHT:g}",
                        minimum=0,
                        maximum=MAX_HEIGHT,
                    ),
                ],
                "description": "metres in the tray frame: [x, y] drops it from above onto whatever is below, "
                "[x, y, z] places its centre",
            },
            "rpy": {
                "type": "array",
                "minItems": 3,
                "maxItems": 3,
                "items": _angle("degrees"),
                "description": "roll, pitch, yaw in degrees",
            },
            "yaw": _angle("degrees about the vertical (the same as rpy [0, 0, yaw])"),
            "mass": _number(
                f"kg, at least {MIN_MASS:g} (a letter) and under one pound, {MAX_MASS:g}",
                minimum=MIN_MASS,
                exclusiveMaximum=MAX_MASS,
            ),
            "porous": {"type": "boolean", "description": "the suction cup cannot seal on it"},
            "hole": {"type": "boolean", "description": "a hole through it: suction there leaks"},
            "cavity": {
                "type": "boolean",
                "description": "an open box: the jaws or the cup meet an empty inside",
            },
            "flexible": {"type": "boolean", "description": "a flat that bends when lifted"},
            "file": {
                "type": "string",
                "minLength": 1,
                "maxLength": MAX_PATH_LENGTH,
                "description": f"mesh: an OBJ or STL file, relative to the scene file (at most "
                f"{MAX_MESH_BYTES >> 20} MiB and {MAX_MESH_FACES} triangles)",
            },
            "scale": {
                "type": ["number", "array"],
                "minimum": MIN_SCALE,
                "maximum": MAX_SCALE,
                "minItems": 3,
                "maxItems": 3,
                "items": _number(
                    f"scale factor, {MIN_SCALE:g} to {MAX_SCALE:g}", minimum=MIN_SCALE, maximum=MAX_SCALE
                ),
                "description": f"mesh: one factor or [sx, sy, sz], each {MIN_SCALE:g} to {MAX_SCALE:g}; "
                f"0.001 reads a file in millimetres; no side of the scaled mesh under {MIN_SIDE * 1000:g} mm",
            },
            "class": {
                "enum": list(CLASSES),
                "description": "mesh: the mail class it stands for, what the Look should see it as",
            },
        },
        "required": ["kind", "position"],
        "additionalProperties": False,
        "allOf": [
            _when_kind(
                (MESH,),
                {
                    "required": ["file", "class", "mass"],
                    "description": "a mesh object needs file, class and mass",
                    "properties": {"size": _forbidden("a mesh takes its size from the file; use scale")},
                },
                {
                    "required": ["size"],
                    "properties": {
                        name: _forbidden(f"only objects of kind mesh have a {name}")
                        for name in ("file", "scale", "class")
                    },
                },
            ),
            _when_kind(
                (MailClass.TUBE,),
                {"properties": {"size": {"minItems": 2, "maxItems": 2, "description": "[length, diameter]"}}},
            ),
            _when_kind(
                (MailClass.PARCEL, MailClass.FLAT),
                {
                    "properties": {
                        "size": {"minItems": 3, "maxItems": 3, "description": "[x length, y width, z height]"}
                    }
                },
            ),
            _when_kind(
                (MailClass.FLAT,),
                {"properties": {"size": {"prefixItems": [{}, {}, _number(thin, minimum=lo, maximum=hi)]}}},
                {"properties": {"flexible": {"const": False, "description": "only flats can be flexible"}}},
            ),
            {
                "if": {"required": ["rpy"]},
                "then": {"properties": {"yaw": _forbidden("give either rpy or yaw, not both")}},
            },
        ],
    }


def _random_schema() -> dict[str, Any]:
    default = RandomSpec(1)
    return {
        "type": ["object", "null"],
        "description": "A random heap: `count` objects of a class mix, poured in waves and left to settle; "
        "nothing for none.",
        "properties": {
            "count": {
                "type": "integer",
                "minimum": 0,
                "maximum": MAX_COUNT,
                "description": f"objects in the heap, 0 to {MAX_COUNT}, and at most {MAX_OBJECTS} with the "
                "explicit objects",
            },
            "mix": {
                "type": "object",
                "properties": {
                    str(cls): _number(f"relative weight, 0 to {MAX_WEIGHT:g}", minimum=0, maximum=MAX_WEIGHT)
                    for cls in CLASSES
                },
                "additionalProperties": False,
                "description": "relative weights of the mail classes, not all zero; default "
                + ", ".join(f"{c} {w:g}" for c, w in default.mix),
            },
            "porous": _fraction("probability that an object is porous"),
            "hole": _fraction("probability that an object has a hole through it"),
            "cavity": _fraction("probability that an object without a hole has a cavity"),
            "flexible": {"type": "boolean", "description": "every flat of the heap bends; default false"},
            "layers": {
                "type": "integer",
                "minimum": 1,
                "maximum": MAX_LAYERS,
                "description": "stack the heap to this many object layers instead of pouring it",
            },
            "seed": {
                "type": "integer",
                "minimum": 0,
                "maximum": MAX_SEED,
                "description": "the heap's seed; an episode's seed replaces it",
            },
            "spread": _fraction(
                f"share of the tray per axis the objects are poured over, {MIN_SPREAD:g} to 1; default "
                f"{default.spread:g}",
                minimum=MIN_SPREAD,
            ),
        },
        "required": ["count"],
        "additionalProperties": False,
    }


def scene_schema() -> dict[str, Any]:
    """The schema of a ``heapseg-scene/1`` file (draft 2020-12)."""
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://heapseg.invalid/schemas/scene.schema.json",
        "title": f"Heapseg scene ({FORMAT})",
        "description": "What is in the tray before the first Look: explicit objects (parcels, flats, tubes, "
        "and meshes standing for one of them) and/or a random heap. Lengths in metres in the tray frame "
        "(origin at the centre of the tray surface, z up), angles in degrees, masses in kg. Numbers are "
        "finite; integers are whole numbers written without a decimal point. A file is at most "
        f"{LIMITS.max_bytes >> 10} KiB of UTF-8, nests at most {LIMITS.max_depth} levels and holds at most "
        f"{LIMITS.max_values} values with its aliases expanded.",
        "type": "object",
        "properties": {
            "format": {"const": FORMAT, "description": "the file format and its version"},
            "name": _name("defaults to the file's stem"),
            "description": {"type": "string"},
            "tray": {
                "type": "object",
                "properties": {
                    "size": {
                        "type": "array",
                        "minItems": 2,
                        "maxItems": 2,
                        "items": _number(
                            f"metres, more than {TRAY_SIDE[0]:g} and at most {TRAY_SIDE[1]:g}",
                            exclusiveMinimum=TRAY_SIDE[0],
                            maximum=TRAY_SIDE[1],
                        ),
                        "description": "inner size [x, y] of the tray, metres; default [0.6, 0.45]",
                    }
                },
                "additionalProperties": False,
            },
            "settle": {
                "type": "boolean",
                "description": "let explicit objects settle under gravity before the first Look; default "
                "true",
            },
            "objects": {
                "type": ["array", "null"],
                "maxItems": MAX_OBJECTS,
                "items": {"$ref": "#/$defs/object"},
                "description": "explicit objects, placed in order; nothing for none; at most "
                f"{MAX_OBJECTS} with the random ones",
            },
            "random": {"$ref": "#/$defs/random"},
        },
        "required": ["format"],
        "additionalProperties": False,
        "$defs": {"object": _object_schema(), "random": _random_schema()},
    }


def render_schema() -> str:
    return json.dumps(scene_schema(), indent=2) + "\n"


def load_published_schema() -> dict[str, Any]:
    """The published schema file (what the loader validates against)."""
    data: dict[str, Any] = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
    return data


if __name__ == "__main__":
    print(render_schema(), end="")
