"""viser, the 3D view's server: started on loopback and reached only through the workbench (its page under
/viser/, its websocket proxied), with its page adapted for the iframe.

viser's own port takes no request without the link's secret (`SECRET_HEADER`), which only the workbench's
proxy knows: any process of the machine, and any web page (a browser opens a websocket to 127.0.0.1 from
any origin), can reach a loopback port, and viser checks neither an Origin nor a token."""

from __future__ import annotations

import contextlib
import functools
import hmac
import inspect
import io
import secrets
from collections.abc import Iterator
from dataclasses import dataclass, field
from http import HTTPStatus
from pathlib import Path
from typing import Any
from unittest import mock

import viser
import websockets.asyncio.server

from heapseg.server.settings import Settings
from heapseg.server.view3d import View3D

EMBED_STYLE = (
    "<style>/* heapseg: the workbench shows status itself; viser's toasts (e.g. 'Software WebGL"
    " rendering detected') would cover the embedded 3D view */"
    " .mantine-Notifications-root { display: none !important; }"
    " /* and viser's own control panel (connection, scene tree): the workbench has the controls, and in a"
    " narrow iframe viser opens it as a sheet over half the view */"
    " .mantine-Paper-root { display: none !important; }"
    "</style>"
)
EMBED_SCRIPT = Path(__file__).parent / "embed" / "viser-embed.js"


SECRET_HEADER = "X-Heapseg-Viser"


@dataclass
class ViserLink:
    """How the workbench reaches viser: its loopback port, the secret its port asks for, and the frames
    forwarded to browsers so far."""

    port: int
    secret: str = field(repr=False)
    frames: int = 0

    @property
    def headers(self) -> dict[str, str]:
        return {SECRET_HEADER: self.secret}


@contextlib.contextmanager
def _guarded_port(secret: str) -> Iterator[list[bool]]:
    """While viser starts: its websocket server (websockets' `serve`, which viser calls on its own thread
    before its constructor returns) refuses every handshake and file request without `secret`. Yields a
    list that holds True once the guard was put in place (else viser changed how it serves: fail closed)."""
    applied: list[bool] = []
    original = websockets.asyncio.server.serve

    def serve(handler: Any, *args: Any, process_request: Any = None, **kwargs: Any) -> Any:
        async def check(connection: Any, request: Any) -> Any:
            given = str(request.headers.get(SECRET_HEADER, ""))
            if not hmac.compare_digest(given.encode("utf-8", "surrogateescape"), secret.encode()):
                return connection.respond(HTTPStatus.FORBIDDEN, "viser is reached through the workbench\n")
            if process_request is None:
                return None
            out = process_request(connection, request)
            return await out if inspect.isawaitable(out) else out

        applied.append(True)
        return original(handler, *args, process_request=check, **kwargs)

    with mock.patch.object(websockets.asyncio.server, "serve", serve):
        yield applied


def start_viser(settings: Settings) -> tuple[viser.ViserServer, View3D, ViserLink]:
    """viser on loopback, guarded by a secret, and the cell's 3D view in it (nothing is selected by clicking
    until the app sets the view's `on_select`)."""
    secret = secrets.token_urlsafe(24)
    # viser prints a banner with its own (loopback, internal) URL even when not verbose: two URLs on the
    # terminal, and the first is not the workbench. The workbench's URL is the one `heapseg serve` prints.
    with contextlib.redirect_stdout(io.StringIO()), _guarded_port(secret) as guarded:
        server = viser.ViserServer(host="127.0.0.1", port=settings.viser_port, verbose=False)
    if not guarded:
        server.stop()
        raise RuntimeError("viser's port could not be guarded (viser no longer serves through websockets)")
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
    return server, View3D(server, lambda _: None), ViserLink(server.get_port(), secret)


def viser_root() -> Path:
    """viser's built page."""
    return Path(viser.__file__).parent / "client" / "build"


@functools.cache
def embedded_viser_index(path: Path) -> str:
    """viser's page for the iframe, with its notifications hidden and its frame rate capped on request
    (`embed/viser-embed.js`, which must run before viser's own scripts)."""
    html = path.read_text(encoding="utf-8")
    script = EMBED_SCRIPT.read_text(encoding="utf-8")
    return html.replace("<head>", "<head>" + EMBED_STYLE + "<script>" + script + "</script>", 1)
