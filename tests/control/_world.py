"""Helpers for control tests: small strategies in text, regions, and a scripted fake world."""

from __future__ import annotations

import textwrap
from collections.abc import Iterable

from heapseg.control import Decision, Engine, Observation, RegionInfo, Strategy, parse_strategy

HEADER = """\
format: heapseg-strategy/1
name: test
initial: START
"""


def strategy(body: str, header: str = HEADER) -> Strategy:
    """A strategy from a dedented YAML body appended to a minimal header."""
    return parse_strategy(header + textwrap.dedent(body), "<test>")


def box(
    rid: int,
    x: float = 0.0,
    y: float = 0.0,
    z: float = 0.05,
    *,
    shape: str = "box",
    size: tuple[float, float, float] = (0.1, 0.06, 0.04),
    yaw_deg: float = 0.0,
    topmost: bool = True,
    partially_visible: bool = False,
    graspable: bool = True,
) -> RegionInfo:
    return RegionInfo(
        rid, shape, (x, y, z), size, yaw_deg, (0.0, 0.0, 1.0), topmost, partially_visible, graspable
    )


def flat(rid: int, x: float = 0.0, y: float = 0.0, z: float = 0.05, **kw: bool) -> RegionInfo:
    return box(rid, x, y, z, shape="flat", size=(0.24, 0.16, 0.005), **kw)


def obs(
    scene: str, regions: Iterable[RegionInfo] = (), edges: Iterable[tuple[int, int]] = (), outcome: str = "ok"
) -> Observation:
    return Observation(scene, tuple(regions), tuple(edges), outcome)


def run(
    engine: Engine, script: list[tuple[str, Observation]], first: Observation | None = None
) -> list[Decision]:
    """Drive `engine` through a scripted world: each entry is (next state, observation after the action)."""
    decisions = []
    current = first or Observation.initial()
    for next_state, observation in script:
        decision = engine.decide(current)
        decisions.append(decision)
        engine.advance(decision, next_state, observation)
        current = observation
    return decisions
