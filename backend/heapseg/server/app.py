"""Wires the app: settings, the gate, the hub, viser and its 3D view, the session, the routes, the error
handlers. Nothing else lives here."""

from __future__ import annotations

import asyncio
import contextlib
import sys
from collections.abc import AsyncIterator, Callable

from fastapi import FastAPI
from fastapi_offline import FastAPIOffline
from starlette.routing import BaseRoute, Match
from starlette.types import Scope

from heapseg import __version__
from heapseg.server import errors, files
from heapseg.server import messages as M
from heapseg.server.files import Shipped
from heapseg.server.gate import Gate, Policy
from heapseg.server.hub import Hub
from heapseg.server.routes import OPEN_PATHS, ROUTERS, frontend
from heapseg.server.session import Session
from heapseg.server.settings import Settings
from heapseg.server.strictjson import SafeJSONResponse
from heapseg.server.viserhost import start_viser

DESCRIPTION = (
    "Active scene segmentation (Tsikos & Bajcsy): one session, its controls, strategies and scenes. "
    "Live state travels on the websocket /ws."
)


def create_app(settings: Settings) -> FastAPI:
    settings = settings.secured()
    policy = Policy.of(settings)  # a bad --allow-origin fails here, before anything starts
    for folder in (settings.scenes_dir, settings.strategies_dir):
        for name in files.clean_temporary(folder):  # left by a save that was killed mid-way
            print(f"heapseg: removed {folder.name}/{name}, left by an interrupted save", file=sys.stderr)
    hub = Hub()
    viser_server, viewer, link = start_viser(settings) if settings.viser else (None, None, None)
    session = Session(settings, hub, viewer)
    if viewer is not None:  # selecting in 3D goes through the session, to every panel of every tab
        viewer.on_select = lambda object_id: session.select(M.Selection(object_id, 0, "3d"))

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        hub.bind(asyncio.get_running_loop())
        yield
        session.close()
        if viser_server is not None:
            viser_server.stop()

    # The API docs (/docs) with Swagger's files served from here, not from a CDN: the workbench must work
    # on a machine without internet access.
    app = FastAPIOffline(
        title="Heapseg workbench",
        version=__version__,
        lifespan=lifespan,
        description=DESCRIPTION,
        default_response_class=SafeJSONResponse,
    )
    app.state.settings = settings
    app.state.policy = policy
    app.state.session = session
    app.state.hub = hub
    app.state.viewer = viewer
    app.state.viser = link
    app.state.shipped = Shipped.read(settings.scenes_dir, settings.strategies_dir)
    for router in ROUTERS:
        app.include_router(router)
    app.include_router(frontend.router)  # last: it answers every path no other route does
    errors.install(app)
    app.add_middleware(Gate, policy=policy, is_open=open_routes(app.router.routes))
    return app


def open_routes(routes: list[BaseRoute]) -> Callable[[Scope], bool]:
    """Whether the route a request goes to needs no token: /api/config and /api/auth, the page's own files
    (the frontend's catch-all route), and paths nothing answers (a 404). Every other route needs it, those
    FastAPI adds (the docs, /openapi.json) too."""

    def is_open(scope: Scope) -> bool:
        if scope["path"] in OPEN_PATHS:
            return True
        # As the router picks: the first full match, else the first partial one (a wrong method: 405).
        matches = [(match, route) for route in routes if (match := route.matches(scope)[0]) is not Match.NONE]
        if not matches:
            return True
        _, route = min(matches, key=lambda m: m[0] is not Match.FULL)
        # FastAPI keeps an included router as one route (`original_router`); older ones copied its routes.
        return getattr(route, "original_router", None) is frontend.router or (
            getattr(route, "endpoint", None) is frontend.frontend
        )

    return is_open
