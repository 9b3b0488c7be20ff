"""The episode runner: look, decide, act, look again, until the goal, a fatal state or the budget.

A step is one automaton transition. Its next state is the scene state of the Look after the action, or the
pathological state the action's sensors reported (never simulation truth). The run is deterministic for a
given scene, strategy and seed.
"""

from __future__ import annotations

import copy
import time
from collections import Counter
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

from heapseg.actions.outcome import ActionOutcome
from heapseg.actions.pick import PICKED
from heapseg.cell.cell import Cell, CellState
from heapseg.cell.config import CellConfig
from heapseg.control.catalogue import ACTIONS
from heapseg.control.engine import Engine, blocked
from heapseg.control.engine_state import EngineState
from heapseg.control.model import ActionRequest, Decision, Observation, Strategy
from heapseg.control.planners.planner import Planner
from heapseg.control.rules.tools import tool_changes
from heapseg.control.vocabulary import DEFAULT_STOPPED, StateKind
from heapseg.episode.hands import Hands, HandsState
from heapseg.episode.observe import observation
from heapseg.episode.record import StepRecord
from heapseg.episode.summary import EpisodeSummary, RobotCounts, TruthCounts, summary_actions
from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult, perceive
from heapseg.scene.spec import SceneSpec
from heapseg.vocabulary import ActionKind, Pathological, Role

OBJECT_LOST = (Pathological.LOST_OBJECT_AWAY_FROM_WORKSPACE, Pathological.TOOL_AND_OBJECT_LOST)
"""Reports of an object lost to the robot (out of the workspace, or with the tool)."""
TOOL_LOST = (Pathological.LOST_TOOL, Pathological.TOOL_AND_OBJECT_LOST)


@dataclass
class Tally:
    """Running counts for the summary."""

    actions: Counter[str] = field(default_factory=Counter)
    pathological: Counter[str] = field(default_factory=Counter)
    states: Counter[str] = field(default_factory=Counter)
    scene_states: Counter[str] = field(default_factory=Counter)
    removed: int = 0
    lost: int = 0
    tool_losses: int = 0
    pick_attempts: int = 0
    picks_ok: int = 0
    failed_streak: int = 0
    max_failed_streak: int = 0


@dataclass(frozen=True)
class Snapshot:
    """Everything needed to return to a step and go on from there (a fork)."""

    step: int
    history: tuple[StepRecord, ...]
    """The steps up to here: a restore brings them back, also after a restore to an earlier step."""
    cell: CellState
    """MuJoCo's state, the robot's and its tool rack's, the sensor noise generator's."""
    engine: EngineState
    hands: HandsState
    look: LookResult | None
    image: RangeImage | None
    obs: Observation
    tally: Tally
    done: bool
    end_reason: str
    sim_time: float


class Episode:
    """One cell, one automaton. `step()` fires one transition; `run()` goes to the end."""

    def __init__(
        self,
        scene: SceneSpec,
        strategy: Strategy,
        seed: int = 0,
        config: CellConfig | None = None,
        max_actions: int | None = None,
    ) -> None:
        self.scene = scene
        self.strategy = strategy
        self.seed = seed
        self.cell = Cell(scene, config=config, seed=seed)
        self.engine = Engine(strategy, seed=seed)
        self.hands = Hands(self.cell, strategy.params)
        self.max_actions = max_actions
        self.look: LookResult | None = None
        self.image: RangeImage | None = None
        self.obs = Observation.initial()
        self.history: list[StepRecord] = []
        self.tally = Tally()
        self.done = False
        self.end_reason = ""
        self._pending_strategy: Strategy | None = None
        self.acting: Decision | None = None
        """The decision whose action runs now (None between steps): what a watcher of the action shows."""
        self.last_look_ms = 0.0
        self._wall = 0.0
        self._sim_start = self.cell.d.time
        self.tally.states[self.engine.state] += 1

    def close(self) -> None:
        self.cell.close()

    def __enter__(self) -> Episode:
        return self

    def __exit__(self, *_: object) -> None:
        self.close()

    # ------------------------------------------------------------------ stepping

    def take_look(self) -> LookResult:
        """Park the arm out of view, take a range image and perceive it."""
        t0 = time.perf_counter()
        self.hands.park()
        self.image = self.cell.sense()
        self.look = perceive(self.image)
        self.last_look_ms = (time.perf_counter() - t0) * 1e3
        return self.look

    def step(self, on_decision: Callable[[Decision], None] | None = None) -> StepRecord:
        """Fire one transition of the automaton. `on_decision` is told the decision before its action runs
        (the workbench shows the plan: `heapseg.episode.record.plan_shapes(decision.request)`)."""
        if self.done:
            raise RuntimeError(f"the episode is over: {self.end_reason}")
        t0 = time.perf_counter()
        state_before = self.engine.state
        decision = self.acting = self.engine.decide(self.obs)
        try:
            if on_decision is not None:
                on_decision(decision)
            record = self._execute(decision, state_before)
        finally:
            self.acting = None
        self._wall += time.perf_counter() - t0
        return record

    def manual(self, request: ActionRequest) -> StepRecord:
        """An intervention while paused: the user's action, executed and looked at, outside the automaton."""
        t0 = time.perf_counter()
        decision = Decision(
            self.engine.step, self.engine.state, None, request, {}, (), "manual", "manual action by the user"
        )
        tool_before = self.hands.tool
        self.acting = decision
        try:
            outcome = self.hands.execute(request, self.look)
        finally:
            self.acting = None
        look = self.take_look()
        self.obs = self._observation(look, outcome.event, outcome.readings, outcome.tool)
        self._count(request, outcome, tool_before)
        record = StepRecord(
            len(self.history),
            self.engine.state,
            decision,
            request,
            outcome,
            look,
            self.engine.state,
            outcome.pathological,
            True,
            dict(outcome.readings),
            self.cell.d.time - self._sim_start,
            (time.perf_counter() - t0) * 1e3,
        )
        self.history.append(record)
        return record

    def _execute(self, decision: Decision, state_before: str) -> StepRecord:
        req = decision.request
        t0 = time.perf_counter()
        outcome: ActionOutcome | None = None
        pathological: str | None = None
        role = ACTIONS[req.kind].role
        if role is Role.END:
            next_state = self._stopped_state()
            look = self.look
        else:
            if role is not Role.SENSING:  # a look's Look is the one every step takes
                tool_before = self.hands.tool
                outcome = self.hands.execute(req, self.look)
                self._count(req, outcome, tool_before)
                pathological = outcome.pathological
            self.tally.actions[ActionKind.LOOK] += 1
            look = self.take_look()
            next_state = look.state.value
            if pathological is not None:
                next_state = pathological if pathological in self.strategy.states else next_state
            if outcome is not None:
                self.obs = self._observation(look, outcome.event, outcome.readings, outcome.tool)
            else:
                self.obs = self._observation(look, "looked", self.hands.readings(), self.hands.tool)
            self.tally.scene_states[look.state.value] += 1
        expected = self.engine.advance(decision, next_state, self.obs)
        self.tally.states[next_state] += 1
        if pathological:
            self.tally.pathological[pathological] += 1
        sensors = dict(outcome.readings) if outcome else self.hands.readings()
        record = StepRecord(
            len(self.history),
            state_before,
            decision,
            req,
            outcome,
            look,
            next_state,
            pathological,
            expected,
            sensors,
            self.cell.d.time - self._sim_start,
            (time.perf_counter() - t0) * 1e3,
            0.0 if role is Role.END else self.last_look_ms,
        )
        self.history.append(record)
        self._check_end(decision)
        if self._pending_strategy is not None and role is not Role.END:
            self._swap_strategy()
        return record

    def _observation(
        self, look: LookResult, outcome: str, sensors: Mapping[str, float], tool: str
    ) -> Observation:
        config = self.cell.config
        planner = Planner(self.image, look) if self.image is not None else None
        return observation(look, outcome, sensors, tool, config.inner_half, config.robot.max_opening, planner)

    def _count(self, req: ActionRequest, outcome: ActionOutcome, tool_before: str) -> None:
        t = self.tally
        role = ACTIONS[req.kind].role
        if role is Role.TOOL_CHANGE:
            t.actions[Role.TOOL_CHANGE] += 1
        else:
            t.actions[req.kind] += 1
            t.actions[Role.TOOL_CHANGE] += tool_changes(tool_before, outcome.tool)
        if role is Role.ACQUISITION:
            t.pick_attempts += 1
            if outcome.event == PICKED:
                t.picks_ok += 1
        if outcome.event == PICKED:
            t.removed += 1
        if outcome.pathological in OBJECT_LOST:
            t.lost += 1
        if outcome.pathological in TOOL_LOST:
            t.tool_losses += 1
        t.failed_streak = t.failed_streak + 1 if outcome.pathological else 0
        t.max_failed_streak = max(t.max_failed_streak, t.failed_streak)

    def _stopped_state(self) -> str:
        for name, s in self.strategy.states.items():
            if s.kind == StateKind.STOPPED:
                return name
        return DEFAULT_STOPPED

    def _check_end(self, decision: Decision) -> None:
        s = self.strategy
        if ACTIONS[decision.request.kind].role is Role.END or s.is_terminal(self.engine.state):
            self.done = True
            if decision.state == s.goal:
                self.end_reason = f"goal {s.goal} reached"
            elif decision.transition is None:
                self.end_reason = f"stuck in {decision.state}: {decision.reason}"
            else:
                note = decision.transition.note or decision.transition.label
                self.end_reason = (
                    f"stopped in {decision.state} by transition {decision.transition.index} ({note})"
                )
                others = [a for a in decision.alternatives if not a.enabled]
                if others:  # what kept the other transitions from firing: objects and rules
                    self.end_reason += f"; {blocked(tuple(others))}"
        elif self.max_actions is not None and self.engine.counters["actions"] >= self.max_actions:
            self.done = True
            self.end_reason = f"action budget of {self.max_actions} spent in {self.engine.state}"

    # ------------------------------------------------------------------ runs

    def run(self, max_steps: int = 10_000) -> EpisodeSummary:
        while not self.done and len(self.history) < max_steps:
            self.step()
        return self.summary()

    @property
    def converged(self) -> bool:
        return self.done and self.end_reason.startswith("goal")

    def summary(self) -> EpisodeSummary:
        t = self.tally
        # Removals and losses are counted in the simulation (evaluation may use truth, control never does):
        # a pick can carry two objects, a push can knock one out of the tray unseen by the robot.
        in_bin = len(self.hands.binned_objects())
        in_tray = len(self.cell.objects_in_tray())
        return EpisodeSummary(
            scene=self.scene.name,
            strategy=self.strategy.name,
            seed=self.seed,
            converged=self.converged,
            final_state=self.engine.state,
            last_scene_state=self.look.state.value if self.look else None,
            why=self.end_reason or "still running",
            actions={k: int(t.actions.get(k, 0)) for k in summary_actions()},
            objects=len(self.cell.objects),
            objects_removed=in_bin,
            objects_lost=len(self.cell.objects) - in_bin - in_tray,
            tool_losses=t.tool_losses,
            pathological=dict(sorted(t.pathological.items())),
            states_visited=dict(sorted(t.states.items())),
            scene_states_seen=dict(sorted(t.scene_states.items())),
            pick_attempts=t.pick_attempts,
            picks_succeeded=t.picks_ok,
            max_consecutive_failures=t.max_failed_streak,
            steps=len(self.history),
            sim_seconds=round(self.cell.d.time - self._sim_start, 3),
            wall_seconds=round(self._wall, 3),
            truth=TruthCounts(objects_in_bin=in_bin, objects_in_tray=in_tray),
            robot=RobotCounts(objects_picked=t.removed, objects_reported_lost=t.lost),
        )

    # ------------------------------------------------------------------ timeline

    def snapshot(self) -> Snapshot:
        return Snapshot(
            len(self.history),
            tuple(self.history),
            self.cell.snapshot(),
            self.engine.snapshot(),
            self.hands.snapshot(),
            self.look,
            self.image,
            self._light(self.obs),
            copy.deepcopy(self.tally),
            self.done,
            self.end_reason,
            self.cell.d.time,
        )

    @staticmethod
    def _light(obs: Observation) -> Observation:
        """`obs` with a planner that has built nothing yet (a snapshot kept per step must stay small)."""
        return obs if obs.planner is None else replace(obs, planner=obs.planner.forgetful())

    def restore(self, snap: Snapshot) -> None:
        """Return to `snap`: its history replaces the episode's (the steps after it are dropped, those
        before it come back even when an earlier snapshot was restored in between), so the run goes on from
        there (a fork) exactly as it went on from the snapshot the first time."""
        self.cell.restore(snap.cell)
        self.engine.restore(snap.engine)
        self.hands.restore(snap.hands)
        self.look, self.image, self.obs = snap.look, snap.image, snap.obs
        self.tally = copy.deepcopy(snap.tally)
        self.done, self.end_reason = snap.done, snap.end_reason
        self.history = list(snap.history)

    def set_strategy(self, strategy: Strategy) -> None:
        """Swap the strategy in at the next Look (the automaton restarts from its initial state)."""
        self._pending_strategy = strategy
        if self.engine.state == self.strategy.initial and not self.history:
            self._swap_strategy()

    def _swap_strategy(self) -> None:
        assert self._pending_strategy is not None
        new = self._pending_strategy
        self._pending_strategy = None
        self.strategy = new
        self.engine = Engine(new, seed=self.seed)
        self.hands.set_params(new.params)
