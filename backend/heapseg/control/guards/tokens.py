"""The guard tokenizer: text to a list of tokens, each with its 1-based column."""

from __future__ import annotations

import re
from dataclasses import dataclass

from heapseg.control.guards.errors import GuardError

_TOKEN = re.compile(
    r"""(?P<ws>\s+)
      |(?P<num>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][+-]?\d+)?)
      |(?P<str>'[^'\n]*'|"[^"\n]*")
      |(?P<ident>[A-Za-z_][A-Za-z0-9_]*)
      |(?P<op>==|!=|<=|>=|[<>()\[\],.=+\-*/])""",
    re.VERBOSE,
)
KEYWORDS = frozenset({"and", "or", "not", "in", "true", "false", "True", "False"})


@dataclass(frozen=True)
class Token:
    kind: str  # num, str, ident, kw, op, end
    text: str
    col: int


def tokenize(text: str) -> list[Token]:
    """The tokens of `text`, ending with an `end` token; GuardError on a character no token starts with."""
    toks: list[Token] = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise GuardError(f"unexpected character {text[pos]!r}", pos + 1)
        kind = m.lastgroup or ""
        tok = m.group()
        if kind == "ident":
            if tok.startswith("_"):
                raise GuardError(f"names may not start with '_': {tok!r}", pos + 1)
            if tok in KEYWORDS:
                kind = "kw"
        if kind != "ws":
            toks.append(Token(kind, tok, pos + 1))
        pos = m.end()
    toks.append(Token("end", "", len(text) + 1))
    return toks
