"""The planners' margins, candidate sets and score scales: one frozen dataclass, a reason for each value."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PlannerParams:
    """Margins in metres, angles in degrees."""

    height_tolerance: float = 0.003
    """A finger or blade coming down to z needs the cells under it lower than z by this (range noise is
    0.3 mm; a neighbour's top level with the fingertips is one they land on)."""
    finger_margin: float = 0.004
    """Room a finger keeps from every obstacle: the Look's edges are good to about a pixel (2 mm), the
    hand's position to a millimetre."""
    finger_gaps: tuple[float, ...] = (0.02, 0.012, 0.006)
    """Candidate gaps between a jaw face and the object, widest first (the pick opens 2 cm either side
    today). The widest the neighbours allow is taken: it forgives the most error in the object's width."""
    grasp_angles: int = 8
    """Hand yaws tried, evenly over 180 degrees from the region's yaw: both principal axes and between."""
    grasp_offsets: int = 5
    """Grasp centres tried along the fingers' length, spread over the object's extent there."""
    min_bite: float = 0.004
    """The fingertips must reach at least this far below the object's top (a flat on the tray is too thin)."""
    clearance_scale: float = 0.01
    """Clearance beyond the margin at which a footprint's score stops growing."""
    centre_scale: float = 0.05
    """Distance from the visible centroid at which a grasp's or seal's score falls to exp(-1/2): the torque of
    a pick off the centre of gravity grows with it."""

    cup_sample: int = 2
    """Suction candidates: every this many height-map cells of the region, each way."""
    flat_rms_good: float = 0.0006
    flat_rms_bad: float = 0.003
    """RMS distance of the surface under the cup from its fitted plane: sealing surely at the first, never
    at the second (a 5 cm tube's barrel under the cup is about 3 mm off a plane)."""
    max_tilt_deg: float = 35.0
    """A cup coming straight down does not seal on a face tilted more than this."""
    cup_border_scale: float = 0.01
    """Distance from the region's border beyond the cup's rim at which the seal's score stops growing."""

    push_turns_deg: tuple[float, ...] = (0.0, -30.0, 30.0, -60.0, 60.0, -90.0, 90.0, -135.0, 135.0, 180.0)
    """Directions tried around the asked one (all round: against a wall the way out may be sideways or back;
    the score falls with the turn); with no asked direction, `push_directions` evenly."""
    push_directions: int = 12
    blade_offsets: tuple[float, ...] = (0.0, -0.02, 0.02)
    """Blade centre's offsets across the push from the object's centroid line (it still covers the line)."""
    setbacks: tuple[float, ...] = (0.006, 0.012, 0.02, 0.03, 0.045)
    """Gap between the blade's face and the object where the blade comes down, nearest first."""
    blade_margin: float = 0.004
    wall_margin: float = 0.015
    """A pushed object keeps this far from the walls (`control.walls.WALL_MARGIN`)."""
    min_push: float = 0.01
    """`control.walls.MIN_PUSH`: a push with less room than this is not made."""
    max_push: float = 0.15
    shove_length: float = 0.05
    """How far a push goes that must move something else along (the strategies' usual push distance)."""
    separation: float = 0.02
    """A push aims to leave this much free space around the object: room for a finger (1 cm) and margins."""
    object_tolerance: float = 0.005
    """Cells higher than the pushed object's underside by more than this are things it would run into."""


DEFAULT_PARAMS = PlannerParams()
