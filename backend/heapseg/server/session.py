"""A session: one Episode, its history of snapshots (the timeline), the run loop, the control lease.

Everything that touches the simulation runs on the session's worker thread (MuJoCo's renderer is bound
to the thread that made it); requests queue commands and wait for their result. A second thread pumps
poses to the 3D view and live range images while an action runs, from a copy of the state the worker
makes between physics steps (`StateMirror`). "Step one primitive" holds the worker inside the action
(`PrimitiveGate`); the controls then release or abandon it directly, since the worker cannot take commands.
"""

from __future__ import annotations

import contextlib
import math
import queue
import threading
import time
import traceback
from collections.abc import Callable
from concurrent.futures import Future
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from heapseg import __version__
from heapseg.actions.observer import ActionAborted
from heapseg.actions.outcome import StepRecord
from heapseg.control import Strategy, load_strategy
from heapseg.control.model import ActionRequest
from heapseg.errors import HeapsegError
from heapseg.scene import load_scene
from heapseg.scene.spec import SceneSpec
from heapseg.scene.writer import scene_document
from heapseg.server import messages as M
from heapseg.server import views
from heapseg.server.hub import Hub
from heapseg.server.mirror import StateMirror
from heapseg.server.settings import Settings
from heapseg.server.stepping import Held, PrimitiveGate
from heapseg.threads import name_os_thread

POSE_HZ = 60.0
"""Rate at which the live pump offers poses to the 3D view while an action runs."""


class SessionError(HeapsegError):
    """A request the session refuses (nothing was changed)."""


@dataclass
class Point:
    """One point of the timeline: the state after `step` steps."""

    step: int
    snapshot: Any
    frame: M.Frame
    image: bytes
    log: list[M.LogEntry]
    state_after: str
    scene_state: str
    transition: int


@dataclass
class Breakpoints:
    states: set[str] = field(default_factory=set)
    transitions: set[int] = field(default_factory=set)
    scene_change: bool = False

    def as_dict(self) -> dict[str, list[str]]:
        return {
            "states": sorted(self.states),
            "transitions": [str(t) for t in sorted(self.transitions)],
            "scene_change": ["on"] if self.scene_change else [],
        }


class Session:
    def __init__(self, settings: Settings, hub: Hub, viewer: Any = None) -> None:
        self.settings = settings
        self.hub = hub
        self.viewer = viewer
        self.scene_path = settings.scene
        self.strategy_path = settings.strategy
        self.seed = settings.seed
        self.scene: SceneSpec = load_scene(str(settings.scene))
        self.strategy: Strategy = load_strategy(str(settings.strategy))
        self.speed = settings.speed
        self.breakpoints = Breakpoints()
        self.controller: str | None = None
        self.selection = M.Selection(0, 0, "server")
        self.running = False
        self.history: list[Point] = []
        self.cursor = 0
        self.ep: Any = None
        self.steps_done = 0
        self.last_step_time = 0.0
        self._owners: dict[int, int] = {}
        self._commands: queue.Queue[tuple[Callable[[], Any], Future[Any]]] = queue.Queue()
        self._stop = threading.Event()
        self._busy = threading.Event()
        self._image_lock = threading.Lock()
        self._worker = threading.Thread(target=self._work, name="heapseg-session", daemon=True)
        self._pump = threading.Thread(target=self._pump_loop, name="heapseg-live", daemon=True)
        self._pump_sensor: Any = None
        self._pump_model: Any = None
        self._mirror: StateMirror | None = None
        self.gate = PrimitiveGate(self._on_hold)
        self._held_step: Future[Any] | None = None
        """The command running the step whose action the gate holds."""
        self._rng = np.random.default_rng(12345)
        self._worker.start()
        self.call(self._new_episode)
        self._pump.start()

    # ------------------------------------------------------------ the worker

    def call(self, fn: Callable[[], Any], timeout: float = 120.0) -> Any:
        """Run `fn` on the worker thread, return its result (or raise its exception). A held action is
        abandoned first: the worker is inside it and `fn` may change the state under it."""
        self._abandon_held()
        return self.submit(fn).result(timeout)

    def submit(self, fn: Callable[[], Any]) -> Future[Any]:
        fut: Future[Any] = Future()
        self._commands.put((fn, fut))
        return fut

    def _abandon_held(self) -> None:
        fut = self._held_step
        if fut is not None and self.gate.abort():
            with contextlib.suppress(Exception):
                fut.result(30)

    def _work(self) -> None:
        name_os_thread("heapseg-session")
        while not self._stop.is_set():
            try:
                fn, fut = self._commands.get(timeout=0.02)
            except queue.Empty:
                if self.running:
                    self._run_once()
                continue
            try:
                fut.set_result(fn())
            except BaseException as exc:  # handed to the caller
                fut.set_exception(exc)

    def _run_once(self) -> None:
        ep = self.ep
        if ep is None or ep.done:
            self.running = False
            self._publish_frame()
            return
        try:
            point = self._step()
        except ActionAborted:
            self.running = False
            return
        except Exception as exc:
            self.running = False
            traceback.print_exc()
            self._log(M.LogEntry(self.cursor, "info", f"run stopped: {exc}", "", ""))
            self._publish_frame()
            return
        if self._hits_breakpoint(point):
            self.running = False
            self._log(
                M.LogEntry(
                    point.step,
                    "breakpoint",
                    f"breakpoint at step {point.step}: {point.state_after}",
                    "",
                    point.state_after,
                )
            )
            self._publish_frame()
            return
        delay = 0.25 / max(self.speed, 1e-3) if self.speed < 100 else 0.0
        deadline = time.monotonic() + delay
        while self.running and time.monotonic() < deadline and self._commands.empty():
            time.sleep(min(0.01, delay))

    def close(self) -> None:
        self.running = False
        if self.ep is not None:
            with contextlib.suppress(Exception):
                self.call(self.ep.close, timeout=10)
        self._stop.set()
        self._worker.join(5)
        self._pump.join(5)

    # ------------------------------------------------------------ episode

    def _new_episode(self) -> None:
        from heapseg.episode import Episode

        self.running = False
        if self.ep is not None:
            self.ep.close()
        self.ep = Episode(self.scene, self.strategy, seed=self.seed)
        self._mirror = StateMirror(self.ep.cell.m, POSE_HZ)
        self.ep.executor.observe(_Observer(self._mirror, self.gate))
        self.history = []
        self.cursor = 0
        self._record(None)
        if self.viewer is not None:
            self.viewer.build(self.ep.cell.m, self.ep.cell.d, self.ep.cell.geom_to_object)
        self.hub.publish("diagram", views.encode(self.diagram_msg()))
        self.hub.publish("log", views.encode(M.LogReset(self._log_entries())))
        self._publish_point(self.history[-1])

    def diagram_msg(self) -> M.DiagramMsg:
        return M.DiagramMsg(self.ep.engine.diagram().to_dict())

    def _step(self, manual: ActionRequest | None = None) -> Point:
        ep = self.ep
        if self.cursor < len(self.history) - 1:
            self._fork()
        self._busy.set()
        t0 = time.perf_counter()
        try:
            before = ep.engine.strategy
            rec = ep.manual(manual) if manual is not None else ep.step()
        except ActionAborted:
            ep.restore(self.history[self.cursor].snapshot)  # back to the point before the action
            self._restored = self.cursor
            self._log(M.LogEntry(self.cursor, "info", "action abandoned mid-way: back to this step", "", ""))
            self._publish_point(self.history[self.cursor])
            raise
        finally:
            with self._image_lock:  # no live image of this action is published after this point's image
                self._busy.clear()
        fired_at = time.time()
        self.last_step_time = time.perf_counter() - t0
        self.steps_done += 1
        point = self._record(rec, fired_at)
        if ep.engine.strategy is not before:
            self.strategy = ep.engine.strategy
            self.hub.publish("diagram", views.encode(self.diagram_msg()))
        self._publish_point(point, log=True)
        return point

    def _fork(self) -> None:
        keep = self.history[: self.cursor + 1]
        self.history = keep
        self.hub.publish("log", views.encode(M.LogReset(self._log_entries())))
        self._log(M.LogEntry(self.cursor, "fork", f"forked the run at step {self.cursor}", "", ""))

    def _log_entries(self) -> list[M.LogEntry]:
        return [e for p in self.history for e in p.log]

    def _log(self, entry: M.LogEntry) -> None:
        if self.history:
            self.history[min(self.cursor, len(self.history) - 1)].log.append(entry)
        self.hub.publish("log", views.encode(entry))

    def _record(self, rec: Any, fired_at: float = 0.0) -> Point:
        ep = self.ep
        look = ep.look
        truth = ep.cell.label_image() if look is not None else None
        self._owners = views.region_objects(look, truth) if look is not None else {}
        step = len(self.history)
        frame = self._frame(rec, step, fired_at)
        image = views.encode_binary(views.range_image(step, ep.image, look, live=False))
        log = [views.log_entry(rec)] if rec is not None else []
        point = Point(
            step,
            ep.snapshot(),
            frame,
            image,
            log,
            frame.automaton_state,
            frame.scene_state,
            frame.fired_transition,
        )
        self.history.append(point)
        self.cursor = step
        return point

    def _frame(self, rec: Any, step: int, fired_at: float) -> M.Frame:
        ep = self.ep
        look = ep.look
        edges, cyc = views.digraph(look)
        d = rec.decision if rec is not None else None
        alternatives = [
            M.AlternativeView(a.transition, a.label, a.enabled, a.reason)
            for a in (d.alternatives if d is not None else ())
        ]
        objects = [M.ObjectView(o.id, o.name, o.kind, o.in_tray) for o in ep.cell.object_states()]
        return M.Frame(
            step=step,
            history=step + 1,
            running=self.running,
            done=bool(ep.done),
            end_reason=str(getattr(ep, "end_reason", "")),
            scene=self.scene.name,
            seed=self.seed,
            strategy=ep.engine.strategy.name,
            strategy_path=str(self.strategy_path),
            automaton_state=ep.engine.state,
            scene_state=look.state.value if look is not None else "none",
            fired_transition=d.transition.index if d is not None and d.transition is not None else -1,
            state_before=rec.state_before if rec is not None else "",
            guard_values={k: views.plain(v) for k, v in (d.guard_values.items() if d is not None else ())},
            why=d.reason if d is not None else "",
            alternatives=alternatives,
            request=rec.request.to_dict() if rec is not None else {},
            pathological=rec.pathological if rec is not None else None,
            regions=views.region_views(look, self._owners),
            edges=edges,
            cycles=cyc,
            objects=objects,
            sensors=views.finite(dict(rec.sensors)) if rec is not None else {},
            sim_time=float(rec.sim_time) if rec is not None else 0.0,
            speed=self.speed,
            server_time=time.time(),
            fired_at=fired_at,
            breakpoints=self.breakpoints.as_dict(),
        )

    def current_frame(self) -> M.Frame:
        p = self.history[self.cursor]
        held = self.gate.held
        return replace(
            p.frame,
            running=self.running,
            history=len(self.history),
            speed=self.speed,
            server_time=time.time(),
            breakpoints=self.breakpoints.as_dict(),
            held=_held_view(held) if held is not None else None,
        )

    def _publish_frame(self) -> None:
        self.hub.publish("frame", views.encode(self.current_frame()))

    def _publish_point(self, point: Point, log: bool = False) -> None:
        if log:
            for e in point.log:
                self.hub.publish("log", views.encode(e))
        self._publish_frame()
        self.hub.publish("range_image", point.image)
        if self.viewer is not None:
            self.viewer.update(self.ep.cell.d)

    def _hits_breakpoint(self, p: Point) -> bool:
        bp = self.breakpoints
        if p.state_after in bp.states or p.transition in bp.transitions:
            return True
        prev = self.history[p.step - 1] if p.step >= 1 else None
        return bp.scene_change and prev is not None and prev.scene_state != p.scene_state

    # ------------------------------------------------------------ the live pump

    def _pump_loop(self) -> None:
        name_os_thread("heapseg-live")
        image_period = 1.0 / max(self.settings.live_hz, 1e-3)
        next_image = 0.0
        while not self._stop.is_set():
            mirror, ep = self._mirror, self.ep
            if mirror is None or ep is None:
                time.sleep(0.1)
                continue
            d = mirror.take(timeout=0.1)
            if d is None or not self._busy.is_set():
                continue
            if self.viewer is not None:
                with contextlib.suppress(Exception):
                    self.viewer.update(d)  # sends nothing when nothing moved
            t = time.monotonic()
            if t >= next_image or self.gate.held is not None:
                next_image = t + image_period
                self._live_image(ep, mirror.m, d)
        if self._pump_sensor is not None:
            self._pump_sensor.close()

    def _live_image(self, ep: Any, m: Any, d: Any) -> None:
        """A range image mid-action, from the pump's own sensor (own GL context, own noise generator) and
        its own copy of the state."""
        from heapseg.cell.sensor import RangeSensor

        try:
            if self._pump_model is not m:
                if self._pump_sensor is not None:
                    self._pump_sensor.close()
                self._pump_sensor = RangeSensor(m, ep.cell.config)
                self._pump_model = m
            image = self._pump_sensor.capture(d, self._rng)
            msg = views.range_image(len(self.history) - 1, image, ep.look, live=True)
            payload = views.encode_binary(msg)
            with self._image_lock:
                if self._busy.is_set():  # the action is still running: its final image comes after this one
                    self.hub.publish("range_image", payload)
        except Exception:
            traceback.print_exc()

    # ------------------------------------------------------------ lease

    def acquire(self, client: str, force: bool = False) -> None:
        if self.controller not in (None, client) and not force:
            raise SessionError(f"client {self.controller} controls the session (take control to override)")
        self.controller = client
        self.hub.publish("lease", views.encode(M.Lease(self.controller)))

    def release(self, client: str) -> None:
        if self.controller == client:
            self.controller = None
            self.hub.publish("lease", views.encode(M.Lease(None)))

    def check_control(self, client: str | None) -> None:
        if self.controller is None and client:
            self.acquire(client)
        elif self.controller is not None and client != self.controller:
            raise SessionError(f"client {client} does not hold the control lease ({self.controller} does)")

    # ------------------------------------------------------------ controls (from requests)

    def run(self) -> None:
        if self.gate.held is not None:  # run on from inside the held action
            self.running = True
            self.gate.release(hold_again=False)
            self._publish_frame()
            return

        def go() -> None:
            if self.ep.done and self.cursor == len(self.history) - 1:
                raise SessionError("the run is over: reset, or scrub back and resume from an earlier step")
            self._restore_cursor()
            self.running = True
            self._publish_frame()

        self.call(go)

    def pause(self) -> None:
        def stop() -> None:
            self.running = False
            self._publish_frame()

        if self.gate.held is not None:  # already stopped, inside the action
            stop()
            return
        self.call(stop)

    def step(self) -> M.Frame:
        """One transition; when an action is held, the rest of it."""
        fut = self._held_step
        if fut is not None and self.gate.held is not None:
            self.gate.release(hold_again=False)
            fut.result(120)
            return self.current_frame()

        def one() -> M.Frame:
            self.running = False
            self._restore_cursor()
            if self.ep.done:
                raise SessionError("the run is over: reset, or scrub back to an earlier step")
            self._step()
            return self.current_frame()

        result: M.Frame = self.call(one)
        return result

    def step_primitive(self) -> M.Frame:
        """Run the current (or next) action up to the end of its next primitive and hold it there; the
        frame's `held` says where. When the action ends first, the step is complete as with `step`."""
        fut = self._held_step
        if fut is not None and self.gate.held is not None:
            count = self.gate.release(hold_again=True)
        else:
            count = self.gate.count

            def one() -> M.Frame:
                self.running = False
                self._restore_cursor()
                if self.ep.done:
                    raise SessionError("the run is over: reset, or scrub back to an earlier step")
                self.gate.arm()
                try:
                    self._step()
                except ActionAborted:
                    pass
                finally:
                    self.gate.arm(False)
                    self._held_step = None
                return self.current_frame()

            fut = self._held_step = self.submit(one)
            fut.add_done_callback(lambda _: self.gate.wake())
        self.gate.wait_hold(count, fut.done, 120)
        if fut.done():
            fut.result()  # raises what the step raised
        return self.current_frame()

    def _on_hold(self, held: Held) -> None:
        """On the worker, when the gate holds an action: show where (poses, a live image, the frame)."""
        if self._mirror is not None:
            self._mirror.offer(self.ep.cell.d, force=True)
        self._publish_frame()

    def _restore_cursor(self) -> None:
        """Make the episode's state the one the timeline shows (a fork happens at the next step)."""
        if self.cursor < len(self.history) - 1 or self._restored != self.cursor:
            self.ep.restore(self.history[self.cursor].snapshot)
            self._restored = self.cursor

    _restored = -1

    def seek(self, step: int) -> M.Frame:
        def go() -> M.Frame:
            if not 0 <= step < len(self.history):
                raise SessionError(f"step {step} is not on the timeline (0..{len(self.history) - 1})")
            self.running = False
            self.cursor = step
            self.ep.restore(self.history[step].snapshot)
            self._restored = step
            self._publish_point(self.history[step])
            return self.current_frame()

        result: M.Frame = self.call(go)
        return result

    def set_speed(self, speed: float) -> None:
        if not (math.isfinite(speed) and 0.05 <= speed <= 1000):
            raise SessionError("speed must be between 0.05 and 1000")
        self.speed = speed
        self._publish_frame()

    def reset(self, seed: int | None = None, scene: str | None = None) -> M.Frame:
        new_scene = self.scene
        new_path = self.scene_path
        if scene is not None:
            new_path = self.resolve(scene, self.settings.scenes_dir)
            new_scene = load_scene(str(new_path))

        def go() -> M.Frame:
            self.scene, self.scene_path = new_scene, new_path
            if seed is not None:
                self.seed = seed
            self._restored = -1
            self._new_episode()
            self._restored = 0
            return self.current_frame()

        result: M.Frame = self.call(go)
        return result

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
            self._log(M.LogEntry(self.cursor, "info", f"strategy {strategy.name} applied: {when}", "", ""))
            return when

        result: str = self.call(go)
        return result

    def manual(self, kind: str, region: int) -> M.Frame:
        def go() -> M.Frame:
            if self.running:
                raise SessionError("pause the run before a manual action")
            self._restore_cursor()
            look = self.ep.look
            if look is None:
                raise SessionError("no Look yet: step once first")
            request = manual_request(kind, region, self.ep)
            self._step(manual=request)
            return self.current_frame()

        result: M.Frame = self.call(go)
        return result

    def set_breakpoints(self, states: list[str], transitions: list[int], scene_change: bool) -> None:
        strategy = self.ep.engine.strategy
        unknown = [s for s in states if s not in strategy.states]
        if unknown:
            raise SessionError(f"unknown states {unknown}")
        indices = {t.index for t in strategy.transitions}
        missing = sorted(t for t in transitions if t not in indices)
        if missing:
            raise SessionError(
                f"no transition {', '.join(f't{t}' for t in missing)} in {strategy.name} "
                f"(t0..t{max(indices, default=0)})"
            )
        self.breakpoints = Breakpoints(set(states), set(transitions), scene_change)
        self._publish_frame()

    def set_overlays(self, show_contacts: bool, show_forces: bool) -> None:
        viewer = self.viewer
        if viewer is None:
            raise SessionError("this server has no 3D view (started without viser)")
        if self.gate.held is not None:  # the worker is parked inside the action: its state holds still
            viewer.set_overlays(show_contacts, show_forces, self.ep.cell.d)
            return
        viewer.set_overlays(show_contacts, show_forces)
        self.submit(lambda: viewer.set_overlays(show_contacts, show_forces, self.ep.cell.d))

    def select(self, sel: M.Selection) -> None:
        self.selection = sel
        if self.viewer is not None:
            self.viewer.select(sel.object_id)
        self.hub.publish("selection", views.encode(sel))

    def scene_yaml(self, name: str) -> str:
        return self.call(lambda: scene_document(self.ep.cell, name))

    def summary(self) -> dict[str, Any]:
        return self.call(lambda: self.ep.summary())

    @staticmethod
    def resolve(name: str, folder: Path) -> Path:
        """A file named by the client: a bare name or a path inside `folder`, never outside it."""
        p = Path(name)
        if not p.suffix:
            p = p.with_suffix(".yaml")
        full = (folder / p.name) if len(p.parts) == 1 else p
        full = full.resolve()
        if full.parent != folder.resolve():
            raise SessionError(f"{name}: only files in {folder.name}/ can be used")
        if not full.is_file():
            raise SessionError(f"{name}: no such file in {folder.name}/")
        return full

    def status(self) -> dict[str, Any]:
        return {
            "version": __version__,
            "scene": self.scene.name,
            "scene_path": str(self.scene_path),
            "strategy": self.strategy.name,
            "strategy_path": str(self.strategy_path),
            "seed": self.seed,
            "running": self.running,
            "step": self.cursor,
            "history": len(self.history),
            "controller": self.controller,
            "speed": self.speed,
            "clients": len(self.hub.clients),
            "breakpoints": self.breakpoints.as_dict(),
            "selection": M.to_dict(self.selection),
        }


class _Observer:
    """What the session watches in every action: steps (for the mirror) and primitives (for the gate)."""

    def __init__(self, mirror: StateMirror, gate: PrimitiveGate) -> None:
        self.mirror, self.gate = mirror, gate

    def stepped(self, d: Any) -> None:
        self.mirror.offer(d)

    def primitive_done(self, action: str, record: StepRecord) -> None:
        self.gate.primitive_done(action, record)


def _held_view(held: Held) -> M.HeldView:
    r = held.record
    readings = views.finite(dict(r.readings))
    return M.HeldView(held.action, r.state, r.primitive, r.result, float(r.time), readings)


def manual_request(kind: str, region: int, ep: Any) -> ActionRequest:
    """The request for a user's pick, push or shake of `region` (shake: the whole tray), made by the
    episode's engine as its strategy makes its own requests."""
    if kind not in ("pick", "push", "shake"):
        raise SessionError(f"unknown manual action {kind!r} (pick, push or shake)")
    info = None
    if kind != "shake":
        info = next((r for r in ep.obs.regions if r.id == region), None)
        if info is None:
            raise SessionError(f"no region {region} in the current Look")
    request: ActionRequest = ep.engine.manual_request(kind, ep.obs, info)
    return request
