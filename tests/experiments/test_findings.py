"""The claims' verdicts on made-up trails: each claim is reproduced, refused or left open by the counts."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from heapseg.experiments.findings import (
    NOT_REPRODUCED,
    NOT_SHOWN,
    REPRODUCED,
    above,
    findings,
    five_states,
    flexible_cycles,
    more,
    pick_losses,
    porous,
    shake_flats,
    well,
)
from heapseg.experiments.findings_report import markdown, plot, sweep_rows
from heapseg.experiments.intervals import Rate

S1 = "strategy-1"


def episode(converged: bool = True, acts: list[dict[str, Any]] | None = None, **over: Any) -> dict[str, Any]:
    r: dict[str, Any] = {
        "ok": True,
        "converged": converged,
        "why": "goal" if converged else "budget",
        "actions": {"look": 5, "pick": 4, "push": 0, "shake": 1},
        "objects": 4,
        "tool_losses": 0,
        "objects_lost": 0,
        "pathological": {},
        "scene_states_seen": {"EMPTY": 1, "DISPERSED": 1, "OVERLAPPED": 2, "UNSTABLE": 1},
        "looks": [["OVERLAPPED", "OVERLAPPED"], ["EMPTY", "EMPTY"]],
        "acts": acts or [],
    }
    r.update(over)
    return r


def act(kind: str, before: str = "OVERLAPPED", **over: Any) -> dict[str, Any]:
    a: dict[str, Any] = {
        "kind": kind,
        "look_before": before,
        "look_after": before,
        "truth_before": before,
        "truth_after": before,
        "rings_before": 0,
        "flat_ring_before": False,
        "rings_broken": 0,
        "target": None,
        "target_in_ring": False,
        "event": "picked",
        "pathological": None,
        "loss": False,
    }
    a.update(over)
    return a


def test_verdicts_follow_the_interval() -> None:
    assert above(Rate(20, 20), 0.75) == REPRODUCED
    assert above(Rate(10, 20), 0.75) == NOT_REPRODUCED
    assert above(Rate(16, 20), 0.75) == NOT_SHOWN
    assert more(Rate(15, 20), Rate(2, 20))[0] == REPRODUCED
    assert more(Rate(2, 20), Rate(15, 20))[0] == NOT_REPRODUCED
    assert more(Rate(5, 20), Rate(4, 20))[0] == NOT_SHOWN


def test_performs_well_when_the_easy_heaps_converge() -> None:
    runs = {
        (S1, s): [episode() for _ in range(20)]
        for s in ("paper-unstable", "paper-overlapped", "paper-dispersed")
    }
    assert well(runs).verdict == REPRODUCED
    for s in ("paper-unstable", "paper-overlapped", "paper-dispersed"):
        runs[(S1, s)] = [episode(converged=i % 2 == 0) for i in range(20)]
    found = well(runs)
    assert (
        found.verdict.startswith(NOT_REPRODUCED)
        and "explained: " in found.verdict
        and "budget" in found.verdict
    )


def test_shakes_that_leave_rings_of_flats_whole_reproduce_the_claim() -> None:
    shakes = [act("shake", "AMBIGUOUS", rings_before=1, flat_ring_before=True) for _ in range(19)]
    shakes.append(act("shake", "AMBIGUOUS", rings_before=1, flat_ring_before=True, rings_broken=1))
    runs = {(S1, "ring-3"): [episode(acts=shakes)]}
    found = shake_flats(runs)
    assert found.verdict == REPRODUCED and found.rate == Rate(1, 20)


def test_picks_through_ambiguity_compared_with_picks_from_clear_heaps() -> None:
    through = [act("pick", "AMBIGUOUS", loss=i < 8) for i in range(20)]
    clear = [act("pick", "OVERLAPPED", loss=i < 1) for i in range(40)]
    runs = {(S1, "paper"): [episode(acts=through + clear)]}
    assert pick_losses(runs).verdict == REPRODUCED
    even = [act("pick", "AMBIGUOUS", loss=i < 1) for i in range(20)]
    assert pick_losses({(S1, "paper"): [episode(acts=even + clear)]}).verdict.startswith(NOT_SHOWN)


def test_flexible_flats_out_of_a_ring_without_losses() -> None:
    target = {"id": 1, "kind": "flat", "flexible": True}
    picks = [act("pick", "AMBIGUOUS", target=target, target_in_ring=True) for _ in range(20)]
    rigid = [act("pick", "AMBIGUOUS", target={**target, "flexible": False}, target_in_ring=True, loss=True)]
    runs = {(S1, "ring-3"): [episode(acts=picks)], (S1, "ambiguous"): [episode(acts=rigid * 5)]}
    found = flexible_cycles(runs)
    assert found.verdict == REPRODUCED and found.rate == Rate(0, 20) and "5/5" in found.measured


def test_porous_and_five_states() -> None:
    runs = {
        (S1, "paper-porous"): [episode(converged=False) for _ in range(20)],
        (S1, "paper"): [episode() for _ in range(20)],
    }
    assert porous(runs).verdict == REPRODUCED
    found = five_states(runs)  # no episode saw AMBIGUOUS
    assert found.verdict.startswith(NOT_REPRODUCED) and "0 of 40 Looks read AMBIGUOUS" in found.verdict


def test_every_claim_reports_on_an_empty_experiment_and_the_report_renders(tmp_path: Path) -> None:
    found = findings({})
    assert len(found) == 11 and all(f.verdict.startswith(NOT_SHOWN) for f in found if f.rate is not None)
    trials = [
        {
            "accel": 2.5,
            "scene": "ring-3",
            "rings_before": 1,
            "rings_broken": 0,
            "support_changed": False,
            "look_before": "AMBIGUOUS",
            "look_after": "AMBIGUOUS",
        },
        {
            "accel": 10.0,
            "scene": "ring-3",
            "rings_before": 1,
            "rings_broken": 1,
            "support_changed": True,
            "look_before": "AMBIGUOUS",
            "look_after": "OVERLAPPED",
        },
    ]
    assert [row[2] for row in sweep_rows(trials)] == [str(Rate(0, 1)), str(Rate(1, 1))]
    text = markdown(found, {}, trials, "test")
    assert text.startswith("# test") and text.count("\n|") > 11
    assert plot(found, {}, trials, tmp_path / "f.png").stat().st_size > 1000


def test_a_claim_with_no_cases_or_too_few_says_so_not_a_canned_reason() -> None:
    """A verdict 'not shown' once carried the reason written for 'not reproduced': 2 of 2 episodes with a
    wrong Look converged, and the table said they mostly failed."""
    assert shake_flats({}).verdict == "not shown: not measured, these episodes hold no such case"
    shakes = [act("shake", "AMBIGUOUS", rings_before=1, flat_ring_before=True, rings_broken=1)]
    found = shake_flats({(S1, "ring-3"): [episode(acts=shakes)]})
    assert (
        found.verdict.startswith("not shown: the 95 % interval reaches") and "come apart" not in found.verdict
    )
