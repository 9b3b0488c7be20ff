"""What the page is told beyond the robot's account: objects lost (simulation truth), why a failed action
failed, the sensors sampled through each action, and what the robot meant to do (issue 14, defects 4, 5)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import pytest
from fastapi.testclient import TestClient
from tests.server._client import LocalClient

from heapseg.server.app import create_app
from heapseg.server.settings import ROOT, Settings

H: dict[str, str] = {}
"""A program's controls: no client id, so they pass while no tab holds the control lease."""


@pytest.fixture(scope="module")
def paper(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[TestClient, list[dict[str, Any]]]]:
    """paper-heap, seed 2, stepped to step 7 (a pick drops parcel-7 out of the tray at step 7: the robot
    calls it lost above the workspace), with every frame the steps returned. (On seed 0 a shake threw a
    parcel out until the shake was built at the stage's limits.)"""
    settings = Settings(
        scene=ROOT / "scenes" / "paper-heap.yaml",
        strategy=ROOT / "strategies" / "strategy-1.yaml",
        scenes_dir=ROOT / "scenes",
        strategies_dir=tmp_path_factory.mktemp("strategies"),
        viser=False,
        seed=2,
    )
    with LocalClient(create_app(settings)) as c:
        frames = [c.get("/api/session/frame").json()]
        for _ in range(7):
            frames.append(c.post("/api/session/step", headers=H).json())
        yield c, frames


def test_an_object_that_left_the_tray_is_said_lost_as_simulation_truth(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, frames = paper
    f6, f7 = frames[6], frames[7]
    assert f7["request"]["kind"] == "pick"
    where = {o["name"]: o["where"] for o in f7["objects"]}
    assert where["parcel-7"] == "lost" and {o["where"] for o in f6["objects"]} <= {"tray", "bin", "held"}
    assert f6["truth_note"] == ""
    assert "simulation truth" in f7["truth_note"] and "parcel-7" in f7["truth_note"]
    assert "did not report" in f7["truth_note"], "the robot's own account is said apart"
    with client.websocket_connect("/ws") as ws:  # the log a page gets on connect
        log = _log(ws)
    lost = [e for e in log if e["kind"] == "lost"]
    assert [(e["step"], "parcel-7" in e["text"]) for e in lost] == [(7, True)]
    assert client.get("/api/session/summary").json()["objects_lost"] == 1


def test_a_failed_pick_names_the_primitive_that_failed_and_its_readings(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, frames = paper
    assert frames[7]["pathological"] == "lost_object_above_workspace"
    with client.websocket_connect("/ws") as ws:
        log = _log(ws)
    (entry,) = [e for e in log if e["kind"] == "pathological" and e["step"] == 7]
    # The parcel slipped out on the way to the bin: the move that noticed it, not the release after it.
    assert "primitive move_to in state PLACE gave 'dropped'" in entry["detail"]
    assert "jaw_force_left" in entry["detail"] and " N" in entry["detail"]


def test_each_step_carries_its_sensors_sampled_through_the_action(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    _, frames = paper
    assert frames[0]["sensor_trace"] is None, "step 0: nothing ran"
    moves = [f for f in frames[1:] if f["request"]["kind"] != "look"]
    assert len(moves) >= 5
    for f in moves:
        trace = f["sensor_trace"]
        assert trace is not None, f["step"]
        times = trace["times"]
        assert len(times) > 10, f"step {f['step']}: {len(times)} samples"
        assert times == sorted(times) and times[0] >= 0
        assert {len(v) for v in trace["readings"].values()} == {len(times)}
        assert {t["sensor"] for t in trace["thresholds"]} >= {"wrist_force", "vacuum"}
    # Force changes within an action show (one reading per step could not).
    pick = next(f for f in frames[1:] if f["request"]["kind"] == "pick")
    force = pick["sensor_trace"]["readings"]["wrist_force"]
    assert max(force) - min(force) > 1.0


def test_a_manipulation_step_says_what_the_robot_meant_to_do(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    _, frames = paper
    pick = next(f for f in frames[1:] if f["request"]["kind"] == "pick")
    intent = pick["intent"]
    assert intent["action"] == "pick" and intent["tool"] in ("gripper", "suction")
    assert intent["target_region"] == pick["request"]["target_region"]
    (point,) = [s for s in intent["shapes"] if s["kind"] == "point"]
    u, v = point["pixels"][0]
    assert 0 <= u < 320 and 0 <= v < 240, "the target projects into the range image"
    assert frames[0]["intent"] is None


def test_live_samples_and_intents_reach_the_page_while_an_action_runs(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, _ = paper
    with client.websocket_connect("/ws") as ws:
        _log(ws)
        for _ in range(3):  # up to an action that moves (a Look samples nothing)
            frame = client.post("/api/session/step", headers=H).json()
            seen: list[dict[str, Any]] = []
            while not any(m["type"] == "frame" and m["step"] == frame["step"] for m in seen):
                m = ws.receive()
                if m.get("text"):
                    seen.append(json.loads(m["text"]))
            if frame["request"]["kind"] != "look":
                break
    samples = [m for m in seen if m["type"] == "sensor_samples"]
    assert samples and samples[0]["first"] == 0 and samples[0]["thresholds"]
    assert all(m["step"] == frame["step"] for m in samples)
    firsts = [m["first"] for m in samples]
    assert firsts == sorted(firsts)
    intents = [m for m in seen if m["type"] == "intent"]
    assert intents[0]["action"] == frame["request"]["kind"], "said as the action begins"
    assert intents[-1]["action"] == "", "cleared when the step is done"


def _log(ws: Any) -> list[dict[str, Any]]:
    """The log a newly connected page is sent (hello, then the log among the first messages)."""
    for _ in range(50):
        m = ws.receive()
        if m.get("text"):
            j = json.loads(m["text"])
            if j["type"] == "log_reset":
                entries: list[dict[str, Any]] = j["entries"]
                return entries
    raise AssertionError("no log_reset on connect")
