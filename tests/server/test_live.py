"""/ws against hostile clients: every bad message gets an error reply and the connection lives on (it
answers a ping after each); a flood is bounded; a client that goes is dropped with its lease."""

from __future__ import annotations

import json
import time
from typing import Any

import pytest
from fastapi.testclient import TestClient

from heapseg.server.routes.live import BURST, MAX_MESSAGE, Budget


def _until(ws: Any, kind: str, limit: int = 200) -> dict[str, Any]:
    """The next text message of type `kind` (others, and binary range images, are skipped)."""
    for _ in range(limit):
        m = ws.receive()
        if m.get("text") is not None and (j := json.loads(m["text"]))["type"] == kind:
            out: dict[str, Any] = j
            return out
    raise AssertionError(f"no {kind} message")


def _alive(ws: Any) -> None:
    ws.send_text(json.dumps({"type": "ping", "t": 7.25}))
    assert _until(ws, "pong")["t"] == 7.25


HOSTILE: list[tuple[str | bytes, str]] = [
    (b"\x00\x01binary", "binary messages are not accepted"),
    ('{"type": "ping", "t": NaN}', "NaN is not JSON"),
    ('{"type": "ping", "t": Infinity}', "Infinity is not JSON"),
    ('{"type": "ping", "t": 1e999}', "out of range"),
    ('{"type": "ping", "t": 1e300}', "t must be a time"),
    ("[" * 100_000 + "]" * 100_000, "too large"),
    ("[" * 1000 + "]" * 1000, "nested too deeply"),
    ('{"type": "ping", "t": [[[[[1]]]]]}', "nested too deeply"),
    ("x" * (MAX_MESSAGE + 1), "too large"),
    ("{not json", "not JSON"),
    ("[]", "a JSON object with a string 'type'"),
    ('{"type": 5}', "a JSON object with a string 'type'"),
    ('{"type": "' + "z" * 5000 + '"}', "unknown message type"),
    ('{"type": "ping"}', "missing field 't'"),
    ('{"type": "ping", "t": "soon"}', "expected float"),
    ('{"type": "ping", "t": true}', "expected float"),
    ('{"type": "ack", "received": 1.5}', "expected int"),
    ('{"type": "ping", "t": 1, "extra": 2}', "unknown fields"),
    ('{"type": "selection", "object_id": -1, "region_id": 0, "source": "x"}', "from 0 to"),
    ('{"type": "selection", "object_id": 99999999999, "region_id": 0, "source": "x"}', "from 0 to"),
    ('{"type": "client_hello", "protocol": 999}', "reload"),
    ('"\\ud800"', "a JSON object"),
]


@pytest.mark.parametrize(("message", "why"), HOSTILE)
def test_a_bad_message_gets_an_error_reply_and_the_connection_lives(
    client: TestClient, message: str | bytes, why: str
) -> None:
    with client.websocket_connect("/ws") as ws:
        _until(ws, "hello")
        if isinstance(message, bytes):
            ws.send_bytes(message)
        else:
            ws.send_text(message)
        error = _until(ws, "error")
        assert why in error["message"] and len(error["message"]) <= 310
        _alive(ws)


def test_a_flood_is_bounded_and_told_once_and_the_connection_lives(client: TestClient) -> None:
    with client.websocket_connect("/ws") as ws:
        _until(ws, "hello")
        for i in range(int(BURST) + 300):
            ws.send_text(json.dumps({"type": "ack", "received": i}))
        error = _until(ws, "error", limit=100)
        assert "too many messages" in error["message"]
        time.sleep(1.2)  # the budget refills
        _alive(ws)


def test_the_budget_refills_at_its_rate() -> None:
    budget = Budget(rate=100.0, burst=3.0)
    assert [budget.take() for _ in range(4)] == [True, True, True, False]
    assert budget.refused == 1 and budget.tell() and not budget.tell()
    time.sleep(0.05)
    assert budget.take()


def test_a_well_formed_selection_is_shared_with_every_client(client: TestClient) -> None:
    with client.websocket_connect("/ws") as a, client.websocket_connect("/ws") as b:
        me = _until(a, "hello")["client_id"]
        _until(b, "hello")
        a.send_text(json.dumps({"type": "selection", "object_id": 2, "region_id": 0, "source": "spoofed"}))
        for _ in range(20):
            seen = _until(b, "selection")
            if seen["object_id"] == 2:
                break
        assert seen["source"] == me  # the server says who selected, not the client
    client.post("/api/session/select", json={})


def test_a_client_that_goes_away_drops_its_lease(client: TestClient) -> None:
    with client.websocket_connect("/ws") as ws:
        me = _until(ws, "hello")["client_id"]
        assert client.post("/api/session/lease", json={"client_id": me}).json()["controller"] == me
    deadline = time.monotonic() + 10
    while client.get("/api/session").json()["controller"] is not None:
        assert time.monotonic() < deadline, "the lease outlived its connection"
        time.sleep(0.05)
    r = client.post("/api/session/lease", json={"client_id": me})
    assert r.status_code == 400 and "not connected" in r.json()["detail"]
