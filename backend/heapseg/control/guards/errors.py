"""The guard language's two errors, and the one way it words an unknown name."""

from __future__ import annotations

import difflib
from collections.abc import Sequence


class GuardError(Exception):
    """A guard that cannot be parsed or names something unknown; `column` is 1-based."""

    def __init__(self, message: str, column: int | None = None) -> None:
        self.message = message
        self.column = column
        super().__init__(f"{message} (column {column})" if column is not None else message)


class GuardEvalError(Exception):
    """A guard failed at run time (e.g. division by zero); the engine disables the transition."""


def unknown(what: str, name: str, options: Sequence[str], col: int) -> GuardError:
    """A GuardError for an unknown `name`, suggesting the closest of `options` (or listing them)."""
    close = difflib.get_close_matches(name, list(options), n=1)
    hint = f"; did you mean {close[0]!r}?" if close else f"; known: {', '.join(sorted(options))}"
    return GuardError(f"unknown {what} {name!r}{hint}", col)
