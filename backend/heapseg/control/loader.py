"""The one loader of strategy files: YAML -> plain data with line marks -> JSON Schema -> `Strategy`.

Every problem (unreadable file, YAML syntax, schema violation, unknown state/action/rule/input name, bad
guard) is a `StrategyError` naming the file, the line and the field, e.g. ``line 12, transitions[3].when``.

States the loader adds (``declared=False``): the five scene states (a Look can perceive any of them; the one
named ``goal:`` has kind ``goal``), every pathological state some transition can lead to, the initial state
when not declared (kind ``start``), and ``STOPPED`` when the file stops without declaring a stopped state.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import jsonschema

from heapseg.control.catalogue import ACTIONS, default_targets
from heapseg.control.guards import GuardError, Namespace, parse_guard
from heapseg.control.guards.errors import shorten
from heapseg.control.model import StateSpec, Strategy, Transition, frozen_map
from heapseg.control.rules import RULES, RuleConfig
from heapseg.control.schema import FORMAT, validator
from heapseg.control.vocabulary import (
    DEFAULT_STOPPED,
    PATHOLOGICAL_STATES,
    PERCEIVED,
    SCENE_STATES,
    StateKind,
)
from heapseg.errors import StrategyError
from heapseg.vocabulary import Role, SceneState
from heapseg.yamlfile import Lines, parse_yaml, read_text

PathT = tuple[str | int, ...]
GROUPS = ("@scene", "@pathological", "@any")


def field_name(path: Sequence[str | int]) -> str:
    """``('transitions', 3, 'when')`` -> ``transitions[3].when``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


class _Marks:
    """Line numbers (1-based) of every key and item of the document."""

    def __init__(self, path: str, lines: Lines) -> None:
        self.path = path
        self.lines = lines

    def where(self, at: Sequence[str | int]) -> str:
        at = tuple(at)
        for n in range(len(at), -1, -1):
            if at[:n] in self.lines:
                line = self.lines[at[:n]]
                return f"line {line}, {field_name(at)}" if at else f"line {line}"
        return field_name(at)

    def error(self, at: Sequence[str | int], message: str) -> StrategyError:
        return StrategyError(self.path, self.where(at), message)


def _named_states(source: Any) -> list[str]:
    """State names a transition's `from` lists explicitly (selectors such as "@any" name none)."""
    items = source if isinstance(source, list) else [source]
    return [x for x in items if isinstance(x, str) and not x.startswith("@")]


def _read(path: str, text: str) -> tuple[Any, _Marks]:
    data, lines = parse_yaml(text, path, StrategyError, lambda at, line: f"line {line}, {field_name(at)}")
    if not isinstance(data, dict):
        raise StrategyError(path, "line 1", "a strategy file must be a YAML mapping")
    return data, _Marks(path, lines)


def _schema_error(err: jsonschema.ValidationError, marks: _Marks) -> StrategyError:
    at = list(err.absolute_path)
    if err.validator == "additionalProperties" and isinstance(err.instance, dict):
        allowed = set(err.schema.get("properties", {}))
        extra = [k for k in err.instance if k not in allowed]
        if extra:
            key = extra[0]
            what = "field"
            if at == ["rules"]:
                what = "rule"
            elif at and at[-1] == "args" and len(at) >= 2:
                what = "argument"
            close = difflib.get_close_matches(key, sorted(allowed), n=1)
            hint = (
                f"; did you mean {close[0]!r}?"
                if close
                else f"; allowed: {', '.join(sorted(allowed)) or 'none'}"
            )
            return marks.error([*at, key], f"unknown {what} {key!r}{hint}")
    if err.validator == "const" and at == ["format"]:
        return marks.error(at, f"format must be {FORMAT!r}, got {_shown(err.instance)}")
    return marks.error(at, _message(err))


_RANGE_WORDS = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}


def _shown(value: Any, width: int = 40) -> str:
    text = repr(value)
    return text if len(text) <= width else text[:width] + f"... ({len(text)} characters)"


def _message(err: jsonschema.ValidationError) -> str:
    """A schema violation in a reader's words, never echoing a huge value whole."""
    value, rule = err.instance, err.validator
    reason = err.schema.get("description") if isinstance(err.schema, dict) else None
    if rule in _RANGE_WORDS and isinstance(value, int | float) and not isinstance(value, bool):
        message = f"must be {_RANGE_WORDS[str(rule)]} {err.validator_value:g}, got {value:g}"
        return f"{message} ({reason})" if reason else message
    if rule == "maxLength" and isinstance(value, str):
        return f"too long: {len(value)} characters, at most {err.validator_value}"
    if rule == "maxItems" and isinstance(value, list):
        return f"too many items: {len(value)}, at most {err.validator_value}"
    if rule == "pattern" and isinstance(value, str):
        return f"{_shown(value)} is not a name" + (f" ({reason})" if reason else "")
    if rule == "type":
        return f"{_shown(value)} is not of type {err.validator_value!r}"
    message = err.message
    return message if len(message) <= 300 else message[:300] + "..."


def _validate(data: dict[str, Any], marks: _Marks) -> None:
    best = jsonschema.exceptions.best_match(validator().iter_errors(data))
    if best is not None:
        raise _schema_error(best, marks)


def _rules(data: Mapping[str, Any]) -> dict[str, RuleConfig]:
    out: dict[str, RuleConfig] = {}
    for name, spec in RULES.items():
        raw = data.get(name, False)
        if isinstance(raw, bool):
            enabled, given = raw, {}
        else:
            enabled, given = bool(raw.get("enabled", True)), {k: v for k, v in raw.items() if k != "enabled"}
        params = {**spec.params, **given}
        out[name] = RuleConfig(name, spec.number, enabled, frozen_map(params))
    return out


def _declared_states(data: Any, goal: str, marks: _Marks) -> dict[str, StateSpec]:
    entries: list[tuple[str, str, str, PathT]] = []
    if isinstance(data, list):
        names: set[str] = set()
        for i, item in enumerate(data):
            if item["name"] in names:
                raise marks.error(("states", i, "name"), f"state {item['name']!r} declared twice")
            names.add(item["name"])
            entries.append((item["name"], item["kind"], item.get("note", ""), ("states", i)))
    elif isinstance(data, dict):
        for name, value in data.items():
            kind, note = (value, "") if isinstance(value, str) else (value["kind"], value.get("note", ""))
            entries.append((name, kind, note, ("states", name)))
    out: dict[str, StateSpec] = {}
    for name, kind, note, at in entries:
        problem = ""
        if name in SCENE_STATES:
            want = (StateKind.GOAL if name == goal else StateKind.SCENE).value  # quoted as a file spells it
            if kind != want:
                role = "the goal" if want == StateKind.GOAL else "a scene state"
                problem = f"{name} is {role}: kind must be {want!r}"
        elif name in PATHOLOGICAL_STATES:
            if kind != StateKind.PATHOLOGICAL:
                problem = f"{name} is a pathological state: kind must be 'pathological'"
        elif kind in (*PERCEIVED, StateKind.PATHOLOGICAL):
            known = SCENE_STATES if kind in PERCEIVED else PATHOLOGICAL_STATES
            close = difflib.get_close_matches(name, list(known), n=1)
            hint = f"did you mean {close[0]!r}?" if close else f"known: {', '.join(known)}"
            problem = f"unknown {kind} state {name!r}; {hint}"
        if problem:
            raise marks.error(at, problem)
        out[name] = StateSpec(name, kind, note, True, marks.lines.get(at))
    return out


def _names(value: str | list[str]) -> list[str]:
    return [value] if isinstance(value, str) else list(value)


def _unknown_state(name: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, list(known), n=1)
    return f"unknown state {name!r}" + (f"; did you mean {close[0]!r}?" if close else "")


def parse_strategy(text: str, path: str = "<string>") -> Strategy:
    """Load a strategy from YAML text (`path` only names it in errors)."""
    data, marks = _read(path, text)
    _validate(data, marks)

    goal = data.get("goal", SceneState.EMPTY.value)
    if goal not in SCENE_STATES:
        raise marks.error(
            ["goal"], f"the goal must be a scene state ({', '.join(SCENE_STATES)}), got {goal!r}"
        )
    params = dict(data.get("params", {}))
    rules = _rules(data.get("rules", {}))
    states = _declared_states(data.get("states", []), goal, marks)
    for name in SCENE_STATES:
        if name not in states:
            kind = StateKind.GOAL if name == goal else StateKind.SCENE
            states[name] = StateSpec(name, kind.value, declared=False)
    initial = data["initial"]
    if initial not in states:
        if initial in PATHOLOGICAL_STATES:
            raise marks.error(
                ["initial"], f"the initial state must have kind 'start', {initial} is pathological"
            )
        named = {n for t in data["transitions"] for n in _named_states(t.get("from"))}
        if initial not in named:  # most likely a typo: the run would have nowhere to go from it
            near = difflib.get_close_matches(initial, sorted(named | set(states)), n=1)
            hint = f" (did you mean {near[0]}?)" if near else ""
            raise marks.error(
                ["initial"], f"the initial state {initial} is not declared and no transition leaves it{hint}"
            )
        line = marks.lines.get(("initial",))
        states[initial] = StateSpec(initial, StateKind.START.value, declared=False, line=line)
    elif states[initial].kind != StateKind.START:
        raise marks.error(
            ["initial"], f"the initial state must have kind 'start', {initial} is {states[initial].kind}"
        )
    raw_transitions: list[dict[str, Any]] = data["transitions"]
    if any(ACTIONS[t["action"]].role is Role.END for t in raw_transitions) and not any(
        s.kind == StateKind.STOPPED for s in states.values()
    ):
        states[DEFAULT_STOPPED] = StateSpec(DEFAULT_STOPPED, StateKind.STOPPED.value, declared=False)
    stopped = [s.name for s in states.values() if s.kind == StateKind.STOPPED]

    # Outcomes of every transition (explicit or default) join the state set before groups are expanded.
    outcomes: list[tuple[str, ...]] = []
    for i, raw in enumerate(raw_transitions):
        action = raw["action"]
        possible = default_targets(action, stopped[0] if stopped else DEFAULT_STOPPED)
        if ACTIONS[action].role is Role.END:
            possible = tuple(stopped)
        if "to" in raw:
            targets = tuple(dict.fromkeys(_names(raw["to"])))
            for name in targets:
                if name not in possible:
                    known = [*states, *PATHOLOGICAL_STATES]
                    msg = (
                        f"{action} cannot lead to {name!r}; its outcomes are {', '.join(possible)}"
                        if name in known
                        else _unknown_state(name, known)
                    )
                    raise marks.error(("transitions", i, "to"), msg)
        else:
            targets = possible
        outcomes.append(targets)
        for name in targets:
            if name not in states:
                states[name] = StateSpec(name, StateKind.PATHOLOGICAL.value, declared=False)

    groups: dict[str, list[str]] = {
        "@scene": [s for s in SCENE_STATES if s != goal],
        "@pathological": [s for s in PATHOLOGICAL_STATES if s in states],
    }
    groups["@any"] = groups["@scene"] + groups["@pathological"]
    ns = Namespace(frozenset(states), frozen_map(params))
    transitions: list[Transition] = []
    for i, raw in enumerate(raw_transitions):
        action = raw["action"]
        at: PathT = ("transitions", i)
        sources: list[str] = []
        for name in _names(raw["from"]):
            if name.startswith("@"):
                if name not in groups:
                    raise marks.error((*at, "from"), f"unknown group {name!r}; groups: {', '.join(GROUPS)}")
                sources += groups[name]
            elif name not in states:
                raise marks.error((*at, "from"), _unknown_state(name, list(states)))
            else:
                sources.append(name)
        guard = None
        if "when" in raw:
            try:
                guard = parse_guard(raw["when"], ns)
            except GuardError as exc:
                shown = shorten(str(raw["when"]), 60)  # a guard may be 1000 characters long
                raise marks.error((*at, "when"), f"bad guard {shown!r}: {exc}") from None
        for source in dict.fromkeys(sources):
            if states[source].kind == StateKind.STOPPED:
                raise marks.error((*at, "from"), f"{source} is a stopped state: nothing can follow it")
            spec = ACTIONS[action]
            for rule in RULES.values():
                needed = rule.required_for is not None and rule.required_for(source, spec.role)
                if needed and rule.name in spec.rules and not rules[rule.name].enabled:
                    raise marks.error(
                        (*at, "from"), f"a {action} from {source} needs rule {rule.name} (rule {rule.number})"
                    )
            transitions.append(
                Transition(
                    index=len(transitions),
                    source=source,
                    action=action,
                    args=frozen_map(raw.get("args", {})),
                    when=guard,
                    priority=float(raw.get("priority", 0)),
                    targets=outcomes[i],
                    explicit_to="to" in raw,
                    note=raw.get("note", ""),
                    line=marks.lines.get(at),
                    field=field_name(at),
                )
            )
    assert all(a in ACTIONS for a in (t.action for t in transitions))
    return Strategy(
        path=path,
        name=data["name"],
        description=data.get("description", ""),
        initial=initial,
        goal=goal,
        choice=data.get("choice", "priority"),
        seed=int(data.get("seed", 0)),
        params=frozen_map(params),
        rules=frozen_map(rules),
        states=frozen_map(states),
        transitions=tuple(transitions),
    )


def load_strategy(path: str | Path) -> Strategy:
    """Load and check a ``heapseg-strategy/1`` file; raises `StrategyError`."""
    name = str(path)
    return parse_strategy(read_text(path, StrategyError), name)
