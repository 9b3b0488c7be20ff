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
    """paper-heap, seed 0, stepped to step 7 (a shake loses parcel-11 at step 5, a pick fails at 7), with
    every frame the steps returned."""
    settings = Settings(
        scene=ROOT / "scenes" / "paper-heap.yaml",
        strategy=ROOT / "strategies" / "strategy-1.yaml",
        scenes_dir=ROOT / "scenes",
        strategies_dir=tmp_path_factory.mktemp("strategies"),
        viser=False,
        seed=0,
    )
    with LocalClient(create_app(settings)) as c:
        frames = [c.get("/api/session/frame").json()]
        for _ in range(7):
            frames.append(c.post("/api/session/step", headers=H).json())
        yield c, frames


def test_an_object_thrown_out_by_a_shake_is_said_lost_as_simulation_truth(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, frames = paper
    f4, f5 = frames[4], frames[5]
    assert f5["request"]["kind"] == "shake"
    where = {o["name"]: o["where"] for o in f5["objects"]}
    assert where["parcel-11"] == "lost" and {o["where"] for o in f4["objects"]} <= {"tray", "bin", "held"}
    assert f4["truth_note"] == ""
    assert "simulation truth" in f5["truth_note"] and "parcel-11" in f5["truth_note"]
    assert "did not report" in f5["truth_note"], "the robot's own account is said apart"
    with client.websocket_connect("/ws") as ws:  # the log a page gets on connect
        log = _log(ws)
    lost = [e for e in log if e["kind"] == "lost"]
    assert [(e["step"], "parcel-11" in e["text"]) for e in lost] == [(5, True)]
    assert client.get("/api/session/summary").json()["objects_lost"] == 1


def test_a_failed_pick_names_the_primitive_that_failed_and_its_readings(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, frames = paper
    assert frames[7]["pathological"] == "unable_to_pick"
    with client.websocket_connect("/ws") as ws:
        log = _log(ws)
    (entry,) = [e for e in log if e["kind"] == "pathological" and e["step"] == 7]
    # The grasp closed on nothing; the retreat after it is not the failure.
    assert "primitive close in state GRASP gave 'empty'" in entry["detail"]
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
        frame = client.post("/api/session/step", headers=H).json()
        seen: list[dict[str, Any]] = []
        while not any(m["type"] == "frame" and m["step"] == frame["step"] for m in seen):
            m = ws.receive()
            if m.get("text"):
                seen.append(json.loads(m["text"]))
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
