"""Generated hostile REST requests and websocket messages against a live session (an empty tray, so that a
request that passes runs quickly): every answer is a 2xx or a 4xx with a JSON reply, in bounded time, no
exception escapes the app, the server answers after each, and memory stays bounded. The issue's cases are
fixed examples. `QUICK` cases run by default, `THOROUGH` under ``pytest -m fuzz``; the counts are printed
at the end of the run (`conftest.pytest_terminal_summary`)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any
from urllib.parse import quote

import pytest
from fastapi.testclient import TestClient
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st
from tests.server._client import LocalClient
from tests.server._fuzzing import TALLY, rss_mb

from heapseg.server.app import create_app
from heapseg.server.settings import Settings

QUICK = 150
THOROUGH = 1500
SETTINGS: dict[str, Any] = {
    "deadline": None,
    "suppress_health_check": [HealthCheck.too_slow, HealthCheck.data_too_large],
    "database": None,  # the session's state changes between runs: replaying a saved case proves nothing
}
MAX_SECONDS = 60.0
"""A request or a message answered within this, at most (a whole episode on an empty tray takes ~1 s)."""
MAX_GROWTH_MB = 50.0
"""Resident memory the cases may add in one of two halves at least, at most."""
WARM_UP = 25

BODY_FIELDS: dict[str, list[str]] = {
    "/api/session/run": [],
    "/api/session/pause": [],
    "/api/session/step": [],
    "/api/session/step_primitive": [],
    "/api/session/speed": ["speed"],
    "/api/session/reset": ["seed", "scene"],
    "/api/session/seek": ["step"],
    "/api/session/manual": ["kind", "region"],
    "/api/session/breakpoints": ["states", "transitions", "scene_change"],
    "/api/session/overlays": ["contacts", "forces"],
    "/api/session/select": ["object_id", "region_id"],
    "/api/session/lease": ["client_id", "force"],
    "/api/strategies/validate": ["text", "name"],
    "/api/strategies/apply": ["text", "name"],
    "/api/strategies/save": ["name", "text", "overwrite"],
    "/api/scenes/save": ["name", "overwrite"],
    "/api/auth": ["token"],
}
"""Every state-changing route and the fields of its body."""
READS = ["/api/session", "/api/session/frame", "/api/session/summary", "/api/strategies", "/api/scenes"]

HOSTILE_TEXT = [
    "",
    ".",
    "..",
    "a\x00b",
    "x\n",
    "\ud800",
    "name.yaml.yaml",
    ".yaml",
    "../../etc/passwd",
    "/etc/passwd",
    "a" * 300,
    "\u202e\u0000",
    "empty",
    "strategy-1",
    "shake",
    "pick",
    "c1",
    "EMPTY",
]
HOSTILE_NUMBERS: list[Any] = [
    0,
    -1,
    1,
    2**31,
    2**63,
    -(2**63),
    10**400,
    1e308,
    -0.0,
    5e-324,
    float("nan"),
    float("inf"),
    float("-inf"),
    0.5,
    1000,
    1e9,
]
LEAF = st.one_of(
    st.none(),
    st.booleans(),
    st.sampled_from(HOSTILE_NUMBERS),
    st.integers(),
    st.floats(),
    st.sampled_from(HOSTILE_TEXT),
    st.text(alphabet=st.characters(exclude_categories=()), max_size=40),
)
JSON_VALUE = st.recursive(
    LEAF,
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=8), inner, max_size=5),
    max_leaves=25,
)


def _deep(depth: int) -> str:
    return "[" * depth + "]" * depth


@st.composite
def bodies(draw: st.DrawFn, path: str) -> bytes:
    """A body for `path`: its own fields with hostile values (and strangers), any JSON, or raw bytes."""
    kind = draw(st.sampled_from(["fields", "fields", "fields", "json", "bytes", "deep"]))
    if kind == "fields":
        names = BODY_FIELDS[path] + draw(
            st.lists(st.sampled_from(["x", "type", "__proto__", ""]), max_size=1)
        )
        value = {n: draw(JSON_VALUE) for n in draw(st.lists(st.sampled_from(names or ["x"]), max_size=4))}
        return json.dumps(value).encode()  # NaN and Infinity as Python writes them
    if kind == "json":
        return json.dumps(draw(JSON_VALUE)).encode()
    if kind == "deep":
        return _deep(draw(st.sampled_from([33, 1000, 100_000]))).encode()
    return draw(st.binary(max_size=200))


@st.composite
def requests(draw: st.DrawFn) -> tuple[str, str, dict[str, str], bytes]:
    """(method, path, headers, body): mostly state-changing routes, some reads and odd paths."""
    which = draw(st.sampled_from(["post"] * 6 + ["get", "delete", "path"]))
    headers: dict[str, str] = {}
    body = b""
    if which == "post":
        method, path = "POST", draw(st.sampled_from(sorted(BODY_FIELDS)))
        body = draw(bodies(path))
        headers["Content-Type"] = draw(
            st.sampled_from(
                ["application/json"] * 6 + ["text/plain", "application/x-www-form-urlencoded", ""]
            )
        )
    elif which == "get":
        method = "GET"
        path = draw(st.sampled_from([*READS, "/api/strategies/strategy-1"]))
        if draw(st.booleans()):
            name = draw(st.sampled_from(HOSTILE_TEXT) | st.text(max_size=20))
            path = "/api/strategies/" + quote(name, safe="", errors="surrogatepass")
    elif which == "delete":
        method, path = "DELETE", "/api/session/lease"
    else:
        method = "GET"
        path = "/" + draw(
            st.sampled_from(["a" * 300, "%00", "assets/..%2F..%2Fpyproject.toml", "viser/x", "api/nope"])
        )
    if draw(st.integers(0, 3)) == 0:
        headers["X-Client-Id"] = draw(st.sampled_from(["", "c1", "tester", "x" * 100, "c1\t"]))
    if draw(st.integers(0, 5)) == 0:
        headers["Origin"] = draw(st.sampled_from(["http://evil.example", "null", "http://127.0.0.1:8000"]))
    if draw(st.integers(0, 7)) == 0:
        headers["Host"] = draw(st.sampled_from(["evil.example", "127.0.0.1:8000", "localhost"]))
    return method, path, {k: v for k, v in headers.items() if v}, body


@pytest.fixture(scope="module")
def fuzzed(folders: tuple[Path, Path]) -> Iterator[TestClient]:
    scenes, strategies = folders
    settings = Settings(
        scene=scenes / "empty.yaml",
        strategy=strategies / "strategy-1.yaml",
        scenes_dir=scenes,
        strategies_dir=strategies,
        viser=False,
        speed=1000.0,
    )
    with LocalClient(create_app(settings)) as c:
        yield c


def _request(client: TestClient, method: str, path: str, headers: dict[str, str], body: bytes) -> None:
    """One request, judged; then the server must answer its config."""
    t0 = time.monotonic()
    r = client.request(method, path, headers=headers, content=body)  # an escaping exception fails here
    seconds = time.monotonic() - t0
    TALLY.request(r.status_code, seconds)
    assert r.status_code < 500, (method, path, headers, body[:200], r.status_code, r.text[:500])
    assert seconds < MAX_SECONDS, f"{method} {path} took {seconds:.1f} s"
    if r.status_code >= 400 and r.headers.get("content-type", "").startswith("application/json"):
        assert "detail" in r.json()
    assert len(r.content) < 2 * 1024 * 1024, "a reply that echoes what it was sent"
    assert client.get("/api/config").status_code == 200, "the server stopped answering"


ISSUE_REQUESTS: list[tuple[str, str, dict[str, str], bytes]] = [
    *(("POST", p, {"Content-Type": "application/json"}, b'{"x": NaN, "speed": NaN}') for p in BODY_FIELDS),
    ("POST", "/api/session/reset", {"Content-Type": "application/json"}, b'{"scene": ""}'),
    ("POST", "/api/session/reset", {"Content-Type": "application/json"}, b'{"scene": "."}'),
    ("POST", "/api/session/reset", {"Content-Type": "application/json"}, b'{"scene": "a\\u0000b"}'),
    ("POST", "/api/session/reset", {"Content-Type": "application/json"}, b'{"seed": -1}'),
    ("POST", "/api/session/reset", {"Content-Type": "application/json"}, b'{"scene": "\\ud800"}'),
    (
        "POST",
        "/api/strategies/save",
        {"Content-Type": "application/json"},
        b'{"name": "x\\n", "text": "a: 1"}',
    ),
    ("POST", "/api/session/step", {"Content-Type": "text/plain"}, b"{}"),
    ("POST", "/api/session/pause", {"Content-Type": "text/plain"}, b""),
    ("GET", "/api/session", {"Host": "evil.example"}, b""),
    ("POST", "/api/session/lease", {"Content-Type": "application/json"}, b'{"client_id": ""}'),
    ("POST", "/api/auth", {"Content-Type": "application/json"}, b'{"token": "' + b"x" * 5_000_000 + b'"}'),
    ("GET", "/" + "a" * 300, {}, b""),
    ("POST", "/api/session/speed", {"Content-Type": "application/json"}, _deep(100_000).encode()),
]


def _rest_cases(client: TestClient, n: int) -> None:
    @settings(max_examples=n, **SETTINGS)
    @given(requests())
    def case(request: tuple[str, str, dict[str, str], bytes]) -> None:
        _request(client, *request)

    for fixed in ISSUE_REQUESTS:
        case = example(fixed)(case)
    case()


def _bounded_memory(client: TestClient, run: Callable[[TestClient, int], None], n: int) -> None:
    """`n` cases in two halves after a warm-up: one of the halves at least may not grow memory by more than
    `MAX_GROWTH_MB`. A leak grows with every case, so in both halves; what fills once (the allocator's
    arenas, caches, the timeline up to the snapshots it keeps) grows one half only, whichever the cases
    that fill it fall in: run after the other server tests, the second half once grew 95 MB, and 106 MB
    with the first at +0 (RSS read after gc and malloc_trim)."""
    run(client, WARM_UP)
    warm = rss_mb()
    run(client, n // 2)
    middle = rss_mb()
    run(client, n - n // 2)
    first, second = middle - warm, rss_mb() - middle
    TALLY.memory(first, second)
    assert min(first, second) < MAX_GROWTH_MB, f"memory grew {first:.0f} then {second:.0f} MB"


def test_generated_requests_get_a_2xx_or_a_4xx(fuzzed: TestClient) -> None:
    _bounded_memory(fuzzed, _rest_cases, QUICK)


@pytest.mark.fuzz
def test_generated_requests_get_a_2xx_or_a_4xx_thoroughly(fuzzed: TestClient) -> None:
    _bounded_memory(fuzzed, _rest_cases, THOROUGH)


@st.composite
def messages(draw: st.DrawFn) -> str | bytes:
    """A client message: the protocol's types with hostile values, any JSON, raw text, bytes, or deep."""
    kind = draw(st.sampled_from(["typed"] * 4 + ["json", "text", "bytes", "deep", "nan"]))
    if kind == "typed":
        fields = {"ping": ["t"], "ack": ["received"], "selection": ["object_id", "region_id", "source"]}
        fields["client_hello"] = ["protocol"]
        type_ = draw(st.sampled_from([*fields, "nope", ""]))
        names = fields.get(type_, []) + draw(st.lists(st.sampled_from(["extra", "type"]), max_size=1))
        message: dict[str, Any] = {n: draw(JSON_VALUE) for n in names if draw(st.integers(0, 4))}
        message["type"] = type_
        return json.dumps(message)
    if kind == "json":
        return json.dumps(draw(JSON_VALUE))
    if kind == "text":
        return draw(st.text(alphabet=st.characters(exclude_categories=()), max_size=200))
    if kind == "deep":
        return _deep(draw(st.sampled_from([5, 33, 1000, 40_000])))
    if kind == "nan":
        return (
            '{"type": "ping", "t": ' + draw(st.sampled_from(["NaN", "Infinity", "-Infinity", "1e999"])) + "}"
        )
    return draw(st.binary(max_size=200))


def _pong(ws: Any, t: float) -> None:
    """Ping, and wait for the pong (skipping the session's own messages and the error replies)."""
    ws.send_text(json.dumps({"type": "ping", "t": t}))
    for _ in range(500):
        m = ws.receive()
        if m.get("text") is not None and (j := json.loads(m["text"]))["type"] == "pong" and j["t"] == t:
            return
    raise AssertionError("no pong: the connection does not answer")


def _ws_cases(client: TestClient, n: int) -> None:
    @settings(max_examples=n, **SETTINGS)
    @given(st.lists(messages(), min_size=1, max_size=6))
    def case(sent: list[str | bytes]) -> None:
        t0 = time.monotonic()
        with client.websocket_connect("/ws") as ws:
            for m in sent:
                if isinstance(m, bytes):
                    ws.send_bytes(m)
                else:
                    ws.send_text(m)
            _pong(ws, 12.5)  # after everything it was sent, the connection lives
        seconds = time.monotonic() - t0
        TALLY.messages(len(sent), seconds)
        assert seconds < MAX_SECONDS

    for fixed in (
        [b"\x00binary"],
        ['{"type": "ping", "t": NaN}'],
        [_deep(100_000)],
        ['{"type":"selection"}'],
    ):
        case = example(fixed)(case)
    case()


def test_generated_websocket_messages_get_answers_and_the_connection_lives(fuzzed: TestClient) -> None:
    _bounded_memory(fuzzed, _ws_cases, QUICK)


@pytest.mark.fuzz
def test_generated_websocket_messages_get_answers_and_the_connection_lives_thoroughly(
    fuzzed: TestClient,
) -> None:
    _bounded_memory(fuzzed, _ws_cases, THOROUGH)
