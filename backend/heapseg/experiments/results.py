"""``episodes.jsonl``: one JSON line per finished episode, appended as it finishes and made durable.

Each line is written whole, flushed and fsync'd, so an interrupted run (Ctrl-C, kill, power loss) leaves
every finished episode on disk and at most one torn last line, which `ResultsLog` cuts off on opening. A key
already in the file is never written again, so a resumed run neither loses nor repeats an episode.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from heapseg.experiments.plan import Key, PlanError


def key_of(record: dict[str, Any]) -> Key:
    return (str(record["strategy"]), str(record["scene"]), int(record["seed"]))


def read_records(path: Path) -> list[dict[str, Any]]:
    """Every complete line of `path` (a torn last line is ignored)."""
    if not path.exists():
        return []
    out = []
    with path.open("rb") as f:
        for n, raw in enumerate(f, 1):
            if not raw.endswith(b"\n"):
                break
            try:
                out.append(json.loads(raw))
            except json.JSONDecodeError as exc:
                raise PlanError(
                    f"{path}: line {n} is not JSON ({exc}); move the file away to start over"
                ) from None
    return out


class ResultsLog:
    """An append-only, durable episode log; ``with ResultsLog(path) as log: log.append(record)``."""

    def __init__(self, path: Path) -> None:
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        self._truncate_torn_tail()
        self.records = read_records(path)
        self.keys: set[Key] = {key_of(r) for r in self.records}
        self._f: IO[bytes] = path.open("ab")

    def _truncate_torn_tail(self) -> None:
        if not self.path.exists():
            return
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            with self.path.open("r+b") as f:
                f.truncate(data.rfind(b"\n") + 1)
                f.flush()
                os.fsync(f.fileno())

    def __contains__(self, key: Key) -> bool:
        return key in self.keys

    def __iter__(self) -> Iterator[dict[str, Any]]:
        return iter(self.records)

    def append(self, record: dict[str, Any]) -> bool:
        """Write `record` durably; False (and nothing written) if its key is already in the log."""
        key = key_of(record)
        if key in self.keys:
            return False
        self._f.write((json.dumps(record, sort_keys=True) + "\n").encode())
        self._f.flush()
        os.fsync(self._f.fileno())
        self.keys.add(key)
        self.records.append(record)
        return True

    def close(self) -> None:
        self._f.close()

    def __enter__(self) -> ResultsLog:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()
