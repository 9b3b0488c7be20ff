"""The routes, one module per resource. `GUARDED` need the access token (when the server has one); `OPEN`
check it themselves (the auth routes, the websockets, viser's page); `frontend` is included last."""

from fastapi import APIRouter

from heapseg.server.routes import auth, debug, frontend, live, scenes, session, strategies, viser

GUARDED: tuple[APIRouter, ...] = (session.router, strategies.router, scenes.router, debug.router)
OPEN: tuple[APIRouter, ...] = (auth.router, live.router, viser.router)
REST: tuple[APIRouter, ...] = (session.router, strategies.router, scenes.router, auth.router, debug.router)
"""The REST routers, whose replies the page's TypeScript types are generated from."""

__all__ = ["GUARDED", "OPEN", "REST", "frontend"]
