"""The rules that choose the tool and where it touches: 9 (flats by suction at the visible centroid) and 10
(boxes and tubes by the gripper, pushed at their edges).

`by_shape` is the two rules' choice from the shape alone: what ``tool: auto`` means without a strategy (a
request built by hand); the rules' hooks refine it with the strategy's parameters and the engine's memory.
"""

from __future__ import annotations

from collections.abc import Mapping

from heapseg.control.memory import same_target
from heapseg.control.observation import RegionInfo
from heapseg.control.rules.spec import RuleConfig, RuleSpec, Situation
from heapseg.control.vocabulary import AUTO
from heapseg.vocabulary import Role, Shape, Tool


def default_tool(role: Role) -> Tool:
    """The tool when no rule chooses: the push tool to displace, the bare gripper otherwise."""
    return Tool.PUSH_TOOL if role is Role.LOCAL_DISPLACEMENT else Tool.GRIPPER


def _rule9(shape: str | None) -> Tool | None:
    return Tool.SUCTION if shape == Shape.FLAT else None


def _rule10(role: Role, shape: str | None) -> Tool | None:
    if shape not in (Shape.BOX, Shape.TUBE):
        return None
    return Tool.PUSH_TOOL if role is Role.LOCAL_DISPLACEMENT else Tool.GRIPPER


def by_shape(role: Role, shape: str | None) -> Tool:
    """Rules 9 and 10 on the shape alone (None: no region known)."""
    return _rule9(shape) or _rule10(role, shape) or default_tool(role)


# ------------------------------------------------------------------ rule 9


def _suction_for_flats(cfg: RuleConfig, region: RegionInfo, sit: Situation, notes: list[str]) -> str | None:
    tool = _rule9(region.shape)
    if tool is not None:
        notes.append("rule 9: flat by suction at the visible centroid")
    return tool


FLATS_BY_SUCTION = RuleSpec(
    "flats_by_suction",
    9,
    {},
    "Flat objects are picked/pushed with a suction tool, applied at the center of gravity of the "
    "visible surface segment.",
    "tool: auto resolves to suction for flats; the point is the visible region's centroid.",
    tool=_suction_for_flats,
)

# ------------------------------------------------------------------ rule 10


def _gripper_for_boxes(cfg: RuleConfig, region: RegionInfo, sit: Situation, notes: list[str]) -> str | None:
    tool = _rule10(sit.role, region.shape)
    if tool is None:
        return None
    if tool is Tool.PUSH_TOOL:
        notes.append("rule 10: pushed at the edge")
        return tool
    if min(region.size[0], region.size[1]) > float(cfg.params["max_opening"]):
        notes.append("rule 10: wider than the gripper opens, suction")
        return Tool.SUCTION
    failed = sit.memory.failed_picks
    if any(f.tool == Tool.GRIPPER and same_target(region, f, sit.tolerance) for f in failed):
        notes.append("rule 10: the gripper failed on it, suction")
        return Tool.SUCTION
    notes.append("rule 10: box/tube by the gripper")
    return tool


BOXES_TUBES_GRIPPER_EDGES = RuleSpec(
    "boxes_tubes_gripper_edges",
    10,
    {"max_opening": 0.08},
    "Box-shaped objects and tubes/rolls are picked either with the gripper or a suction tool and are "
    "pushed at the edges.",
    "tool: auto resolves to the gripper for boxes and tubes (suction when the region is wider than "
    "max_opening m, or when a gripper pick of the same target failed since the last pick that did "
    "not); pushes use the push "
    "tool at the far edge opposite the push direction, at mid-height.",
    tool=_gripper_for_boxes,
    edge_contact=lambda tool: tool != Tool.SUCTION,
)

# ------------------------------------------------------------------ applying them


def choose_tool(args: Mapping[str, object], sit: Situation, region: RegionInfo, notes: list[str]) -> str:
    """The tool for an action on `region`: the file's ``tool``, or by the rules for ``auto``."""
    tool = str(args.get("tool", AUTO))
    if tool != AUTO:
        return tool
    for spec, cfg in sit.active:
        if spec.tool is not None and (chosen := spec.tool(cfg, region, sit, notes)) is not None:
            return chosen
    return default_tool(sit.role)


def at_edge(tool: str, sit: Situation) -> bool:
    """Whether a push with `tool` touches the region at its edge (rule 10), not at its centroid (rule 9)."""
    return any(spec.edge_contact is not None and spec.edge_contact(tool) for spec, _ in sit.active)
