"""Parameters of the work cell. Overrides are passed in with `dataclasses.replace`, never edited in place."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from heapseg.vocabulary import Tool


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
class RobotConfig:
    """The manipulator, its instrumented gripper, the tools and the cell constants of their sensors.

    Scale (from the masses: objects weigh 0.02-0.44 kg, i.e. 0.2-4.3 N): a 0.44 kg object held 0.1 m off
    its centre of gravity loads the wrist with 0.43 N m; one supporting others drags 1-2 kg. The strategy
    thresholds live in the strategy's params (see `heapseg.actions.params`); the ratings here are fixed
    properties of the hardware, above any threshold a strategy should use.
    """

    base: tuple[float, float] = (0.0, 0.0)
    """Reach envelope: the wrist reaches horizontally within `reach_radius` of this point."""
    reach_radius: float = 0.56
    reach_z: tuple[float, float] = (-0.005, 0.60)
    """Lowest and highest tool-tip height the arm reaches."""
    home: tuple[float, float, float] = (-0.45, 0.0, 0.45)
    """Wrist position of the park pose, outside the range sensor's view."""
    travel_z: float = 0.42
    """Wrist height of transit moves (fingertips 0.11 m lower, a tool tip 0.16 m lower)."""
    speed: float = 1.5
    accel: float = 6.0
    loaded_accel: float = 3.0
    """Acceleration with an object or tool in hand: lower, so it is not shed."""
    slow_speed: float = 0.12
    slow_accel: float = 1.0
    """Guarded moves: slow and smooth, so the inertial force of the hand stays far below the contact force."""
    max_opening: float = 0.16
    jaw_force_limit: float = 20.0
    """N: forcerange of each jaw's position actuator."""
    jaw_kp: float = 1000.0
    pad_friction: float = 1.0
    contact_force: float = 1.5
    """N: change of wrist force that counts as touching something (descend_until_contact)."""
    force_rating: float = 60.0
    """N: wrist force above which the force/torque sensor is damaged."""
    torque_rating: float = 1.5
    """N m: wrist torque above which the force/torque sensor is damaged."""
    tool_hold_torque: float = 0.9
    """N m: the tool coupling's holding limit; above it the tool slips off the wrist."""
    tool_spares: int = 2
    """Spare copies of each tool in the rack's magazine (a lost tool is replaced at the next get_tool)."""
    suction_force: float = 25.0
    """N: holding force of a sealed cup (adhesion actuator gain)."""
    vacuum_sealed: float = 70.0
    vacuum_cavity: float = 38.0
    vacuum_leak: float = 6.0
    """kPa below ambient read by the vacuum sensor: sealed, sealed over a cavity, leaking (porous or hole)."""
    vacuum_hold: float = 20.0
    """kPa: the least vacuum that holds an object."""


@dataclass(frozen=True)
class FlexConfig:
    """Flexible flats: a few plates along a flat's length on stiff damped hinges (see
    `heapseg.cell.build.flexible`), as stiff as a stack of paper sheets."""

    plates: int = 3
    """Plates along a flat's length: 3 (two hinges) drape over an edge, sag between two supports and bend
    when lifted by one end; more bend more smoothly and cost more (a flat's contacts grow with its plates)."""
    sheet_modulus: float = 4.0e9
    """Pa, Young's modulus of paper."""
    sheet_thickness: float = 1.0e-4
    """m, one sheet of paper. A flat (an envelope, a catalogue) is a stack of sheets free to slide on one
    another, so each bends on its own: the stack's bending stiffness is n E s^3 / 12 with n = t / s sheets,
    E s^2 t / 12 per metre of width, (t / s)^2 times below that of a solid card of the flat's thickness."""
    damping_ratio: float = 1.0
    """Of each hinge's spring against the plate it turns: critically damped, a bent flat comes to rest
    without ringing."""
    armature: float = 6.0
    """Added inertia of each hinge, in multiples of the plate's own about the hinge. Without it a light plate
    pressed between stiff contacts chatters at the 2 ms step (a heap never came to rest, its settle ran to
    the time limit); the bend at rest does not depend on it."""

    def bending_stiffness(self, thickness: float) -> float:
        """N m (per metre of width): the plate bending stiffness D of a flat `thickness` thick."""
        return self.sheet_modulus * self.sheet_thickness**2 * thickness / 12.0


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
    stage_max_speed: float = 0.25
    """m/s: the linear stage's top speed. The paper gives no figure; this is a ball-screw positioning stage's
    (a 5 mm lead at 3000 rpm). The shake runs the stage at it (`heapseg.actions.vibration`)."""
    stage_max_accel: float = 2.5
    """m/s^2: the stage's top acceleration loaded with the tray and a heap (a quarter g). Objects slide on the
    tray only when it accelerates beyond friction (0.6 g), so at this limit only what rolls or lies on a
    slope moves: bench/paper_findings.py measures the shake at other limits too."""
    bin_centre: tuple[float, float] = (0.52, 0.0)
    bin_size: tuple[float, float, float] = (0.26, 0.40, 0.12)
    rack_places: tuple[tuple[str, tuple[float, float, float]], ...] = (
        (Tool.SUCTION, (-0.45, 0.12, 0.02)),
        (Tool.PUSH_TOOL, (-0.45, -0.12, 0.02)),
    )
    timestep: float = 0.002
    friction: float = 0.6
    tube_rolling_friction: float = 0.0015
    """m: rolling friction of tubes and rolls."""
    contact_timeconst: float = 0.008
    """solref time constant of object contacts: stiff enough that a 3 mm flat does not sink into its
    support, soft enough to stay stable at `timestep` (MuJoCo wants at least twice the timestep)."""
    sleep_tolerance: float = 0.002
    sensor: SensorConfig = field(default_factory=SensorConfig)
    robot: RobotConfig = field(default_factory=RobotConfig)
    flex: FlexConfig = field(default_factory=FlexConfig)

    def in_bin_plan(self, x: float, y: float) -> bool:
        """Whether (x, y) lies inside the release bin's footprint."""
        cx, cy = self.bin_centre
        return abs(x - cx) < self.bin_size[0] / 2 and abs(y - cy) < self.bin_size[1] / 2

    @property
    def inner_half(self) -> tuple[float, float]:
        """Half sizes of the tray floor inside its walls."""
        return (self.tray_size[0] / 2, self.tray_size[1] / 2)
