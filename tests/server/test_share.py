"""Export and sharing (the trace as JSONL, a scenario that reopens the same moment), the truth beside the
vision, and the slow-motion replay of a step (issue 14)."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from fastapi.testclient import TestClient
from tests.server._client import LocalClient

from heapseg.server import scenario
from heapseg.server.app import create_app
from heapseg.server.settings import ROOT, Settings

H: dict[str, str] = {}
"""A program's controls: no client id, so they pass while no tab holds the control lease."""


@pytest.fixture(scope="module")
def client(tmp_path_factory: pytest.TempPathFactory) -> Iterator[TestClient]:
    strategies = tmp_path_factory.mktemp("strategies")
    (strategies / "strategy-1.yaml").write_text((ROOT / "strategies" / "strategy-1.yaml").read_text())
    settings = Settings(
        scene=ROOT / "scenes" / "flat-over-box.yaml",
        strategy=strategies / "strategy-1.yaml",
        scenes_dir=ROOT / "scenes",
        strategies_dir=strategies,
        viser=False,
    )
    with LocalClient(create_app(settings)) as c:
        yield c


def test_the_truth_says_where_vision_is_wrong_on_flat_over_box(client: TestClient) -> None:
    client.post("/api/session/reset", json={}, headers=H)
    before = client.get("/api/session/truth").json()
    assert before["looked"] is False and "no Look" in before["note"]
    client.post("/api/session/step", headers=H)
    t = client.get("/api/session/truth").json()
    assert t["looked"] and t["step"] == 1
    assert (t["vision_state"], t["truth_state"], t["agrees"]) == ("DISPERSED", "OVERLAPPED", False)
    assert t["hidden"] == ["hidden-box"]
    assert [(e["above"], e["below"]) for e in t["unseen_edges"]] == [("covering-flat", "hidden-box")]
    assert "hidden-box" in t["note"] and "DISPERSED" in t["note"]


def test_the_trace_downloads_as_one_json_line_per_step(client: TestClient) -> None:
    client.post("/api/session/reset", json={}, headers=H)
    for _ in range(2):
        client.post("/api/session/step", headers=H)
    r = client.get("/api/session/trace.jsonl")
    assert r.headers["content-type"].startswith("application/x-ndjson")
    assert "attachment" in r.headers["content-disposition"]
    lines = [json.loads(line) for line in r.text.splitlines()]
    assert [line["step"] for line in lines] == [0, 1]
    assert lines[1]["action"]["kind"] == client.get("/api/session/frame").json()["request"]["kind"]


def test_a_scenario_reopens_the_same_moment(client: TestClient) -> None:
    client.post("/api/session/reset", json={"seed": 3}, headers=H)
    for _ in range(2):
        client.post("/api/session/step", headers=H)
    want = client.get("/api/session/frame").json()
    scenario = client.get("/api/scenario").json()
    assert (scenario["seed"], scenario["step"], scenario["format"]) == (3, 2, "heapseg-scenario/1")
    assert "heapseg-strategy/1" in scenario["strategy"] and "heapseg-scene/1" in scenario["scene"]
    client.post("/api/session/reset", json={"seed": 0, "scene": "overlapped.yaml"}, headers=H)
    got = client.post("/api/scenario", json=scenario, headers=H).json()
    same = ("step", "scene", "seed", "automaton_state", "scene_state", "edges", "request")
    assert {k: got[k] for k in same} == {k: want[k] for k in same}
    status = client.get("/api/session").json()
    assert Path(status["scene_path"]).name == "flat-over-box.yaml"


def test_a_scenario_of_an_edited_scene_can_be_shared_again(client: TestClient) -> None:
    scenario = client.get("/api/scenario").json()
    edited = dict(
        scenario, scene=scenario["scene"].replace("name: flat-over-box", "name: edited-heap"), step=1
    )
    assert edited["scene"] != scenario["scene"]
    frame = client.post("/api/scenario", json=edited, headers=H).json()
    assert (frame["scene"], frame["step"]) == ("edited-heap", 1)
    again = client.get("/api/scenario").json()
    assert again["scene"] == edited["scene"] and again["scene_file"] == "flat-over-box.yaml"


def test_an_applied_strategy_text_is_what_the_scenario_carries(client: TestClient) -> None:
    text = (ROOT / "strategies" / "strategy-1.yaml").read_text().replace("max_failures: 4", "max_failures: 6")
    r = client.post("/api/strategies/apply", json={"name": "edited", "text": text}, headers=H)
    assert r.status_code == 200, r.text
    assert client.get("/api/scenario").json()["strategy"] == text


def test_a_broken_scenario_is_refused_naming_the_part_and_the_line(client: TestClient) -> None:
    scenario = client.get("/api/scenario").json()
    bad = dict(scenario, scene=scenario["scene"] + "\nobjects: [\n")
    r = client.post("/api/scenario", json=bad, headers=H)
    assert r.status_code == 400
    assert "the scenario's scene (flat-over-box.yaml): line" in r.json()["detail"], r.json()
    r = client.post("/api/scenario", json=dict(scenario, strategy="format: heapseg-strategy/1\n"), headers=H)
    assert r.status_code == 422 and r.json()["detail"]["ok"] is False
    r = client.post("/api/scenario", json=dict(scenario, format="other/1"), headers=H)
    assert r.status_code == 422 and "format" in r.text


@pytest.mark.parametrize(
    "field, value",
    [("scene_file", "../../x.yaml"), ("scene_file", ".."), ("strategy_file", "a/b.yaml"), ("seed", -1)],
)
def test_a_scenario_names_no_path_and_no_bad_seed(client: TestClient, field: str, value: object) -> None:
    """Its file names name files here (the scene's copy, the strategy's path): a word, as every name a
    client sends; a path or a dot name is refused, as is a seed numpy cannot take."""
    scenario = client.get("/api/scenario").json()
    r = client.post("/api/scenario", json=dict(scenario, **{field: value}), headers=H)
    assert r.status_code == 422 and field in r.text, r.text


def test_a_scenario_s_strategy_is_its_file_not_the_scenario(client: TestClient) -> None:
    """Loaded, the strategy is named as the file it came from: the page validates and saves it by that
    name (it was "scenario strategy (strategy-1.yaml)", which the page then sent as a file name)."""
    s = scenario.Scenario(**client.get("/api/scenario").json())
    _, strategy = scenario.checked(s.model_copy(update={"strategy_file": "strategy-1"}), ROOT / "scenes")
    assert strategy.path == "strategies/strategy-1.yaml"


def test_slow_motion_replays_a_step_through_the_live_pump_and_changes_nothing(client: TestClient) -> None:
    client.post("/api/session/reset", json={"seed": 0}, headers=H)
    for _ in range(2):
        client.post("/api/session/step", headers=H)
    shown = client.get("/api/session/frame").json()
    assert shown["request"]["kind"] != "look" and shown["sensor_trace"]
    sim = shown["sensor_trace"]["times"][-1]
    rate = 0.5
    with client.websocket_connect("/ws") as ws:
        t0 = time.monotonic()
        r = client.post("/api/session/replay", json={"rate": rate}, headers=H)
        wall = time.monotonic() - t0
        seen = _drain(ws)
    assert r.status_code == 200, r.text
    assert wall >= 0.8 * sim / rate, f"{sim:.2f} s simulated took {wall:.2f} s at {rate}x"
    assert any(m.get("type") == "sensor_samples" for m in seen)
    assert any(m.get("type") == "intent" and m["action"] == shown["request"]["kind"] for m in seen)
    after = client.get("/api/session/frame").json()
    assert (after["step"], after["history"]) == (shown["step"], shown["history"])
    again = client.post("/api/session/step", headers=H).json()
    client.post("/api/session/seek", json={"step": 2}, headers=H)
    same = client.post("/api/session/step", headers=H).json()
    assert (again["request"], again["automaton_state"]) == (same["request"], same["automaton_state"])
    assert client.post("/api/session/replay", json={"rate": 5}, headers=H).status_code == 422


def _drain(ws: Any) -> list[dict[str, Any]]:
    """The text messages received so far (up to the newest frame)."""
    out: list[dict[str, Any]] = []
    for _ in range(400):
        m = ws.receive()
        if m.get("text"):
            j = json.loads(m["text"])
            out.append(j)
            if j["type"] == "frame" and out and any(x["type"] == "intent" and x["action"] == "" for x in out):
                break
    return out
