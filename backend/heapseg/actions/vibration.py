"""The shake as the paper built it: "the linear stage in a vibration mode at maximum speed and acceleration".

A sinusoid of amplitude A and angular frequency w peaks at speed A w and acceleration A w^2; both at the
stage's limits gives A = v^2 / a and w = a / v, so the stage's limits alone set the vibration (with the
cell's defaults, 25 mm at 1.6 Hz). A strategy may ask for less (a smaller amplitude, a lower frequency);
never for more than the stage can do. To start and stop at rest without a jump in speed, the stage first
moves to one end of the stroke at its limits, swings whole half-cycles from end to end, and moves back home.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from heapseg.cell.config import CellConfig
from heapseg.control.ranges import SHAKE_FREQUENCY

CHUNK = 4096
"""Steps of the swing computed at a time (numpy's cosine, as the whole path once was, to the last bit)."""


@dataclass(frozen=True)
class Vibration:
    """One shake of the stage's x axis."""

    amplitude: float
    """m, either side of home."""
    frequency: float
    """Hz."""
    half_cycles: int
    """Swings from one end of the stroke to the other."""

    @property
    def peak_speed(self) -> float:
        return self.amplitude * 2 * math.pi * self.frequency

    @property
    def peak_acceleration(self) -> float:
        return self.amplitude * (2 * math.pi * self.frequency) ** 2


def vibration(
    config: CellConfig, amplitude: float | None, frequency: float | None, duration: float
) -> Vibration:
    """The vibration the stage makes for a request: what it names, within the stage's travel, speed and
    acceleration; what it leaves out (None), at the stage's limits."""
    v, a = config.stage_max_speed, config.stage_max_accel
    # A tiny amplitude would allow any frequency: the physics step bounds it (SHAKE_FREQUENCY's why). A tiny
    # frequency would never swing: the shake swings at least once within its duration.
    w_top = 2 * math.pi * SHAKE_FREQUENCY.high
    w_floor = min(math.pi / duration, w_top) if duration > 0 else w_top

    def bounded(w: float) -> float:
        return min(max(w, w_floor), w_top)

    if amplitude is None:
        w = bounded(2 * math.pi * frequency) if frequency is not None else a / v
        amp = min(v / w, a / w**2)
    else:
        amp = float(amplitude)
    amp = min(amp, config.stage_travel)
    w_max = min(v / amp, math.sqrt(a / amp), w_top)
    w = min(bounded(2 * math.pi * frequency), w_max) if frequency is not None else w_max
    half = w / (2 * math.pi) * 2  # half-cycles per second
    return Vibration(amp, w / (2 * math.pi), max(1, round(duration * half)))


def stage_positions(vib: Vibration, config: CellConfig, dt: float) -> Iterator[float]:
    """The stage's x position at every step of the shake, one at a time (a budget may end a long shake
    long before its last step, so the path is never held whole): out to -A, the swings, back home (m)."""
    v, a = config.stage_max_speed, config.stage_max_accel
    w = 2 * math.pi * vib.frequency
    yield from _move(0.0, -vib.amplitude, v, a, dt).tolist()
    steps = round(min(vib.half_cycles * math.pi / w / dt, 2.0**62))  # a duration set in code may be 1e300
    for first in range(1, steps + 1, CHUNK):
        t = np.arange(first, min(first + CHUNK, steps + 1)) * dt
        yield from (-vib.amplitude * np.cos(w * t)).tolist()
    end = -vib.amplitude * math.cos(vib.half_cycles * math.pi)
    yield end
    yield from _move(end, 0.0, v, a, dt).tolist()


def stage_path(vib: Vibration, config: CellConfig, dt: float) -> NDArray[np.float64]:
    """`stage_positions` as one array (for a short shake: a test, a plot)."""
    return np.fromiter(stage_positions(vib, config, dt), np.float64)


def _move(start: float, goal: float, v: float, a: float, dt: float) -> NDArray[np.float64]:
    """Positions of a rest-to-rest move at speed up to `v` and acceleration `a` (a trapezoid, or a
    triangle on a short move), one per step, ending on `goal`."""
    dist = abs(goal - start)
    if dist < 1e-12:
        return np.array([goal])
    peak = min(v, math.sqrt(dist * a))
    ta = peak / a
    total = dist / peak + ta
    t = np.arange(1, math.ceil(total / dt) + 1) * dt
    t = np.minimum(t, total)
    s = np.where(
        t <= ta,
        0.5 * a * t**2,
        np.where(t <= total - ta, 0.5 * a * ta**2 + peak * (t - ta), dist - 0.5 * a * (total - t) ** 2),
    )
    return np.asarray(start + math.copysign(1.0, goal - start) * s, np.float64)
