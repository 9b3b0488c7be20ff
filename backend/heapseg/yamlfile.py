"""Reading user YAML files safely, with the line of every value, so errors can point into the file."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from heapseg.errors import InputFileError

PathKey = tuple[str | int, ...]


def _walk(node: yaml.Node, key: PathKey, lines: dict[PathKey, int]) -> None:
    lines[key] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        for k, v in node.value:
            name = k.value if isinstance(k, yaml.ScalarNode) else str(k)
            lines[(*key, name)] = k.start_mark.line + 1
            _walk(v, (*key, name), lines)
            # the key's own line is the better pointer for a field name
            lines[(*key, name)] = k.start_mark.line + 1
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            _walk(v, (*key, i), lines)


def read_yaml(
    path: str | Path, error: type[InputFileError] = InputFileError
) -> tuple[Any, dict[PathKey, int]]:
    """Parse `path` with the safe loader; returns the data and a map from key path to 1-based line.

    Raises `error` (naming the file and the line) on a missing file or a YAML syntax error.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(str(path), "", "no such file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise error(str(path), "", f"cannot read: {exc}") from None
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        raise error(str(path), where, f"YAML syntax error: {exc.problem}") from None
    except yaml.YAMLError as exc:
        raise error(str(path), "", f"YAML error: {exc}") from None
    lines: dict[PathKey, int] = {}
    if node is not None:
        _walk(node, (), lines)
    return data, lines


def line_of(lines: dict[PathKey, int], key: PathKey) -> int | None:
    """The line of `key`, or of its nearest enclosing key that has one."""
    k = tuple(key)
    while k:
        if k in lines:
            return lines[k]
        k = k[:-1]
    return lines.get(())
