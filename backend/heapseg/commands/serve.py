"""`heapseg serve`: the browser workbench (FastAPI + viser) on one port."""

from __future__ import annotations

import argparse
from pathlib import Path

from heapseg.server.settings import Settings, is_loopback


def add_arguments(p: argparse.ArgumentParser) -> None:
    d = Settings()
    p.add_argument("--host", default=d.host, help="address to bind (default loopback; others need a token)")
    p.add_argument("--port", type=int, default=d.port)
    p.add_argument("--scene", default=str(d.scene), help="scene file to start with")
    p.add_argument("--strategy", default=str(d.strategy), help="strategy file to start with")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--token", default=None, help="access token (generated when binding beyond loopback)")
    p.add_argument("--no-viser", action="store_true", help="no 3D view")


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
    ).secured()
    app = create_app(settings)
    shown = "127.0.0.1" if is_loopback(settings.host) or settings.host == "0.0.0.0" else settings.host
    print(f"Heapseg workbench: http://{shown}:{settings.port}/  (API docs: /docs)", flush=True)
    if settings.token:
        print(f"access token: {settings.token}", flush=True)
    uvicorn.run(app, host=settings.host, port=settings.port, log_level="warning", ws_max_size=64 * 2**20)
    return 0
