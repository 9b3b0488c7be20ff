"""Reading a file a user names (a scene, a strategy, a mesh), within a size limit decided before reading.

Only regular files are read, whatever a symlink points to: a device (``/dev/zero``) never ends and a pipe
blocks forever. The type and size are those of the opened file (``fstat``), so a symlink is judged by its
target and nothing can be swapped between the check and the read; at most ``limit + 1`` bytes are read in any
case, so a file that grows while it is read is caught too.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path


class UnreadableFileError(Exception):
    """A file that cannot or must not be read; `reason` says why in a user's words (no path in it)."""

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


def _size_words(n: int) -> str:
    for unit, size in (("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:g} {unit}"
    return f"{n} bytes"


_REASONS = {
    errno.ENOENT: "no such file",
    errno.ENOTDIR: "no such file (a folder on its path is a file)",
    errno.EACCES: "permission denied",
    errno.EPERM: "permission denied",
    errno.ENAMETOOLONG: "the file name is too long (at most 255 bytes a folder or file name)",
    errno.ELOOP: "too many levels of symbolic links",
    errno.EISDIR: "a folder, not a file",
}


def read_limited(path: str | Path, limit: int) -> bytes:
    """The bytes of the regular file at `path`, if it holds at most `limit` of them.

    Raises `UnreadableFileError` for a missing, unreadable or non-regular file and for one over the limit.
    """
    try:
        # O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer.
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise UnreadableFileError(_REASONS.get(exc.errno or 0, f"cannot open it ({exc.strerror})")) from None
    except ValueError:  # an embedded NUL in the name
        raise UnreadableFileError("the file name holds a NUL character") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise UnreadableFileError("a folder, not a file")
        if not stat.S_ISREG(info.st_mode):
            raise UnreadableFileError("not a regular file (a device, a pipe or a socket)")
        if info.st_size > limit:
            raise UnreadableFileError(f"too large: {_size_words(info.st_size)}, at most {_size_words(limit)}")
        chunks: list[bytes] = []
        total = 0
        while total <= limit:
            chunk = os.read(fd, min(1 << 16, limit + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
        if total > limit:
            raise UnreadableFileError(f"too large: more than {_size_words(limit)}")
        return b"".join(chunks)
    except OSError as exc:
        raise UnreadableFileError(f"cannot read it ({exc.strerror})") from None
    finally:
        os.close(fd)
