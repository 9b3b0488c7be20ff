"""Episodes: determinism, forks from snapshots, strategies clearing the scenes they should."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from heapseg.cli import main
from heapseg.control.loader import load_strategy
from heapseg.episode import Episode
from heapseg.episode.record import plan_shapes
from heapseg.scene import load_scene
from heapseg.vocabulary import ActionKind

ROOT = Path(__file__).resolve().parents[2]


def episode(scene: str, strategy: str = "strategy-1", seed: int = 0, **kw: Any) -> Episode:
    return Episode(
        load_scene(ROOT / "scenes" / f"{scene}.yaml"),
        load_strategy(ROOT / "strategies" / f"{strategy}.yaml"),
        seed=seed,
        **kw,
    )


def comparable(record: dict[str, Any]) -> dict[str, Any]:
    out = dict(record)
    out.pop("wall_ms")
    out.pop("look_ms")
    return out


def test_same_seed_same_trace() -> None:
    traces = []
    for _ in range(2):
        with episode("overlapped", max_actions=6) as ep:
            ep.run()
            traces.append([comparable(r.to_json()) for r in ep.history])
    assert traces[0] == traces[1] and len(traces[0]) >= 3


def test_a_fork_from_a_snapshot_replays_the_same_future() -> None:
    with episode("overlapped", max_actions=8) as ep:
        for _ in range(2):
            ep.step()
        snap = ep.snapshot()
        first = [comparable(ep.step().to_json()) for _ in range(2)]
        ep.restore(snap)
        assert len(ep.history) == 2
        again = [comparable(ep.step().to_json()) for _ in range(2)]
    assert first == again


def test_the_observation_knows_the_tray_walls() -> None:
    """Pushes are resolved against the tray's walls: the runner passes the cell's geometry to the engine."""
    with episode("dispersed", max_actions=1) as ep:
        ep.step()
        assert ep.obs.workspace == ep.cell.config.inner_half
        assert ep.obs.regions


def test_trace_explains_every_step() -> None:
    with episode("dispersed", max_actions=3) as ep:
        ep.run()
        for r in ep.history:
            j = r.to_json()
            assert j["state"] and j["next_state"] and j["why"]
            assert j["action"]["kind"] in {
                "look",
                "pick",
                "push",
                "shake",
                "get_tool",
                "release_tool",
                "stop",
            }
            assert isinstance(j["alternatives"], list)
            if j["action"]["kind"] == "pick":
                assert j["outcome"]["steps"], "a pick records its primitive steps"
                assert j["digraph"] is not None and j["sensors"]


def test_run_json_summary_and_trace(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trace = tmp_path / "trace.jsonl"
    code = main(
        [
            "run",
            str(ROOT / "scenes" / "dispersed.yaml"),
            "--strategy",
            str(ROOT / "strategies" / "strategy-1.yaml"),
            "--max-actions",
            "4",
            "--json",
            "--trace",
            str(trace),
        ]
    )
    assert code == 0
    s = json.loads(capsys.readouterr().out)
    for key in (
        "converged",
        "final_state",
        "actions",
        "objects_removed",
        "objects_lost",
        "tool_losses",
        "pathological",
        "states_visited",
        "sim_seconds",
        "wall_seconds",
    ):
        assert key in s
    assert set(s["actions"]) == {"look", "pick", "push", "shake", "tool_change"}
    lines = trace.read_text().splitlines()
    assert len(lines) == s["steps"] and all(json.loads(line)["step"] == i for i, line in enumerate(lines))


def test_bad_strategy_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "s.yaml"
    bad.write_text("format: heapseg-strategy/1\nstates: [unclosed\n")
    assert main(["run", str(ROOT / "scenes" / "empty.yaml"), "--strategy", str(bad)]) == 2
    assert "line" in capsys.readouterr().err


def test_a_planned_action_records_its_plan_and_the_shapes_to_draw() -> None:
    """The workbench draws the plan before the action runs: the trace holds it, for the pick's tool."""
    with episode("dispersed", max_actions=3) as ep:
        ep.run()
        picks = [r.to_json() for r in ep.history if r.request.kind == ActionKind.PICK]
    assert picks
    for j in picks:
        plan = j["plan"]
        assert plan is not None and plan["chosen"] is not None, j["why"]
        assert plan["tool"] == j["action"]["tool"]
        assert any(s["chosen"] for s in plan["shapes"])


def test_the_plan_is_told_before_its_action_runs() -> None:
    """The workbench draws the plan before the action: `on_decision` sees the request with its shapes while
    the cell has not moved yet."""
    seen: list[tuple[list[dict[str, Any]], float]] = []
    with episode("dispersed", max_actions=3) as ep:
        ep.step()  # the first look
        ep.step(on_decision=lambda d: seen.append((plan_shapes(d.request), ep.cell.d.time)))
        assert ep.history[-1].request.kind == ActionKind.PICK
        after = ep.cell.d.time
    ((shapes, when),) = seen
    assert shapes and shapes == ep.history[-1].to_json()["plan"]["shapes"]
    assert when < after
