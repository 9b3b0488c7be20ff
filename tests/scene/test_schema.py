"""The published scene schema: in step with its generator, usable by any JSON Schema tool, and the loader's
first gate (what it refuses the loader refuses, with a SceneError and never another exception)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import jsonschema
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from heapseg.errors import SceneError
from heapseg.scene import parse_scene
from heapseg.scene.schema import SCHEMA_PATH, render_schema, scene_schema
from heapseg.scene.spec import MAX_COUNT, MAX_MASS

SCENES = Path(__file__).resolve().parents[2] / "scenes"
STRATEGY_SCHEMA = SCHEMA_PATH.parent / "strategy.schema.json"


def test_published_schema_matches_the_generator() -> None:
    assert SCHEMA_PATH.read_text() == render_schema(), "regenerate: python -m heapseg.scene.schema"


def test_schema_is_draft_2020_12_beside_the_strategy_schema() -> None:
    schema = json.loads(SCHEMA_PATH.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    assert schema["$schema"] == json.loads(STRATEGY_SCHEMA.read_text())["$schema"]
    assert schema["properties"]["format"]["const"] == "heapseg-scene/1"


def test_schema_documents_the_limits_of_the_spec() -> None:
    defs = scene_schema()["$defs"]
    assert defs["object"]["properties"]["mass"]["exclusiveMaximum"] == MAX_MASS
    assert defs["random"]["properties"]["count"]["maximum"] == MAX_COUNT
    undocumented = [name for name, prop in defs["object"]["properties"].items() if "description" not in prop]
    assert undocumented == []


@pytest.mark.parametrize("path", sorted(SCENES.rglob("*.yaml")), ids=lambda p: str(p.relative_to(SCENES)))
def test_every_shipped_scene_is_valid_for_a_plain_validator(path: Path) -> None:
    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA_PATH.read_text()))
    assert list(validator.iter_errors(yaml.safe_load(path.read_text()))) == []


MODELINE = "# yaml-language-server: $schema="


@pytest.mark.parametrize("path", sorted(SCENES.rglob("*.yaml")), ids=lambda p: str(p.relative_to(SCENES)))
def test_every_shipped_scene_names_the_schema_for_editors(path: Path) -> None:
    first = path.read_text().splitlines()[0]
    assert first.startswith(MODELINE)
    assert (path.parent / first.removeprefix(MODELINE)).resolve() == SCHEMA_PATH.resolve()


FIELDS = ["kind", "size", "position", "rpy", "yaw", "mass", "porous", "flexible", "name", "file", "class"]
JUNK = st.recursive(
    st.one_of(
        st.none(),
        st.booleans(),
        st.integers(-3, 70),
        st.floats(allow_nan=True, allow_infinity=True, width=32),
        st.sampled_from(["parcel", "flat", "tube", "mesh", "crate", "x.obj", ""]),
    ),
    lambda inner: st.lists(inner, max_size=4),
    max_leaves=6,
)
SIZES = {
    "parcel": st.lists(st.floats(0.03, 0.15), min_size=3, max_size=3),
    "flat": st.tuples(st.floats(0.05, 0.3), st.floats(0.05, 0.2), st.floats(0.002, 0.006)).map(list),
    "tube": st.tuples(st.floats(0.1, 0.3), st.floats(0.02, 0.07)).map(list),
}


def _object(kind: str) -> st.SearchStrategy[dict[str, Any]]:
    return st.fixed_dictionaries(
        {
            "kind": st.just(kind),
            "size": SIZES[kind],
            "position": st.lists(st.floats(-0.2, 0.2), min_size=2, max_size=3),
        },
        optional={"yaw": st.floats(-180, 180), "mass": st.floats(0.01, 0.44), "porous": st.booleans()},
    )


def _spoilt(obj: dict[str, Any], field: str, value: Any, drop: bool) -> dict[str, Any]:
    out = {k: v for k, v in obj.items() if k != field}
    return out if drop else {**out, field: value}


OBJECTS = st.sampled_from(sorted(SIZES)).flatmap(_object)
SPOILT = st.builds(_spoilt, OBJECTS, st.sampled_from(FIELDS), JUNK, st.booleans())
RANDOM = st.fixed_dictionaries(
    {"count": st.integers(0, 20)}, optional={"seed": st.integers(0, 99), "spread": st.floats(0.1, 1.0)}
)
DOCUMENTS = st.fixed_dictionaries(
    {"format": st.just("heapseg-scene/1")},
    optional={
        "objects": st.lists(st.one_of(OBJECTS, SPOILT), max_size=3),
        "random": st.one_of(
            RANDOM, st.builds(_spoilt, RANDOM, st.sampled_from(["count", "mix"]), JUNK, st.booleans())
        ),
        "settle": st.one_of(st.booleans(), JUNK),
    },
)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(DOCUMENTS)
def test_any_document_is_a_scene_or_a_scene_error(doc: dict[str, Any]) -> None:
    validator = jsonschema.Draft202012Validator(json.loads(SCHEMA_PATH.read_text()))
    try:
        spec = parse_scene(doc, "doc.yaml")
    except SceneError as exc:
        assert str(exc).startswith("doc.yaml: ")
        return
    assert validator.is_valid(doc), "the loader took what the schema refuses"
    for obj, raw in zip(spec.objects, doc.get("objects") or [], strict=True):
        assert (
            obj.kind == raw["kind"]
            and obj.size == tuple(raw["size"])
            and obj.position == tuple(raw["position"])
        )
