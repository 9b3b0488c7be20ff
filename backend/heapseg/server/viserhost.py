"""viser, the 3D view's server: started on loopback and reached only through the workbench (its page under
/viser/, its websocket proxied), with its page adapted for the iframe."""

from __future__ import annotations

import contextlib
import functools
import io
from dataclasses import dataclass
from pathlib import Path

import viser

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


@dataclass
class ViserLink:
    """How the workbench reaches viser: its loopback port, and the frames forwarded to browsers so far."""

    port: int
    frames: int = 0


def start_viser(settings: Settings) -> tuple[viser.ViserServer, View3D]:
    """viser on loopback, and the cell's 3D view in it (nothing is selected by clicking until the app sets
    the view's `on_select`)."""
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
    return server, View3D(server, lambda _: None)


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
