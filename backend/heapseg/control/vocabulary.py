"""The fixed vocabulary of the strategy language: states, state kinds, arguments, guard inputs, parameters.

State names are the paper's (`heapseg.vocabulary`): the five scene states as perceived by the range sensor in
upper case, the nine pathological states in snake_case, listed most severe first. A strategy
file may add one or more states of kind ``start`` and ``stopped`` under names of its choosing; it cannot
invent scene or pathological states (new sensors would need new code here, as the paper says). The actions
are in the catalogue (`heapseg.control.catalogue`), the rules in `heapseg.control.rules`.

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

from enum import StrEnum
from typing import Final

from heapseg.vocabulary import Pathological, SceneState, Shape, Tool

# The tuples below hold the words as plain strings: messages quote them with repr() as a file spells them.

SCENE_STATES: Final = tuple(s.value for s in SceneState)
"""The states of the environment as perceived by the sensors; EMPTY is the goal."""

PATHOLOGICAL_STATES: Final = tuple(p.value for p in Pathological)
"""The paper's nine pathological states, most severe first."""


class StateKind(StrEnum):
    """What an automaton state is. ``goal`` is the scene state named by the file's ``goal:`` (EMPTY);
    ``stopped`` is terminal."""

    START = "start"
    SCENE = "scene"
    PATHOLOGICAL = "pathological"
    GOAL = "goal"
    STOPPED = "stopped"


KINDS: Final = tuple(k.value for k in StateKind)
"""State kinds, as a file spells them."""
PERCEIVED: Final = (StateKind.SCENE, StateKind.GOAL)
"""The kinds of the states a Look can perceive."""

DEFAULT_STOPPED: Final = "STOPPED"
"""The stopped state added when a file uses ``stop`` without declaring a state of kind ``stopped``."""

TOOLS: Final = tuple(t.value for t in Tool)
AUTO: Final = "auto"
"""The ``tool`` argument that leaves the choice to rules 9 and 10."""
TOOL_ARGS: Final = (*TOOLS, AUTO)
TARGETS: Final = ("topmost", "partially_visible", "outermost", "largest", "any", "another", "last", "on_top")
"""Target selectors. Extensions to the paper's vocabulary: ``another``: any region but the previous action's
target (to try a different object); ``last``: the previous action's target, if still visible (to push an
object that could not be reached or picked); ``on_top``: the regions lying on top of another (the tails of
the On-Top-Of edges), what a push can move apart ("push until dispersed": a dispersed scene is a null
digraph)."""
TOPMOST, PARTIALLY_VISIBLE, OUTERMOST, LARGEST, ANY, ANOTHER, LAST, ON_TOP = TARGETS
SHAPES: Final = tuple(s.value for s in Shape)
PUSH_DIRECTIONS: Final = ("outward", "inward")
"""``outward``: radially away from the heap centroid; ``inward``: toward the tray centre (back into reach)."""
OUTWARD, INWARD = PUSH_DIRECTIONS
SEPARATES: Final = "separates"
"""A push argument: ``true`` makes only the pushes the planner expects to leave the object apart (a clean
path to free space, off what it lies on); a region with none is not a target. Needs the Look's range image
(without one it has no effect)."""

COUNTERS: Final = {
    "shakes": "consecutive shakes (reset by any other manipulation: pick, push, get_tool, release_tool)",
    "shakes_unchanged": (
        "shakes since a pick or push last changed the scene state (the Look after it showed another "
        "state): how often shaking has failed to settle what it shook"
    ),
    "repeats": (
        "consecutive runs of the same action on the same target (looks and stops don't break it; "
        "0 after a pick that removed its object)"
    ),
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
    "shake_amplitude": "m, default shake amplitude (none: the stage's vibration mode)",
    "shake_frequency": "Hz, default shake frequency (none: the stage's vibration mode)",
    "shake_duration": "s, default shake duration",
    "max_failures": "consecutive failures before the strategy gives up (used in guards)",
    "max_tool_retries": "tool re-acquisitions allowed (used in guards)",
    "max_actions": "action budget (used in guards)",
}
"""Conventional ``params`` names the runner reads; files may define others for their own guards."""

DEFAULT_PUSH_DISTANCE: Final = 0.05
"""m: how far a push moves an object when neither its ``distance`` nor ``params.push_distance`` says."""
DEFAULT_SHAKE_DURATION: Final = 1.0
"""s: the shake's duration when neither its ``duration`` nor ``params.shake_duration`` says. A shake's
amplitude and frequency left out likewise are the stage's vibration mode (`heapseg.actions.vibration`)."""
