"""Files the workbench reads and writes: strategies and scenes under their folders, written atomically."""

from __future__ import annotations

import os
import re
import tempfile
from pathlib import Path
from typing import Any

from heapseg.control import parse_strategy, verify
from heapseg.control.model import Strategy
from heapseg.control.vocabulary import KNOWN_PARAMS
from heapseg.errors import HeapsegError, StrategyError

NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")


class FileRequestError(HeapsegError):
    """A bad file name, or a write that needs confirmation."""


def checked_name(name: str) -> str:
    stem = name[:-5] if name.endswith(".yaml") else name
    if not NAME.match(stem) or ".." in stem:
        raise FileRequestError(f"{name!r}: a name is letters, digits, '-', '_' or '.' (at most 64)")
    return stem


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _umask()
"""Read once at import (os.umask can only be read by setting it, which is not safe once threads run)."""


def atomic_write(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file in the same folder and os.replace."""
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fchmod(f.fileno(), 0o666 & ~_UMASK)  # mkstemp makes it 0600; give it a new file's mode
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def listing(folder: Path, shipped: frozenset[str]) -> list[dict[str, Any]]:
    return [
        {"name": p.stem, "file": p.name, "shipped": p.name in shipped} for p in sorted(folder.glob("*.yaml"))
    ]


def save(folder: Path, name: str, text: str, shipped: frozenset[str], overwrite: bool) -> Path:
    path = folder / f"{checked_name(name)}.yaml"
    if path.exists() and not overwrite:
        what = "a shipped file" if path.name in shipped else "an existing file"
        raise FileRequestError(f"{path.name} is {what}: confirm to overwrite it")
    atomic_write(path, text)
    return path


def line_of(where: str) -> int | None:
    m = re.search(r"line (\d+)", where or "")
    return int(m.group(1)) if m else None


def validate(text: str, path: str) -> tuple[Strategy | None, dict[str, Any]]:
    """Load `text` as a strategy and verify it: (the strategy or None, a JSON-ready report)."""
    try:
        strategy = parse_strategy(text, path)
    except StrategyError as exc:
        error = {"line": line_of(exc.where), "where": exc.where, "message": exc.detail}
        return None, {"ok": False, "loaded": False, "errors": [error], "checks": []}
    report = verify(strategy)
    checks = [
        {"name": c.name, "ok": c.ok, "warning": c.warning, "summary": c.summary, "details": list(c.details)}
        for c in report.checks
    ]
    errors = [
        {
            "line": None,
            "where": c.name,
            "message": c.summary + (": " + "; ".join(c.details[:3]) if c.details else ""),
        }
        for c in report.checks
        if not c.ok and not c.warning
    ]
    return strategy, {
        "ok": report.ok,
        "loaded": True,
        "errors": errors,
        "checks": checks,
        "name": strategy.name,
        "params": {k: v for k, v in strategy.params.items()},
        "param_help": {k: KNOWN_PARAMS[k] for k in strategy.params if k in KNOWN_PARAMS},
    }
