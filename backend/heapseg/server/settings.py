"""The server's settings: one frozen value, made by `heapseg serve` from its arguments."""

from __future__ import annotations

import ipaddress
import secrets
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
"""The repository (scenes/, strategies/, frontend/dist/)."""


WILDCARDS = frozenset({"", "0.0.0.0", "::"})
"""Bind addresses that mean every interface."""


def is_loopback(host: str) -> bool:
    """Whether `host` (an address or a name) is loopback: localhost, *.localhost, 127/8, ::1."""
    host = host.lower().rstrip(".").removeprefix("[").removesuffix("]")
    if host == "localhost" or host.endswith(".localhost"):
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


@dataclass(frozen=True)
class Settings:
    host: str = "127.0.0.1"
    port: int = 8000
    scene: Path = ROOT / "scenes" / "paper-heap.yaml"
    strategy: Path = ROOT / "strategies" / "strategy-1.yaml"
    seed: int = 0
    token: str | None = None
    """Required by every request when set (always set when binding beyond loopback)."""
    scenes_dir: Path = ROOT / "scenes"
    strategies_dir: Path = ROOT / "strategies"
    static_dir: Path = ROOT / "frontend" / "dist"
    viser_port: int = 0
    """0: any free port (viser binds to 127.0.0.1 only and is reached through the server)."""
    viser: bool = True
    live_hz: float = 15.0
    """Rate of pose updates and live range images while an action runs."""
    speed: float = 1.0
    allowed_hosts: tuple[str, ...] = ()
    """Host names served besides the bound address's (this machine's DNS name, a proxy's); see README."""
    allowed_origins: tuple[str, ...] = ()
    """Origins (scheme://host[:port]) whose pages may use the workbench besides the page it serves itself."""
    ssl_certfile: Path | None = None
    ssl_keyfile: Path | None = None
    """Serve HTTPS (the token's cookie is then `Secure`)."""

    @property
    def loopback(self) -> bool:
        """Bound to loopback only: no token needed, only loopback names served."""
        return is_loopback(self.host)

    def secured(self) -> Settings:
        """These settings with a token generated when the host is not loopback and none was given."""
        if self.token is None and not is_loopback(self.host):
            return replace(self, token=secrets.token_urlsafe(18))
        return self
