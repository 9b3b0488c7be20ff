"""The thresholds an action reads, from a strategy's ``params`` (missing names take the defaults).

Scale: objects weigh 0.2-4.3 N; the bare hand 3.8 N, a tool 1.2 N. A 0.44 kg object held 0.1 m off its
centre of gravity loads the wrist with 0.43 N m, one dragging others 1-2 N m; pushing a heavy box with a
tool 0.15 m below the wrist takes about 3 N, 0.45 N m. The cell's fixed ratings (`RobotConfig`) are a
torque of 1.5 N m and a force of 60 N (the sensor is damaged above them) and a tool coupling that holds
0.9 N m. Defaults keep every threshold below the coupling's limit: refusals, no losses. Strategy 1 raises
them past it (torque 1.2 N m): fewer refusals, more tool losses, and dynamic peaks reach the rating.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

from heapseg.control.vocabulary import DEFAULT_PUSH_DISTANCE, DEFAULT_SHAKE_DURATION


@dataclass(frozen=True)
class ActionParams:
    force_limit: float = 25.0
    """N: a wrist force above which a motion is aborted (a lift is refused)."""
    torque_limit: float = 0.4
    """N m: a wrist torque above which a grasp is refused (put back) or a push stopped."""
    collision_threshold: float = 10.0
    """N: a change of wrist force during a move that counts as a collision."""
    grip_force: float = 12.0
    """N: the jaw force set point of force-servoed grasping."""
    push_distance: float = DEFAULT_PUSH_DISTANCE
    """m: a push request's travel when it names none (the engine always names one)."""
    shake_amplitude: float | None = None
    """m; None: the stage's vibration mode at its top speed and acceleration (`heapseg.actions.vibration`)."""
    shake_frequency: float | None = None
    """Hz; None likewise."""
    shake_duration: float = DEFAULT_SHAKE_DURATION

    @staticmethod
    def from_params(params: Mapping[str, Any] | None) -> ActionParams:
        """Read the known names from a strategy's params; others are ignored."""
        known = {f.name for f in fields(ActionParams)}
        return ActionParams(**{k: float(v) for k, v in (params or {}).items() if k in known})


STRATEGY_1 = ActionParams(force_limit=45.0, torque_limit=1.2, collision_threshold=20.0)
"""Strategy 1's raised thresholds (the paper: raised to tolerate picks off the centre of gravity)."""
