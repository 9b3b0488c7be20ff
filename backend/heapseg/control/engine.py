"""The automaton engine: in a state, given an observation, choose a transition and resolve its action.

A run, as the runner drives it::

    engine = Engine(strategy, seed)
    obs = Observation.initial()
    while not strategy.is_terminal(engine.state):
        decision = engine.decide(obs)            # transition + ActionRequest + why
        ...execute decision.request; Look again (unless it was a stop); detect pathological states...
        engine.advance(decision, next_state, obs)  # obs: the new Look, outcome, sensors, tool

`decide` evaluates the guard of every outgoing transition of the current state (recording the values it
read), then the rules that choose between actions (`heapseg.control.rules.gates`): first those that say what
the scene allows now (rules 5 and 6: shake before local displacement in AMBIGUOUS / UNSTABLE, at most
``max_shakes``), then those that rank what is left (rule 3: a pick beats a push). Each rule acts on the
kinds that consult it (`heapseg.control.catalogue`). A transition's target and tool (rules 1, 2, 4, 7-10, in
`heapseg.control.resolve`) are resolved when the choice or a gate needs to know whether it is enabled.
Among the enabled transitions, ``choice: priority`` takes the highest priority, then file order (what lies
below the one it takes is not resolved: "not weighed"); ``choice: random`` resolves them all and draws
uniformly with the engine's seeded generator. When nothing is enabled the decision has no transition and
asks for a stop (fatal unless at the goal); the verifier warns about states where this can happen.

Counter semantics are in `heapseg.control.vocabulary.COUNTERS`; which counter an action moves, and whether it
breaks a run of shakes, its catalogue entry says (its `counter` and its role).
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable

from heapseg.control.catalogue import ACTIONS
from heapseg.control.diagram import Diagram, diagram
from heapseg.control.engine_state import EngineState
from heapseg.control.guards import GuardEvalError, Value
from heapseg.control.memory import Context, LastAction
from heapseg.control.model import (
    ActionRequest,
    Alternative,
    Decision,
    Observation,
    RegionInfo,
    Strategy,
    Transition,
    frozen_map,
)
from heapseg.control.resolve import request_for, resolve
from heapseg.control.rules import RULES, RuleConfig, RuleSpec
from heapseg.control.rules.spec import Gate
from heapseg.control.rules.targets import same_object_tolerance
from heapseg.control.vocabulary import COUNTERS, PERCEIVED, StateKind
from heapseg.vocabulary import ActionKind, Pathological, Role, Tool

Resolved = tuple[ActionRequest | None, str]
"""A transition's request, or None and why it cannot be made."""


def blocked(alternatives: tuple[Alternative, ...]) -> str:
    """Why each disabled alternative is disabled, one clause each (the transition's label, the reason); those
    not weighed are left out."""
    reasons = [f"{a.label}: {a.reason}" for a in alternatives if a.weighed and not a.enabled]
    return "; ".join(reasons) if reasons else "no outgoing transition"


class EngineError(ValueError):
    """The runner asked the engine something impossible (an unknown state, a foreign decision)."""


class _Inputs:
    """Guard inputs in one situation."""

    def __init__(self, engine: Engine, obs: Observation) -> None:
        self.engine = engine
        self.obs = obs

    def value(self, parts: tuple[str, ...]) -> Value:
        e, obs = self.engine, self.obs
        root = parts[0]
        if root == "scene":
            return obs.scene or "none"
        if root == "previous_scene":
            return e.previous_scene or "none"
        if root == "state":
            return e.state
        if root == "outcome":
            return obs.outcome
        if root == "tool":
            return obs.tool
        if root == "counters":
            if parts[1] == "visits":
                return e.visits.get(parts[2], 0)
            return e.counters[parts[1]]
        if root == "sensor":
            return float(obs.sensors.get(parts[1], math.nan))
        if root == "params":
            return e.strategy.params[parts[1]]
        if root == "rules":
            return e.strategy.rules[parts[1]].params[parts[2]]
        raise GuardEvalError(f"unknown name {'.'.join(parts)!r}")

    def count(self, func: str, shape: str | None) -> int:
        regions = [r for r in self.obs.regions if shape is None or r.shape == shape]
        if func == "regions":
            return len(regions)
        return sum(1 for r in regions if getattr(r, func))


class _Alt:
    """One outgoing transition while the engine decides (a `heapseg.control.rules.spec.Candidate`). Its
    request is resolved the first time someone asks whether it is enabled: a pick or a push costs the
    planners milliseconds, and a transition a gate disables, or one below the priority that fires, is
    never asked."""

    def __init__(self, t: Transition, resolve_request: Callable[[Transition], Resolved]) -> None:
        self.t = t
        self.kind = t.action
        self.role = ACTIONS[t.action].role
        self.reason = ""
        self.reads: dict[str, Value] = {}
        self.request: ActionRequest | None = None
        self._resolve = resolve_request

    @property
    def enabled(self) -> bool:
        """Its guard holds, no gate disabled it, and its request resolves (resolved now if not yet)."""
        if not self.reason and self.request is None:
            self.request, why = self._resolve(self.t)
            if self.request is None:
                self.reason = why
        return not self.reason

    @property
    def possible(self) -> bool:
        """Not known to be disabled (its request perhaps not resolved yet)."""
        return not self.reason

    @property
    def weighed(self) -> bool:
        """Whether it is known to be enabled or not."""
        return bool(self.reason) or self.request is not None

    def disable(self, reason: str) -> None:
        self.reason = reason

    def freeze(self, fired: _Alt | None) -> Alternative:
        if not self.weighed:
            assert fired is not None  # only a priority choice leaves some unweighed, below the one it took
            why = f"not weighed: {fired.t.label} fired first (priority {fired.t.priority:g})"
            return Alternative(self.t.index, self.t.label, False, why, frozen_map(self.reads), None, False)
        return Alternative(
            self.t.index, self.t.label, self.enabled, self.reason, frozen_map(self.reads), self.request
        )


class Engine:
    """Runs one strategy. Not thread-safe; one engine per run."""

    def __init__(self, strategy: Strategy, seed: int | None = None) -> None:
        self.strategy = strategy
        self.seed = strategy.seed if seed is None else seed
        self._rng = random.Random(self.seed)
        self.state = strategy.initial
        self.step = 0
        self.counters: dict[str, int] = dict.fromkeys(COUNTERS, 0)
        self.visits: dict[str, int] = {strategy.initial: 1}
        self.scene: str | None = None
        self.previous_scene: str | None = None
        self._last: LastAction | None = None
        self._failed_picks: list[LastAction] = []
        self._failed_pushes: list[LastAction] = []
        self._last_tool: str | None = None

    # ------------------------------------------------------------ deciding

    def _context(self) -> Context:
        return Context(
            self.state,
            self.counters["repeats"],
            self._last,
            self._last_tool,
            tuple(self._failed_picks),
            tuple(self._failed_pushes),
        )

    def manual_request(self, action: str, obs: Observation, region: RegionInfo | None) -> ActionRequest:
        """A user's `action` (on `region` for pick and push) made as this strategy makes its own: tools by
        rules 9 and 10, contact points, its parameters; marked manual."""
        return request_for(action, {}, self.strategy, obs, self._context(), region, ("manual",))

    def decide(self, obs: Observation) -> Decision:
        """Choose among the current state's transitions; `obs` is the latest observation."""
        strategy = self.strategy
        inputs = _Inputs(self, obs)
        ctx = self._context()
        alts = [_Alt(t, lambda t: resolve(t, strategy, obs, ctx)) for t in strategy.outgoing(self.state)]
        for alt in alts:
            if alt.t.when is not None:
                try:
                    ok, alt.reads = alt.t.when.evaluate(inputs)
                except GuardEvalError as exc:
                    alt.reason = f"guard failed: {exc}"
                    continue
                if not ok:
                    alt.reason = "guard is false"
        self._gate(alts, lambda rule: rule.allow)
        self._gate(alts, lambda rule: rule.prioritise)
        chosen: _Alt | None
        if strategy.choice == "random":
            enabled = [a for a in alts if a.enabled]
            if len(enabled) > 1:
                chosen = enabled[self._rng.randrange(len(enabled))]
            else:
                chosen = enabled[0] if enabled else None
            reason = f"random choice among {len(enabled)} enabled (seed {self.seed})"
        else:  # the first enabled by priority, then file order: those below it are not resolved
            by_priority = sorted(alts, key=lambda a: (-a.t.priority, a.t.index))
            chosen = next((a for a in by_priority if a.enabled), None)
            unweighed = sum(not a.weighed for a in alts)
            below = f"; {unweighed} below it not weighed" if unweighed else ""
            reason = f"highest priority ({chosen.t.priority:g}) enabled{below}" if chosen else ""
        frozen = tuple(a.freeze(chosen) for a in alts)
        if chosen is None:
            return Decision(
                self.step,
                self.state,
                None,
                ActionRequest(ActionKind.STOP, notes=("no enabled transition",)),
                frozen_map(),
                frozen,
                "none",
                f"no transition out of {self.state} is enabled: stop ({blocked(frozen)})",
            )
        assert chosen.request is not None
        return Decision(
            self.step,
            self.state,
            chosen.t,
            chosen.request,
            frozen_map(chosen.reads),
            frozen,
            strategy.choice,
            reason,
        )

    def _gate(self, alts: list[_Alt], hook: Callable[[RuleSpec], Gate | None]) -> None:
        """Apply one kind of gate of every enabled rule, in the paper's order, to the alternatives of the
        kinds that consult it."""
        for name, rule in RULES.items():
            gate = hook(rule)
            cfg: RuleConfig | None = self.strategy.rule(name)
            if gate is None or cfg is None:
                continue
            gate(cfg, self.state, self.counters, [a for a in alts if name in ACTIONS[a.kind].rules])

    # ------------------------------------------------------------ advancing

    def advance(self, decision: Decision, next_state: str, obs: Observation) -> bool:
        """Enter `next_state` after executing `decision`; `obs` is what the runner saw afterwards.

        Returns whether `next_state` was among the transition's targets (the runner may log a surprise).
        """
        strategy = self.strategy
        if next_state not in strategy.states:
            raise EngineError(f"unknown state {next_state!r}")
        if decision.state != self.state or decision.step != self.step:
            raise EngineError(f"decision of step {decision.step} in {decision.state} is not the current one")
        req = decision.request
        kind = req.kind
        spec = ACTIONS[kind]
        c = self.counters
        c["actions"] += 1
        if spec.counter is not None:
            c[spec.counter] += 1
        if spec.role is Role.GLOBAL_DISPLACEMENT:
            c["shakes"] += 1
            c["shakes_unchanged"] += 1
        elif spec.role.moves_robot:
            c["shakes"] = 0
        if spec.role in (Role.ACQUISITION, Role.LOCAL_DISPLACEMENT) and obs.scene not in (None, self.scene):
            c["shakes_unchanged"] = 0  # the Look after it shows another scene state
        if spec.role.moves_robot:
            current = LastAction(kind, req.target_region, req.target_centroid, req.tool)
            same = self._same(current, same_object_tolerance(strategy.rules))
            c["repeats"] = c["repeats"] + 1 if same else 1
            self._last = current
            failed = next_state in spec.failures
            if spec.role is Role.ACQUISITION:
                self._failed_picks = [*self._failed_picks, current] if failed else []
                if not failed:  # the object is gone: a pick where it lay is on the one beneath (rule 1)
                    c["repeats"] = 0
            elif spec.role is Role.LOCAL_DISPLACEMENT:
                self._failed_pushes = [*self._failed_pushes, current] if failed else []
            if spec.role is Role.LOCAL_DISPLACEMENT and not failed and current.centroid is not None:
                # The object was moved: a pick that failed on it where it lay may not fail where it lies now.
                self._failed_picks = [f for f in self._failed_picks if not self._near(f, current, strategy)]
            if req.tool not in (None, Tool.GRIPPER) and "tool" in spec.args:
                self._last_tool = req.tool  # a tool from the rack: what get_tool(auto) fetches again
        kind_next = strategy.states[next_state].kind
        if kind_next == StateKind.PATHOLOGICAL:
            c["failures"] += 1
        elif kind_next in PERCEIVED:
            c["failures"] = 0
        if next_state == Pathological.LOST_OBJECT_AWAY_FROM_WORKSPACE:
            c["lost"] += 1
        self.visits[next_state] = self.visits.get(next_state, 0) + 1
        if obs.scene is not None and spec.role is not Role.END:
            self.previous_scene, self.scene = self.scene, obs.scene
        self.state = next_state
        self.step += 1
        if decision.transition is None:
            return strategy.states[next_state].kind == StateKind.STOPPED
        return next_state in decision.transition.targets

    @staticmethod
    def _near(a: LastAction, b: LastAction, strategy: Strategy) -> bool:
        if a.centroid is None or b.centroid is None:
            return a.target == b.target
        return math.dist(a.centroid, b.centroid) <= same_object_tolerance(strategy.rules)

    def _same(self, current: LastAction, tolerance: float) -> bool:
        last = self._last
        if last is None or last.kind != current.kind:
            return False
        if current.target is None and last.target is None:
            return True
        if current.centroid is not None and last.centroid is not None:
            return math.dist(current.centroid, last.centroid) <= tolerance
        return current.target == last.target

    # ------------------------------------------------------------ timeline

    def snapshot(self) -> EngineState:
        """The engine's whole state, to `restore` later."""
        return EngineState(
            self.state,
            self.step,
            frozen_map(self.counters),
            frozen_map(self.visits),
            self.scene,
            self.previous_scene,
            self._last,
            tuple(self._failed_picks),
            tuple(self._failed_pushes),
            self._last_tool,
            self._rng.getstate(),
        )

    def restore(self, snap: EngineState) -> None:
        """Return to a `snapshot`."""
        if snap.state not in self.strategy.states:
            raise EngineError(f"unknown state {snap.state!r}")
        self.state = snap.state
        self.step = snap.step
        self.counters = {k: int(snap.counters.get(k, 0)) for k in COUNTERS}
        self.visits = dict(snap.visits)
        self.scene = snap.scene
        self.previous_scene = snap.previous_scene
        self._last = snap.last
        self._failed_picks = list(snap.failed_picks)
        self._failed_pushes = list(snap.failed_pushes)
        self._last_tool = snap.last_tool
        self._rng.setstate(snap.rng)

    def diagram(self) -> Diagram:
        """The strategy's automaton with the current state marked active."""
        return diagram(self.strategy, self.state)
