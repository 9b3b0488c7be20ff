"""The action catalogue: every action kind the automaton can output, registered once with all it needs.

An entry (`ActionSpec`) says what a strategy file may write (arguments), what can follow the action (its
pathological states, and whether the runner Looks afterwards), its role in the paper's terms, the rules it
consults, the engine counter it moves, its request builder (`heapseg.control.requests`), and where the runner
finds its action automaton (``module:function``, imported when first executed, so that this package needs no
simulator). The loader, the schema, the resolver, the engine, the verifier, the runner and the summaries all
read it; a new action kind is one `register` call, a word in `heapseg.vocabulary.ActionKind` and its action
automaton.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Final

from heapseg.control import requests
from heapseg.control.requests import RequestBuilder
from heapseg.control.rules.gates import ACQUISITION_PRIORITY, AMBIGUOUS_GLOBAL_THEN_LOCAL, UNSTABLE_GLOBAL
from heapseg.control.rules.targets import (
    DISPLACE_NON_GRASPABLE,
    DISPLACE_PARTIALLY_VISIBLE,
    NO_REPEAT,
    OUTERMOST_FIRST,
    TOPOLOGICAL_ACQUISITION,
)
from heapseg.control.rules.tools import BOXES_TUBES_GRIPPER_EDGES, FLATS_BY_SUCTION
from heapseg.control.vocabulary import SCENE_STATES, SEPARATES
from heapseg.vocabulary import ActionKind, Pathological, Role

P = Pathological


@dataclass(frozen=True)
class ActionSpec:
    """One entry of the action catalogue."""

    name: str
    role: Role
    args: tuple[str, ...]
    """Argument names the action accepts."""
    pathological: tuple[str, ...]
    """Pathological states the runner may detect after the action."""
    looks_after: bool
    """Whether the runner Looks after the action, so that any scene state can follow."""
    targeted: bool
    """Whether the action applies to one region (the resolver chooses it; rule 1 counts repeats on it)."""
    doc: str
    build: RequestBuilder
    automaton: str
    """``module:function`` returning the action automaton and its handlers for a request
    (see `heapseg.actions.executor.Selector`)."""
    rules: frozenset[str] = frozenset()
    """Names of the rules that act on this kind (when the strategy switches them on)."""
    counter: str | None = None
    """The engine counter (`heapseg.control.vocabulary.COUNTERS`) each execution increments."""
    failures: frozenset[str] = frozenset()
    """Next states in which the action failed and left its target in the tray: the recovery remembers it
    and tries other targets first (acquisitions and local displacements)."""
    arg_schemas: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    """JSON Schemas of the arguments that the shared ones (`heapseg.control.schema`) do not cover."""

    def __post_init__(self) -> None:
        # Plain strings, as a file spells them (messages quote them with repr()).
        object.__setattr__(self, "name", str(self.name))
        object.__setattr__(self, "pathological", tuple(str(p) for p in self.pathological))
        object.__setattr__(self, "failures", frozenset(str(p) for p in self.failures))


ACTIONS: Final[dict[str, ActionSpec]] = {}
"""The action catalogue: name -> spec, in the order the paper introduces them. Change it only through
`register` and `registered`."""
_changes = [0]


def revision() -> int:
    """A number that changes whenever the catalogue does (for caches of what is built from it)."""
    return _changes[0]


def register(spec: ActionSpec) -> ActionSpec:
    """Add `spec` to the catalogue (its name must be new)."""
    if spec.name in ACTIONS:
        raise ValueError(f"action kind {spec.name!r} is registered already")
    ACTIONS[spec.name] = spec
    _changes[0] += 1
    return spec


@contextmanager
def registered(spec: ActionSpec) -> Iterator[ActionSpec]:
    """`spec` in the catalogue for the block only (a toy or a plug-in kind in a test)."""
    register(spec)
    try:
        yield spec
    finally:
        del ACTIONS[spec.name]
        _changes[0] += 1


def manipulations() -> tuple[str, ...]:
    """The paper's manipulation actions (acquisition, local and global displacement): those on the heap."""
    return tuple(name for name, spec in ACTIONS.items() if spec.role.manipulation)


def default_targets(action: str, stopped: str) -> tuple[str, ...]:
    """The states an action may lead to when a transition does not narrow ``to:``."""
    spec = ACTIONS[action]
    if spec.role is Role.END:
        return (stopped,)
    return (*SCENE_STATES, *spec.pathological) if spec.looks_after else spec.pathological


_TARGETING = frozenset(r.name for r in (NO_REPEAT, DISPLACE_NON_GRASPABLE, ACQUISITION_PRIORITY))
_SHAKE_FIRST = frozenset(r.name for r in (AMBIGUOUS_GLOBAL_THEN_LOCAL, UNSTABLE_GLOBAL))
_TOOLS = frozenset(r.name for r in (FLATS_BY_SUCTION, BOXES_TUBES_GRIPPER_EDGES))

register(
    ActionSpec(
        ActionKind.LOOK,
        Role.SENSING,
        (),
        (),
        True,
        False,
        "Take a range image; the next state is the perceived scene state.",
        requests.plain,
        "heapseg.actions.park:select_park",
        counter="looks",
    )
)
register(
    ActionSpec(
        ActionKind.PICK,
        Role.ACQUISITION,
        ("tool", "target"),
        (
            P.SENSOR_DAMAGED,
            P.TOOL_AND_OBJECT_LOST,
            P.LOST_TOOL,
            P.LOST_OBJECT_ABOVE_WORKSPACE,
            P.LOST_OBJECT_AWAY_FROM_WORKSPACE,
            P.UNABLE_TO_REACH_OBJECT,
            P.UNABLE_TO_PICK,
        ),
        True,
        True,
        "Acquisition: remove one region's object from the scene (vertex removal).",
        requests.pick,
        "heapseg.actions.pick:select",
        rules=_TARGETING | _SHAKE_FIRST | _TOOLS | {TOPOLOGICAL_ACQUISITION.name},
        counter="picks",
        failures=frozenset({P.UNABLE_TO_PICK, P.LOST_OBJECT_ABOVE_WORKSPACE}),
    )
)
register(
    ActionSpec(
        ActionKind.PUSH,
        Role.LOCAL_DISPLACEMENT,
        ("tool", "target", "distance", "direction", SEPARATES),
        (P.SENSOR_DAMAGED, P.LOST_TOOL, P.UNABLE_TO_REACH_OBJECT, P.UNABLE_TO_PUSH),
        True,
        True,
        "Local displacement: slide one object (edge removal).",
        requests.push,
        "heapseg.actions.push:select",
        rules=_TARGETING | _SHAKE_FIRST | _TOOLS | {DISPLACE_PARTIALLY_VISIBLE.name, OUTERMOST_FIRST.name},
        counter="pushes",
        failures=frozenset({P.UNABLE_TO_PUSH}),
    )
)
register(
    ActionSpec(
        ActionKind.SHAKE,
        Role.GLOBAL_DISPLACEMENT,
        ("amplitude", "frequency", "duration"),
        (),
        True,
        False,
        "Global displacement: vibrate the tray with the linear stage.",
        requests.shake,
        "heapseg.actions.shake:select_shake",
        rules=_SHAKE_FIRST,
    )
)
register(
    ActionSpec(
        ActionKind.GET_TOOL,
        Role.TOOL_CHANGE,
        ("tool",),
        (P.SENSOR_DAMAGED, P.UNABLE_TO_GET_TOOL),
        True,
        False,
        "Fetch a tool from its fixture (auto: the last tool used, the suction tool if none was).",
        requests.get_tool,
        "heapseg.actions.toolchange:select_get",
    )
)
register(
    ActionSpec(
        ActionKind.RELEASE_TOOL,
        Role.TOOL_CHANGE,
        (),
        (P.LOST_TOOL,),
        True,
        False,
        "Put the held tool back in its fixture.",
        requests.plain,
        "heapseg.actions.toolchange:select_release",
    )
)
register(
    ActionSpec(
        ActionKind.STOP,
        Role.END,
        (),
        (),
        False,
        False,
        "End the run: success at the goal, fatal anywhere else.",
        requests.plain,
        "heapseg.actions.stop:select_stop",
    )
)
