"""What the server's fuzz tests sent and got, for the summary at the end of the run."""

from __future__ import annotations

import ctypes
import ctypes.util
import gc
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path


def rss_mb() -> float:
    """This process's resident memory (the app under test runs in it), in MB, once what is garbage was
    collected and freed memory handed back to the system.

    Read raw, it counted memory already freed: an earlier test's sessions (their MuJoCo data, renderers)
    freed while a half ran, into glibc's arenas, which keep it resident; the second half once "grew" 95 MB
    run after other server tests. A leak is live memory, which neither collecting nor trimming returns."""
    gc.collect()
    libc = ctypes.util.find_library("c")
    if libc is not None:
        trim = getattr(ctypes.CDLL(libc), "malloc_trim", None)
        if trim is not None:
            trim(0)
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    return 0.0


@dataclass
class Tally:
    requests: Counter[str] = field(default_factory=Counter)
    """Requests by status class ("2xx", "4xx", "5xx")."""
    statuses: Counter[int] = field(default_factory=Counter)
    sent_messages: int = 0
    connections: int = 0
    slowest: float = 0.0
    grown_mb: list[tuple[float, float]] = field(default_factory=list)
    """Memory added by each fuzz test's first half of cases (after a warm-up), and by its second half."""

    def request(self, status: int, seconds: float) -> None:
        self.requests[f"{status // 100}xx"] += 1
        self.statuses[status] += 1
        self.slowest = max(self.slowest, seconds)

    def messages(self, count: int, seconds: float) -> None:
        self.sent_messages += count
        self.connections += 1
        self.slowest = max(self.slowest, seconds)

    def memory(self, first_half: float, second_half: float) -> None:
        self.grown_mb.append((first_half, second_half))

    def summary(self) -> str | None:
        total = sum(self.requests.values())
        if not total and not self.sent_messages:
            return None
        classes = ", ".join(f"{k}: {v}" for k, v in sorted(self.requests.items()))
        common = ", ".join(f"{s}: {n}" for s, n in self.statuses.most_common(8))
        grown = ", ".join(f"{a:+.0f} then {b:+.0f} MB" for a, b in self.grown_mb)
        return (
            f"server fuzz: {total} requests ({classes}; most common {common}), "
            f"{self.sent_messages} websocket messages on {self.connections} connections, "
            f"slowest {self.slowest:.2f} s, memory by half after a warm-up: {grown or 'not measured'}"
        )


TALLY = Tally()
