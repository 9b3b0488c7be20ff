"""The one YAML reader of scene and strategy files: safe loading, a line for every key, clean errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.control.loader import parse_strategy
from heapseg.errors import InputFileError, SceneError, StrategyError
from heapseg.scene import load_scene
from heapseg.yamlfile import line_of, parse_yaml, read_yaml

TEXT = """name: x
objects:
  - kind: parcel
    size: [1, 2, 3]
  - {kind: tube,
     size: [4, 5]}
"""


def test_every_key_and_item_has_its_line() -> None:
    data, lines = parse_yaml(TEXT, "t.yaml")
    assert data["objects"][1]["size"] == [4, 5]
    assert lines[("name",)] == 1 and lines[("objects",)] == 2
    assert lines[("objects", 0)] == 3 and lines[("objects", 0, "size")] == 4
    assert lines[("objects", 1, "size")] == 6 and lines[("objects", 1, "size", 1)] == 6


def test_line_of_falls_back_to_the_enclosing_key() -> None:
    _, lines = parse_yaml(TEXT, "t.yaml")
    assert line_of(lines, ("objects", 0, "mass")) == 3
    assert line_of(lines, ("colour",)) == 1
    assert line_of({}, ("a",)) is None


def test_an_empty_document_is_nothing() -> None:
    assert parse_yaml("", "t.yaml") == (None, {})
    assert parse_yaml("# only a comment\n", "t.yaml") == (None, {})


def test_a_duplicate_key_is_an_error_where_the_file_kind_places_it() -> None:
    with pytest.raises(StrategyError) as info:
        parse_yaml("a: 1\nb:\n  c: 1\n  c: 2\n", "t.yaml", StrategyError, lambda key, line: f"L{line} {key}")
    assert str(info.value) == "t.yaml: L4 ('b', 'c'): duplicate key 'c'"


def test_a_syntax_error_names_line_and_column() -> None:
    with pytest.raises(InputFileError, match=r"t.yaml: line 2, column \d+: YAML syntax error"):
        parse_yaml("a: 1\nb: c: d\n", "t.yaml")


def test_no_tag_builds_a_python_object() -> None:
    with pytest.raises(
        InputFileError, match=r"line 1, a: the tag !!python/object/apply:os.system is not allowed"
    ):
        parse_yaml("a: !!python/object/apply:os.system ['true']\n", "t.yaml")


def test_missing_and_unreadable_files(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="no such file"):
        read_yaml(tmp_path / "none.yaml", SceneError)
    bad = tmp_path / "latin1.yaml"
    bad.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(SceneError, match=r"latin1.yaml: line 1, column 10: not UTF-8 text \(byte 0xe9\)"):
        read_yaml(bad, SceneError)


def test_scene_and_strategy_files_report_duplicate_keys_in_their_own_words(tmp_path: Path) -> None:
    scene = tmp_path / "s.yaml"
    scene.write_text("format: heapseg-scene/1\nobjects:\n  - {kind: parcel, kind: flat}\n")
    with pytest.raises(SceneError, match=r"line 3, objects\[0\], field 'kind': duplicate key 'kind'"):
        load_scene(scene)
    with pytest.raises(StrategyError, match=r"line 2, name: duplicate key 'name'"):
        parse_strategy("name: a\nname: b\n", "s.yaml")
