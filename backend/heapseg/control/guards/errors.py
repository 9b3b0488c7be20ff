"""The guard language's two errors, and the one way it words an unknown name."""

from __future__ import annotations

import difflib
from collections.abc import Sequence

from heapseg.errors import HeapsegError


class GuardError(HeapsegError):
    """A guard that cannot be parsed, is too big, or names something unknown.

    `column` is 1-based. Inside the language's own modules it counts characters from the start of the guard;
    `parse_guard` hands out errors `located` in the text: for a guard of several lines (a YAML block scalar)
    `line` is the 1-based line and `column` counts within it; for a one-line guard `line` is None.
    """

    def __init__(self, message: str, column: int | None = None, line: int | None = None) -> None:
        self.message = message
        self.column = column
        self.line = line
        if column is None:
            where = ""
        elif line is None:
            where = f" (column {column})"
        else:
            where = f" (line {line}, column {column})"
        super().__init__(f"{message}{where}")

    def located(self, text: str) -> GuardError:
        """This error with its position as line and column in `text`, when `text` has several lines."""
        if self.column is None or self.line is not None or "\n" not in text:
            return self
        offset = self.column - 1
        line_start = text.rfind("\n", 0, offset) + 1
        return GuardError(self.message, offset - line_start + 1, text.count("\n", 0, offset) + 1)


class GuardEvalError(HeapsegError):
    """A guard failed at run time (e.g. division by zero); the engine disables the transition."""


def shorten(text: str, limit: int = 40) -> str:
    """`text` cut to `limit` characters for a message, so a hostile token cannot flood it."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def unknown(what: str, name: str, options: Sequence[str], col: int) -> GuardError:
    """A GuardError for an unknown `name`, suggesting the closest of `options` (or listing them)."""
    close = difflib.get_close_matches(name, list(options), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(sorted(options))}"
    return GuardError(f"unknown {what} {shorten(name)!r}{hint}", col)
