"""Hypothesis strategies for strategy files as an attacker or a careless user writes them.

The shipped strategies, mutated: a few of their values replaced by hostile ones (numbers past every range,
NaN, huge integers, names with separators or control characters, lists where names go), keys added where
they do not belong, or whole sections swapped; then as YAML text with the issue's constructs spliced in;
then raw bytes. `numeric_mutants` only touches the numbers an episode acts on (for `heapseg run`).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import yaml
from hypothesis import strategies as st

from .scenes import HOSTILE, HOSTILE_NUMBERS, SPLICES

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = [yaml.safe_load(p.read_text()) for p in sorted((ROOT / "strategies").glob("*.yaml"))]
MINIMAL: dict[str, Any] = {
    "format": "heapseg-strategy/1",
    "name": "minimal",
    "initial": "START",
    "transitions": [
        {"from": "START", "action": "look"},
        {"from": "@scene", "action": "shake", "args": {"duration": 0.5}},
        {"from": "EMPTY", "action": "stop"},
    ],
}
NAMES = ["START", "EMPTY", "AMBIGUOUS", "sensor_damaged", "@any", "@scene", "@nope", "STOPPED", "START\n",
         "look", "pick", "shake", "push", "stop", "get_tool", "1", "x" * 100, "a b", "../x"]  # fmt: skip
BENIGN: st.SearchStrategy[Any] = st.sampled_from(
    [0, 1, 2, 5, 0.01, 0.5, 3.0, True, False, "START", "EMPTY", "@scene", "look", "topmost", "auto", "x"]
)
"""Values that are often still valid where they land: the verifier then has a strategy to check."""
VALUES: st.SearchStrategy[Any] = st.one_of(
    BENIGN,
    BENIGN,
    HOSTILE,
    st.sampled_from(NAMES),
    st.lists(st.sampled_from(NAMES), max_size=4),
    st.sampled_from(
        [{"kind": "start"}, {"enabled": False, "x": 10**6}, {"duration": 1e12}, {"tool": "auto"}]
    ),
)


def _paths(doc: Any, at: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every place in `doc` a value sits (mapping values and list items), shallow ones first."""
    out: list[tuple[Any, ...]] = []
    items = doc.items() if isinstance(doc, dict) else enumerate(doc) if isinstance(doc, list) else ()
    for k, v in items:
        out.append((*at, k))
        out += _paths(v, (*at, k))
    return out


def _set(doc: Any, path: tuple[Any, ...], value: Any) -> None:
    for k in path[:-1]:
        doc = doc[k]
    doc[path[-1]] = value


@st.composite
def strategy_documents(draw: st.DrawFn) -> dict[str, Any]:
    """A shipped (or minimal) strategy with one to three places mutated (most often one)."""
    doc = copy.deepcopy(draw(st.sampled_from([*SHIPPED, MINIMAL])))
    for _ in range(draw(st.sampled_from([1, 1, 1, 2, 3]))):
        paths = _paths(doc)
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        how = draw(st.sampled_from(["value", "value", "value", "key", "drop"]))
        parent = doc
        for k in path[:-1]:
            parent = parent[k]
        value = copy.deepcopy(draw(VALUES))  # sampled values are shared: never mutate them in place
        if how == "value":
            _set(doc, path, value)
        elif how == "key" and isinstance(parent, dict):
            parent[draw(st.sampled_from(["extra", "when", "to", "args", "1", "kind"]))] = value
        elif how == "drop" and isinstance(parent, dict):
            del parent[path[-1]]
    return doc


_RUN_NUMBERS = [1e12, 1e308, math.nan, math.inf, 0.0, -1.0, 10**309, 5e-324, 1e-9, 0.03, 10.0, 25.0]


@st.composite
def numeric_mutants(draw: st.DrawFn) -> dict[str, Any]:
    """The minimal strategy (look, shake, stop) with the numbers a run acts on set to hostile values."""
    doc = copy.deepcopy(MINIMAL)
    args = doc["transitions"][1]["args"]
    for name in draw(st.sets(st.sampled_from(["duration", "amplitude", "frequency"]), min_size=1)):
        args[name] = draw(st.sampled_from(_RUN_NUMBERS))
    if draw(st.booleans()):
        doc["params"] = {
            draw(st.sampled_from(["shake_duration", "grip_force", "force_limit", "max_actions"])): draw(
                st.sampled_from([*_RUN_NUMBERS, *HOSTILE_NUMBERS])
            )
        }
    return doc


def dump(doc: dict[str, Any]) -> str:
    return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True, width=200)


@st.composite
def strategy_texts(draw: st.DrawFn) -> str:
    """A mutated strategy as YAML, with a hostile construct spliced in, or cut short."""
    text = dump(draw(strategy_documents()))
    how = draw(st.sampled_from(["splice", "cut", "insert"]))
    if how == "splice":
        lines = text.splitlines(keepends=True)
        lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(SPLICES)))
        return "".join(lines)
    if how == "cut":
        return text[: draw(st.integers(0, len(text)))]
    at = draw(st.integers(0, len(text)))
    return text[:at] + draw(st.text(max_size=8)) + text[at:]


def strategy_bytes() -> st.SearchStrategy[bytes]:
    head = st.sampled_from([b"format: heapseg-strategy/1\nname: x\ninitial: START\n", b""])
    return st.tuples(head, st.binary(max_size=600)).map(lambda parts: parts[0] + parts[1])
