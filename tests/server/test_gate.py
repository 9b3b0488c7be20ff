"""The gate: Host and Origin checked on loopback too, JSON-only bounded bodies, the token from the header or
the cookie only; on a small app behind it (the workbench's own routes: test_auth.py, test_live.py)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from fastapi import FastAPI, WebSocket
from fastapi.testclient import TestClient
from starlette.websockets import WebSocketDisconnect

from heapseg.errors import HeapsegError
from heapseg.server.app import open_routes
from heapseg.server.gate import MAX_BODY, Authority, Gate, Policy
from heapseg.server.settings import Settings

LOCAL = "http://127.0.0.1:8000"


def _app(settings: Settings) -> FastAPI:
    app = FastAPI()

    @app.get("/api/config")
    def config() -> dict[str, bool]:
        return {"open": True}

    @app.post("/api/session/step")
    def step() -> dict[str, bool]:
        return {"moved": True}

    @app.get("/api/session")
    def status() -> dict[str, bool]:
        return {"read": True}

    @app.websocket("/ws")
    async def live(ws: WebSocket) -> None:
        await ws.accept()
        await ws.send_text("hello")
        await ws.close()

    app.add_middleware(Gate, policy=Policy.of(settings), is_open=open_routes(app.router.routes))
    return app


@pytest.fixture(scope="module")
def local() -> Iterator[TestClient]:
    with TestClient(_app(Settings()), base_url=LOCAL) as c:
        yield c


@pytest.fixture(scope="module")
def remote() -> Iterator[TestClient]:
    settings = Settings(host="0.0.0.0", token="s3cret-token", allowed_origins=("https://lab.example",))
    with TestClient(_app(settings), base_url="http://10.0.0.5:8000") as c:
        yield c


JSON = {"Content-Type": "application/json"}


@pytest.mark.parametrize(
    "host", ["127.0.0.1:8000", "localhost:8000", "[::1]:8000", "app.localhost", "127.9.9.9"]
)
def test_loopback_names_are_served(local: TestClient, host: str) -> None:
    assert local.get("/api/session", headers={"Host": host}).status_code == 200


@pytest.mark.parametrize(
    "host",
    ["evil.example", "evil.example:8000", "10.0.0.5:8000", "127.0.0.1.evil.example", "", "a@b", "x:99999"],
)
def test_other_hosts_are_refused_on_loopback(local: TestClient, host: str) -> None:
    """DNS rebinding: a page of evil.example whose name now resolves to 127.0.0.1 sends its own Host."""
    r = local.get("/api/session", headers={"Host": host})
    assert r.status_code == 421 and "host" in r.json()["detail"].lower()
    r = local.post("/api/session/step", headers={"Host": host, **JSON}, content=b"{}")
    assert r.status_code == 421


def test_a_configured_host_is_served() -> None:
    with TestClient(_app(Settings(allowed_hosts=("lab-pc.example",))), base_url="http://lab-pc.example") as c:
        assert c.get("/api/session").status_code == 200
        assert c.get("/api/session", headers={"Host": "other.example"}).status_code == 421


@pytest.mark.parametrize(
    ("origin", "ok"),
    [
        (LOCAL, True),
        ("http://127.0.0.1:8000", True),
        ("http://evil.example", False),
        ("http://127.0.0.1:9999", False),  # another server on this machine is another origin
        ("https://127.0.0.1:8000", False),
        ("null", False),  # a sandboxed frame or a file:// page
        ("http://127.0.0.1:8000/path", False),
        ("javascript:alert(1)", False),
    ],
)
def test_state_changing_requests_come_from_the_served_page_only(
    local: TestClient, origin: str, ok: bool
) -> None:
    r = local.post("/api/session/step", headers={"Origin": origin, **JSON}, content=b"{}")
    assert (r.status_code == 200) == ok, r.text
    if not ok:
        assert r.status_code == 403 and "may not use this workbench" in r.json()["detail"]


def test_a_request_without_origin_is_a_programs_unless_the_browser_says_cross_site(local: TestClient) -> None:
    assert local.post("/api/session/step", headers=JSON, content=b"{}").status_code == 200
    for site in ("cross-site", "same-site"):
        r = local.post("/api/session/step", headers={"Sec-Fetch-Site": site, **JSON}, content=b"{}")
        assert r.status_code == 403
    r = local.post("/api/session/step", headers={"Sec-Fetch-Site": "same-origin", **JSON}, content=b"{}")
    assert r.status_code == 200


def test_reads_need_no_origin_check(local: TestClient) -> None:
    """A cross-origin page cannot read a reply without CORS, which the server never grants."""
    r = local.get("/api/session", headers={"Origin": "http://evil.example"})
    assert r.status_code == 200 and "access-control-allow-origin" not in r.headers


@pytest.mark.parametrize(
    ("headers", "body"),
    [
        ({"Content-Type": "text/plain"}, b"{}"),  # no preflight: what a page can send anywhere
        ({"Content-Type": "text/plain"}, b""),
        ({"Content-Type": "application/x-www-form-urlencoded"}, b"a=1"),
        ({"Content-Type": "multipart/form-data; boundary=x"}, b"--x--"),
        ({}, b"{}"),  # a body without a type
    ],
)
def test_bodies_are_json_only(local: TestClient, headers: dict[str, str], body: bytes) -> None:
    r = local.post("/api/session/step", headers=headers, content=body)
    assert r.status_code == 415 and "send JSON" in r.json()["detail"]


def test_an_empty_untyped_body_and_typed_json_pass(local: TestClient) -> None:
    assert local.post("/api/session/step").status_code == 200  # the page's controls without a body
    typed = {"Content-Type": "application/json; charset=utf-8"}
    assert local.post("/api/session/step", headers=typed, content=b'{"a": 1}').status_code == 200


@pytest.mark.parametrize(
    ("body", "status", "why"),
    [
        (b'{"speed": NaN}', 400, "NaN is not JSON"),
        (b'{"speed": Infinity}', 400, "Infinity is not JSON"),
        (b"[" * 50_000 + b"]" * 50_000, 400, "nested too deeply"),
        (b'{"a": "\xff"}', 400, "not UTF-8"),
        (b"x" * (MAX_BODY + 1), 413, "limited to"),
    ],
)
def test_bodies_are_standard_json_within_bounds(
    local: TestClient, body: bytes, status: int, why: str
) -> None:
    r = local.post("/api/session/step", headers=JSON, content=body)
    assert r.status_code == status and why in r.json()["detail"]


def test_a_streamed_body_is_bounded_as_it_comes(local: TestClient) -> None:
    def chunks() -> Iterator[bytes]:
        for _ in range(3):
            yield b" " * MAX_BODY

    r = local.post("/api/session/step", headers=JSON, content=chunks())
    assert r.status_code == 413


def test_the_websocket_refuses_another_origin_and_host(local: TestClient) -> None:
    with local.websocket_connect(f"{LOCAL.replace('http', 'ws')}/ws") as ws:
        assert ws.receive_text() == "hello"
    for headers in ({"Origin": "http://evil.example"}, {"Host": "evil.example"}):
        with (
            pytest.raises(WebSocketDisconnect) as refused,
            local.websocket_connect("ws://127.0.0.1:8000/ws", headers=headers),
        ):
            pass
        assert refused.value.code == 4403


def test_off_loopback_everything_but_the_config_needs_the_token(remote: TestClient) -> None:
    assert remote.get("/api/config").status_code == 200
    assert remote.get("/api/session").status_code == 401
    assert remote.post("/api/session/step", headers=JSON, content=b"{}").status_code == 401
    bearer = {"Authorization": "Bearer s3cret-token"}
    assert remote.get("/api/session", headers=bearer).status_code == 200
    assert remote.get("/api/session", headers={"Authorization": "Bearer wrong"}).status_code == 401
    assert remote.get("/api/session", headers={"Cookie": "heapseg_token=s3cret-token"}).status_code == 200


def test_the_token_is_never_taken_from_the_url(remote: TestClient) -> None:
    """It leaks into logs, the browser's history and Referer headers."""
    assert remote.get("/api/session?token=s3cret-token").status_code == 401
    with (
        pytest.raises(WebSocketDisconnect) as refused,
        remote.websocket_connect("ws://10.0.0.5:8000/ws?token=s3cret-token"),
    ):
        pass
    assert refused.value.code == 4401


def test_a_token_in_any_text_compares_without_error(remote: TestClient) -> None:
    for given in ("\u00e9" * 3, "x" * 10_000, ""):
        r = remote.get("/api/session", headers={"Cookie": f"heapseg_token={given}".encode()})
        assert r.status_code == 401


def test_a_configured_origin_may_use_the_workbench(remote: TestClient) -> None:
    auth = {"Authorization": "Bearer s3cret-token", **JSON}
    ok = remote.post("/api/session/step", headers={"Origin": "https://lab.example", **auth}, content=b"{}")
    assert ok.status_code == 200
    bad = remote.post("/api/session/step", headers={"Origin": "https://evil.example", **auth}, content=b"{}")
    assert bad.status_code == 403


def test_off_loopback_on_every_interface_any_host_is_served_with_the_token(remote: TestClient) -> None:
    r = remote.get("/api/session", headers={"Host": "lab-pc.example", "Authorization": "Bearer s3cret-token"})
    assert r.status_code == 200


def test_on_every_interface_named_hosts_narrow_what_is_served() -> None:
    settings = Settings(host="0.0.0.0", token="t", allowed_hosts=("lab-pc.example",))
    with TestClient(_app(settings), base_url="http://lab-pc.example") as c:
        auth = {"Authorization": "Bearer t"}
        assert c.get("/api/session", headers=auth).status_code == 200
        assert c.get("/api/session", headers={"Host": "127.0.0.1:8000", **auth}).status_code == 200
        assert c.get("/api/session", headers={"Host": "other.example", **auth}).status_code == 421


def test_a_bad_configured_origin_is_refused_at_start() -> None:
    with pytest.raises(HeapsegError, match="--allow-origin"):
        Policy.of(Settings(allowed_origins=("lab.example",)))


@pytest.mark.parametrize(
    ("origin", "parsed"),
    [
        ("http://a.example", Authority("http", "a.example", 80)),
        ("HTTPS://A.example:8443", Authority("https", "a.example", 8443)),
        ("http://[::1]:8000", Authority("http", "::1", 8000)),
        ("ftp://a.example", None),
        ("http://", None),
        ("http://a.example:port", None),
    ],
)
def test_origins_parse_to_scheme_host_and_port(origin: str, parsed: Authority | None) -> None:
    assert Authority.origin(origin) == parsed
