"""Wires the app: settings, the session, viser, the routes, the built frontend. Nothing else lives here."""

from __future__ import annotations

import contextlib
import functools
import io
from collections.abc import AsyncIterator
from pathlib import Path
from typing import Any

from fastapi import Depends, FastAPI, HTTPException, Request, Response
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse
from fastapi_offline import FastAPIOffline
from pydantic import BaseModel

from heapseg import __version__
from heapseg.server.deps import COOKIE, require_token, token_ok
from heapseg.server.hub import Hub
from heapseg.server.live import router as live_router
from heapseg.server.routes.files import scenes, strategies
from heapseg.server.routes.session import router as session_router
from heapseg.server.session import Session
from heapseg.server.settings import Settings


class AuthBody(BaseModel):
    token: str


def start_viser(settings: Settings, session_ref: dict[str, Any]) -> tuple[Any, Any]:
    """viser on loopback, and the cell's 3D view in it; selecting in 3D goes through the session."""
    import viser

    from heapseg.server import messages as M
    from heapseg.server.scene3d import Scene3D

    # viser prints a banner with its own (loopback, internal) URL even when not verbose: two URLs on the
    # terminal, and the first is not the workbench. The workbench's URL is the one `heapseg serve` prints.
    with contextlib.redirect_stdout(io.StringIO()):
        server = viser.ViserServer(host="127.0.0.1", port=settings.viser_port, verbose=False)
    server.scene.set_up_direction("+z")
    server.gui.configure_theme(
        control_width="small", show_logo=False, show_share_button=False, dark_mode=False
    )
    server.gui.main_panel.minimize()  # viser's own panel starts as a bar: the workbench has the controls
    # Light that software WebGL renders cheaply: no cascaded shadow maps (three extra passes a frame) and
    # no image-based lighting; a hemisphere light fills in what the environment map lit.
    server.scene.configure_default_lights(cast_shadow=False)
    server.scene.configure_environment_map(None)
    server.scene.add_light_hemisphere("/light/fill", intensity=1.2)
    server.initial_camera.position = (0.0, -0.62, 0.62)
    server.initial_camera.look_at = (0.0, 0.0, 0.0)

    def on_select(object_id: int) -> None:
        s = session_ref.get("session")
        if s is not None:
            s.select(M.Selection(object_id, 0, "3d"))

    return server, Scene3D(server, on_select)


def viser_root() -> Path:
    import viser

    return Path(viser.__file__).parent / "client" / "build"


EMBED_STYLE = (
    "<style>/* heapseg: the workbench shows status itself; viser's toasts (e.g. 'Software WebGL"
    " rendering detected') would cover the embedded 3D view */"
    " .mantine-Notifications-root { display: none !important; }"
    " /* and viser's own control panel (connection, scene tree): the workbench has the controls, and in a"
    " narrow iframe viser opens it as a sheet over half the view */"
    " .mantine-Paper-root { display: none !important; }"
    "</style>"
)


@functools.cache
def embedded_viser_index(path: Path) -> str:
    """viser's page for the iframe, with its notifications hidden and its frame rate capped on request
    (`embed/viser-embed.js`, which must run before viser's own scripts)."""
    html = path.read_text(encoding="utf-8")
    script = (Path(__file__).parent / "embed" / "viser-embed.js").read_text(encoding="utf-8")
    return html.replace("<head>", "<head>" + EMBED_STYLE + "<script>" + script + "</script>", 1)


def create_app(settings: Settings) -> FastAPI:
    settings = settings.secured()
    hub = Hub()
    ref: dict[str, Any] = {}
    viser_server, viewer = start_viser(settings, ref) if settings.viser else (None, None)
    session = Session(settings, hub, viewer)
    ref["session"] = session

    @contextlib.asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        import asyncio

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
        description="Active scene segmentation (Tsikos & Bajcsy): one session, its controls, "
        "strategies and scenes. Live state travels on the websocket /ws.",
    )
    app.state.settings = settings
    app.state.session = session
    app.state.hub = hub
    app.state.viewer = viewer
    app.state.viser_frames = 0
    app.state.viser_port = viser_server.get_port() if viser_server is not None else None
    app.state.shipped_strategies = frozenset(p.name for p in settings.strategies_dir.glob("*.yaml"))
    app.state.shipped_scenes = frozenset(p.name for p in settings.scenes_dir.glob("*.yaml"))
    guard = [Depends(require_token)]
    app.include_router(session_router, dependencies=guard)
    app.include_router(strategies, dependencies=guard)
    app.include_router(scenes, dependencies=guard)
    app.include_router(live_router)

    @app.get("/api/config", tags=["auth"])
    def config(request: Request) -> dict[str, Any]:
        """Whether a token is needed, and whether this browser has it."""
        ok = token_ok(settings, request.cookies.get(COOKIE), request.headers.get("authorization"), None)
        return {"token_required": settings.token is not None, "authorized": ok, "version": __version__}

    @app.post("/api/auth", tags=["auth"])
    def auth(body: AuthBody, response: Response) -> dict[str, bool]:
        """Check the access token and keep it in a cookie (the page, its websocket and the 3D view use it)."""
        if not token_ok(settings, None, f"Bearer {body.token}", None):
            raise HTTPException(401, "wrong token")
        response.set_cookie(COOKIE, body.token, httponly=True, samesite="strict")
        return {"ok": True}

    @app.get("/api/debug/viewer", tags=["debug"], dependencies=guard)
    def viewer_state(request: Request) -> dict[str, Any]:
        """What the 3D view shows selected, pose updates made, frames forwarded to browsers' 3D views."""
        frames = request.app.state.viser_frames
        if viewer is None:
            return {"selected": 0, "instances": [], "updates": 0, "proxied_frames": frames, "overlays": {}}
        return {
            "selected": viewer.selected,
            "instances": viewer.selected_instances(),
            "updates": viewer.updates,
            "proxied_frames": frames,
            "overlays": viewer.overlay_counts(),
        }

    root = viser_root()

    @app.get("/viser/{path:path}", include_in_schema=False)
    def viser_files(path: str, request: Request) -> Response:
        if not token_ok(settings, request.cookies.get(COOKIE), None, request.query_params.get("token")):
            return HTMLResponse("access token required", 401)
        rel = path or "index.html"
        full = (root / rel).resolve()
        if root.resolve() not in full.parents or not full.is_file():
            return JSONResponse({"detail": "not found"}, 404)
        if rel == "index.html":
            return HTMLResponse(embedded_viser_index(full))
        return FileResponse(full)

    static = settings.static_dir

    @app.get("/{path:path}", include_in_schema=False)
    def frontend(path: str) -> Response:
        if path.startswith(("api/", "ws", "viser")):
            return JSONResponse({"detail": "not found"}, 404)
        index = static / "index.html"
        if not index.is_file():
            return HTMLResponse(
                "<h1>Heapseg</h1><p>The frontend is not built: run <code>make frontend</code>.</p>", 503
            )
        full = (static / path).resolve() if path else index
        if path and static.resolve() in full.parents and full.is_file():
            return FileResponse(full)
        return FileResponse(index)

    return app
