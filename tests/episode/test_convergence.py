"""The issue's bar: strategies 1-4 clear the scenes they should, and strategy 1 fails on porous flats."""

from __future__ import annotations

from pathlib import Path

import pytest

from heapseg.control.loader import load_strategy
from heapseg.episode import Episode
from heapseg.episode.summary import EpisodeSummary
from heapseg.scene import load_scene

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
