"""`heapseg serve` stops on SIGTERM and Ctrl-C while an endless action runs, a request waits on it and a
websocket is open (it ignored SIGTERM: the worker held every request for 120 s). The 2 s target is timed by
bench/load_soak.py; here the bound only says it does not hang."""

from __future__ import annotations

import json
import re
import signal
import socket
import subprocess
import threading
import time
import urllib.error
import urllib.request
from pathlib import Path

import pytest
from tests._slowshake import LONGEST, SLOW_HEAPSEG
from websockets.sync.client import connect

from heapseg.server.settings import ROOT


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
        deadline = time.monotonic() + 120
        while True:
            assert server.poll() is None and time.monotonic() < deadline, "the server did not start"
            try:
                urllib.request.urlopen(base + "/api/config", timeout=2)
                break
            except OSError:
                time.sleep(0.2)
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
