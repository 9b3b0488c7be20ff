"""Parameters of the work cell. Overrides are passed in with `dataclasses.replace`, never edited in place."""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class SensorConfig:
    """The overhead range sensor: a pinhole at `height` above the tray centre, looking straight down."""

    width: int = 320
    height_px: int = 240
    height: float = 1.2
    """Metres above the tray surface."""
    margin: float = 0.02
    """The field of view covers the tray plus this margin on every side."""
    noise_sigma: float = 0.0003
    """Gaussian range noise, metres."""
    dropout_start_deg: float = 72.0
    """Incidence angle (from the surface normal) where dropouts begin; certain at `dropout_full_deg`."""
    dropout_full_deg: float = 86.0
    dropout_random: float = 0.0005
    """Probability of a dropout anywhere."""
    backend: str = "auto"
    """`render` (depth rendering, needs a GL context), `raycast` (mj_multiRay, needs nothing) or `auto`."""
    ray_threads: int = 2

    def fov_y_deg(self, tray_size: tuple[float, float]) -> float:
        """The vertical field of view that sees the whole tray at this resolution's aspect ratio."""
        aspect = self.width / self.height_px
        half_y = max(tray_size[1] / 2 + self.margin, (tray_size[0] / 2 + self.margin) / aspect)
        return math.degrees(2 * math.atan(half_y / self.height))


@dataclass(frozen=True)
class CellConfig:
    """The tray, stage, bin and rack geometry and the physics settings."""

    tray_size: tuple[float, float] = (0.60, 0.45)
    wall_height: float = 0.04
    wall_thickness: float = 0.01
    tray_mass: float = 4.0
    stage_kp: float = 40000.0
    """Stiffness of the stage's position actuators, N/m: stiff enough to vibrate the tray."""
    stage_damping: float = 400.0
    stage_travel: float = 0.03
    """Stage travel either side of home, metres."""
    bin_centre: tuple[float, float] = (0.52, 0.0)
    bin_size: tuple[float, float, float] = (0.26, 0.40, 0.12)
    rack_places: tuple[tuple[str, tuple[float, float, float]], ...] = (
        ("suction", (-0.45, 0.12, 0.02)),
        ("push_tool", (-0.45, -0.12, 0.02)),
    )
    timestep: float = 0.002
    friction: float = 0.6
    contact_timeconst: float = 0.008
    """solref time constant of object contacts: stiff enough that a 3 mm flat does not sink into its
    support, soft enough to stay stable at `timestep` (MuJoCo wants at least twice the timestep)."""
    sleep_tolerance: float = 0.002
    sensor: SensorConfig = field(default_factory=SensorConfig)

    @property
    def inner_half(self) -> tuple[float, float]:
        """Half sizes of the tray floor inside its walls."""
        return (self.tray_size[0] / 2, self.tray_size[1] / 2)
