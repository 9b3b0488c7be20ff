"""The one YAML reader of scene and strategy files: safe loading, a line for every key, clean errors."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from heapseg import yamlfile
from heapseg.control.loader import parse_strategy
from heapseg.errors import InputFileError, SceneError, StrategyError
from heapseg.scene import load_scene
from heapseg.userfiles import UnreadableFileError, read_limited
from heapseg.yamlfile import LIMITS, YamlLimits, line_of, parse_yaml, read_yaml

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


# Hostile input (issue 12): each is refused with the file and the line, in bounded time, by either parser.

LAUGHS = "a: &a [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n" + "".join(
    f"{c}: &{c} [{', '.join(['*' + p] * 10)}]\n" for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)
HOSTILE: dict[str, tuple[str, str]] = {
    "integer-1e308": ("a:\n  b: 1" + "0" * 310 + "\n", r"line 2, a\.b: the integer .* is too large"),
    "integer-4300-digits": (
        "a: " + "7" * 4400 + "\n",
        r"line 1, a: the integer .*4400 characters.* too large",
    ),
    "integer-binary": ("a: 0b" + "1" * 64 + "\n", r"line 1, a: the integer .* too large: at most 63 bits"),
    "integer-sexagesimal": ("a: " + ":".join(["59"] * 2000) + "\n", "line 1, a: the integer"),
    "nesting-flow": ("a: " + "[" * 1200 + "]" * 1200 + "\n", r"line 1, column \d+: nested deeper than 32"),
    "nesting-block": (
        "".join(" " * i + "a:\n" for i in range(40)) + " " * 40 + "1\n",
        "nested deeper than 32",
    ),
    "recursive-alias": ("a: &a [*a]\n", r"line 1, column 8: the alias \*a is inside the node it names"),
    "recursive-mapping": ("a: &a {b: {c: *a}}\n", r"the alias \*a is inside the node it names"),
    "billion-laughs": (LAUGHS, r"line \d+, column \d+: too many values: more than 20000"),
    "escaped-nul": ('a: "x\\0y"\n', r"line 1, a: U\+0000 is a control character"),
    "escaped-control": ('a:\n  - "x\\x1b[2J"\n', r"line 2, a\.0: U\+001B is a control character"),
    "raw-nul": ("a: 1\nb: x\0y\n", r"line 2, column 5: U\+0000 is a control character"),
    "raw-surrogate": ("a: 1\nb: x\ud800\n", r"line 2, column 5: U\+D800 is a lone surrogate"),
    "integer-key": (
        "states:\n  1: start\n",
        r"line 2, states\.1: the key '1' is read as an integer.*quote it",
    ),
    "boolean-key": ("params:\n  on: 1\n", r"line 2, params\.on: the key 'on' is read as true or false"),
    "null-key": ("~: 1\n", "the key '~' is read as nothing"),
    "list-key": ("? [a, b]\n: 1\n", "a key must be a name, not a list"),
    "binary-tag": ("a: !!binary aGk=\n", "line 1, a: the tag !!binary is not allowed"),
    "set-tag": ("a: !!set {x: null}\n", "line 1, a: the tag !!set is not allowed"),
    "python-tag": ("a: !!python/name:os.system\n", "the tag !!python/name:os.system is not allowed"),
    "local-tag": ("a: !thing 1\n", "the tag !thing is not allowed"),
    "timestamp-tag": ("a: !!timestamp 2001-13-45\n", "the tag !!timestamp is not allowed"),
}


@pytest.fixture(params=["libyaml", "python"])
def parser(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Every test that takes it runs with libyaml's parser and with PyYAML's own (where libyaml is absent)."""
    if request.param == "python":
        monkeypatch.setattr(yamlfile, "_events", yamlfile._PyEvents)
    return str(request.param)


@pytest.mark.parametrize(("text", "expected"), HOSTILE.values(), ids=HOSTILE.keys())
def test_hostile_documents_are_refused_at_their_line_quickly(parser: str, text: str, expected: str) -> None:
    start = time.process_time()
    with pytest.raises(StrategyError, match=expected) as info:
        parse_yaml(text, "t.yaml", StrategyError)
    assert str(info.value).startswith("t.yaml: ")
    assert time.process_time() - start < 5.0, "bounded work, not a hang"


def test_aliases_within_the_budget_still_work(parser: str) -> None:
    data, lines = parse_yaml("base: &b {x: 1, y: [2, 3]}\nc: *b\nd:\n  <<: *b\n  y: 4\n", "t.yaml")
    assert data["c"] == {"x": 1, "y": [2, 3]} and data["d"] == {"x": 1, "y": 4}
    assert lines[("c", "y", 1)] == 1  # an alias's values are where the anchor wrote them


def test_the_value_budget_counts_every_alias_expansion(parser: str) -> None:
    limits = YamlLimits(max_values=50)
    shared = "a: &a [1, 2, 3, 4]\n"  # the list is 5 values; with the document and the keys, 9 before aliases
    parse_yaml(shared + "b: [" + ", ".join(["*a"] * 8) + "]\n", "t.yaml", limits=limits)  # 9 + 8 * 5 = 49
    with pytest.raises(InputFileError, match="line 2, column 37: too many values: more than 50"):
        parse_yaml(shared + "b: [" + ", ".join(["*a"] * 9) + "]\n", "t.yaml", limits=limits)


def test_the_deepest_allowed_nesting_loads(parser: str) -> None:
    depth = LIMITS.max_depth - 1  # the document is the first level, the scalar the last
    data, _ = parse_yaml("a: " + "[" * (depth - 1) + "1" + "]" * (depth - 1) + "\n", "t.yaml")
    for _ in range(depth):  # "a", then each list
        data = data["a"] if isinstance(data, dict) else data[0]
    assert data == 1
    with pytest.raises(InputFileError, match="nested deeper than 32"):
        parse_yaml("a: " + "[" * depth + "1" + "]" * depth + "\n", "t.yaml")


def test_integers_at_the_edge_of_64_bits(parser: str) -> None:
    big = 2**63 - 1
    assert parse_yaml(f"a: [{big}, -{big}, 0x{big:x}, 0b{big:b}]\n", "t.yaml")[0] == {
        "a": [big, -big, big, big]
    }
    with pytest.raises(InputFileError, match="too large"):
        parse_yaml(f"a: {big + 1}\n", "t.yaml")


def test_json_numbers_and_plain_dates(parser: str) -> None:
    data, _ = parse_yaml(
        "a: [1e-9, 2E+3, -1.5e2, 1.0e-3, 007, 1_000]\nb: 2001-13-45\nc: 2024-01-01\n", "t.yaml"
    )
    assert data == {"a": [1e-9, 2000.0, -150.0, 0.001, 7, 1000], "b": "2001-13-45", "c": "2024-01-01"}


def test_text_over_the_size_limit_is_refused_before_parsing() -> None:
    with pytest.raises(InputFileError, match=r"t.yaml: too large: 1001 characters, at most 1000"):
        parse_yaml("#" * 1001, "t.yaml", limits=YamlLimits(max_bytes=1000))


def test_files_are_read_within_their_limit(tmp_path: Path) -> None:
    big = tmp_path / "big.yaml"
    big.write_text("#" * 2000)
    with pytest.raises(SceneError, match=r"big.yaml: too large: 1.95312 KiB, at most 1000 bytes"):
        read_yaml(big, SceneError, limits=YamlLimits(max_bytes=1000))
    assert read_yaml(big, SceneError, limits=YamlLimits(max_bytes=2000)) == (None, {})


@pytest.mark.parametrize("target", ["/dev/zero", "/dev/urandom", "folder", "fifo"])
def test_a_symlink_is_judged_by_its_target(tmp_path: Path, target: str) -> None:
    if target == "folder":
        (tmp_path / "folder").mkdir()
    elif target == "fifo":
        os.mkfifo(tmp_path / "fifo")  # opening it for reading would block without O_NONBLOCK
    link = tmp_path / "scene.yaml"
    link.symlink_to(target if target.startswith("/") else tmp_path / target)
    with pytest.raises(SceneError, match=r"scene.yaml: (not a regular file|a folder, not a file)"):
        read_yaml(link, SceneError)


def test_a_symlink_to_a_small_file_is_read(tmp_path: Path) -> None:
    (tmp_path / "real.yaml").write_text("a: 1\n")
    (tmp_path / "link.yaml").symlink_to(tmp_path / "real.yaml")
    assert read_yaml(tmp_path / "link.yaml")[0] == {"a": 1}


def test_a_path_component_over_255_bytes_is_an_error_not_an_oserror(tmp_path: Path) -> None:
    with pytest.raises(SceneError, match="the file name is too long"):
        read_yaml(tmp_path / ("a" * 300 + ".yaml"), SceneError)
    with pytest.raises(SceneError, match="NUL"):
        read_yaml(str(tmp_path / "a\0b.yaml"), SceneError)


def test_read_limited_stops_at_the_limit_even_if_the_size_lies(tmp_path: Path) -> None:
    """A file that grows after fstat (here: /proc files report size 0) is still cut at the limit."""
    assert read_limited("/proc/self/status", 1 << 20).startswith(b"Name:")
    with pytest.raises(UnreadableFileError, match="too large: more than 10 bytes"):
        read_limited("/proc/self/status", 10)
