"""`heapseg serve` stops on SIGTERM and Ctrl-C while an endless action runs, a request waits on it and a
websocket is open (it ignored SIGTERM: the worker held every request for 120 s). The 2 s target is timed by
bench/load_soak.py; here the bound only says it does not hang."""

from __future__ import annotations

import contextlib
import json
import re
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
import zlib
from pathlib import Path

import msgpack
import pytest
import viser
from tests._slowshake import LONGEST, SLOW_HEAPSEG
from websockets.sync.client import ClientConnection, connect

from heapseg.server.settings import ROOT

HEAP = "format: heapseg-scene/1\nname: heap-30\ndescription: a long episode.\nrandom: {count: 30, seed: 11}\n"
"""The soak benchmark's heap: its episode outlasts the test, so poses keep flowing."""
STALL = 5.0
"""Seconds the sockets are open, the session running at full speed, before the signal."""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


def _post(base: str, path: str, body: dict[str, object]) -> int:
    request = urllib.request.Request(
        base + path, json.dumps(body).encode(), {"Content-Type": "application/json"}, method="POST"
    )
    try:
        return int(urllib.request.urlopen(request, timeout=60).status)
    except urllib.error.HTTPError as exc:
        return int(exc.code)
    except OSError:
        return 0  # the server went away mid-request


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_a_signal_stops_the_server_while_an_endless_action_runs(tmp_path: Path, sig: signal.Signals) -> None:
    text = re.sub(
        r"shake_duration: [0-9.]+",
        f"shake_duration: {LONGEST}",
        (ROOT / "strategies/strategy-1.yaml").read_text(),
    )
    strategy = tmp_path / "endless.yaml"
    strategy.write_text(text)
    port = _free_port()
    args = ["serve", "--port", str(port), "--no-viser", "--scene", str(ROOT / "scenes/overlapped.yaml")]
    server = subprocess.Popen(
        [*SLOW_HEAPSEG, *args, "--strategy", str(strategy)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        _wait_started(server, base)
        with connect(f"ws://127.0.0.1:{port}/ws") as ws:
            ws.recv(10)
            assert _post(base, "/api/session/step", {}) == 200  # the first Look
            for body in ({"kind": "shake"}, {}):  # the endless shake, and a step waiting behind it
                path = "/api/session/manual" if body else "/api/session/step"
                threading.Thread(target=_post, args=(base, path, body), daemon=True).start()
            time.sleep(2.0)
            t0 = time.monotonic()
            server.send_signal(sig)
            server.wait(30)
            stopped = time.monotonic() - t0
    finally:
        if server.poll() is None:
            server.kill()
        out = server.communicate(timeout=30)[0].decode()
    assert stopped < 15, f"stopped after {stopped:.1f} s"
    assert "Traceback" not in out, out
    assert server.returncode in (0, -signal.SIGTERM), out


def _wait_started(server: subprocess.Popen[bytes], base: str) -> None:
    deadline = time.monotonic() + 120
    while True:
        assert server.poll() is None and time.monotonic() < deadline, "the server did not start"
        try:
            urllib.request.urlopen(base + "/api/config", timeout=2)
            return
        except OSError:
            time.sleep(0.2)


def _read_until(ws: ClientConnection, stop: threading.Event) -> None:
    with contextlib.suppress(Exception):  # the server going away ends it
        while not stop.is_set():
            with contextlib.suppress(TimeoutError):
                ws.recv(0.5)


@pytest.mark.slow
def test_sigterm_with_watchers_and_a_stalled_3d_view_stops_at_once_and_quietly(tmp_path: Path) -> None:
    """Tabs' sockets (/ws and the 3D view's /viser) open while the session runs, one a tab that stopped
    reading. Its proxy waited 10 s on a close handshake it could not read (uvicorn cancelled it after its
    1 s grace: a CancelledError traceback; viser's stop took ~9 s more); its socket backs up only after
    minutes of poses, so that wait is tested in tests/server/test_viser.py, and here the whole shutdown."""
    scene = tmp_path / "heap.yaml"
    scene.write_text(HEAP)
    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "heapseg.cli", "serve", "--port", str(port), "--scene", str(scene)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    base, address = f"http://127.0.0.1:{port}", f"127.0.0.1:{port}"
    proto = [f"viser-v{viser.__version__}"]
    stop, sockets, readers = threading.Event(), [], []
    try:
        _wait_started(server, base)
        assert _post(base, "/api/session/speed", {"speed": 1000}) == 200
        assert _post(base, "/api/session/run", {}) == 200
        for _ in range(3):
            sockets += [
                connect(f"ws://{address}/ws", max_size=None),
                connect(f"ws://{address}/viser", subprotocols=proto, max_size=None),  # type: ignore[list-item]
            ]
        for ws in sockets:
            readers.append(threading.Thread(target=_read_until, args=(ws, stop), daemon=True))
            readers[-1].start()
        # Stalled: the client library stops reading its socket once its queue holds one message, and a
        # small receive buffer backs the server's sends up in seconds rather than minutes.
        tiny = socket.socket()
        tiny.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        tiny.connect(("127.0.0.1", port))
        stalled = connect(f"ws://{address}/viser", sock=tiny, subprotocols=proto, max_size=None, max_queue=1)  # type: ignore[list-item]
        sockets.append(stalled)
        time.sleep(STALL)
        t0 = time.monotonic()
        server.send_signal(signal.SIGTERM)
        server.wait(30)
        stopped = time.monotonic() - t0
    finally:
        stop.set()
        if server.poll() is None:
            server.kill()
        out = server.communicate(timeout=30)[0].decode()
        for ws in sockets:
            ws.socket.close()
    assert "Traceback" not in out, out
    assert stopped < 4, f"stopped after {stopped:.1f} s"  # 2 s is the target (bench/load_soak.py)


def test_the_served_websocket_is_not_deflated_and_its_range_images_come_compressed() -> None:
    """Per-message deflate compressed every message once per tab on the event loop's thread; the range
    image, the only large message, comes compressed once by the server instead (zlib around msgpack)."""
    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "heapseg.cli", "serve", "--port", str(port), "--no-viser"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    try:
        _wait_started(server, f"http://127.0.0.1:{port}")
        with connect(f"ws://127.0.0.1:{port}/ws", max_size=None) as ws:  # the client offers deflate
            assert "Sec-WebSocket-Extensions" not in ws.response.headers
            deadline = time.monotonic() + 60
            while True:
                assert time.monotonic() < deadline, "no range image within 60 s"
                message = ws.recv(60)
                if isinstance(message, bytes):
                    break
    finally:
        server.terminate()
        server.communicate(timeout=30)
    image = msgpack.unpackb(zlib.decompress(message))
    assert image["type"] == "range_image" and image["width"] * image["height"] * 2 == len(image["depth"])
