"""What the page is told about the step under way, besides poses and live images: what the robot means to
do (an `Intent` as each action begins, drawn in the 3D view too) and its sensors sampled through the
actions; afterwards, the step's whole sensor trace and its intent go in the step's frame. A slow-motion
replay paces the physics here too (the actions call back after every physics step)."""

from __future__ import annotations

import time
from collections.abc import Callable

from heapseg.control.model import ActionRequest
from heapseg.episode import Episode
from heapseg.server import intent, sampling
from heapseg.server import messages as M
from heapseg.server.mirror import StateMirror
from heapseg.server.pump import Watcher
from heapseg.server.stepping import PrimitiveGate
from heapseg.server.view3d import View3D
from heapseg.vocabulary import ActionKind

Publish = Callable[[str, object], None]


class Pacer:
    """Holds the simulation back to `rate` times real time (a slow-motion replay)."""

    def __init__(self, rate: float, sim_start: float) -> None:
        self.rate, self.sim_start, self.wall_start = rate, sim_start, time.monotonic()

    def __call__(self, sim_time: float) -> None:
        ahead = self.wall_start + (sim_time - self.sim_start) / self.rate - time.monotonic()
        if ahead > 0.001:
            time.sleep(ahead)


class Narrator:
    def __init__(self, publish: Publish, viewer: View3D | None) -> None:
        self._publish, self.viewer = publish, viewer
        self.ep: Episode | None = None
        self.sampler: sampling.SensorSampler | None = None
        self.meant: M.Intent | None = None
        """The step's intent: its first action other than a Look."""
        self._step = 0
        self.pacer: Pacer | None = None

    def watcher(self, ep: Episode, mirror: StateMirror, gate: PrimitiveGate) -> Watcher:
        """Follow a new episode: the observer its actions call."""
        self.ep = ep
        self.sampler = sampling.SensorSampler(
            ep.hands.readings,
            lambda: sampling.thresholds(ep.hands.runner.params, ep.cell.config),
            lambda batch: self._publish("sensor_samples", batch),
        )
        return Watcher(mirror, gate, self.sampler, self.started, self._paced)

    def begin(self, step: int) -> None:
        """Step `step` is about to be made."""
        assert self.ep is not None and self.sampler is not None
        self._step, self.meant = step, None
        self.sampler.begin(step, float(self.ep.cell.d.time))

    def started(self, request: ActionRequest, tool: str) -> None:
        """On the worker, as an action begins (a Look's parking is said too; the step's intent stays its
        manipulation)."""
        assert self.ep is not None
        camera = self.ep.image.camera if self.ep.image is not None else None
        looking = request.kind == ActionKind.LOOK
        now = intent.intent(self._step, request, "" if looking else tool, camera)
        if self.meant is None and not looking:
            self.meant = now
        self.tell(now)

    def finish(self) -> tuple[M.SensorTraceView | None, M.Intent | None]:
        """The step's sensor trace and intent, once it is made."""
        trace = self.sampler.end() if self.sampler is not None else None
        return trace, self.meant

    def idle(self, step: int) -> None:
        """Nothing under way any more: the page and the 3D view clear their drawing."""
        self.tell(intent.idle(step))

    def tell(self, now: M.Intent) -> None:
        self._publish("intent", now)
        if self.viewer is not None:
            self.viewer.show_intent(now)

    def _paced(self, sim_time: float) -> None:
        if self.pacer is not None:
            self.pacer(sim_time)
