"""The JSON Schema of ``heapseg-strategy/1``, generated from the vocabulary, the action catalogue and the rule
registry.

The loader validates against `strategy_schema()` of the catalogue as it is (an action kind registered at run
time is valid at once). The published copy, for editors and other tools, lives at
``heapseg/schemas/strategy.schema.json``; a test fails when it drifts from the built-in catalogue's schema.
Regenerate with ``python -m heapseg.control.schema > backend/heapseg/schemas/strategy.schema.json``.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any

import jsonschema

from heapseg.control import catalogue, ranges
from heapseg.control.catalogue import ACTIONS, ActionSpec
from heapseg.control.rules import RULES
from heapseg.control.vocabulary import (
    COUNTERS,
    KINDS,
    KNOWN_PARAMS,
    PUSH_DIRECTIONS,
    REGION_FUNCTIONS,
    SCALAR_INPUTS,
    SENSORS,
    SEPARATES,
    TARGETS,
    TOOL_ARGS,
    TOOLS,
)
from heapseg.names import MAX_NAME_LENGTH, NAME_CHARACTERS, SCHEMA_PATTERN
from heapseg.schemacheck import validator_for
from heapseg.vocabulary import SceneState

SCHEMA_PATH = Path(__file__).resolve().parent.parent / "schemas" / "strategy.schema.json"
FORMAT = "heapseg-strategy/1"

MAX_STATE_NAME = 64
"""Characters of a state name: longer than any the paper or a file needs, short enough for any display."""
STATE_NAME_PATTERN = "^@?[A-Za-z][A-Za-z0-9_]*(?!\n)$"
"""A state name or a group (``@any``). The lookahead keeps Python's ``$`` from taking a trailing newline
("START\n" would be a second START); JSON Schema's ECMA regular expressions read it the same."""
_STATE_NAME = {"type": "string", "pattern": STATE_NAME_PATTERN, "maxLength": MAX_STATE_NAME + 1}
_ARG_SCHEMAS: dict[str, dict[str, Any]] = {
    "tool": {"enum": list(TOOL_ARGS)},
    "target": {"enum": list(TARGETS)},
    "direction": {"enum": list(PUSH_DIRECTIONS)},
    SEPARATES: {
        "type": "boolean",
        "description": "only pushes the planner expects to leave the object apart from everything",
    },
    **{name: r.schema(what) for name, (r, what) in ranges.ARGS.items()},
}
MAX_TRANSITIONS = 1000
"""Transitions in a file: the paper's strategies have about 20; the verifier's checks grow with the square."""
_TEXT = {"type": "string", "maxLength": 4000}
"""A note or a description: a paragraph."""


def _arg_schema(spec: ActionSpec, arg: str) -> Mapping[str, Any]:
    schema = spec.arg_schemas.get(arg, _ARG_SCHEMAS.get(arg))
    if schema is None:
        raise ValueError(f"action {spec.name!r}: argument {arg!r} has no schema (give it in arg_schemas)")
    return schema


def _guard_vocabulary() -> str:
    lines = ["Guard vocabulary (a `when:` expression):"]
    lines += [f"  {k}: {v}" for k, v in SCALAR_INPUTS.items()]
    lines += [f"  counters.{k}: {v}" for k, v in COUNTERS.items()]
    lines.append("  counters.visits.<STATE>: entries into the state")
    lines += [f"  sensor.{k}: {v}" for k, v in SENSORS.items()]
    lines += [f"  {k}(shape=...): {v}" for k, v in REGION_FUNCTIONS.items()]
    lines.append("  rules.<rule>.<param>, params.<name>: constants of the file")
    lines.append(
        "Operators: literals (numbers, 'strings', true/false, [lists]), == != < <= > >= in, not in, + - * /, "
        "and, or, not, parentheses."
    )
    return "\n".join(lines)


def _param_schema(name: str, doc: str) -> dict[str, Any]:
    """The runner's parameters: budgets are counts, the physical ones within what the cell can do."""
    return ranges.param_range(name).schema(doc)


def _known_params() -> dict[str, str]:
    """The parameters the runner reads, with what they are: the vocabulary's, and the grip force."""
    return {**KNOWN_PARAMS, "grip_force": ranges.GRIP_FORCE_DOC}


def _rule_schema(name: str) -> dict[str, Any]:
    spec = RULES[name]
    props: dict[str, Any] = {"enabled": {"type": "boolean", "default": True}}
    for param, default in spec.params.items():
        if isinstance(default, bool):
            props[param] = {"type": "boolean", "default": default}
        elif isinstance(default, int):
            props[param] = {**ranges.RULE_COUNT.schema(param), "default": default}
        else:
            props[param] = {**ranges.RULE_NUMBER.schema(param), "default": default}
    return {
        "description": f"Rule {spec.number}: {spec.paper}\n{spec.effect}",
        "oneOf": [
            {"type": "boolean"},
            {"type": "object", "properties": props, "additionalProperties": False},
        ],
    }


def strategy_schema() -> dict[str, Any]:
    """The schema as a dict (Draft 2020-12)."""
    state_names = {"oneOf": [_STATE_NAME, {"type": "array", "items": _STATE_NAME, "minItems": 1}]}
    state_entry = {
        "type": "object",
        "properties": {"name": _STATE_NAME, "kind": {"enum": list(KINDS)}, "note": _TEXT},
        "required": ["name", "kind"],
        "additionalProperties": False,
    }
    state_value = {
        "oneOf": [
            {"enum": list(KINDS)},
            {
                "type": "object",
                "properties": {"kind": {"enum": list(KINDS)}, "note": _TEXT},
                "required": ["kind"],
                "additionalProperties": False,
            },
        ]
    }
    per_action = []
    for action, spec in ACTIONS.items():
        per_action.append(
            {
                "if": {"properties": {"action": {"const": action}}, "required": ["action"]},
                "then": {
                    "properties": {
                        "args": {
                            "type": "object",
                            "properties": {a: _arg_schema(spec, a) for a in spec.args},
                            "additionalProperties": False,
                        }
                    }
                },
            }
        )
    transition = {
        "type": "object",
        "properties": {
            "from": {
                **state_names,
                "description": "a state, a list of states, or a group: @scene (scene states but the goal), "
                "@pathological (those the file's actions can produce), @any (@scene and @pathological)",
            },
            "action": {"enum": list(ACTIONS)},
            "args": {"type": "object"},
            "when": {"type": "string", "minLength": 1, "description": _guard_vocabulary()},
            "priority": {**ranges.PRIORITY.schema("higher first"), "default": 0},
            "to": {**state_names, "description": "narrow the action's possible outcomes"},
            "note": _TEXT,
            "name": {
                "type": "string",
                "minLength": 1,
                "maxLength": 60,
                "description": "a short name, unique in the file, that the workbench shows for the "
                "transition (in the diagram, the decision and breakpoints) instead of its note",
            },
        },
        "required": ["from", "action"],
        "additionalProperties": False,
        "allOf": per_action,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": "https://heapseg.invalid/schemas/strategy.schema.json",
        "title": "Heapseg segmentation strategy (heapseg-strategy/1)",
        "description": "An NDFSA controlling active scene segmentation after Tsikos & Bajcsy (1987). States "
        "have kinds (start, scene, pathological, goal, stopped); transitions perform an action from the "
        "catalogue ("
        + ", ".join(ACTIONS)
        + ") and lead to one of its outcomes. Tools: "
        + ", ".join(TOOLS)
        + ".\n"
        + _guard_vocabulary(),
        "type": "object",
        "properties": {
            "format": {"const": FORMAT},
            "name": {
                "type": "string",
                "pattern": SCHEMA_PATTERN,
                "maxLength": MAX_NAME_LENGTH,
                "description": f"{NAME_CHARACTERS}, at most {MAX_NAME_LENGTH}",
            },
            "description": _TEXT,
            "initial": {**_STATE_NAME, "description": "the start state"},
            "goal": {**_STATE_NAME, "default": SceneState.EMPTY.value},
            "choice": {"enum": ["priority", "random"], "default": "priority"},
            "seed": ranges.SEED.schema("the seed of random choices"),
            "params": {
                "type": "object",
                "propertyNames": {"pattern": "^[a-z][a-z0-9_]*(?!\\n)$", "maxLength": MAX_STATE_NAME},
                "properties": {name: _param_schema(name, doc) for name, doc in _known_params().items()},
                "additionalProperties": {
                    "oneOf": [
                        ranges.OWN_NUMBER.schema("a number the file's guards read"),
                        {"type": "string", "maxLength": ranges.MAX_TEXT},
                        {"type": "boolean"},
                    ]
                },
            },
            "rules": {
                "type": "object",
                "properties": {name: _rule_schema(name) for name in RULES},
                "additionalProperties": False,
            },
            "states": {
                "oneOf": [
                    {"type": "array", "items": state_entry},
                    {
                        "type": "object",
                        "propertyNames": {**_STATE_NAME, "pattern": "^[A-Za-z][A-Za-z0-9_]*(?!\\n)$"},
                        "additionalProperties": state_value,
                    },
                ]
            },
            "transitions": {
                "type": "array",
                "items": transition,
                "minItems": 1,
                "maxItems": MAX_TRANSITIONS,
            },
        },
        "required": ["format", "name", "initial", "transitions"],
        "additionalProperties": False,
    }


def validator() -> jsonschema.Draft202012Validator:
    """A validator of strategy files against the catalogue as it is now (built again when a kind is
    registered or removed)."""
    return _validator(catalogue.revision())


@cache
def _validator(revision: int) -> jsonschema.Draft202012Validator:
    """One validator per `revision` of the catalogue, with JSON's numbers (no NaN: it passes every range)."""
    found: jsonschema.Draft202012Validator = validator_for(strategy_schema())
    return found


def render_schema() -> str:
    return json.dumps(strategy_schema(), indent=2) + "\n"


if __name__ == "__main__":
    print(render_schema(), end="")
