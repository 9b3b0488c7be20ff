"""The running strategy as every tab is shown it: its automaton, its text, and whether that text is saved."""

from __future__ import annotations

from pathlib import Path

from heapseg.control import Strategy
from heapseg.episode import Episode
from heapseg.server import messages as M


def diagram_message(ep: Episode, applied: Strategy, strategies_dir: Path) -> M.DiagramMsg:
    """The strategy `ep` runs, and `applied` as the one waiting to take over at the next Look (if it is
    another)."""
    running = ep.engine.strategy
    pending = applied if applied is not running else None
    return M.DiagramMsg(
        ep.engine.diagram(),
        text=running.source,
        path=running.path,
        saved=on_disk(running, strategies_dir),
        pending=pending.name if pending is not None else "",
        pending_text=pending.source if pending is not None else "",
    )


def on_disk(strategy: Strategy, strategies_dir: Path) -> bool:
    """Whether `strategy`'s text is its file's as the file is now (an edit applied unsaved is not)."""
    path = Path(strategy.path)
    if not path.is_absolute():  # applied from the editor as strategies/NAME.yaml
        path = strategies_dir / path.name
    try:
        return path.read_text(encoding="utf-8") == strategy.source
    except OSError:
        return False
