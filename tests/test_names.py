"""The one name check: what it takes is a safe file name and a plain word; what it refuses it says why."""

from __future__ import annotations

import re

import pytest
from hypothesis import example, given
from hypothesis import strategies as st

from heapseg.names import MAX_NAME_LENGTH, NAME_PATTERN, BadNameError, check_name, is_name

GOOD = ["paper-heap", "strategy-1", "A", "0", "x_y", "a" * MAX_NAME_LENGTH]


@pytest.mark.parametrize("name", GOOD)
def test_plain_words_are_names(name: str) -> None:
    assert check_name(name) == name
    assert check_name(name + ".yaml", suffix=".yaml") == name


REFUSED: dict[str, tuple[object, str | None, str]] = {
    "empty": ("", None, "empty"),
    "only-suffix": (".yaml", ".yaml", "nothing before '.yaml'"),
    "two-suffixes": ("a.yaml.yaml", ".yaml", "no dot but the one of '.yaml'"),
    "other-suffix": ("a.json", ".yaml", "no dot but the one of '.yaml'"),
    "dot-dot": ("..", None, "no leading dot"),
    "hidden": (".env", ".yaml", "no leading dot"),
    "parent": ("../../etc/passwd", ".yaml", "a name, not a path"),
    "slash": ("a/b", None, "a name, not a path"),
    "backslash": ("a\\b", None, "a name, not a path"),
    "nul": ("a\0b", None, "U+0000"),
    "newline": ("a\n", None, "U+000A"),
    "trailing-newline-with-suffix": ("a\n.yaml", ".yaml", "U+000A"),
    "space": ("my heap", None, "U+0020"),
    "surrogate": ("a\ud800", None, "U+D800"),
    "zero-width": ("a\u200bb", None, "U+200B"),
    "too-long": ("a" * (MAX_NAME_LENGTH + 1), None, f"at most {MAX_NAME_LENGTH}"),
    "256-bytes": ("a" * 256 + ".yaml", ".yaml", "too long: 256 characters"),
    "leading-dash": ("-rf", None, "starting with a letter or a digit"),
    "accent": ("café", None, "only ASCII letters"),
    "not-text": (7, None, "a name is text"),
    "none": (None, None, "a name is text"),
}


@pytest.mark.parametrize(("name", "suffix", "reason"), REFUSED.values(), ids=REFUSED.keys())
def test_what_is_not_a_name_is_refused_with_why(name: object, suffix: str | None, reason: str) -> None:
    with pytest.raises(BadNameError) as info:
        check_name(name, "scene file", suffix)
    assert reason in info.value.reason, info.value.reason
    assert str(info.value).startswith("scene file ")
    assert not is_name(name, suffix)


def test_a_long_name_is_cut_in_the_message() -> None:
    with pytest.raises(BadNameError) as info:
        check_name("x" * 100_000)
    assert len(str(info.value)) < 300


@given(st.text(max_size=300))
@example("a" * MAX_NAME_LENGTH + "\n")
@example("con\x00.yaml")
def test_anything_taken_is_a_safe_file_name(text: str) -> None:
    """Whatever the check takes is one path component of at most 64 ASCII characters, no dot, matched in
    full by the published pattern; whatever it refuses raises BadNameError and nothing else."""
    try:
        stem = check_name(text, suffix=".yaml")
    except BadNameError as exc:
        assert exc.reason and exc.name == text
        return
    assert re.fullmatch(NAME_PATTERN, stem) and 1 <= len(stem) <= MAX_NAME_LENGTH
    assert stem.isascii() and stem.isprintable() and not set(stem) & set("/\\.\0\n\r\t ")
    assert len((stem + ".yaml").encode()) <= 255
    assert text in (stem, stem + ".yaml")
