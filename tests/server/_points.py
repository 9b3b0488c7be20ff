"""Timeline points without an episode (the timeline and the run loop never look inside a snapshot)."""

from __future__ import annotations

from typing import cast

from heapseg.episode.episode import Snapshot
from heapseg.server import messages as M
from heapseg.server.timeline import Point


def frame(step: int, state: str = "LOOK", scene_state: str = "none", transition: int = -1) -> M.Frame:
    return M.Frame(
        step=step,
        history=step + 1,
        running=False,
        done=False,
        end_reason="",
        scene="test",
        seed=0,
        strategy="s",
        strategy_path="s.yaml",
        automaton_state=state,
        scene_state=scene_state,
        fired_transition=transition,
        state_before="",
        guard_values={},
        why="",
        alternatives=[],
        request={},
        pathological=None,
        regions=[],
        edges=[],
        cycles=[],
        objects=[],
        sensors={},
        sim_time=0.0,
        speed=1.0,
        server_time=0.0,
        fired_at=0.0,
        breakpoints={},
    )


def point(step: int, state: str = "LOOK", scene_state: str = "none", transition: int = -1) -> Point:
    snapshot = cast(Snapshot, f"snapshot {step}")
    return Point(step, snapshot, frame(step, state, scene_state, transition), b"", [])
