"""`heapseg serve`: the browser workbench (FastAPI + viser) on one port.

SIGTERM and Ctrl-C stop it within 2 s, whatever the session does: the signal halts the session at once
(the running action interrupted, waiting requests refused), so no request holds the shutdown, and
uvicorn waits at most `SHUTDOWN_WAIT` s for connections to close."""

from __future__ import annotations

import argparse
import contextlib
import os
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from types import FrameType
from typing import TYPE_CHECKING

from heapseg.server.settings import Settings, is_loopback

if TYPE_CHECKING:
    import uvicorn

SHUTDOWN_WAIT = 1
"""Seconds uvicorn lets open connections (websockets, requests) finish after a signal."""
WS_DEFLATE = False
"""Websockets are not compressed. Per-message deflate compressed every message once per tab on the event
loop's thread (py-spy: half of its samples over a run of the bench), and the 3D view's frames are
zstd-compressed already. Range images, the only large messages, are compressed once by the server
(`views.encode_binary`). Measured with `bench/ui_rates.py --busy --baseline` (one run): the serving threads'
CPU per tab 0.16 -> 0.05 cores."""
WS_MAX_SIZE = 4 * 1024 * 1024
"""Bytes of a websocket message, at most, before the connection is closed (1009): /ws answers anything
above its own 64 KiB with an error and lives; viser's client sends far less."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    d = Settings()
    p.add_argument("--host", default=d.host, help="address to bind (default loopback; others need a token)")
    p.add_argument("--port", type=int, default=d.port)
    p.add_argument("--scene", default=str(d.scene), help="scene file to start with")
    p.add_argument("--strategy", default=str(d.strategy), help="strategy file to start with")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--token", default=None, help="access token (generated when binding beyond loopback)")
    p.add_argument("--no-viser", action="store_true", help="no 3D view")
    p.add_argument(
        "--allow-host",
        action="append",
        default=[],
        metavar="NAME",
        help="a host name the workbench is also reached by (this machine's DNS name, a proxy's); repeatable",
    )
    p.add_argument(
        "--allow-origin",
        action="append",
        default=[],
        metavar="ORIGIN",
        help="scheme://host[:port] of another page that may use the workbench; repeatable",
    )
    p.add_argument("--ssl-certfile", default=None, help="serve HTTPS with this certificate (PEM)")
    p.add_argument("--ssl-keyfile", default=None, help="the certificate's private key (PEM)")


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from heapseg.control import load_strategy
    from heapseg.scene import load_scene
    from heapseg.server.app import create_app

    load_scene(args.scene)  # bad files fail here, with the CLI's message
    load_strategy(args.strategy)
    settings = Settings(
        host=args.host,
        port=args.port,
        scene=Path(args.scene).resolve(),
        strategy=Path(args.strategy).resolve(),
        seed=args.seed,
        token=args.token,
        viser=not args.no_viser,
        allowed_hosts=tuple(args.allow_host),
        allowed_origins=tuple(args.allow_origin),
        ssl_certfile=Path(args.ssl_certfile) if args.ssl_certfile else None,
        ssl_keyfile=Path(args.ssl_keyfile) if args.ssl_keyfile else None,
    ).secured()
    app = create_app(settings)
    shown = "127.0.0.1" if is_loopback(settings.host) or settings.host == "0.0.0.0" else settings.host
    scheme = "https" if settings.ssl_certfile else "http"
    print(f"Heapseg workbench: {scheme}://{shown}:{settings.port}/  (API docs: /docs)", flush=True)
    if settings.token:
        print(f"access token: {settings.token}", flush=True)
    config = uvicorn.Config(
        app,
        host=settings.host,
        port=settings.port,
        log_level="warning",
        ws_max_size=WS_MAX_SIZE,
        ws_per_message_deflate=WS_DEFLATE,
        timeout_graceful_shutdown=SHUTDOWN_WAIT,
        ssl_certfile=settings.ssl_certfile,
        ssl_keyfile=settings.ssl_keyfile,
    )
    server = stopping_server(config, app.state.session.halt)
    with contextlib.suppress(KeyboardInterrupt):  # uvicorn raises the Ctrl-C again once it has shut down
        server.run()
    # The session, viser and every connection are closed now; what is left is the interpreter tearing
    # down native libraries (EGL contexts, MuJoCo's models), which took two seconds more after a Ctrl-C.
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0 if server.started else 1)


def stopping_server(config: uvicorn.Config, halt: Callable[[], None]) -> uvicorn.Server:
    """uvicorn's server, calling `halt` (on a thread of its own: it takes locks) at the first signal."""
    import uvicorn

    class Server(uvicorn.Server):
        def handle_exit(self, sig: int, frame: FrameType | None) -> None:
            if not self.should_exit:
                threading.Thread(target=halt, name="heapseg-halt", daemon=True).start()
            super().handle_exit(sig, frame)

    return Server(config)
