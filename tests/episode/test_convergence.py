"""The issue's bar: strategies 1-4 clear the scenes they should, and strategy 1 fails on porous flats."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.control.loader import load_strategy
from heapseg.episode import Episode
from heapseg.episode.summary import EpisodeSummary
from heapseg.scene import load_scene
from heapseg.vocabulary import ActionKind, Tool

ROOT = Path(__file__).resolve().parents[2]
STRATEGIES = sorted(p.stem for p in (ROOT / "strategies").glob("strategy-*.yaml"))
CLEARED = ["dispersed", "overlapped", "unstable", "flat-over-box"]


def run(scene: str, strategy: str, seed: int = 0) -> EpisodeSummary:
    with Episode(
        load_scene(ROOT / "scenes" / f"{scene}.yaml"),
        load_strategy(ROOT / "strategies" / f"{strategy}.yaml"),
        seed=seed,
        max_actions=80,
    ) as ep:
        return ep.run()


@pytest.mark.slow
@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("scene", CLEARED)
def test_strategy_clears_scene(strategy: str, scene: str) -> None:
    s = run(scene, strategy)
    assert s.converged, s.why
    assert s.final_state == "STOPPED" and s.last_scene_state == "EMPTY"
    assert s.truth.objects_in_tray == 0
    assert s.objects_removed + s.objects_lost >= s.objects


@pytest.mark.slow
def test_hidden_box_is_found_by_contact_sensors() -> None:
    s = run("flat-over-box", "strategy-1")
    # vision saw one object; the robot removed two: the box under the flat came to light after the first pick
    assert s.converged and s.objects_removed == 2


@pytest.mark.slow
def test_strategy_1_does_not_converge_on_porous_flats() -> None:
    s = run("porous", "strategy-1")
    assert not s.converged
    assert "unable_to_pick" in s.pathological
    assert s.why


WALL_TUBE = """\
format: heapseg-scene/1
name: wall-tube
description: A tube along the -x wall, 4 mm from it, one end near the -y wall.
objects:
  - {kind: tube, size: [0.197, 0.037], position: [-0.2775, -0.1165], yaw: 90, name: tube-a}
"""


def test_a_tube_against_the_wall_is_rolled_off_it_and_picked(tmp_path: Path) -> None:
    """Nothing could take it (a finger on the wall, the cup too wide for it) nor push it (no floor behind
    it), and strategy 2 stopped with it left; now it is rolled away from the wall, then gripped."""
    scene = tmp_path / "wall-tube.yaml"
    scene.write_text(WALL_TUBE)
    with Episode(load_scene(scene), load_strategy(ROOT / "strategies" / "strategy-2.yaml"), seed=0) as ep:
        ep.run()
        actions = [r.request for r in ep.history if r.request.kind in (ActionKind.PICK, ActionKind.PUSH)]
        assert ep.summary().objects_removed == 1, ep.end_reason
    rolls = [a for a in actions if a.kind == ActionKind.PUSH and a.rolls]
    assert rolls and rolls[0].tool == Tool.PUSH_TOOL
