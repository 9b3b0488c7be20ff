"""What the page is told beyond the robot's account: objects lost (simulation truth), why a failed action
failed, the sensors sampled through each action, and what the robot meant to do (issue 14, defects 4, 5)."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

import numpy as np
import pytest
from fastapi.testclient import TestClient
from tests.server._client import LocalClient

from heapseg.server.app import create_app
from heapseg.server.settings import ROOT, Settings

H: dict[str, str] = {}
"""A program's controls: no client id, so they pass while no tab holds the control lease."""


THROWN = "parcel-7"
"""The object thrown out of the tray before step 7 (as a shake or a slipping grasp can throw one)."""


def _throw_out_during_the_next_step(session: Any, name: str) -> None:
    """As the next step's action begins (after the step has restored its starting point), put object `name`
    on the floor beside the cell, as a throw would leave it."""
    import mujoco

    from heapseg.cell.physics import set_free_pose

    def arm() -> None:
        ep = session.ep
        execute = ep.hands.execute

        def throwing(*args: Any) -> Any:
            ep.hands.execute = execute
            cell = ep.cell
            (body,) = [b for e, b in zip(cell.objects, cell.body_ids, strict=True) if e.spec.name == name]
            set_free_pose(cell.m, cell.d, body, np.array([0.9, 0.9, 0.05]), np.array([1.0, 0.0, 0.0, 0.0]))
            mujoco.mj_forward(cell.m, cell.d)
            return execute(*args)

        ep.hands.execute = throwing

    session.call(arm)


def _settings(tmp_path_factory: pytest.TempPathFactory, scene: str, seed: int) -> Settings:
    """A session on shipped scene `scene` with strategy 1, saving strategies into a temporary folder."""
    return Settings(
        scene=ROOT / "scenes" / f"{scene}.yaml",
        strategy=ROOT / "strategies" / "strategy-1.yaml",
        scenes_dir=ROOT / "scenes",
        strategies_dir=tmp_path_factory.mktemp("strategies"),
        viser=False,
        seed=seed,
    )


@pytest.fixture(scope="module")
def paper(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[TestClient, list[dict[str, Any]]]]:
    """paper-heap, seed 2, stepped to step 7, with every frame the steps returned; parcel-7 is thrown out of
    the tray between steps 6 and 7, unseen by the robot's sensors. (The hand no longer drops anything on
    the shipped heaps' first steps, so the test throws it.)"""
    settings = _settings(tmp_path_factory, "paper-heap", 2)
    with LocalClient(create_app(settings)) as c:
        frames = [c.get("/api/session/frame").json()]
        for step in range(1, 8):
            if step == 7:
                _throw_out_during_the_next_step(c.app.state.session, THROWN)  # type: ignore[attr-defined]
            frames.append(c.post("/api/session/step", headers=H).json())
        yield c, frames


def test_an_object_that_left_the_tray_is_said_lost_as_simulation_truth(
    paper: tuple[TestClient, list[dict[str, Any]]],
) -> None:
    client, frames = paper
    f6, f7 = frames[6], frames[7]
    where = {o["name"]: o["where"] for o in f7["objects"]}
    assert where[THROWN] == "lost" and {o["where"] for o in f6["objects"]} <= {"tray", "bin", "held"}
    assert f6["truth_note"] == ""
    assert "simulation truth" in f7["truth_note"] and THROWN in f7["truth_note"]
    assert "did not report" in f7["truth_note"], "the robot's own account is said apart"
    with client.websocket_connect("/ws") as ws:  # the log a page gets on connect
        log = _log(ws)
    lost = [e for e in log if e["kind"] == "lost"]
    assert [(e["step"], THROWN in e["text"]) for e in lost] == [(7, True)]
    assert client.get("/api/session/summary").json()["objects_lost"] == 1


def test_a_failed_pick_names_the_primitive_that_failed_and_its_readings(
    tmp_path_factory: pytest.TempPathFactory,
) -> None:
    """porous, seed 0: after the first Look and two picks, the cup cannot seal on the porous parcel."""
    settings = _settings(tmp_path_factory, "porous", 0)
    with LocalClient(create_app(settings)) as client:
        frames = [client.post("/api/session/step", headers=H).json() for _ in range(4)]
        assert [f["pathological"] for f in frames] == [None, None, None, "unable_to_pick"]
        with client.websocket_connect("/ws") as ws:
            log = _log(ws)
    (entry,) = [e for e in log if e["kind"] == "pathological" and e["step"] == 4]
    # The primitive that decided it and what it read, not only the outcome's name.
    assert "primitive" in entry["detail"] and "gave 'leak'" in entry["detail"], entry["detail"]
    assert "vacuum" in entry["detail"] and " kPa" in entry["detail"], entry["detail"]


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
    (point,) = [s for s in intent["shapes"] if s["kind"] == "point" and s["label"].endswith("target")]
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
