"""A session: one Episode and the rooms around it, composed here and nowhere else.

The worker thread owns the simulation (`worker`); every recorded step is a point of the timeline
(`timeline`), frames are assembled from the episode's records (`frames`); the run loop steps between
commands and stops at breakpoints (`runloop`); a second thread pumps poses and live range images while an
action runs (`pump`); one client controls at a time (`lease`). "Step one primitive" holds the worker inside
the action (`stepping.PrimitiveGate`, driven by `holding.Stepper`); the running strategy's message is
`running`'s.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import TypeVar

from heapseg.actions.observer import ActionAborted
from heapseg.control import Strategy, load_strategy
from heapseg.control.model import ActionRequest
from heapseg.episode import Episode, StepRecord
from heapseg.episode.summary import EpisodeSummary
from heapseg.perception.image import RangeImage
from heapseg.scene import load_scene
from heapseg.scene.spec import SceneSpec
from heapseg.scene.writer import scene_document
from heapseg.server import files, frames, replay, running, views
from heapseg.server import messages as M
from heapseg.server.errors import SessionError
from heapseg.server.holding import Stepper
from heapseg.server.hub import Hub
from heapseg.server.lease import ControlLease
from heapseg.server.manual import ManualAction, manual_request
from heapseg.server.mirror import StateMirror
from heapseg.server.narrator import Narrator
from heapseg.server.pump import LivePump
from heapseg.server.runloop import Breakpoints, RunLoop
from heapseg.server.settings import Settings
from heapseg.server.stepping import Held, PrimitiveGate
from heapseg.server.timeline import Point, Timeline
from heapseg.server.view3d import View3D
from heapseg.server.worker import Interruptible, Worker

T = TypeVar("T")
OVER = "the run is over: reset, or scrub back to an earlier step"
PAUSE_WAIT = 5.0
"""Seconds a pause lets the running step finish before it interrupts the step's action."""
CLOSE_WAIT = 1.0
"""Seconds closing waits for each thread (the server must stop within 2 s of a SIGTERM)."""


class Session:
    ep: Episode
    """The episode; replaced (on the worker) by a reset."""

    def __init__(self, settings: Settings, hub: Hub, viewer: View3D | None = None) -> None:
        self.settings, self.hub, self.viewer = settings, hub, viewer
        self.scene_path: Path = settings.scene
        self.strategy_path: Path = settings.strategy
        self.seed = settings.seed
        self.scene: SceneSpec = load_scene(str(settings.scene))
        self.strategy: Strategy = load_strategy(str(settings.strategy))
        self.selection = M.Selection(0, 0, "server")
        self.overlays = {"contacts": False, "forces": False}
        """The 3D view's overlays, as every tab (and a reloaded one) is shown them."""
        self.timeline = Timeline()
        self.loop = RunLoop(settings.speed)
        self.lease = ControlLease(
            lambda controller: self._publish("lease", M.Lease(controller)), hub.connected
        )
        self.gate = PrimitiveGate(self._on_hold)
        self.pump = LivePump(hub, viewer, settings.live_hz, self._holding, self._live_message)
        self._mirror: StateMirror | None = None
        self.narrator = Narrator(self._publish, viewer)
        self.worker = Worker("heapseg-session", self._idle)
        self.stepper = Stepper(self.gate, self.worker, self._ready_to_step, self._step, self.current_frame)
        self.worker.start()
        self.worker.call(lambda: self._new_episode(None))
        self.pump.start()

    def halt(self) -> None:
        """Stop at once, from any thread: no next step, the running action interrupted, the held one
        abandoned, every waiting command refused (the server is stopping)."""
        self.loop.running = False
        self.gate.abort()
        self.worker.halt()

    def close(self) -> None:
        self.loop.running = False
        self.gate.abort()
        self.worker.interrupt()
        with contextlib.suppress(Exception):  # on the worker (the renderer's thread); refused once halted
            self.worker.call(self.ep.close, timeout=CLOSE_WAIT)
        self.worker.stop(CLOSE_WAIT)
        self.pump.stop(CLOSE_WAIT)

    # ------------------------------------------------------------ the worker

    def call(self, fn: Callable[[], T], timeout: float = 120.0) -> T:
        """Run `fn` on the worker. A held action is abandoned first: the worker is inside it, and `fn` may
        change the state under it."""
        self.stepper.abandon()
        return self.worker.call(fn, timeout)

    def _idle(self) -> None:
        self.loop.tick(self)

    # ------------------------------------------------------------ what the run loop drives

    def over(self) -> bool:
        return self.ep.done

    def step_once(self) -> Point:
        return self._step()

    def halted(self, entry: M.LogEntry | None) -> None:
        if entry is not None:
            self._note(entry)
        self._publish_frame()

    def has_commands(self) -> bool:
        return self.worker.has_commands()

    # ------------------------------------------------------------ episode and timeline (on the worker)

    def _new_episode(self, previous: Episode | None) -> None:
        self.loop.running = False
        if previous is not None:
            previous.close()
        ep = self.ep = Episode(self.scene, self.strategy, seed=self.seed)
        self._mirror = self.pump.attach(ep.cell.m, ep.cell.config)
        watcher = self.narrator.watcher(ep, self._mirror, self.gate)
        ep.hands.observe(Interruptible(watcher, self.worker.checkpoint))
        self.timeline.clear()
        self._record(None)
        if self.viewer is not None:
            self.viewer.build(ep.cell.m, ep.cell.d, ep.cell.geom_to_object)
        self._publish("diagram", self.diagram_msg())
        self._publish("log", M.LogReset(self.timeline.entries()))
        self.narrator.idle(0)
        self._show(self.timeline.current)

    def _step(self, manual: ActionRequest | None = None) -> Point:
        """One transition (or the user's manual action) from the point the cursor shows."""
        ep, timeline = self.ep, self.timeline
        if timeline.fork():
            self._publish("log", M.LogReset(timeline.entries()))
            self._note(frames.fork(timeline.cursor))
        before = ep.engine.strategy
        self.narrator.begin(len(timeline))
        try:
            with self.pump.action():
                rec = ep.manual(manual) if manual is not None else ep.step()
        except ActionAborted:
            self.narrator.idle(timeline.cursor)
            ep.restore(timeline.restorable(timeline.cursor))  # back to the point before the action
            timeline.restored = timeline.cursor
            self._note(frames.info(timeline.cursor, "action abandoned mid-way: back to this step"))
            self._show(timeline.current)
            raise
        point = self._record(rec, fired_at=time.time())
        self.narrator.idle(point.step)
        if ep.engine.strategy is not before:
            self.strategy = ep.engine.strategy
            self._publish("diagram", self.diagram_msg())
        self._show(point, log=True)
        return point

    def _record(self, rec: StepRecord | None, fired_at: float = 0.0) -> Point:
        narrated = self.narrator.finish() if rec is not None else (None, None)
        before = self.timeline.points[-1].frame.objects if len(self.timeline) else []
        point = frames.point(self.ep, rec, len(self.timeline), fired_at, self._context(), narrated, before)
        self.timeline.append(point)
        return point

    def _restore_cursor(self) -> None:
        """Make the episode's state the one the timeline shows (a fork happens at the next step)."""
        if self.timeline.needs_restore():
            self.ep.restore(self.timeline.restorable(self.timeline.cursor))
            self.timeline.restored = self.timeline.cursor

    # ------------------------------------------------------------ what the page is shown

    def _context(self) -> frames.Context:
        loop = self.loop
        return frames.Context(str(self.strategy_path), loop.running, loop.speed, loop.breakpoints.as_dict())

    def current_frame(self) -> M.Frame:
        """The frame of the point the timeline shows, as it stands now."""
        frame = frames.shown(self.timeline.current.frame, len(self.timeline), self._context(), self.gate.held)
        held, acting = frame.held, self.ep.acting
        if held is not None and acting is not None:  # the step being made, not the one the frame shows
            index = acting.transition.index if acting.transition is not None else -1
            held = replace(held, transition=index, fired_from=acting.state)
        return replace(frame, held=held, overlays=dict(self.overlays))

    def diagram_msg(self) -> M.DiagramMsg:
        return running.diagram_message(self.ep, self.strategy, self.settings.strategies_dir)

    def _publish(self, key: str, msg: object) -> None:
        self.hub.publish(key, views.encode(msg))

    def _publish_frame(self) -> None:
        self._publish("frame", self.current_frame())

    def _note(self, entry: M.LogEntry) -> None:
        self.timeline.note(entry)
        self._publish("log", entry)

    def _show(self, point: Point, log: bool = False) -> None:
        if log:
            for e in point.log:
                self._publish("log", e)
        self._publish_frame()
        self.hub.publish("range_image", point.image)
        if self.viewer is not None:
            self.viewer.update(self.ep.cell.d)

    def _holding(self) -> bool:
        return self.gate.held is not None

    def _on_hold(self, held: Held) -> None:
        """On the worker, when the gate holds an action: show where (poses, a live image, the frame)."""
        if self._mirror is not None:
            self._mirror.offer(self.ep.cell.d, force=True)
        self._publish_frame()

    def _live_message(self, image: RangeImage) -> bytes:
        """A live range image (on the pump), with the labels of the last Look."""
        return views.encode_binary(views.range_image(len(self.timeline) - 1, image, self.ep.look, live=True))

    # ------------------------------------------------------------ controls (from requests)

    def run(self) -> None:
        if self.gate.held is not None:  # run on from inside the held action
            self.loop.running = True
            self.gate.release(hold_again=False)
            self._publish_frame()
            return

        def go() -> None:
            if self.ep.done and self.timeline.at_end:
                raise SessionError("the run is over: reset, or scrub back and resume from an earlier step")
            self._restore_cursor()
            self.loop.running = True
            self._publish_frame()

        self.call(go)

    def pause(self) -> None:
        def stop() -> None:
            self.loop.running = False
            self._publish_frame()

        if self.gate.held is not None:  # already stopped, inside the action
            stop()
            return
        self.loop.running = False  # no next step, whatever the worker runs now
        self.worker.call(stop, interrupt_after=PAUSE_WAIT)

    def _ready_to_step(self) -> None:
        self.loop.running = False
        self._restore_cursor()
        if self.ep.done:
            raise SessionError(OVER)

    def step(self) -> M.Frame:
        return self.stepper.step()

    def step_primitive(self) -> M.Frame:
        return self.stepper.step_primitive()

    def seek(self, step: int) -> M.Frame:
        """Show `step` and return the simulation to it; run or step resumes from there (refused when the
        timeline no longer keeps its snapshot: the simulation stays where it was)."""

        def go() -> M.Frame:
            point = self.timeline.checked(step)
            self.loop.running = False
            self.timeline.cursor = step
            if point.snapshot is not None:  # else shown only: resuming from it is refused
                self.ep.restore(point.snapshot)
                self.timeline.restored = step
            self._show(point)
            return self.current_frame()

        return self.call(go)

    def set_speed(self, speed: float) -> None:
        self.loop.set_speed(speed)
        self._publish_frame()

    def reset(self, seed: int | None = None, scene: str | None = None) -> M.Frame:
        """A new episode: the same or another scene (a file in scenes/), the same or another seed."""
        new_scene, new_path = self.scene, self.scene_path
        if scene is not None:
            new_path = files.resolve(scene, self.settings.scenes_dir)
            new_scene = load_scene(str(new_path))
        self.loop.running = False
        self.worker.interrupt()  # a reset abandons the action under way, however long it would run

        def go() -> M.Frame:
            self.scene, self.scene_path = new_scene, new_path
            if seed is not None:
                self.seed = seed
            self.select(M.Selection(0, 0, "server"))  # region and object ids name nothing in a new episode
            self._new_episode(self.ep)
            self.timeline.restored = 0
            return self.current_frame()

        return self.call(go)

    def apply_strategy(self, strategy: Strategy, path: Path | None) -> str:
        """Swap `strategy` in at the episode's next Look, and for every reset from now on; says when."""

        def go() -> str:
            self._restore_cursor()
            self.ep.set_strategy(strategy)
            self.strategy = strategy  # a reset before that Look starts with it too
            if path is not None:
                self.strategy_path = path
            when = (
                "the run is over: it takes effect at Reset (or scrub back and fork)"
                if self.ep.done
                else "the session switches to it at the next Look"
            )
            self._note(frames.info(self.timeline.cursor, f"strategy {strategy.name} applied: {when}"))
            self._publish("diagram", self.diagram_msg())  # every tab's header and editor follow
            self._publish_frame()
            return when

        return self.call(go)

    def manual(self, kind: ManualAction, region: int) -> M.Frame:
        """A manual pick, push (of a region of the current Look) or shake, while paused."""

        def go() -> M.Frame:
            if self.loop.running:
                raise SessionError("pause the run before a manual action")
            self._restore_cursor()
            self._step(manual=manual_request(kind, region, self.ep))
            return self.current_frame()

        return self.call(go)

    def replay(self, rate: float) -> M.Frame:
        """The physics of the step shown again at `rate` times real time, through the live pump (3D view,
        live images, sensor charts); the state is the recorded one afterwards."""

        def go() -> M.Frame:
            self.loop.running = False
            self._show(replay.replay(self.ep, self.timeline, self.pump.action, self.narrator, rate))
            return self.current_frame()

        return self.call(go, timeout=600)

    def set_breakpoints(self, states: list[str], transitions: list[int], scene_change: bool) -> None:
        self.loop.breakpoints = Breakpoints.checked(
            self.ep.engine.strategy, states, transitions, scene_change
        )
        self._publish_frame()

    def set_overlays(self, show_contacts: bool, show_forces: bool) -> None:
        viewer = self.viewer
        if viewer is None:
            raise SessionError("this server has no 3D view (started without viser)")
        self.overlays = {"contacts": show_contacts, "forces": show_forces}
        self._publish_frame()
        if self.gate.held is not None:  # the worker is parked inside the action: its state holds still
            viewer.set_overlays(show_contacts, show_forces, self.ep.cell.d)
            return
        viewer.set_overlays(show_contacts, show_forces)
        self.worker.submit(lambda: viewer.set_overlays(show_contacts, show_forces, self.ep.cell.d))

    def select(self, sel: M.Selection) -> None:
        self.selection = sel
        if self.viewer is not None:
            self.viewer.select(sel.object_id)
        self._publish("selection", sel)

    def scene_yaml(self, name: str) -> str:
        """The heap as it is now, as a scene file `name` in the scenes folder (mesh paths relative to it)."""
        return self.call(lambda: scene_document(self.ep.cell, name, self.settings.scenes_dir))

    def summary(self) -> EpisodeSummary:
        return self.call(self.ep.summary)
