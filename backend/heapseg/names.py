"""The one check of a name a user or a client gives: a file to save or open, a scene to reset to, an object.

A name is a word, never a path: ASCII letters and digits, then also ``-`` and ``_``, at most `MAX_NAME_LENGTH`
characters, matched in full (no separator, no NUL or newline, no leading dot, no ``..``, nothing a shell,
a URL or a file system reads specially, and far below the 255 bytes a file name may take). The one suffix
rule: a file name may end in its folder's suffix (``.yaml``), which is taken off once; no other dot is
allowed, so ``a.yaml.yaml`` and ``.yaml`` are refused rather than guessed at.
"""

from __future__ import annotations

import re
import unicodedata
from typing import Final

from heapseg.errors import HeapsegError

MAX_NAME_LENGTH: Final = 64
NAME_CHARACTERS: Final = "ASCII letters, digits, '-' and '_', starting with a letter or a digit"
NAME_PATTERN: Final = f"[A-Za-z0-9][A-Za-z0-9_-]{{0,{MAX_NAME_LENGTH - 1}}}"
"""The rule as a regular expression, to be matched in full (`re.fullmatch`)."""
SCHEMA_PATTERN: Final = f"^{NAME_PATTERN}(?!\\n)$"
"""The rule for a JSON Schema: anchored, and the lookahead keeps Python's ``$`` from taking a trailing newline
(jsonschema searches with `re`; ECMA regular expressions, as editors use, read it the same)."""
_NAME = re.compile(NAME_PATTERN)


class BadNameError(HeapsegError):
    """A name that is not one: `what` it names and `reason`, in a user's words."""

    def __init__(self, what: str, name: object, reason: str) -> None:
        self.what = what
        self.name = name
        self.reason = reason
        super().__init__(f"{what} {_shown(name)}: {reason}")


def _shown(name: object) -> str:
    """The name as a message can carry it: escaped, and cut when long (it may be a megabyte of junk)."""
    if not isinstance(name, str):
        return f"of type {type(name).__name__}"
    text = name if len(name) <= MAX_NAME_LENGTH else name[:MAX_NAME_LENGTH] + "..."
    return ascii(text)


def _reason(stem: str, suffix: str | None) -> str:
    """Why `stem` breaks the rule, the most telling reason first."""
    if not stem:
        return f"nothing before {suffix!r}" if suffix else "empty"
    if len(stem) > MAX_NAME_LENGTH:
        return f"too long: {len(stem)} characters, at most {MAX_NAME_LENGTH}"
    if "/" in stem or "\\" in stem:
        return "a name, not a path: no '/' or '\\'"
    if stem.startswith("."):
        return "no leading dot"
    if "." in stem:
        return f"no dot but the one of {suffix!r}" if suffix else "no dots"
    odd = next((c for c in stem if unicodedata.category(c)[0] in "CZ"), None)
    if odd is not None:
        return f"no spaces, control or invisible characters (U+{ord(odd):04X})"
    return f"only {NAME_CHARACTERS}"


def check_name(name: object, what: str = "name", suffix: str | None = None) -> str:
    """`name` if it is a name by the one rule (without `suffix`, when it ends in it); else `BadNameError`.

    `what` says what the name is for, in the message: ``"scene file"``, ``"object name"``.
    """
    if not isinstance(name, str):
        raise BadNameError(what, name, "a name is text")
    stem = name.removesuffix(suffix) if suffix else name
    if _NAME.fullmatch(stem) is None:
        raise BadNameError(what, name, _reason(stem, suffix))
    return stem


def is_name(name: object, suffix: str | None = None) -> bool:
    """Whether `check_name` would take `name`."""
    try:
        check_name(name, suffix=suffix)
    except BadNameError:
        return False
    return True
