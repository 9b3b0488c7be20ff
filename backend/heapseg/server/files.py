"""Files the client names: scenes and strategies in their folders, never outside them, written atomically.

Every name a client sends (a file to save, open or reset to) goes through `checked_name`, the one rule:
a word, never a path. When `heapseg.names` (the file side's pure name check) lands, `checked_name` becomes
a call to `heapseg.names.check_name(name, what, SUFFIX)`: the rule below is the same.
"""

from __future__ import annotations

import os
import re
import stat
import tempfile
from dataclasses import dataclass
from pathlib import Path

from heapseg.server.errors import FileExistsConflict, FileRequestError, NotFound
from heapseg.server.replies import FileEntry

MAX_NAME = 64
NAME = re.compile(rf"[A-Za-z0-9][A-Za-z0-9_-]{{0,{MAX_NAME - 1}}}")
"""Matched in full (`fullmatch`: a `$` would let a trailing newline through)."""
SUFFIX = ".yaml"
MAX_TEXT = 1024 * 1024
"""Bytes of a scene or strategy file the server reads at most."""
RULE = f"a name is letters, digits, '-' and '_' (starting with a letter or a digit, at most {MAX_NAME})"
TEMPORARY = re.compile(rf"\.{NAME.pattern}\{SUFFIX}\.[A-Za-z0-9_]+\.tmp")
"""The temporary files `atomic_write` makes (`.NAME.yaml.XXXXXXXX.tmp`): left behind by a kill -9 mid-save."""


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


def shown(text: str, width: int = 40) -> str:
    """Client text as a message can quote it: escaped (no newline, NUL or lone surrogate) and cut."""
    return ascii(text if len(text) <= width else text[:width] + "...")


def _reason(stem: str) -> str:
    if not stem:
        return "empty"
    if len(stem) > MAX_NAME:
        return f"too long ({len(stem)} characters)"
    if any(c in stem for c in "/\\"):
        return "a name, not a path"
    if stem.startswith("."):
        return "no leading dot"
    if "." in stem:
        return f"no dot but the one of {SUFFIX!r}"
    return "a character outside the rule"


def checked_name(name: str, what: str = "file name") -> str:
    """The stem of a name the client gave (`SUFFIX`, when it ends the name, taken off once), refused unless
    it follows the one rule: no folder, separator, NUL, newline, leading dot or other dot; a length limit."""
    stem = name.removesuffix(SUFFIX)
    if NAME.fullmatch(stem) is None:
        raise FileRequestError(f"{what} {shown(name)}: {_reason(stem)}; {RULE}")
    return stem


def resolve(name: str, folder: Path) -> Path:
    """FOLDER/NAME.yaml for a name the client gave (a name, never a path), which must exist."""
    path = folder / f"{checked_name(name, 'scene')}{SUFFIX}"
    if not path.is_file():
        raise FileRequestError(f"{shown(name)}: no such file in {folder.name}/")
    return path


def named(folder: Path, name: str, what: str) -> Path:
    """FOLDER/NAME.yaml, which must exist."""
    stem = checked_name(name, f"{what} name")
    path = folder / f"{stem}{SUFFIX}"
    if not path.is_file():
        raise NotFound(f"no {what} {stem!r} in {folder.name}/")
    return path


def read_text(path: Path, limit: int = MAX_TEXT) -> str:
    """The text of a regular file of at most `limit` bytes (a link to /dev/zero or a huge file is refused
    before it is read whole)."""
    with path.open("rb") as f:
        info = os.fstat(f.fileno())
        data = f.read(limit + 1) if stat.S_ISREG(info.st_mode) else None
    if data is None or len(data) > limit:
        raise FileRequestError(f"{path.name}: not a regular file of at most {limit} bytes")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FileRequestError(f"{path.name}: not UTF-8 text (byte {exc.start})") from None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


_UMASK = _umask()
"""Read once at import (os.umask can only be read by setting it, which is not safe once threads run)."""


def atomic_write(path: Path, text: str) -> None:
    """Write `text` to `path` through a temporary file in the same folder: written, fsynced, renamed over
    `path`, and the folder fsynced, so a crash leaves the old file or the new one, never half of one."""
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
    folder = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(folder)  # the rename itself
    finally:
        os.close(folder)


def clean_temporary(folder: Path) -> list[str]:
    """Remove the temporary files a killed save left in `folder` (only `atomic_write`'s); their names."""
    gone = []
    for p in folder.iterdir() if folder.is_dir() else ():
        if TEMPORARY.fullmatch(p.name) and p.is_file() and not p.is_symlink():
            p.unlink(missing_ok=True)
            gone.append(p.name)
    return sorted(gone)


def listing(folder: Path, shipped: frozenset[str]) -> list[FileEntry]:
    return [
        FileEntry(name=p.stem, file=p.name, shipped=p.name in shipped)
        for p in sorted(folder.glob(f"*{SUFFIX}"))
        if NAME.fullmatch(p.stem)  # a file no client could name is not offered
    ]


def save(folder: Path, name: str, text: str, shipped: frozenset[str], overwrite: bool) -> Path:
    """Write FOLDER/NAME.yaml; an existing file only with `overwrite`."""
    path = folder / f"{checked_name(name)}{SUFFIX}"
    if path.exists() and not overwrite:
        what = "a shipped file" if path.name in shipped else "an existing file"
        raise FileExistsConflict(f"{path.name} is {what}: confirm to overwrite it")
    atomic_write(path, text)
    return path
