"""The one reader of user YAML files (scenes and strategies): the safe loader, and the line of every value.

Errors point into the file, so the reader keeps, for every key path (``("objects", 0, "size")``), the
1-based line it starts on: for a mapping entry the line of its key, a better pointer than its value's.
A duplicate key, which YAML itself would silently resolve to the last value, is an error.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml

from heapseg.errors import InputFileError

PathKey = tuple[str | int, ...]
Lines = dict[PathKey, int]
Locate = Callable[[PathKey, int], str]
"""How a file kind names a place: (key path, line) -> e.g. ``line 4, objects[0], field 'size'``."""


def _line_and_key(key: PathKey, line: int) -> str:
    return f"line {line}, " + ".".join(str(k) for k in key) if key else f"line {line}"


def _walk(node: yaml.Node, key: PathKey, lines: Lines, on_duplicate: Callable[[PathKey, int], None]) -> None:
    lines.setdefault(key, node.start_mark.line + 1)
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for k, v in node.value:
            name = str(k.value) if isinstance(k, yaml.ScalarNode) else str(k)
            at = (*key, name)
            if name in seen:
                on_duplicate(at, k.start_mark.line + 1)
            seen.add(name)
            lines[at] = k.start_mark.line + 1
            _walk(v, at, lines, on_duplicate)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _walk(v, (*key, i), lines, on_duplicate)


def parse_yaml(
    text: str,
    path: str,
    error: type[InputFileError] = InputFileError,
    locate: Locate = _line_and_key,
) -> tuple[Any, Lines]:
    """Parse `text` (from `path`) with the safe loader; returns the data and the line of every key path.

    Raises `error` naming the file and the line on a YAML syntax error or a duplicate key (placed by
    `locate`, so each file kind keeps its own way of naming a field). An empty document is None.
    """
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None, {}

        def duplicate(at: PathKey, line: int) -> None:
            raise error(path, locate(at, line), f"duplicate key {at[-1]!r}")

        lines: Lines = {}
        _walk(node, (), lines, duplicate)
        data = loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise error(path, where, f"YAML syntax error: {exc.problem or exc.context}") from None
    except yaml.YAMLError as exc:
        raise error(path, "", f"YAML error: {exc}") from None
    finally:
        loader.dispose()
    return data, lines


def read_yaml(
    path: str | Path,
    error: type[InputFileError] = InputFileError,
    locate: Locate = _line_and_key,
) -> tuple[Any, Lines]:
    """`parse_yaml` of the file at `path`; a missing or unreadable file is an `error` too."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(name, "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(name, "", f"cannot read: {exc}") from None
    return parse_yaml(text, name, error, locate)


def line_of(lines: Lines, key: PathKey) -> int | None:
    """The line of `key`, or of its nearest enclosing key that has one."""
    k = tuple(key)
    while k:
        if k in lines:
            return lines[k]
        k = k[:-1]
    return lines.get(())
