"""The action catalogue: a kind registered once is known to the loader, the schema, the engine, the resolver's
rules and the verifier; the built-in kinds keep the paper's roles."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from heapseg.cli import main
from heapseg.control import Engine, Observation, load_strategy, verify
from heapseg.control.catalogue import ACTIONS, manipulations, register, registered
from heapseg.control.schema import SCHEMA_PATH, render_schema, strategy_schema
from heapseg.errors import StrategyError

from . import _toy
from ._world import box, obs, strategy

WIGGLING = """
rules: {no_repeat: {x: 1}}
transitions:
  - {from: START, action: look}
  - {from: "@scene", action: wiggle, args: {target: any, cycles: 3}, priority: 1}
  - {from: "@scene", action: stop}
  - {from: unable_to_push, action: look}
"""


@pytest.fixture
def wiggle() -> Iterator[None]:
    with registered(_toy.SPEC):
        yield


def test_without_registration_a_file_cannot_use_the_kind() -> None:
    with pytest.raises(StrategyError, match="wiggle"):
        strategy(WIGGLING)


def test_a_registered_kind_decides_and_advances_through_its_rules(wiggle: None) -> None:
    e = Engine(strategy(WIGGLING))
    world = obs("OVERLAPPED", [box(1), box(2, 0.2)], [(1, 2)])
    e.advance(e.decide(Observation.initial()), "OVERLAPPED", world)
    first = e.decide(world)
    assert first.request.kind == "wiggle" and first.request.target_region == 1
    assert first.request.amplitude == 0.01 and "3 cycles" in first.request.notes
    e.advance(first, "OVERLAPPED", world)
    assert e.counters["repeats"] == 1 and e.counters["shakes"] == 0
    second = e.decide(world)  # rule 1 with x = 1, which the kind consults: not the same object again
    assert second.request.target_region == 2
    assert any(n.startswith("rule 1: not a 2th wiggle") for n in second.request.notes)


def test_a_registered_kind_passes_the_verifier(
    wiggle: None, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "wiggle.yaml"
    path.write_text("format: heapseg-strategy/1\nname: wiggling\ninitial: START\n" + WIGGLING)
    report = verify(load_strategy(path))
    assert report.ok and report.check("cycles").ok  # the wiggle loop is bounded by rule 1
    assert main(["verify", str(path)]) == 0
    assert "verified: ok" in capsys.readouterr().out


def test_its_arguments_are_checked_by_the_schema(wiggle: None) -> None:
    bad = WIGGLING.replace("cycles: 3", "cycles: 0")
    with pytest.raises(StrategyError, match=r"transitions\[1\]\.args\.cycles"):
        strategy(bad)
    assert "wiggle" in strategy_schema()["properties"]["transitions"]["items"]["properties"]["action"]["enum"]


def test_the_published_schema_is_the_built_in_catalogue(wiggle: None) -> None:
    assert "wiggle" not in SCHEMA_PATH.read_text()
    assert "wiggle" in render_schema()


def test_registration_is_once_and_undone() -> None:
    with registered(_toy.SPEC), pytest.raises(ValueError, match="registered already"):
        register(_toy.SPEC)
    assert "wiggle" not in ACTIONS


def test_the_paper_manipulations() -> None:
    """The paper: "The manipulation actions are: Acquisition (pick), Local displacement (push), and Global
    displacement (shake)"."""
    assert manipulations() == ("pick", "push", "shake")
    assert [a for a, spec in ACTIONS.items() if spec.targeted] == ["pick", "push"]
