"""A snapshot of the automaton engine: everything it remembers between steps, as one frozen value."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from heapseg.control.resolve import LastAction


@dataclass(frozen=True)
class EngineState:
    """The engine's whole state at one step; `Engine.restore` returns to it (a timeline point, a fork)."""

    state: str
    step: int
    counters: Mapping[str, int]
    visits: Mapping[str, int]
    """Entries into each state."""
    scene: str | None
    previous_scene: str | None
    last: LastAction | None
    """The previous targeted action (rule 1 compares the next with it)."""
    failed_picks: tuple[LastAction, ...]
    """The picks that failed since the last one that did not."""
    failed_pushes: tuple[LastAction, ...]
    last_tool: str | None
    """The last tool from the rack that was asked for: what get_tool(auto) fetches again."""
    rng: tuple[Any, ...]
    """`random.Random.getstate()` of the generator behind ``choice: random``."""
