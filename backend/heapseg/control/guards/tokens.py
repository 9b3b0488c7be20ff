"""The guard tokenizer: text to a list of tokens, each with its 1-based column.

The text is measured before it is scanned, and every name, string and number token is measured as it is
found (see `heapseg.control.guards.limits`). Strings may not hold control, format or surrogate characters:
a NUL or a lone surrogate is never a state or outcome name, and would break the JSON and UTF-8 the guard
travels in to the browser.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass
from enum import StrEnum

from heapseg.control.guards.errors import GuardError
from heapseg.control.guards.limits import MAX_GUARD_CHARS, MAX_TOKEN_CHARS


class TokenKind(StrEnum):
    """What a token is; the first five are the tokenizer's pattern groups."""

    SPACE = "ws"
    NUMBER = "num"
    STRING = "str"
    IDENT = "ident"
    OP = "op"
    KEYWORD = "kw"
    END = "end"


_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      |(?P<num>(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?)
      |(?P<str>'[^'\n]*'|"[^"\n]*")
      |(?P<ident>[A-Za-z_][A-Za-z0-9_]*)
      |(?P<op>==|!=|<=|>=|[<>()\[\],.=+\-*/])""",
    re.VERBOSE,
)
KEYWORDS = frozenset({"and", "or", "not", "in", "true", "false", "True", "False"})

_KIND_OF_GROUP = {kind.value: kind for kind in TokenKind}  # a dict look-up: TokenKind(...) costs more
_MEASURED = {TokenKind.NUMBER: "number", TokenKind.STRING: "string", TokenKind.IDENT: "name"}
_REFUSED_IN_STRINGS = frozenset({"Cc", "Cf", "Cs"})  # control, format (e.g. bidi overrides), surrogate


@dataclass(frozen=True)
class Token:
    kind: TokenKind
    text: str
    col: int


def tokenize(text: str) -> list[Token]:
    """The tokens of `text`, ending with an END token; GuardError on overlong text or a bad token."""
    if len(text) > MAX_GUARD_CHARS:
        raise GuardError(
            f"guard is {len(text)} characters long, more than {MAX_GUARD_CHARS}", MAX_GUARD_CHARS + 1
        )
    toks: list[Token] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise _bad_character(text, pos)
        kind = _KIND_OF_GROUP[str(m.lastgroup)]  # every alternative is a named group
        tok = m.group()
        if kind in _MEASURED and len(tok) > MAX_TOKEN_CHARS:
            raise GuardError(f"{_MEASURED[kind]} longer than {MAX_TOKEN_CHARS} characters", pos + 1)
        if kind == TokenKind.STRING:
            _check_string(tok, pos)
        if kind == TokenKind.IDENT:
            if tok.startswith("_"):
                raise GuardError(f"names may not start with '_': {tok!r}", pos + 1)
            if tok in KEYWORDS:
                kind = TokenKind.KEYWORD
        if kind != TokenKind.SPACE:
            toks.append(Token(kind, tok, pos + 1))
        pos = m.end()
    toks.append(Token(TokenKind.END, "", len(text) + 1))
    return toks


def _bad_character(text: str, pos: int) -> GuardError:
    char = text[pos]
    if char in "'\"":
        return GuardError(f"string not closed: no {char} before the end of the line", pos + 1)
    return GuardError(f"unexpected character {char!r}", pos + 1)


def _check_string(tok: str, pos: int) -> None:
    for i, char in enumerate(tok):
        if unicodedata.category(char) in _REFUSED_IN_STRINGS:
            raise GuardError(
                f"strings may not contain control, format or surrogate characters, found U+{ord(char):04X}",
                pos + i + 1,
            )
