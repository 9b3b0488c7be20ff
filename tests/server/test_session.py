"""The session as the page sees it, through the REST API and the websocket (scenes/overlapped.yaml, no
viser): step numbers across scrubs, what a reset clears, manual actions in the log, the running strategy."""

from __future__ import annotations

import json
from typing import Any

from fastapi.testclient import TestClient

H: dict[str, str] = {}
"""A program's controls: no client id, so they pass while no tab holds the control lease."""


def greeting(client: TestClient, until: set[str]) -> dict[str, Any]:
    """The messages a newly connected page is sent, by type, once it has every type in `until`."""
    seen: dict[str, Any] = {}
    with client.websocket_connect("/ws") as ws:
        while not until <= set(seen):
            m = ws.receive()
            if m.get("text") is not None:
                j = json.loads(m["text"])
                seen[j["type"]] = j
    return seen


def steps(client: TestClient, n: int) -> dict[str, Any]:
    f: dict[str, Any] = {}
    for _ in range(n):
        f = client.post("/api/session/step", headers=H).json()
    return f


def test_step_numbers_hold_after_scrubbing_back_and_forth(client: TestClient) -> None:
    """Issue 14, defect 1: reset, Step x3, scrub to 1 then to 3, Step: the timeline said step 4, the log
    "step 2", and the summary counted 2 steps."""
    client.post("/api/session/reset", json={"seed": 0}, headers=H)
    steps(client, 3)
    client.post("/api/session/seek", json={"step": 1}, headers=H)
    client.post("/api/session/seek", json={"step": 3}, headers=H)
    f = steps(client, 1)
    assert (f["step"], f["history"]) == (4, 5)
    log = greeting(client, {"log_reset"})["log_reset"]["entries"]
    assert [e["step"] for e in log if e["kind"] in ("transition", "pathological")] == [1, 2, 3, 4]
    assert not [e for e in log if e["kind"] == "fork"], "scrubbing to the end and stepping is no fork"
    assert client.get("/api/session/summary").json()["steps"] == 4


def test_a_reset_clears_the_selection(client: TestClient) -> None:
    """Issue 14, defect 15: the selection survived Reset (region ids name nothing in the new episode)."""
    client.post("/api/session/select", json={"object_id": 2, "region_id": 3})
    assert client.get("/api/session").json()["selection"]["object_id"] == 2
    client.post("/api/session/reset", json={}, headers=H)
    selection = client.get("/api/session").json()["selection"]
    assert (selection["object_id"], selection["region_id"]) == (0, 0)
    assert greeting(client, {"selection"})["selection"]["object_id"] == 0


def test_a_manual_pick_says_what_it_picked_with_what_and_what_came_of_it(client: TestClient) -> None:
    """Issue 14, defect 15: a manual pick was logged as "manual pick: pick"."""
    client.post("/api/session/reset", json={"seed": 0}, headers=H)
    first = steps(client, 1)
    region = first["regions"][0]["id"]
    picked = client.post("/api/session/manual", json={"kind": "pick", "region": region}, headers=H).json()
    (entry,) = [e for e in greeting(client, {"log_reset"})["log_reset"]["entries"] if e["kind"] == "manual"]
    tool = picked["request"]["tool"]
    outcome = picked["pathological"] or picked["scene_state"]
    assert entry["text"] == f"manual pick of region {region} with {tool} → {outcome}"
    assert entry["step"] == 2


def test_every_page_is_sent_the_running_strategys_text_and_the_one_applied_to_follow(
    client: TestClient,
) -> None:
    """Issue 14, defect 9: after Apply the header kept the old name, and a reloaded page's editor showed the
    file on disk, not the text the session runs."""
    client.post("/api/session/reset", json={}, headers=H)
    steps(client, 1)  # past the first Look: an applied strategy waits for the next one
    running = greeting(client, {"diagram"})["diagram"]
    assert running["diagram"]["name"] == "strategy-1" and "name: strategy-1" in running["text"]
    assert running["pending"] == "" and running["saved"]
    edited = (
        running["text"]
        .replace("max_failures: 4", "max_failures: 5")
        .replace("name: strategy-1", "name: strategy-1-edited")
    )
    r = client.post("/api/strategies/apply", json={"text": edited, "name": "unsaved"}, headers=H)
    assert r.status_code == 200
    shown = greeting(client, {"diagram"})["diagram"]
    assert shown["diagram"]["name"] == "strategy-1" and shown["pending"] == "strategy-1-edited"
    assert shown["pending_text"] == edited
    steps(client, 1)  # the next Look: it runs now
    now = greeting(client, {"diagram"})["diagram"]
    assert now["diagram"]["name"] == "strategy-1-edited" and now["text"] == edited and now["pending"] == ""
    assert now["path"] == "strategies/unsaved.yaml" and not now["saved"]
    back = client.get("/api/strategies/strategy-1").json()["text"]
    client.post("/api/strategies/apply", json={"text": back, "name": "strategy-1"}, headers=H)
    client.post("/api/session/reset", json={}, headers=H)


def test_a_held_action_names_the_transition_that_started_it(client: TestClient) -> None:
    """Issue 14, defect 3: while an action was held, the page could only name the frame's transition,
    the one that fired the step before."""
    client.post("/api/session/reset", json={"seed": 0}, headers=H)
    looked = steps(client, 1)
    held = client.post("/api/session/step_primitive", headers=H).json()
    assert held["step"] == 1 and held["held"] is not None
    assert held["fired_transition"] == looked["fired_transition"]
    assert held["held"]["fired_from"] == looked["automaton_state"]
    done = client.post("/api/session/step", headers=H).json()  # finishes the held action
    assert done["step"] == 2 and done["held"] is None
    assert held["held"]["transition"] == done["fired_transition"] != looked["fired_transition"]
