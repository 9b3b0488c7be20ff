"""The 3D view through the workbench: viser's own loopback port refuses anyone without the proxy's secret,
the proxy forwards both ways, and a browser that goes away (cleanly or not) leaves no traceback. On a real
uvicorn, in a thread: the disconnects TestClient cannot make."""

from __future__ import annotations

import asyncio
import base64
import hashlib
import logging
import socket
import threading
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

import pytest
import uvicorn
import viser
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from heapseg.server.app import create_app
from heapseg.server.routes.viser import UPSTREAM_CLOSE, open_upstream
from heapseg.server.settings import Settings
from heapseg.server.viserhost import SECRET_HEADER, ViserLink

SUBPROTOCOL = f"viser-v{viser.__version__}"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture(scope="module")
def served(folders: tuple[Path, Path]) -> Iterator[tuple[str, ViserLink]]:
    scenes, strategies = folders
    port = _free_port()
    settings = Settings(
        port=port,
        scene=scenes / "empty.yaml",
        strategy=strategies / "strategy-1.yaml",
        scenes_dir=scenes,
        strategies_dir=strategies,
    )
    app = create_app(settings)
    # log_config=None: uvicorn leaves logging alone, so its errors reach caplog
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=port, log_config=None))
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    deadline = time.monotonic() + 60
    while not server.started:
        assert time.monotonic() < deadline and thread.is_alive(), "uvicorn did not start"
        time.sleep(0.05)
    yield f"127.0.0.1:{port}", app.state.viser
    server.should_exit = True
    thread.join(10)


def test_visers_own_port_refuses_a_handshake_and_a_file_without_the_secret(
    served: tuple[str, ViserLink],
) -> None:
    _, link = served
    with pytest.raises(InvalidStatus) as refused:
        connect(f"ws://127.0.0.1:{link.port}", subprotocols=[SUBPROTOCOL], open_timeout=10)  # type: ignore[list-item]
    assert refused.value.response.status_code == 403
    with pytest.raises(urllib.error.HTTPError) as http:
        urllib.request.urlopen(f"http://127.0.0.1:{link.port}/", timeout=10)
    assert http.value.code == 403
    http.value.close()
    wrong = {SECRET_HEADER: "guess"}
    with pytest.raises(InvalidStatus):
        connect(f"ws://127.0.0.1:{link.port}", subprotocols=[SUBPROTOCOL], additional_headers=wrong)  # type: ignore[list-item]


def test_the_proxy_forwards_viser_and_disconnects_quietly(
    served: tuple[str, ViserLink], caplog: pytest.LogCaptureFixture
) -> None:
    address, link = served
    caplog.set_level(logging.WARNING)
    for abrupt in (False, True, False):
        before = link.frames
        ws = connect(f"ws://{address}/viser", subprotocols=[SUBPROTOCOL], max_size=None)  # type: ignore[list-item]
        assert isinstance(ws.recv(10), bytes)  # viser's scene, forwarded
        ws.send("text is not viser's protocol: dropped")
        if abrupt:
            ws.socket.shutdown(socket.SHUT_RDWR)  # the browser's tab killed: no close frame
        ws.close()
        deadline = time.monotonic() + 10
        while link.frames == before and time.monotonic() < deadline:
            time.sleep(0.05)
        assert link.frames > before
    time.sleep(1.0)  # the server notices the last one
    with connect(f"ws://{address}/ws") as live:
        assert live.recv(10)  # the server still answers
    noisy = [r for r in caplog.records if r.levelno >= logging.ERROR or r.exc_info]
    assert not noisy, [r.getMessage() for r in noisy]


def test_the_page_of_the_3d_view_is_served_with_its_embedding(served: tuple[str, ViserLink]) -> None:
    address, _ = served
    page = urllib.request.urlopen(f"http://{address}/viser/", timeout=10).read().decode()
    assert "heapseg" in page and "<script" in page
    with pytest.raises(urllib.error.HTTPError) as missing:
        urllib.request.urlopen(f"http://{address}/viser/{'a' * 300}", timeout=10)
    assert missing.value.code == 404
    missing.value.close()


async def _deaf_viser(reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
    """Accepts the websocket handshake, then never reads again: as viser's side looks to a proxy whose
    client library stopped reading (its queue full behind a browser that stalled)."""
    request = await reader.readuntil(b"\r\n\r\n")
    key = next(
        line.split(b":", 1)[1].strip()
        for line in request.split(b"\r\n")
        if line.lower().startswith(b"sec-websocket-key:")
    )
    accept = base64.b64encode(hashlib.sha1(key + b"258EAFA5-E914-47DA-95CA-C5AB0DC85B11").digest())
    writer.write(
        b"HTTP/1.1 101 Switching Protocols\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
        b"Sec-WebSocket-Accept: " + accept + b"\r\n\r\n"
    )
    await writer.drain()
    try:
        await asyncio.sleep(30)  # cancelled when the test's loop ends
    finally:
        writer.close()


def test_closing_the_upstream_does_not_wait_for_a_handshake_that_never_comes() -> None:
    """It waited websockets' default 10 s: at a SIGTERM uvicorn cancelled the proxy after its 1 s grace
    (a CancelledError traceback in the log) and viser's stop waited ~9 s more."""

    async def close_time() -> float:
        deaf = await asyncio.start_server(_deaf_viser, "127.0.0.1", 0)
        async with deaf:
            link = ViserLink(deaf.sockets[0].getsockname()[1], "secret")
            upstream = await open_upstream(link, [])
            t0 = time.monotonic()
            await upstream.close()
            return time.monotonic() - t0

    took = asyncio.run(close_time())
    assert took < UPSTREAM_CLOSE + 0.5, f"closing took {took:.1f} s"
