"""The rules that choose the tool and where it touches: 9 (flats by suction at the visible centroid) and 10
(boxes and tubes by the gripper or a suction tool, pushed at their edges).

Where rule 10 leaves a choice (a box or a tube to pick: the gripper or the suction tool) and the Look's
range image is at hand (`Observation.planner`), the tool is the one whose plan promises most: the planner's
score (an estimate of the chance of success), times `CHANGE_FACTOR` for each tool change the choice costs
from the tool in the hand. A tool that failed on the same object since the last pick that did not goes
after the others. Without a range image, the choice is by shape and size alone, as the Look measured them.

`by_shape` is the two rules' choice from the shape alone: what ``tool: auto`` means without a strategy (a
request built by hand); the rules' hooks refine it with the strategy's parameters and the engine's memory.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from heapseg.control.geometry import push_direction
from heapseg.control.memory import LastAction, same_target
from heapseg.control.observation import RegionInfo
from heapseg.control.planners.plans import MAX_SCORE, Grasp, PushPlan, Seal
from heapseg.control.rules.spec import RuleConfig, RuleSpec, Situation
from heapseg.control.vocabulary import AUTO, OUTWARD, SEPARATES
from heapseg.vocabulary import Role, Shape, Tool

CHANGE_FACTOR = 0.7
"""A tool change multiplies a tool's expected success by this (two changes, a tool put away and another
fetched, count twice). A change is a trip to the rack and back, seconds of simulated time, and a risk (a
tool that does not couple ends in unable_to_get_tool); and a tool kept in the hand is kept for the next
object too. 0.7: a planned grasp needs to promise about 1.4 times a seal's chance to be worth a change."""
FAILED_FACTOR = 0.25
"""A tool that failed on the same object since the last pick that did not: its plan counts this much (the
other tool first; the same one again only when the other has no plan, within rule 1)."""


def default_tool(role: Role) -> Tool:
    """The tool when no rule chooses: the push tool to displace, the bare gripper otherwise."""
    return Tool.PUSH_TOOL if role is Role.LOCAL_DISPLACEMENT else Tool.GRIPPER


def tool_changes(before: str, after: str) -> int:
    """Tool changes on the way from holding `before` to holding `after`: a release, an acquisition, or both
    ('none' is the bare gripper)."""
    before = Tool.GRIPPER if before not in (Tool.SUCTION, Tool.PUSH_TOOL) else before
    after = Tool.GRIPPER if after not in (Tool.SUCTION, Tool.PUSH_TOOL) else after
    if before == after:
        return 0
    return 1 if Tool.GRIPPER in (before, after) else 2


def _rule9(shape: str | None) -> Tool | None:
    return Tool.SUCTION if shape == Shape.FLAT else None


def _rule10(role: Role, shape: str | None) -> Tool | None:
    if shape not in (Shape.BOX, Shape.TUBE):
        return None
    return Tool.PUSH_TOOL if role is Role.LOCAL_DISPLACEMENT else Tool.GRIPPER


def by_shape(role: Role, shape: str | None) -> Tool:
    """Rules 9 and 10 on the shape alone (None: no region known)."""
    return _rule9(shape) or _rule10(role, shape) or default_tool(role)


# ------------------------------------------------------------------ what the planners offer


def gripper_width_limit(sit: Situation) -> float | None:
    """Rule 10's ``max_opening`` when the rule is on: the widest object the strategy grips (m)."""
    for spec, cfg in sit.active:
        if spec.name == BOXES_TUBES_GRIPPER_EDGES.name:
            return float(cfg.params["max_opening"])
    return None


def planned_seal(region: RegionInfo, sit: Situation) -> Seal | None:
    planner = sit.obs.planner
    plan = planner.suction(region.id) if planner is not None else None
    return plan.best if plan is not None else None


def planned_pick(region: RegionInfo, sit: Situation, tool: str) -> Grasp | Seal | None:
    """The plan a pick of `region` with `tool` follows (None: no range image, or no feasible plan)."""
    planner = sit.obs.planner
    if planner is None:
        return None
    if tool == Tool.SUCTION:
        return planned_seal(region, sit)
    if tool == Tool.GRIPPER:
        limit = gripper_width_limit(sit)
        if limit is not None and min(region.size[0], region.size[1]) > limit:
            return None  # rule 10: wider than this strategy grips (the planner keeps to the jaws' range)
        plan = planner.grasp(region.id)
        return plan.best if plan is not None else None
    return None


EDGE_PUSHERS = (Tool.PUSH_TOOL, Tool.SUCTION, Tool.GRIPPER)
"""What can push a box or a tube at its edge (rule 10): the push tool's blade, the suction cup's side (no
vacuum), the bare gripper's closed fingers."""


def edge_push(region: RegionInfo, tool: str, sit: Situation) -> bool:
    """Whether a push of `region` with `tool` touches it at an edge: rule 10's tools at a box or a tube;
    with a range image the suction tool's cup pushes a box at its edge too (a flat it drags: rule 9)."""
    if sit.obs.planner is not None and tool in EDGE_PUSHERS and region.shape in (Shape.BOX, Shape.TUBE):
        return True
    return at_edge(tool, sit)


def planned_push(region: RegionInfo, sit: Situation, tool: str) -> PushPlan | None:
    """The planners' answer for a push of `region` with `tool` in the direction the arguments ask: an edge
    push, or a suction drag of a flat (None: no range image, or neither); with ``separates: true``, kept to
    the pushes that leave the object apart."""
    planner = sit.obs.planner
    if planner is None or tool not in EDGE_PUSHERS:
        return None
    asked = push_direction(region, sit.obs.regions, str(sit.args.get("direction", OUTWARD)))
    separating = sit.args.get(SEPARATES) is True
    if edge_push(region, tool, sit):
        return planner.push(region.id, asked, Tool(tool), separating)
    if tool == Tool.SUCTION:
        return planner.drag(region.id, asked, separating)
    return None


def acquisition_tools(region: RegionInfo) -> tuple[Tool, ...]:
    """The tools rules 9 and 10 let pick `region`: suction for a flat, the gripper or suction otherwise."""
    return (Tool.SUCTION,) if region.shape == Shape.FLAT else (Tool.GRIPPER, Tool.SUCTION)


def graspable(region: RegionInfo, sit: Situation) -> bool:
    """Whether a tool rules 9 and 10 allow has a feasible plan for `region` (without a range image: the
    Look's judgement by size, `RegionInfo.graspable`). The tool in the hand is asked first: the tool choice
    weighs its plan first too."""
    if sit.obs.planner is None:
        return region.graspable
    tools = sorted(acquisition_tools(region), key=lambda tool: tool != held_tool(sit))
    return any(planned_pick(region, sit, tool) is not None for tool in tools)


def why_not_graspable(region: RegionInfo, sit: Situation) -> str:
    """Region `region` named (id, shape, where) with each tool's reason it has no feasible plan."""
    x, y, _ = region.centroid
    reasons = []
    for tool in acquisition_tools(region):
        plan = None
        if sit.obs.planner is not None:
            plan = (
                sit.obs.planner.suction(region.id)
                if tool == Tool.SUCTION
                else sit.obs.planner.grasp(region.id)
            )
        why = plan.why_not if plan is not None else "no plan"
        reasons.append(f"{tool}: {why or 'wider than the strategy grips (rule 10)'}")
    return f"region {region.id}, a {region.shape} at ({x:.2f}, {y:.2f}) m ({', '.join(reasons)})"


def held_tool(sit: Situation) -> str:
    """The tool in the hand at this decision (the bare gripper before anything was observed)."""
    return sit.obs.tool if sit.obs.tool in (Tool.SUCTION, Tool.PUSH_TOOL) else Tool.GRIPPER


def failed_tools(region: RegionInfo, sit: Situation) -> set[str]:
    """The tools whose action of this kind's role on the same object failed since the last one that did
    not (picks for a pick, pushes for a push)."""
    failures: tuple[LastAction, ...] = sit.memory.failures(sit.role)
    return {str(f.tool) for f in failures if f.tool is not None and same_target(region, f, sit.tolerance)}


def discount(region: RegionInfo, sit: Situation, tool: str) -> float:
    """What a plan's score is multiplied by for `tool`: a factor for each tool change from the tool in the
    hand, and for a failure of the same tool on the same object. It is also the most a plan of `tool` can
    be worth (a score is at most `MAX_SCORE`), before the plan is made."""
    value = CHANGE_FACTOR ** tool_changes(held_tool(sit), tool)
    return value * FAILED_FACTOR if tool in failed_tools(region, sit) else value


def expected_value(region: RegionInfo, sit: Situation, tool: str) -> float:
    """A pick of `region` with `tool`: its plan's score, discounted for the tool changes it costs and for a
    failure of the same tool on the same object (0 with no feasible plan)."""
    plan = planned_pick(region, sit, tool)
    return 0.0 if plan is None else plan.score * discount(region, sit, tool)


def push_value(region: RegionInfo, sit: Situation, tool: str) -> float:
    """An edge push of `region` with `tool`: its plan's score, discounted like a pick's (0: no plan)."""
    plan = planned_push(region, sit, tool)
    return 0.0 if plan is None or plan.best is None else plan.score * discount(region, sit, tool)


Value = Callable[[RegionInfo, Situation, str], float]
"""What an action of `region` with a tool promises (`expected_value`, `push_value`)."""


def weighed(
    region: RegionInfo, sit: Situation, tools: tuple[Tool, ...], value: Value
) -> dict[Tool, float | None]:
    """`value` of each of `tools` for `region`, most promising first (the tool in the hand, then the fewest
    changes); None for a tool not planned because it cannot beat one weighed already, whatever its plan
    (its `discount` times `MAX_SCORE` is less): a plan costs milliseconds."""
    held = held_tool(sit)
    bound = {tool: MAX_SCORE * discount(region, sit, tool) for tool in tools}
    values: dict[Tool, float | None] = dict.fromkeys(tools)
    best = 0.0
    for tool in sorted(tools, key=lambda t: (-bound[t], t != held)):
        if bound[tool] >= best:
            values[tool] = v = value(region, sit, tool)
            best = max(best, v)
    return values


def best_pick_value(region: RegionInfo, sit: Situation) -> float:
    """The most a pick of `region` promises with the tools rules 9 and 10 allow."""
    return max(v or 0.0 for v in weighed(region, sit, acquisition_tools(region), expected_value).values())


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
    "tool: auto resolves to suction for flats; the point is the visible region's centroid, or with a range "
    "image the planned seal point nearest it where the cup seals (not at a border or over a hole).",
    tool=_suction_for_flats,
)

# ------------------------------------------------------------------ rule 10


def _by_plans(region: RegionInfo, sit: Situation, notes: list[str]) -> str | None:
    """The tool with the best expected value (picking: the gripper or suction; pushing at the edge: the
    push tool, the cup or the fingers), with a note saying why; None when none has a plan."""
    held = held_tool(sit)
    if sit.role is Role.LOCAL_DISPLACEMENT:
        values = weighed(region, sit, EDGE_PUSHERS, push_value)
    else:
        values = weighed(region, sit, (Tool.GRIPPER, Tool.SUCTION), expected_value)
    best = max(values, key=lambda tool: (values[tool] or 0.0, tool == held))
    top = values[best] or 0.0
    if top <= 0.0:
        return None

    def said(tool: Tool, value: float | None) -> str:
        if value is None:
            return f"{tool} not planned (at most {MAX_SCORE * discount(region, sit, tool):.2f})"
        return f"{tool} {value:.2f}" if value > 0.0 else f"no {tool} plan"

    others = ", ".join(said(tool, value) for tool, value in values.items() if tool != best)
    changes = tool_changes(held, best)
    cost = f", {changes} tool change{'s' if changes > 1 else ''}" if changes else ", the tool in the hand"
    failed = [tool for tool in values if tool != best and tool in failed_tools(region, sit)]
    after = f", {' and '.join(failed)} failed on it" if failed else ""
    doing = "pushed at the edge with the" if sit.role is Role.LOCAL_DISPLACEMENT else "by the"
    notes.append(f"rule 10: {doing} {best} by the plans ({top:.2f}{cost}; {others}{after})")
    return best


def _gripper_for_boxes(cfg: RuleConfig, region: RegionInfo, sit: Situation, notes: list[str]) -> str | None:
    tool = _rule10(sit.role, region.shape)
    if tool is None:
        return None
    if sit.obs.planner is not None and (planned := _by_plans(region, sit, notes)) is not None:
        return planned
    if tool is Tool.PUSH_TOOL:
        notes.append("rule 10: pushed at the edge")
        return tool
    if min(region.size[0], region.size[1]) > float(cfg.params["max_opening"]):
        notes.append("rule 10: wider than the gripper opens, suction")
        return Tool.SUCTION
    if Tool.GRIPPER in failed_tools(region, sit):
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
    "tool: auto resolves to the gripper or the suction tool for boxes and tubes: with a range image, the one "
    "whose plan scores best, discounted for tool changes from the tool in the hand and for a failure on the "
    "same object; without one, the gripper (suction when the region is wider than max_opening m, or when "
    "a gripper pick of the same target failed since the last pick that did not); a region wider than "
    "max_opening is never gripped. Pushes are at the edge: with a range image, by the push tool's blade, "
    "the suction cup's side or the gripper's closed fingers, the one whose push plan scores best with the "
    "same discounts, at the planned contact on the object's seen outline; without one, by the push tool "
    "at the far edge opposite the push direction, at mid-height.",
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
