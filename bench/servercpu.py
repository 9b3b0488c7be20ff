"""The server's CPU as the benches read it from /proc: the whole process, and its serving threads alone (the
simulation's threads left out), so a bench can say what watching and serving cost beside the physics."""

from __future__ import annotations

import os
from pathlib import Path

SIM_THREADS = ("heapseg-session", "heapseg-live", "heapseg-noise", "llvmpipe")
"""Thread names (as /proc shows them) whose CPU is the simulation's, not the serving's: the session's
worker, its live pump, and the software GL threads rendering their range images."""


def _ticks(stat: Path) -> tuple[str, int]:
    text = stat.read_text()
    name = text[text.index("(") + 1 : text.rindex(")")]
    fields = text.rsplit(")", 1)[1].split()
    return name, int(fields[11]) + int(fields[12])


def cpu_seconds(pid: int) -> tuple[float, float]:
    """(whole process, serving threads only) CPU seconds so far."""
    hz = os.sysconf("SC_CLK_TCK")
    _, total = _ticks(Path(f"/proc/{pid}/stat"))
    sim = 0
    for task in Path(f"/proc/{pid}/task").iterdir():
        try:
            name, ticks = _ticks(task / "stat")
        except (FileNotFoundError, ProcessLookupError):
            continue
        if name.startswith(SIM_THREADS):
            sim += ticks
    return total / hz, (total - sim) / hz
