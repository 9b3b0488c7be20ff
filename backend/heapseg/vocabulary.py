"""The paper's words, one definition each: scene states, shapes, pathological states, actions, tools.

Tsikos & Bajcsy (1987), section STATES: "The states of the environment as perceived by the sensors are:
Empty, Dispersed, Overlapped, Ambiguous, and Unstable"; "The pathological states are listed in order of
severity (most severe first)". Section INPUTS: regions are classified "into one of three generic shapes such
as: flat, box, and tube/roll". Section OUTPUTS: the actions pick, push and shake, with tools (gripper,
suction tool, push tool); Fig. 1 adds look and stop. "The manipulation actions are: Acquisition (pick), Local
displacement (push), and Global displacement (shake)"; the rules speak of actions by these roles.

Every member is a `StrEnum`, so it equals, hashes and serialises as its value: files, traces and messages
keep the plain strings. This module imports nothing of the project: every package may import it.
"""

from __future__ import annotations

from enum import StrEnum


class SceneState(StrEnum):
    """The scene as perceived by the sensors; EMPTY is the goal."""

    EMPTY = "EMPTY"
    DISPERSED = "DISPERSED"
    OVERLAPPED = "OVERLAPPED"
    AMBIGUOUS = "AMBIGUOUS"
    UNSTABLE = "UNSTABLE"


class Shape(StrEnum):
    """The paper's generic shapes, what the Look classifies a surface region as."""

    FLAT = "flat"
    BOX = "box"
    TUBE = "tube"


class MailClass(StrEnum):
    """The kinds of mail an object is (a scene file's ``kind``, or a mesh's ``class``)."""

    PARCEL = "parcel"
    FLAT = "flat"
    TUBE = "tube"

    @property
    def shape(self) -> Shape:
        """The shape the Look should see this mail as: a parcel is a box."""
        return Shape.BOX if self is MailClass.PARCEL else Shape(self.value)


class Pathological(StrEnum):
    """The paper's nine pathological states, most severe first (the order is the severity)."""

    SENSOR_DAMAGED = "sensor_damaged"
    UNABLE_TO_GET_TOOL = "unable_to_get_tool"
    TOOL_AND_OBJECT_LOST = "tool_and_object_lost"
    LOST_TOOL = "lost_tool"
    LOST_OBJECT_ABOVE_WORKSPACE = "lost_object_above_workspace"
    LOST_OBJECT_AWAY_FROM_WORKSPACE = "lost_object_away_from_workspace"
    UNABLE_TO_REACH_OBJECT = "unable_to_reach_object"
    UNABLE_TO_PICK = "unable_to_pick"
    UNABLE_TO_PUSH = "unable_to_push"

    @property
    def severity(self) -> int:
        """0 is the most severe."""
        return list(Pathological).index(self)


class ActionKind(StrEnum):
    """The automaton's outputs (and ``place``, the pick's sub-action that puts an object in the bin)."""

    LOOK = "look"
    PICK = "pick"
    PUSH = "push"
    SHAKE = "shake"
    GET_TOOL = "get_tool"
    RELEASE_TOOL = "release_tool"
    STOP = "stop"
    PLACE = "place"


class Role(StrEnum):
    """What an action does, in the words the paper's rules use ("acquisition has priority over displacement",
    "ambiguous scenes are first displaced globally then locally")."""

    ACQUISITION = "acquisition"
    LOCAL_DISPLACEMENT = "local_displacement"
    GLOBAL_DISPLACEMENT = "global_displacement"
    SENSING = "sensing"
    TOOL_CHANGE = "tool_change"
    END = "end"

    @property
    def manipulation(self) -> bool:
        """The paper's manipulation actions, the ones that act on the heap: acquisition, local and global
        displacement."""
        return self in (Role.ACQUISITION, Role.LOCAL_DISPLACEMENT, Role.GLOBAL_DISPLACEMENT)

    @property
    def moves_robot(self) -> bool:
        """Whether the robot acts in the cell: a manipulation or a tool change (a look parks the arm and a
        stop ends the run; neither counts as acting)."""
        return self.manipulation or self is Role.TOOL_CHANGE


class Tool(StrEnum):
    """What the hand holds: the bare gripper, or a tool from the rack."""

    GRIPPER = "gripper"
    SUCTION = "suction"
    PUSH_TOOL = "push_tool"
