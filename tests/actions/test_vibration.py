"""The shake's vibration: at the stage's top speed and acceleration unless asked for less, never beyond."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from heapseg.actions.vibration import stage_path, stage_positions, vibration
from heapseg.cell.config import CellConfig

CONFIG = CellConfig()
DT = CONFIG.timestep


def peaks(path: np.ndarray) -> tuple[float, float]:
    """Top speed and acceleration of a sampled path (finite differences, one step apart)."""
    x = np.concatenate([[0.0], path])
    v = np.diff(x) / DT
    return float(np.abs(v).max()), float(np.abs(np.diff(v) / DT).max())


def test_left_to_itself_the_stage_vibrates_at_its_limits() -> None:
    vib = vibration(CONFIG, None, None, 1.5)
    assert vib.peak_speed == pytest.approx(CONFIG.stage_max_speed)
    assert vib.peak_acceleration == pytest.approx(CONFIG.stage_max_accel)
    assert vib.amplitude == pytest.approx(0.025) and vib.frequency == pytest.approx(10 / (2 * math.pi))
    speed, accel = peaks(stage_path(vib, CONFIG, DT))
    assert speed == pytest.approx(CONFIG.stage_max_speed, rel=0.02)
    assert accel == pytest.approx(CONFIG.stage_max_accel, rel=0.05)


def test_a_request_beyond_the_stage_is_cut_to_what_it_can_do() -> None:
    """The strategies once asked for 10 mm at 6 Hz: 14 m/s^2, far past a quarter g."""
    vib = vibration(CONFIG, 0.01, 6.0, 1.5)
    assert vib.amplitude == 0.01 and vib.peak_acceleration == pytest.approx(CONFIG.stage_max_accel)
    assert vib.frequency < 6.0


@given(
    st.one_of(st.none(), st.floats(0.001, 0.1)),
    st.one_of(st.none(), st.floats(0.2, 30.0)),
    st.floats(0.1, 3.0),
    st.floats(0.05, 1.0),
    st.floats(0.5, 20.0),
)
def test_the_stage_never_exceeds_its_travel_speed_or_acceleration(
    amplitude: float | None, frequency: float | None, duration: float, speed: float, accel: float
) -> None:
    config = replace(CONFIG, stage_max_speed=speed, stage_max_accel=accel)
    vib = vibration(config, amplitude, frequency, duration)
    assert vib.amplitude <= config.stage_travel + 1e-12 and vib.half_cycles >= 1
    assert vib.peak_speed <= speed * (1 + 1e-9) and vib.peak_acceleration <= accel * (1 + 1e-9)
    path = stage_path(vib, config, DT)
    assert np.abs(path).max() <= vib.amplitude + 1e-9
    assert path[-1] == pytest.approx(0.0, abs=1e-12)  # home again, at rest
    top_speed, top_accel = peaks(path)
    assert top_speed <= speed * 1.02 + 1e-6
    assert top_accel <= accel * 1.1


def test_a_vanishing_amplitude_stays_within_the_physics_step() -> None:
    """5e-324 m passes the schema (more than 0); its frequency is bounded by the step, not infinite."""
    vib = vibration(CONFIG, 5e-324, None, 1.0)
    assert math.isfinite(vib.frequency) and vib.frequency <= 25.0
    assert vib.half_cycles == 50


def test_a_long_shake_is_walked_lazily() -> None:
    """A shake of 1e12 s (past every budget) starts at once: its path is never built whole."""
    positions = stage_positions(vibration(CONFIG, None, None, 1e12), CONFIG, DT)
    first = [next(positions) for _ in range(5)]
    assert first[0] < 0.0 and first == sorted(first, reverse=True)


def test_a_vanishing_frequency_still_swings_within_the_duration() -> None:
    """5e-324 Hz passes the schema; it once divided by zero (its square underflows) and would never swing."""
    for amplitude in (None, 0.01):
        vib = vibration(CONFIG, amplitude, 5e-324, 0.5)
        assert vib.frequency == pytest.approx(1.0) and vib.half_cycles == 1
        assert len(stage_path(vib, CONFIG, DT)) < 2 * 0.5 / DT
