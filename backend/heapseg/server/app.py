"""Wires the app: settings, the hub, viser and its 3D view, the session, the routes, the error handler.
Nothing else lives here."""

from __future__ import annotations

import asyncio
import contextlib
from collections.abc import AsyncIterator

from fastapi import Depends, FastAPI
from fastapi_offline import FastAPIOffline

from heapseg import __version__
from heapseg.server import errors
from heapseg.server import messages as M
from heapseg.server.deps import require_token
from heapseg.server.files import Shipped
from heapseg.server.hub import Hub
from heapseg.server.routes import GUARDED, OPEN, frontend
from heapseg.server.session import Session
from heapseg.server.settings import Settings
from heapseg.server.viserhost import ViserLink, start_viser

DESCRIPTION = (
    "Active scene segmentation (Tsikos & Bajcsy): one session, its controls, strategies and scenes. "
    "Live state travels on the websocket /ws."
)


def create_app(settings: Settings) -> FastAPI:
    settings = settings.secured()
    hub = Hub()
    viser_server, viewer = start_viser(settings) if settings.viser else (None, None)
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
        title="Heapseg workbench", version=__version__, lifespan=lifespan, description=DESCRIPTION
    )
    app.state.settings = settings
    app.state.session = session
    app.state.hub = hub
    app.state.viewer = viewer
    app.state.viser = ViserLink(viser_server.get_port()) if viser_server is not None else None
    app.state.shipped = Shipped.read(settings.scenes_dir, settings.strategies_dir)
    for router in GUARDED:
        app.include_router(router, dependencies=[Depends(require_token)])
    for router in OPEN:
        app.include_router(router)
    app.include_router(frontend.router)  # last: it answers every path no other route does
    errors.install(app)
    return app
