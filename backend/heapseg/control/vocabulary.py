"""The fixed vocabulary of the automaton: states, kinds, the action catalogue, guard inputs.

State names follow the paper (Tsikos & Bajcsy 1987, section STATES): the five scene states as perceived by the
range sensor in upper case, the nine pathological states in snake_case, listed most severe first. A strategy
file may add one or more states of kind ``start`` and ``stopped`` under names of its choosing; it cannot
invent scene or pathological states (new sensors would need new code here, as the paper says).

Guard inputs (what a ``when:`` expression may read):

``scene``, ``previous_scene``
    The last perceived scene state (``'EMPTY'``, ``'DISPERSED'``, ...) and the one before it.
``state``
    The automaton state the engine is in (a scene state, a pathological state, or the start state).
``outcome``
    The last action's outcome event as the runner reports it: ``ok``, ``refused``, ``slipped``,
    ``no_contact``, ``leak``, ``collision``, ``dropped``, ``lost``, ``none`` (nothing done yet), ... (free
    strings).
``tool``
    The tool held: ``gripper``, ``suction``, ``push_tool`` or ``none``.
``counters.<name>``
    Maintained by the engine, see `COUNTERS`; ``counters.visits.<STATE>`` counts entries into a state.
``sensor.<name>``
    Float readings supplied by the runner, see `SENSORS`. A reading the runner did not supply is NaN (every
    comparison with it is false).
``regions(shape=...)``, ``topmost(...)``, ``partially_visible(...)``, ``graspable(...)``
    Counts of regions in the current Look; ``shape`` (``'flat'``, ``'box'``, ``'tube'``) narrows the count.
``rules.<rule>.<param>``, ``params.<name>``
    Constants of the file: a rule's parameter (default filled in) and a strategy parameter.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Final

SCENE_STATES: Final = ("EMPTY", "DISPERSED", "OVERLAPPED", "AMBIGUOUS", "UNSTABLE")
"""The states of the environment as perceived by the sensors; EMPTY is the goal."""

PATHOLOGICAL_STATES: Final = (
    "sensor_damaged",
    "unable_to_get_tool",
    "tool_and_object_lost",
    "lost_tool",
    "lost_object_above_workspace",
    "lost_object_away_from_workspace",
    "unable_to_reach_object",
    "unable_to_pick",
    "unable_to_push",
)
"""The paper's nine pathological states, most severe first."""

SEVERITY: Final = {name: i for i, name in enumerate(PATHOLOGICAL_STATES)}
"""0 is the most severe."""

KINDS: Final = ("start", "scene", "pathological", "goal", "stopped")
"""State kinds. ``goal`` is the scene state named by the file's ``goal:`` (EMPTY); ``stopped`` is terminal."""

DEFAULT_STOPPED: Final = "STOPPED"
"""The stopped state added when a file uses ``stop`` without declaring a state of kind ``stopped``."""

TOOLS: Final = ("gripper", "suction", "push_tool")
TOOL_ARGS: Final = (*TOOLS, "auto")
TARGETS: Final = ("topmost", "partially_visible", "outermost", "largest", "any", "another", "last")
"""Target selectors. Extensions to the paper's vocabulary: ``another``: any region but the previous action's
target (to try a different object); ``last``: the previous action's target, if still visible (to push an
object that could not be reached or picked)."""
SHAPES: Final = ("flat", "box", "tube")
PUSH_DIRECTIONS: Final = ("outward", "inward")
"""``outward``: radially away from the heap centroid; ``inward``: toward the tray centre (back into reach)."""


@dataclass(frozen=True)
class ActionSpec:
    """One entry of the action catalogue."""

    name: str
    args: tuple[str, ...]
    """Argument names the action accepts."""
    pathological: tuple[str, ...]
    """Pathological states the runner may detect after the action."""
    looks_after: bool
    """Whether the runner Looks after the action, so that any scene state can follow."""
    targeted: bool
    """Whether the action applies to one region (rule 1 counts repeats on the same target)."""
    doc: str


ACTIONS: Final = {
    a.name: a
    for a in (
        ActionSpec(
            "look", (), (), True, False, "Take a range image; the next state is the perceived scene state."
        ),
        ActionSpec(
            "pick",
            ("tool", "target"),
            (
                "sensor_damaged",
                "tool_and_object_lost",
                "lost_tool",
                "lost_object_above_workspace",
                "lost_object_away_from_workspace",
                "unable_to_reach_object",
                "unable_to_pick",
            ),
            True,
            True,
            "Acquisition: remove one region's object from the scene (vertex removal).",
        ),
        ActionSpec(
            "push",
            ("tool", "target", "distance", "direction"),
            ("sensor_damaged", "lost_tool", "unable_to_reach_object", "unable_to_push"),
            True,
            True,
            "Local displacement: slide one object (edge removal).",
        ),
        ActionSpec(
            "shake",
            ("amplitude", "frequency", "duration"),
            (),
            True,
            False,
            "Global displacement: vibrate the tray with the linear stage.",
        ),
        ActionSpec(
            "get_tool",
            ("tool",),
            ("sensor_damaged", "unable_to_get_tool"),
            True,
            False,
            "Fetch a tool from its fixture (auto: the last tool used, the suction tool if none was).",
        ),
        ActionSpec("release_tool", (), ("lost_tool",), True, False, "Put the held tool back in its fixture."),
        ActionSpec("stop", (), (), False, False, "End the run: success at the goal, fatal anywhere else."),
    )
}
"""The action catalogue: name -> spec, in the order the paper introduces them."""

COUNTERS: Final = {
    "shakes": "consecutive shakes (reset by any other manipulation: pick, push, get_tool, release_tool)",
    "repeats": "consecutive runs of the same action on the same target (looks and stops don't break it)",
    "failures": "consecutive actions that ended in a pathological state (reset on reaching a scene state)",
    "actions": "actions executed so far (every advanced decision, looks included)",
    "picks": "pick actions executed",
    "pushes": "push actions executed",
    "looks": "explicit look actions executed",
    "lost": "objects lost away from the workspace (entries into lost_object_away_from_workspace)",
}
"""Engine-maintained counters readable as ``counters.<name>``; plus ``counters.visits.<STATE>``."""

SENSORS: Final = {
    "wrist_force": "N, magnitude of the wrist force",
    "wrist_torque": "N m, magnitude of the wrist torque",
    "jaw_force_left": "N, left jaw force sensor",
    "jaw_force_right": "N, right jaw force sensor",
    "opening": "m, gripper finger opening",
    "vacuum": "kPa below ambient at the suction cup",
    "weight": "N, weight of the held object",
}
"""Sensor readings readable as ``sensor.<name>``."""

SCALAR_INPUTS: Final = {
    "scene": "last perceived scene state",
    "previous_scene": "the perceived scene state before the last one ('none' at first)",
    "state": "current automaton state",
    "outcome": "last action's outcome event string",
    "tool": "held tool or 'none'",
}

REGION_FUNCTIONS: Final = {
    "regions": "number of regions in the current Look",
    "topmost": "number of top-most regions (nothing on top of them)",
    "partially_visible": "number of partially visible regions",
    "graspable": "number of regions judged graspable",
}
"""Functions a guard may call; each takes an optional ``shape='flat'|'box'|'tube'`` keyword."""

KNOWN_PARAMS: Final = {
    "force_limit": "N, wrist force above which the runner aborts a motion (sensor protection)",
    "torque_limit": "N m, wrist torque above which the runner aborts a motion",
    "collision_threshold": "N, contact force the runner treats as a collision",
    "push_distance": "m, default push distance",
    "shake_amplitude": "m, default shake amplitude",
    "shake_frequency": "Hz, default shake frequency",
    "shake_duration": "s, default shake duration",
    "max_failures": "consecutive failures before the strategy gives up (used in guards)",
    "max_tool_retries": "tool re-acquisitions allowed (used in guards)",
    "max_actions": "action budget (used in guards)",
}
"""Conventional ``params`` names the runner reads; files may define others for their own guards."""

DEFAULT_PUSH_DISTANCE: Final = 0.05
DEFAULT_SHAKE: Final = {"amplitude": 0.01, "frequency": 5.0, "duration": 1.0}


def default_targets(action: str, stopped: str) -> tuple[str, ...]:
    """The states an action may lead to when a transition does not narrow ``to:``."""
    spec = ACTIONS[action]
    if action == "stop":
        return (stopped,)
    return (*SCENE_STATES, *spec.pathological) if spec.looks_after else spec.pathological
