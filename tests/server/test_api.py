"""The REST API and the websocket against a real session on scenes/overlapped.yaml (no viser)."""

from __future__ import annotations

import json
import time
import zlib

import msgpack
import numpy as np
from fastapi.testclient import TestClient

from heapseg.server import messages as M
from heapseg.server.settings import ROOT

H: dict[str, str] = {}
"""A program's controls: no client id, so they pass while no tab holds the control lease."""


def test_status_and_docs(client: TestClient) -> None:
    s = client.get("/api/session").json()
    assert s["scene"] == "overlapped" and s["strategy"] == "strategy-1"
    assert client.get("/openapi.json").json()["paths"]["/api/session/step"]
    docs = client.get("/docs")
    assert docs.status_code == 200 and "cdn." not in docs.text  # works offline: Swagger is served here
    js = [w.split('"')[1] for w in docs.text.split("src=")[1:] if w.startswith('"')]
    assert js and all(client.get(u).status_code == 200 for u in js)


def test_run_to_empty_then_scrub_back_and_fork(client: TestClient) -> None:
    client.post("/api/session/reset", json={}, headers=H)
    states = []
    for _ in range(10):
        f = client.post("/api/session/step", headers=H).json()
        states.append(f["automaton_state"])
        if f["done"]:
            break
    assert "EMPTY" in states and f["done"]
    assert client.post("/api/session/step", headers=H).status_code == 400
    back = client.post("/api/session/seek", json={"step": 1}, headers=H).json()
    assert back["step"] == 1 and back["history"] == f["history"] and not back["done"]
    again = client.post("/api/session/step", headers=H).json()
    assert again["step"] == 2 and again["history"] == 3  # forked: the old future is gone
    with client.websocket_connect("/ws") as ws:  # a new page gets the log: the fork is marked in it
        while (m := json.loads(ws.receive_text()))["type"] != "log_reset":
            pass
    assert [e["step"] for e in m["entries"] if e["kind"] == "fork"] == [1]


def test_control_lease(client: TestClient) -> None:
    with client.websocket_connect("/ws") as tab, client.websocket_connect("/ws") as other:
        me, them = (json.loads(ws.receive_text())["client_id"] for ws in (tab, other))
        assert client.post("/api/session/lease", json={"client_id": me}).status_code == 200
        r = client.post("/api/session/step", headers={"X-Client-Id": them})
        assert r.status_code == 409
        assert (
            client.post("/api/session/step").status_code == 409
        )  # a program's control, while a tab holds it
        assert client.post("/api/session/lease", json={"client_id": them}).status_code == 409
        assert client.post("/api/session/lease", json={"client_id": them, "force": True}).status_code == 200
    _wait_for_no_controller(client)  # the lease went with its connection


def _wait_for_no_controller(client: TestClient) -> None:
    deadline = time.monotonic() + 10
    while client.get("/api/session").json()["controller"] is not None:
        assert time.monotonic() < deadline, "the lease outlived its connection"
        time.sleep(0.05)


def test_only_a_connected_client_takes_the_lease(client: TestClient) -> None:
    for made_up in ("", "tester", "c999999"):
        r = client.post("/api/session/lease", json={"client_id": made_up})
        assert r.status_code == 400 and "not connected" in r.json()["detail"], made_up
        r = client.post("/api/session/step", headers={"X-Client-Id": made_up}) if made_up else None
        assert r is None or (r.status_code == 400 and "not connected" in r.json()["detail"])
    assert client.get("/api/session").json()["controller"] is None


def test_malformed_requests_change_nothing(client: TestClient) -> None:
    before = client.get("/api/session").json()
    assert client.post("/api/session/speed", json={"speed": "fast"}, headers=H).status_code == 422
    assert client.post("/api/session/seek", json={"step": 999}, headers=H).status_code == 400
    assert client.post("/api/session/reset", json={"scene": "../pyproject"}, headers=H).status_code == 400
    assert client.post("/api/session/manual", json={"kind": "fly"}, headers=H).status_code == 422
    after = client.get("/api/session").json()
    assert {k: before[k] for k in ("step", "history", "seed", "scene")} == {
        k: after[k] for k in ("step", "history", "seed", "scene")
    }


def test_websocket_hello_frame_image_and_errors(client: TestClient) -> None:
    with client.websocket_connect("/ws") as ws:
        hello = json.loads(ws.receive_text())
        assert hello["type"] == "hello" and hello["protocol"] == M.PROTOCOL_VERSION
        seen: dict[str, object] = {}
        while "range_image" not in seen or "frame" not in seen:
            m = ws.receive()
            if m.get("bytes") is not None:
                img = msgpack.unpackb(zlib.decompress(m["bytes"]))
                seen[img["type"]] = img
            else:
                j = json.loads(m["text"])
                seen[j["type"]] = j
        img = seen["range_image"]
        assert isinstance(img, dict)
        depth = np.frombuffer(img["depth"], "<u2").reshape(img["height"], img["width"])
        assert depth.max() > 0
        ws.send_text("{not json")
        while True:
            j = json.loads(ws.receive_text())
            if j["type"] == "error":
                break
        assert "malformed" in j["message"]
        ws.send_text(json.dumps({"type": "ping", "t": 1.5}))
        while True:
            j = json.loads(ws.receive_text())
            if j["type"] == "pong":
                break
        assert j["t"] == 1.5
        assert abs(j["server_time"] - time.time()) < 5, "the pong carries the server's clock"
        ws.send_text(json.dumps({"type": "ack", "received": 3}))
        t0 = time.time()
        me = {"X-Client-Id": hello["client_id"]}
        client.post("/api/session/lease", json={"client_id": hello["client_id"], "force": True})
        frame = client.post("/api/session/step", headers=me).json()
        assert t0 <= frame["fired_at"] <= frame["server_time"] + 1e-3, (
            "the transition is stamped when it fired"
        )


def test_strategy_validate_apply_save(client: TestClient, folders) -> None:  # type: ignore[no-untyped-def]
    text = client.get("/api/strategies/strategy-1").json()["text"]
    ok = client.post("/api/strategies/validate", json={"text": text}).json()
    assert ok["ok"] and ok["checks"]
    bad = text.replace("action: shake", "action: shakee", 1)
    r = client.post("/api/strategies/validate", json={"text": bad}).json()
    assert not r["ok"] and r["errors"][0]["line"] is not None
    assert client.post("/api/strategies/apply", json={"text": bad}, headers=H).status_code == 422
    assert client.post("/api/strategies/apply", json={"text": text}, headers=H).status_code == 200
    assert client.post("/api/strategies/save", json={"name": "strategy-1", "text": text}).status_code == 409
    saved = client.post("/api/strategies/save", json={"name": "mine", "text": text}).json()
    assert saved["file"] == "mine.yaml" and (folders[1] / "mine.yaml").read_text() == text
    # A bad name is a 400, not a 409: the page offers to overwrite on a 409, which a bad name cannot fix.
    bad_name = client.post("/api/strategies/save", json={"name": "../x", "text": text})
    assert bad_name.status_code == 400 and "a name, not a path" in bad_name.json()["detail"]


def test_save_scene_replays(client: TestClient, folders) -> None:  # type: ignore[no-untyped-def]
    from heapseg.scene import load_scene

    client.post("/api/session/reset", json={}, headers=H)
    r = client.post("/api/scenes/save", json={"name": "saved-heap"}).json()
    scene = load_scene(str(folders[0] / "saved-heap.yaml"))
    assert len(scene.objects) == 4 and all(len(o.position) == 3 for o in scene.objects)
    assert not scene.settle and "rpy" in r["text"]
    mode = (folders[0] / "saved-heap.yaml").stat().st_mode & 0o777
    assert mode == 0o666 & ~_umask(), oct(mode)  # the mode of any new file, not mkstemp's 0600


def _umask() -> int:
    import os

    mask = os.umask(0)
    os.umask(mask)
    return mask


def test_an_applied_strategy_survives_a_reset_before_the_next_look(client: TestClient) -> None:
    client.post("/api/session/reset", json={}, headers=H)
    text = client.get("/api/strategies/strategy-2").json()["text"]
    r = client.post("/api/strategies/apply", json={"text": text, "name": "strategy-2"}, headers=H)
    assert r.status_code == 200 and "next Look" in r.json()["applied"]
    client.post("/api/session/reset", json={}, headers=H)  # before any Look
    assert client.get("/api/session").json()["strategy"] == "strategy-2"
    f = client.post("/api/session/step", headers=H).json()
    assert f["strategy"] == "strategy-2"
    back = client.get("/api/strategies/strategy-1").json()["text"]
    client.post("/api/strategies/apply", json={"text": back, "name": "strategy-1"}, headers=H)
    client.post("/api/session/reset", json={}, headers=H)
    assert client.get("/api/session").json()["strategy"] == "strategy-1"


def test_breakpoints_on_unknown_states_or_transitions_are_refused(client: TestClient) -> None:
    r = client.post("/api/session/breakpoints", json={"transitions": [9999]}, headers=H)
    assert r.status_code == 400 and "no transition t9999" in r.json()["detail"]
    r = client.post("/api/session/breakpoints", json={"states": ["NOWHERE"]}, headers=H)
    assert r.status_code == 400 and "NOWHERE" in r.json()["detail"]
    ok = client.post("/api/session/breakpoints", json={"transitions": [1], "states": ["EMPTY"]}, headers=H)
    assert ok.status_code == 200
    client.post("/api/session/breakpoints", json={}, headers=H)


def test_manual_actions_are_refused_before_a_look_and_on_unknown_regions(client: TestClient) -> None:
    client.post("/api/session/reset", json={"seed": 0}, headers=H)
    r = client.post("/api/session/manual", json={"kind": "shake"}, headers=H)
    assert r.status_code == 400 and "no Look yet" in r.json()["detail"]
    f = client.post("/api/session/step", headers=H).json()
    r = client.post("/api/session/manual", json={"kind": "pick", "region": 9999}, headers=H)
    assert r.status_code == 400 and "no region 9999" in r.json()["detail"]
    shaken = client.post("/api/session/manual", json={"kind": "shake"}, headers=H).json()
    assert shaken["step"] == f["step"] + 1 and shaken["request"]["kind"] == "shake"


def test_summary_and_files_replies(client: TestClient) -> None:
    summary = client.get("/api/session/summary").json()
    assert summary["scene"] == "overlapped" and set(summary["actions"]) >= {"look", "pick"}
    assert set(summary["truth"]) == {"objects_in_bin", "objects_in_tray"}
    listing = client.get("/api/strategies").json()
    assert {"name": "strategy-1", "file": "strategy-1.yaml", "shipped": True} in listing
    assert client.get("/api/strategies/nope").status_code == 404
    assert client.get("/api/strategies/a..b").status_code == 400
    r = client.post("/api/scenes/save", json={"name": "../up"})
    assert r.status_code == 400 and "a name, not a path" in r.json()["detail"]
    r = client.post("/api/session/reset", json={"scene": "no-such-scene"}, headers=H)
    assert r.status_code == 400 and "no such file in scenes/" in r.json()["detail"]


def test_a_failed_validation_reports_every_field(client: TestClient) -> None:
    r = client.post("/api/strategies/validate", json={"text": "format: nope\n"}).json()
    assert not r["loaded"] and r["name"] is None and r["params"] is None and r["errors"]


def test_without_viser_the_overlays_are_refused_and_the_viewer_is_empty(client: TestClient) -> None:
    r = client.post("/api/session/overlays", json={"contacts": True})
    assert r.status_code == 400 and "no 3D view" in r.json()["detail"]
    assert client.get("/api/debug/viewer").json() == {
        "selected": 0,
        "instances": [],
        "updates": 0,
        "proxied_frames": 0,
        "overlays": {},
    }


def test_a_saved_heap_names_its_mesh_files_relative_to_scenes(client: TestClient, folders) -> None:  # type: ignore[no-untyped-def]
    """A heap saved into scenes/ names a mesh as `meshes/...`, so the folder can be moved or shared."""
    import shutil

    from heapseg.scene import load_scene

    shutil.copytree(ROOT / "scenes" / "meshes", folders[0] / "meshes", dirs_exist_ok=True)
    try:
        assert client.post("/api/session/reset", json={"scene": "mesh-trough"}, headers=H).status_code == 200
        text = client.post("/api/scenes/save", json={"name": "trough-copy"}).json()["text"]
        assert "file: meshes/trough.obj" in text, text
        scene = load_scene(str(folders[0] / "trough-copy.yaml"))
        assert scene.objects[0].mesh is not None and scene.objects[0].mesh.path.endswith("/meshes/trough.obj")
    finally:
        client.post("/api/session/reset", json={"scene": "overlapped"}, headers=H)
