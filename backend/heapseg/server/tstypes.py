"""Python types as TypeScript types, for the generated files (`tsgen` for the websocket's messages,
`restgen` for the REST replies and bodies)."""

from __future__ import annotations

import dataclasses
import enum
import types
import typing
from typing import Any, Literal, get_args, get_origin

from pydantic import BaseModel


def ts_type(tp: Any) -> str:
    origin = get_origin(tp)
    if tp is bool:
        return "boolean"
    if tp is int or tp is float:
        return "number"
    if tp is str:
        return "string"
    if tp is bytes:
        return "Uint8Array"
    if tp is type(None):
        return "null"
    if tp is Any:
        return "unknown"
    if isinstance(tp, type) and issubclass(tp, enum.Enum):
        return " | ".join(_literal(m) for m in tp)
    if origin is Literal:
        return " | ".join(_literal(a) for a in get_args(tp))
    if origin in (list, tuple):
        args = [a for a in get_args(tp) if a is not Ellipsis]
        return f"{_wrap(ts_type(args[0]))}[]"
    if origin is dict:
        return f"Record<string, {ts_type(get_args(tp)[1])}>"
    if origin in (typing.Union, types.UnionType):
        return " | ".join(ts_type(a) for a in get_args(tp))
    if dataclasses.is_dataclass(tp) or (isinstance(tp, type) and issubclass(tp, BaseModel)):
        return str(getattr(tp, "__name__", tp))
    raise TypeError(f"no TypeScript type for {tp!r}")


def _literal(value: Any) -> str:
    return f'"{value.value if isinstance(value, enum.Enum) else value}"'


def _wrap(s: str) -> str:
    return f"({s})" if "|" in s else s


def doc_line(cls: type) -> list[str]:
    """The class docstring's first line as a TSDoc comment (none for a dataclass's generated one)."""
    doc = (cls.__doc__ or "").strip().splitlines()
    return [f"/** {doc[0]} */"] if doc and not doc[0].startswith(cls.__name__ + "(") else []


def nested(tp: Any) -> list[type]:
    """The dataclasses and models `tp` refers to (its own fields are not followed)."""
    if dataclasses.is_dataclass(tp) or (isinstance(tp, type) and issubclass(tp, BaseModel)):
        return [tp]  # type: ignore[list-item]
    return [c for a in get_args(tp) for c in nested(a)]
