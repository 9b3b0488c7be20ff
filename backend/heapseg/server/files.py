"""Files the client names: scenes and strategies in their folders, never outside them, written atomically."""

from __future__ import annotations

import os
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path

from heapseg.server.errors import FileExistsConflict, FileRequestError, NotFound
from heapseg.server.replies import FileEntry

NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,63}$")
SUFFIX = ".yaml"


@dataclass(frozen=True)
class Shipped:
    """The files that came with Heapseg (read at start: a user's saved files are not among them)."""

    scenes: frozenset[str]
    strategies: frozenset[str]

    @classmethod
    def read(cls, scenes_dir: Path, strategies_dir: Path) -> Shipped:
        return cls(_names(scenes_dir), _names(strategies_dir))


def _names(folder: Path) -> frozenset[str]:
    return frozenset(p.name for p in folder.glob(f"*{SUFFIX}"))


def checked_name(name: str) -> str:
    """The file's stem, refused unless it is a plain name (no folder, no '..')."""
    stem = name.removesuffix(SUFFIX)
    if not NAME.match(stem) or ".." in stem:
        raise FileRequestError(f"{name!r}: a name is letters, digits, '-', '_' or '.' (at most 64)")
    return stem


def resolve(name: str, folder: Path) -> Path:
    """A file named by the client: a bare name or a path inside `folder`, never outside it."""
    p = Path(name)
    if not p.suffix:
        p = p.with_suffix(SUFFIX)
    full = (folder / p.name) if len(p.parts) == 1 else p
    full = full.resolve()
    if full.parent != folder.resolve():
        raise FileRequestError(f"{name}: only files in {folder.name}/ can be used")
    if not full.is_file():
        raise FileRequestError(f"{name}: no such file in {folder.name}/")
    return full


def named(folder: Path, name: str, what: str) -> Path:
    """FOLDER/NAME.yaml, which must exist."""
    path = folder / f"{checked_name(name)}{SUFFIX}"
    if not path.is_file():
        raise NotFound(f"no {what} {name!r} in {folder.name}/")
    return path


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


def listing(folder: Path, shipped: frozenset[str]) -> list[FileEntry]:
    return [
        FileEntry(name=p.stem, file=p.name, shipped=p.name in shipped)
        for p in sorted(folder.glob(f"*{SUFFIX}"))
    ]


def save(folder: Path, name: str, text: str, shipped: frozenset[str], overwrite: bool) -> Path:
    """Write FOLDER/NAME.yaml; an existing file only with `overwrite`."""
    path = folder / f"{checked_name(name)}{SUFFIX}"
    if path.exists() and not overwrite:
        what = "a shipped file" if path.name in shipped else "an existing file"
        raise FileExistsConflict(f"{path.name} is {what}: confirm to overwrite it")
    atomic_write(path, text)
    return path
