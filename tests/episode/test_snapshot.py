"""Snapshots: restoring one returns every part of the episode (cell, robot, tool rack, engine) to it."""

from __future__ import annotations

import json
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st
from tests.golden.episodes import without_timings

from heapseg.control.loader import load_strategy
from heapseg.control.model import ActionRequest
from heapseg.episode import Episode
from heapseg.scene import load_scene
from heapseg.vocabulary import ActionKind, Tool

ROOT = Path(__file__).resolve().parents[2]


def episode(scene: str, strategy: str = "strategy-1", seed: int = 0) -> Episode:
    return Episode(
        load_scene(ROOT / "scenes" / f"{scene}.yaml"),
        load_strategy(ROOT / "strategies" / f"{strategy}.yaml"),
        seed=seed,
    )


def test_restore_returns_the_tool_rack_to_the_snapshot() -> None:
    """The reported bug: the rack's spare count and vacuum kept their changed values after a restore."""
    with episode("empty") as ep:
        rack = ep.cell.robot.tools
        spares = rack.state[Tool.SUCTION].spares
        snap = ep.snapshot()
        rack.unlock(Tool.SUCTION)  # the racked tool falls out of the rack...
        assert rack.restock(Tool.SUCTION)  # ...and the magazine replaces it with a spare
        rack.set_vacuum(True)
        assert rack.state[Tool.SUCTION].spares == spares - 1 and rack.vacuum_on
        ep.restore(snap)
        assert rack.state[Tool.SUCTION].spares == spares
        assert not rack.vacuum_on


def test_a_snapshot_keeps_the_look_but_not_what_its_planners_built() -> None:
    """The soak's server grew by megabytes a step: each snapshot held its Look's height map, point arrays
    and plans. It keeps a planner on the same Look that builds them again when asked."""
    with episode("overlapped") as ep:
        ep.step()  # the first Look
        ep.engine.decide(ep.obs)  # what to do on it: plans made
        planner = ep.obs.planner
        assert planner is not None and planner.plans > 0
        snap = ep.snapshot()
        kept = snap.obs.planner
        assert kept is not None and kept is not planner and kept.plans == 0
        assert kept.look is planner.look and kept.image is planner.image
        assert snap.obs.regions == ep.obs.regions


# ------------------------------------------------------------------ restore and replay

AUTO = "auto"
Move = tuple[str, int]
"""One step of a run: (AUTO, 0) fires the automaton; otherwise a manual action (pick or push of the n-th
region of the latest Look, shake, get_tool of the n-th rack tool, release_tool)."""

MOVES = st.one_of(
    st.just((AUTO, 0)),
    st.tuples(st.sampled_from([ActionKind.PICK, ActionKind.PUSH]), st.integers(0, 3)),
    st.tuples(st.sampled_from([ActionKind.SHAKE, ActionKind.RELEASE_TOOL]), st.just(0)),
    st.tuples(st.just(ActionKind.GET_TOOL), st.integers(0, 1)),
)
RACK_TOOLS = (Tool.SUCTION, Tool.PUSH_TOOL)


def play(ep: Episode, move: Move) -> dict[str, Any]:
    """Take one step; its trace line, timings aside (a finished episode takes no step: an empty line)."""
    kind, n = move
    if ep.done:
        return {}
    if kind == AUTO:
        record = ep.step()
    elif kind in (ActionKind.PICK, ActionKind.PUSH):
        regions = ep.obs.regions
        if not regions:
            record = ep.step()
        else:
            record = ep.manual(ep.engine.manual_request(kind, ep.obs, regions[n % len(regions)]))
    elif kind == ActionKind.SHAKE:
        record = ep.manual(ep.engine.manual_request(ActionKind.SHAKE, ep.obs, None))
    elif kind == ActionKind.GET_TOOL:
        record = ep.manual(ActionRequest(ActionKind.GET_TOOL, tool=RACK_TOOLS[n]))
    else:
        record = ep.manual(ActionRequest(ActionKind.RELEASE_TOOL))
    return without_timings(json.loads(json.dumps(record.to_json())))


def outcome(ep: Episode) -> dict[str, Any]:
    """The episode's summary, wall time aside."""
    return {k: v for k, v in ep.summary().to_dict().items() if k != "wall_seconds"}


def cell_state(ep: Episode) -> tuple[object, ...]:
    """What the cell holds, comparable: the robot's and rack's state, the generator's, MuJoCo's."""
    d = ep.cell.d
    return (
        ep.cell.robot.snapshot(),
        ep.cell.rng.bit_generator.state,
        d.time,
        d.qpos.tobytes(),
        d.qvel.tobytes(),
        d.tree_asleep.tobytes(),
        d.sensordata.tobytes(),
    )


@pytest.fixture(scope="module")
def heap() -> Iterator[tuple[Episode, Any]]:
    """One episode for every example (building a heap is slow): each starts from its initial snapshot."""
    with episode("overlapped", "strategy-1") as ep:
        yield ep, ep.snapshot()


@pytest.mark.slow
# No shrinking: the runs are short already, and shrinking one took over five minutes.
@settings(max_examples=6, deadline=None, phases=(Phase.explicit, Phase.reuse, Phase.generate))
@given(before=st.lists(MOVES, max_size=3), after=st.lists(MOVES, min_size=1, max_size=3))
def test_restoring_a_snapshot_and_replaying_gives_the_same_trace(
    heap: tuple[Episode, Any], before: list[Move], after: list[Move]
) -> None:
    """Snapshot after `before`, run `after`, restore, run `after` again: the same trace, summary and cell."""
    ep, start = heap
    ep.restore(start)
    for move in before:
        play(ep, move)
    snap = ep.snapshot()
    first = [play(ep, move) for move in after]
    summary, state = outcome(ep), cell_state(ep)
    ep.restore(snap)
    again = [play(ep, move) for move in after]
    assert again == first
    assert outcome(ep) == summary
    assert cell_state(ep) == state


def test_restoring_a_later_snapshot_after_an_earlier_one_keeps_the_steps_before_it(
    heap: tuple[Episode, Any],
) -> None:
    """Issue 14, defect 1: scrubbing back to step 1 then forward to step 3 dropped steps 2 and 3 from the
    history, so the next step was numbered 2 and the summary counted 2 steps instead of 4."""
    ep, start = heap
    ep.restore(start)
    snaps = [ep.snapshot()]
    for _ in range(3):
        ep.step()
        snaps.append(ep.snapshot())
    ep.restore(snaps[1])
    assert len(ep.history) == 1
    ep.restore(snaps[3])
    assert [r.index for r in ep.history] == [0, 1, 2]
    record = ep.step()
    assert record.index == 3
    assert ep.summary().steps == 4
