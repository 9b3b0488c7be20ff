"""The routes, one module per resource; `frontend` is included last. None checks the access token, the Host
or the Origin itself: `gate.Gate` does, before any route, for every route but those `OPEN_PATHS` names and
the page's own files."""

from fastapi import APIRouter

from heapseg.server.routes import auth, debug, frontend, live, scenes, session, strategies, viser

ROUTERS: tuple[APIRouter, ...] = (
    session.router,
    strategies.router,
    scenes.router,
    debug.router,
    auth.router,
    live.router,
    viser.router,
)
REST: tuple[APIRouter, ...] = (session.router, strategies.router, scenes.router, auth.router, debug.router)
"""The REST routers, whose replies the page's TypeScript types are generated from."""
OPEN_PATHS = frozenset({"/api/config", "/api/auth"})
"""Routes that need no token: whether one is needed, and giving it."""

__all__ = ["OPEN_PATHS", "REST", "ROUTERS", "frontend"]
