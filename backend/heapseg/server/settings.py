"""The server's settings: one frozen value, made by `heapseg serve` from its arguments."""

from __future__ import annotations

import ipaddress
import secrets
from dataclasses import dataclass, replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
"""The repository (scenes/, strategies/, frontend/dist/)."""


def is_loopback(host: str) -> bool:
    if host == "localhost":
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

    def secured(self) -> Settings:
        """These settings with a token generated when the host is not loopback and none was given."""
        if self.token is None and not is_loopback(self.host):
            return replace(self, token=secrets.token_urlsafe(18))
        return self
