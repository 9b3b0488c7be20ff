"""Sensor readings sampled through an action, on the simulation's thread: the charts show what the wrist,
the jaws and the cup read while the robot moved (a suction pick's vacuum rising and falling), not the one
reading left after the action ended."""

from __future__ import annotations

import time
from collections.abc import Callable

from heapseg.actions.params import ActionParams
from heapseg.cell.config import CellConfig
from heapseg.server import messages as M

SAMPLE_PERIOD_S = 0.02
"""Simulation seconds between samples (50 per simulated second: a grasp's force rise spans several)."""
MAX_SAMPLES = 400
"""A step's trace in its frame keeps at most this many samples (evenly thinned): a long shake stays small."""
SEND_PERIOD_S = 0.1
"""Wall seconds between the live batches sent while an action runs."""

Readings = Callable[[], dict[str, float]]


def thresholds(params: ActionParams, config: CellConfig) -> list[M.Threshold]:
    """The limits the actions compare readings with: the strategy's thresholds and the sensors' ratings."""
    rc = config.robot
    return [
        M.Threshold("wrist_force", params.force_limit, "force limit"),
        M.Threshold("wrist_force", rc.force_rating, "sensor rating"),
        M.Threshold("wrist_torque", params.torque_limit, "torque limit"),
        M.Threshold("wrist_torque", rc.torque_rating, "sensor rating"),
        M.Threshold("jaw_force_left", params.grip_force, "grip set point"),
        M.Threshold("jaw_force_right", params.grip_force, "grip set point"),
        M.Threshold("vacuum", rc.vacuum_hold, "holds an object"),
        M.Threshold("vacuum", rc.vacuum_sealed, "sealed"),
    ]


def _round(v: float) -> float:
    return float(f"{v:.4g}")


class SensorSampler:
    """Samples `readings()` every `period` simulated seconds of a step's actions; `publish(batch)` gets the
    new samples at most every SEND_PERIOD_S of wall time (and the rest at `flush`)."""

    def __init__(
        self,
        readings: Readings,
        limits: Callable[[], list[M.Threshold]],
        publish: Callable[[M.SensorSamples], None],
        period: float = SAMPLE_PERIOD_S,
    ) -> None:
        self._readings, self._limits, self._publish = readings, limits, publish
        self.period = period
        self.step = -1
        self.times: list[float] = []
        self.series: dict[str, list[float]] = {}
        self._t0 = 0.0
        self._next = 0.0
        self._sent = 0
        self._next_send = 0.0
        self.active = False

    def begin(self, step: int, sim_time: float) -> None:
        """A new step's trace starts at simulation time `sim_time`."""
        self.step, self.times, self.series = step, [], {}
        self._t0 = self._next = sim_time
        self._sent, self._next_send = 0, 0.0
        self.active = True

    def offer(self, sim_time: float) -> None:
        """After a physics step: a sample when one is due (cheap otherwise)."""
        if not self.active or sim_time < self._next:
            return
        self._next = sim_time + self.period
        self.times.append(_round(sim_time - self._t0))
        for k, v in self._readings().items():
            self.series.setdefault(k, []).append(_round(v))
        now = time.monotonic()
        if now >= self._next_send:
            self._next_send = now + SEND_PERIOD_S
            self.flush()

    def flush(self) -> None:
        """Send the samples not sent yet."""
        if self._sent >= len(self.times):
            return
        first = self._sent
        batch = M.SensorSamples(
            self.step,
            first,
            self.times[first:],
            {k: v[first:] for k, v in self.series.items()},
            self._limits() if first == 0 else [],
        )
        self._sent = len(self.times)
        self._publish(batch)

    def end(self) -> M.SensorTraceView | None:
        """The step's whole trace (thinned to MAX_SAMPLES, the last sample kept), None when nothing was
        sampled."""
        self.flush()
        self.active = False
        n = len(self.times)
        if n == 0:
            return None
        idx = list(range(n))
        if n > MAX_SAMPLES:
            stride = n / MAX_SAMPLES
            idx = sorted({int(i * stride) for i in range(MAX_SAMPLES - 1)} | {n - 1})
        return M.SensorTraceView(
            [self.times[i] for i in idx],
            {k: [v[i] for i in idx] for k, v in self.series.items()},
            self._limits(),
        )
