"""JSON as the server takes it and gives it: strict in, always encodable out.

In: standard JSON only (Python's `json` also takes NaN, Infinity and 1e999, which no reply can carry back),
within a size and a nesting depth, so a hostile body or websocket message is refused with a message that
says why before any route sees it. Out: a non-finite float becomes null and text that UTF-8 cannot carry (a
lone surrogate a client sent) is escaped, so an error reply never fails to render (a 500 with a traceback).
"""

from __future__ import annotations

import json
import math
from typing import Any

from fastapi.responses import JSONResponse

MAX_DEPTH = 32
"""Nesting of arrays and objects, at most (the server's bodies and messages are two or three deep)."""


class JsonRefused(ValueError):
    """Text that is not the strict JSON the server takes; the message says why."""


def _finite(text: str) -> float:
    value = float(text)
    if not math.isfinite(value):
        raise JsonRefused(f"the number {text[:24]} is out of range (JSON numbers are finite)")
    return value


def _constant(name: str) -> Any:
    raise JsonRefused(f"{name} is not JSON (numbers are finite)")


def depth(value: Any) -> int:
    """The nesting depth of decoded JSON (a scalar is 0), without recursion."""
    deepest, todo = 0, [(value, 0)]
    while todo:
        v, d = todo.pop()
        if isinstance(v, dict | list):
            deepest = max(deepest, d + 1)
            todo.extend((c, d + 1) for c in (v.values() if isinstance(v, dict) else v))
    return deepest


def loads(text: str | bytes, max_bytes: int, max_depth: int = MAX_DEPTH) -> Any:
    """Decode strict JSON: refused (`JsonRefused`) when longer than `max_bytes`, deeper than `max_depth`, not
    UTF-8, or not standard JSON."""
    if len(text) > max_bytes:
        raise JsonRefused(f"too large: {len(text)} bytes, at most {max_bytes}")
    try:
        # Bytes are UTF-8 (RFC 8259): json.loads would take UTF-16 and UTF-32 too, guessing.
        value = json.loads(
            text.decode("utf-8") if isinstance(text, bytes) else text,
            parse_constant=_constant,
            parse_float=_finite,
        )
    except JsonRefused:
        raise
    except RecursionError:
        raise JsonRefused(f"nested too deeply (at most {max_depth} levels)") from None
    except UnicodeDecodeError:
        raise JsonRefused("not UTF-8 text") from None
    except ValueError as exc:  # JSONDecodeError, and integers past Python's 4300 digits
        raise JsonRefused(f"not JSON: {str(exc)[:120]}") from None
    if depth(value) > max_depth:
        raise JsonRefused(f"nested too deeply (at most {max_depth} levels)")
    return value


def finite(value: Any) -> Any:
    """`value` with every non-finite float replaced by None (containers copied, the rest as is)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite(v) for v in value]
    return value


def dumps(value: Any) -> str:
    """Standard JSON text of `value` (`default=str` for enums and paths): non-finite floats as null."""
    try:
        return json.dumps(value, allow_nan=False, default=str)
    except ValueError:
        return json.dumps(finite(value), allow_nan=False, default=str)


def _compact(value: Any, ascii_only: bool) -> str:
    return json.dumps(value, ensure_ascii=ascii_only, allow_nan=False, separators=(",", ":"), default=str)


def encode(value: Any) -> bytes:
    """UTF-8 JSON of `value`, as a reply's body: non-finite floats as null, unpaired surrogates escaped."""
    try:
        text = _compact(value, ascii_only=False)
    except ValueError:
        value = finite(value)
        text = _compact(value, ascii_only=False)
    try:
        return text.encode("utf-8")
    except UnicodeEncodeError:  # a lone surrogate a client sent: JSON's \u escape carries it
        return _compact(value, ascii_only=True).encode()


class SafeJSONResponse(JSONResponse):
    """Every JSON reply of the workbench: one whose body can always be written."""

    def render(self, content: Any) -> bytes:
        return encode(content)
