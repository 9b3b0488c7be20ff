"""The verifier: the paper's convergence argument, checked on a strategy's transition graph.

Tsikos & Bajcsy: with finitely many sensors and actions and a reachable, measurable goal, a strategy
converges when "the goal state is reachable, and the state transition diagram does not contain deadlock
states, or cycles".
Checks (an edge is (transition, one of its outcomes)):

names
    Every state, action, rule and guard input named exists (the loader enforces this for files; strategies
    built in code are checked here too).
reachable
    Every state is reachable from the initial state.
deadlock
    No non-terminal state lacks an outgoing transition; this includes every pathological state an action can
    produce without a recovery transition. Terminal: stopped states, and the goal when it has no transitions.
goal
    The goal is reachable from every non-terminal state, except the *fatal* pathological states, whose only
    transitions are stops (e.g. sensor_damaged -> stop).
cycles
    After removing the progress edges (a pick reaching a scene state or losing the object away from the
    workspace removes a vertex of the on-top-of digraph, and there are finitely many) and the bounded edges
    (a guard bounding a counter from above, see `Guard.bounded_counters`; every pick and push when rule 1 is
    on; shakes in AMBIGUOUS / UNSTABLE under rules 5 / 6), the graph must be acyclic. The argument is
    syntactic, as the paper's is: it trusts the counters and rules to bound what they name.
fallback (warning only)
    Every non-terminal state has a transition that cannot be disabled (no guard, no target to lack). Without
    one the engine may find nothing enabled at run time and stop (fatally).
shakes (warning only)
    Every shake that can fire again (its source is reachable from its outcomes) is bounded by its guard or
    by rule 5 / 6. The cycle check may count such a loop as broken by rule 1 on its picks, but rule 1
    recognises an object by where it lies and a shake moves the objects: only the action budget stops it.
"""

from __future__ import annotations

import sys
from collections import deque
from dataclasses import dataclass, field

import networkx as nx

from heapseg.control.catalogue import ACTIONS
from heapseg.control.guards import Call, GuardError, Name, Namespace, leaves, name_type
from heapseg.control.loader import load_strategy
from heapseg.control.model import Strategy, Transition
from heapseg.control.rules import RULES
from heapseg.control.vocabulary import KINDS, PERCEIVED, REGION_FUNCTIONS, StateKind
from heapseg.errors import StrategyError
from heapseg.vocabulary import Pathological, Role


@dataclass(frozen=True)
class Check:
    name: str
    ok: bool
    summary: str
    details: tuple[str, ...] = ()
    warning: bool = False
    """A warning does not fail the report."""


@dataclass(frozen=True)
class VerifyReport:
    strategy: str
    path: str
    checks: tuple[Check, ...]
    cycles: tuple[tuple[str, ...], ...]
    """Each unbounded cycle as ``('A -shake-> B', 'B -look-> A')``."""
    states: tuple[tuple[str, str], ...]
    """(name, kind) of every state."""
    fatal: tuple[str, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return all(c.ok or c.warning for c in self.checks)

    def check(self, name: str) -> Check:
        return next(c for c in self.checks if c.name == name)

    def format(self) -> str:
        lines = [f"strategy {self.strategy} ({self.path})"]
        for c in self.checks:
            mark = "ok  " if c.ok else ("WARN" if c.warning else "FAIL")
            lines.append(f"  [{mark}] {c.name}: {c.summary}")
            lines += [f"         {d}" for d in c.details]
        by_kind: dict[str, list[str]] = {}
        for name, kind in self.states:
            by_kind.setdefault(kind, []).append(name)
        lines.append("  states:")
        for kind in KINDS:
            if kind in by_kind:
                lines.append(f"    {kind}: {', '.join(by_kind[kind])}")
        if self.fatal:
            lines.append(f"  fatal (stop only): {', '.join(self.fatal)}")
        lines.append("verified: ok" if self.ok else "verified: FAILED")
        return "\n".join(lines)


def _edge(t: Transition, target: str) -> str:
    return f"{t.source} -{t.action}-> {target}"


def _names_check(s: Strategy) -> Check:
    problems: list[str] = []
    for name, spec in s.states.items():
        if spec.kind not in KINDS:
            problems.append(f"state {name}: unknown kind {spec.kind!r}")
    for what, name in (("initial", s.initial), ("goal", s.goal)):
        if name not in s.states:
            problems.append(f"{what}: unknown state {name!r}")
    if s.initial in s.states and s.states[s.initial].kind != StateKind.START:
        problems.append(f"initial: {s.initial} has kind {s.states[s.initial].kind}, not start")
    for rule in s.rules:
        if rule not in RULES:
            problems.append(f"rules: unknown rule {rule!r}")
    ns = Namespace(frozenset(s.states), s.params)
    for t in s.transitions:
        where = f"{t.field or f'transition {t.index}'}"
        if t.action not in ACTIONS:
            problems.append(f"{where}: unknown action {t.action!r}")
        for name in (t.source, *t.targets):
            if name not in s.states:
                problems.append(f"{where}: unknown state {name!r}")
        if t.when is not None:
            for leaf in leaves(t.when.tree):
                try:
                    if isinstance(leaf, Name):
                        name_type(leaf.parts, ns, leaf.col)
                    elif isinstance(leaf, Call) and leaf.func not in REGION_FUNCTIONS:
                        raise GuardError(f"unknown function {leaf.func!r}")
                except GuardError as exc:
                    problems.append(f"{where}.when: {exc.message}")
    return Check(
        "names",
        not problems,
        "all names known" if not problems else f"{len(problems)} unknown",
        tuple(problems),
    )


def _reach(start: str, adj: dict[str, set[str]]) -> set[str]:
    seen = {start}
    todo = deque([start])
    while todo:
        for nxt in adj.get(todo.popleft(), ()):
            if nxt not in seen:
                seen.add(nxt)
                todo.append(nxt)
    return seen


def _bounded(s: Strategy, t: Transition) -> str:
    """Why `t` is bounded ('' when it is not): a guard bounding a counter, or an enabled rule its action
    consults (rule 1 bounds targeted actions, rules 5 and 6 shakes in AMBIGUOUS and UNSTABLE)."""
    if t.when is not None and (counters := t.when.bounded_counters()):
        return "guard bounds " + ", ".join(f"counters.{c}" for c in sorted(counters))
    spec = ACTIONS.get(t.action)
    if spec is None:
        return ""
    for name, rule in RULES.items():
        if rule.bounds is None or name not in spec.rules or not s.rule(name):
            continue
        if rule.bounds(t.source, spec.role, spec.targeted):
            return f"rule {rule.number}"
    return ""


def _progress(s: Strategy, t: Transition, target: str) -> bool:
    """An acquisition that reaches a scene state, or loses its object away from the workspace, removes a
    vertex of the on-top-of digraph."""
    kind = s.states[target].kind if target in s.states else ""
    spec = ACTIONS.get(t.action)
    if spec is None or spec.role is not Role.ACQUISITION:
        return False
    return kind in PERCEIVED or target == Pathological.LOST_OBJECT_AWAY_FROM_WORKSPACE


def _unconditional(s: Strategy, t: Transition) -> bool:
    """No guard, no target to lack, no rule to disable it."""
    if t.when is not None or t.action not in ACTIONS or ACTIONS[t.action].targeted:
        return False
    return not _bounded(s, t)


def _budget(s: Strategy) -> str:
    """The guard of a stop on the action counter (the action budget), '' when the strategy has none."""
    for t in s.transitions:
        if t.when is None or t.action not in ACTIONS or ACTIONS[t.action].role is not Role.END:
            continue
        if any(
            isinstance(leaf, Name) and leaf.parts == ("counters", "actions") for leaf in leaves(t.when.tree)
        ):
            return t.when.text
    return ""


def _shakes_check(s: Strategy, terminal: set[str]) -> Check:
    """Shakes on a cycle that neither a guard nor rule 5 / 6 bounds (see the module's docstring)."""
    graph = nx.DiGraph()
    for t in s.transitions:
        graph.add_edges_from((t.source, target) for target in t.targets if target not in terminal)
    budget = _budget(s)
    stops = (
        f"only the action budget ({budget}) stops it" if budget else "nothing stops it: the run may not end"
    )
    weak = []
    for t in s.transitions:
        spec = ACTIONS.get(t.action)
        if spec is None or spec.role is not Role.GLOBAL_DISPLACEMENT or _bounded(s, t):
            continue
        again = any(x == t.source or (x in graph and nx.has_path(graph, x, t.source)) for x in t.targets)
        if again:
            where = t.field + (f" (line {t.line})" if t.line else "")
            weak.append(f"{where}: {t.action} from {t.source} has no guard on a counter and no rule: {stops}")
    return Check(
        "shakes",
        not weak,
        "every repeatable shake is bounded by a guard or a rule"
        if not weak
        else f"{len(weak)} shake(s) bounded " + ("only by the action budget" if budget else "by nothing"),
        tuple(weak),
        warning=True,
    )


def verify(strategy: Strategy) -> VerifyReport:
    """Check a strategy; never raises for a bad strategy, reports instead."""
    s = strategy
    names = _names_check(s)
    adj: dict[str, set[str]] = {name: set() for name in s.states}
    radj: dict[str, set[str]] = {name: set() for name in s.states}
    for t in s.transitions:
        for target in t.targets:
            adj.setdefault(t.source, set()).add(target)
            radj.setdefault(target, set()).add(t.source)
    terminal = {n for n in s.states if s.is_terminal(n)}
    checks = [names]

    reached = _reach(s.initial, adj) if s.initial in s.states else set()
    unreachable = [n for n in s.states if n not in reached]
    checks.append(
        Check(
            "reachable",
            not unreachable,
            "every state is reachable from " + s.initial
            if not unreachable
            else f"unreachable from {s.initial}: {', '.join(unreachable)}",
        )
    )

    dead = []
    for n in s.states:
        if n not in terminal and not s.outgoing(n):
            sources = sorted({_edge(t, n) for t in s.transitions if n in t.targets})
            dead.append(
                f"{n}: no outgoing transition" + (f" (reached by {'; '.join(sources)})" if sources else "")
            )
    checks.append(
        Check(
            "deadlock",
            not dead,
            "no deadlock state" if not dead else f"{len(dead)} deadlock states",
            tuple(dead),
        )
    )

    fatal = tuple(
        n
        for n in s.states
        if s.states[n].kind == StateKind.PATHOLOGICAL
        and s.outgoing(n)
        and all(t.action in ACTIONS and ACTIONS[t.action].role is Role.END for t in s.outgoing(n))
    )
    to_goal = _reach(s.goal, radj) if s.goal in s.states else set()
    stuck = [n for n in s.states if n not in terminal and n not in fatal and n not in to_goal]
    checks.append(
        Check(
            "goal",
            not stuck,
            f"{s.goal} is reachable from every non-terminal state"
            if not stuck
            else f"{s.goal} is unreachable from: {', '.join(stuck)}",
        )
    )

    graph: nx.MultiDiGraph = nx.MultiDiGraph()
    for t in s.transitions:
        why = _bounded(s, t)
        for target in t.targets:
            if target in terminal or t.source in terminal:
                continue
            if _progress(s, t, target):
                continue
            if why:
                continue
            graph.add_edge(t.source, target, label=_edge(t, target))
    cycles: list[tuple[str, ...]] = []
    loops: list[str] = []
    for comp in nx.strongly_connected_components(graph):
        sub = graph.subgraph(comp)
        if len(comp) == 1 and not any(u == v for u, v in sub.edges()):
            continue
        cyc = nx.find_cycle(sub, source=min(comp))
        cycles.append(tuple(sub.edges[u, v, k]["label"] for u, v, k in cyc))
        order = [n for n in s.states if n in comp]
        loops.append(f"among {', '.join(order)}: e.g. " + ", ".join(cycles[-1]))
    cycles.sort()
    loops.sort()
    checks.append(
        Check(
            "cycles",
            not cycles,
            "every cycle is broken by progress or a bound"
            if not cycles
            else f"{len(cycles)} unbounded cycle(s), not broken by progress, a counter or a rule",
            tuple(loops),
        )
    )

    weak = [
        n
        for n in s.states
        if n not in terminal and s.outgoing(n) and not any(_unconditional(s, t) for t in s.outgoing(n))
    ]
    checks.append(
        Check(
            "fallback",
            not weak,
            "every state has an unconditional transition"
            if not weak
            else "nothing may be enabled at run time in: " + ", ".join(weak),
            warning=True,
        )
    )
    checks.append(_shakes_check(s, terminal))
    return VerifyReport(
        s.name,
        s.path,
        tuple(checks),
        tuple(cycles),
        tuple((n, spec.kind) for n, spec in s.states.items()),
        fatal,
    )


def verify_command(path: str) -> int:
    """``heapseg verify FILE``: 0 when every check passes, 1 when one fails, 2 for a bad file."""
    try:
        strategy = load_strategy(path)
    except StrategyError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    report = verify(strategy)
    print(report.format())
    return 0 if report.ok else 1
