"""The planners on one Look, on demand and remembered: what the request builders and the rules ask.

The engine weighs every outgoing transition at a decision, and rules 2, 4 and 10 ask about several regions
and tools; each plan is made once per Look (the first time it is asked for) and kept. The height map is
built at the first question, not at the Look: a look, a shake or a stop needs none.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import TypeVar

from heapseg.control.planners.drag import drag_target, plan_drag
from heapseg.control.planners.grasp import plan_grasp
from heapseg.control.planners.hand import DEFAULT_HAND, HandGeometry
from heapseg.control.planners.params import DEFAULT_PARAMS, PlannerParams
from heapseg.control.planners.plans import GraspPlan, PlanningError, PushPlan, Rejection, SuctionPlan, Vec2
from heapseg.control.planners.push import may_free, plan_push, push_target
from heapseg.control.planners.roll import plan_roll, rollable
from heapseg.control.planners.scene import PlanningScene
from heapseg.control.planners.suction import plan_suction
from heapseg.perception.image import RangeImage
from heapseg.perception.look import LookResult
from heapseg.vocabulary import Tool

Plan = GraspPlan | SuctionPlan | PushPlan
"""Any planner's answer."""
T = TypeVar("T")
DIRECTION_DIGITS = 3
"""Push directions are remembered to this many decimals (a thousandth of a radian)."""


class Planner:
    """The grasp, suction and push planners on one Look's range image, each plan made once."""

    def __init__(
        self,
        image: RangeImage,
        look: LookResult,
        hand: HandGeometry = DEFAULT_HAND,
        params: PlannerParams = DEFAULT_PARAMS,
    ) -> None:
        self.image = image
        self.look = look
        self.hand = hand
        self.params = params
        self._scene: PlanningScene | None = None
        self._grasps: dict[int, GraspPlan | None] = {}
        self._seals: dict[int, SuctionPlan | None] = {}
        self._pushes: dict[tuple[int, Vec2 | None, str], PushPlan | None] = {}
        self._drags: dict[tuple[int, Vec2 | None], PushPlan | None] = {}
        self.seconds = 0.0
        """Wall time spent planning on this Look (the height map included)."""
        self.plans = 0
        """Plans made (not those answered from memory)."""

    def forgetful(self) -> Planner:
        """A planner on the same Look that remembers nothing yet: what a snapshot keeps (the height map,
        the point arrays and the plans are megabytes a Look, and made again, the same, when asked)."""
        return Planner(self.image, self.look, self.hand, self.params)

    @property
    def scene(self) -> PlanningScene:
        if self._scene is None:
            t0 = time.perf_counter()
            self._scene = PlanningScene.from_look(self.image, self.look, self.hand, self.params)
            self.seconds += time.perf_counter() - t0
        return self._scene

    def knows(self, region_id: int) -> bool:
        """Whether `region_id` is a region of this Look."""
        return any(r.id == region_id for r in self.look.regions)

    def grasp(self, region_id: int) -> GraspPlan | None:
        """The gripper's plan for `region_id` (None: not a region of this Look)."""
        if region_id not in self._grasps:
            self._grasps[region_id] = self._made(lambda: plan_grasp(self.scene, region_id), region_id)
        return self._grasps[region_id]

    def suction(self, region_id: int) -> SuctionPlan | None:
        """The suction tool's plan for `region_id` (None: not a region of this Look)."""
        if region_id not in self._seals:
            self._seals[region_id] = self._made(lambda: plan_suction(self.scene, region_id), region_id)
        return self._seals[region_id]

    def push(
        self, region_id: int, direction: Vec2 | None, tool: Tool = Tool.PUSH_TOOL, separating: bool = False
    ) -> PushPlan | None:
        """An edge push of `region_id` with `tool` along `direction` or near it (any way when None); a tube
        no edge push can move is rolled (`planners.roll`). `separating`: kept to the pushes that set the
        object apart (`PushPlan.separating`)."""
        asked = _rounded(direction)
        if separating and (why := self._cannot_free(region_id, asked, tool)) is not None:
            return PushPlan(region_id, None, (), tool, unplanned=why)
        key = (region_id, asked, str(tool))
        if key not in self._pushes:
            self._pushes[key] = self._made(lambda: self._edge_or_roll(region_id, asked, tool), region_id)
        plan = self._pushes[key]
        return plan.separating if separating and plan is not None else plan

    def _edge_or_roll(self, region_id: int, asked: Vec2 | None, tool: Tool) -> PushPlan:
        """The edge push; for a tube with none, the roll (its candidates after the edge push's rejected)."""
        edge = plan_push(self.scene, region_id, asked, tool)
        if edge.best is not None or not rollable(self.scene, region_id):
            return edge
        roll = plan_roll(self.scene, region_id, asked, tool)
        if roll.best is None:
            return replace(edge, candidates=edge.candidates + roll.candidates)
        return replace(roll, candidates=roll.candidates + edge.candidates)

    def drag(self, region_id: int, direction: Vec2 | None, separating: bool = False) -> PushPlan | None:
        """A suction drag of `region_id` (a flat, rule 9) along `direction` or near it (any way when None);
        `separating` as for `push`."""
        asked = _rounded(direction)
        if separating and (why := self._cannot_free(region_id, asked, None)) is not None:
            return PushPlan(region_id, None, (), Tool.SUCTION, unplanned=why)
        if (region_id, asked) not in self._drags:
            seals = self.suction(region_id)
            plan = self._made(lambda: plan_drag(self.scene, region_id, asked, seals), region_id)
            self._drags[region_id, asked] = plan
        plan = self._drags[region_id, asked]
        return plan.separating if separating and plan is not None else plan

    def _cannot_free(self, region_id: int, asked: Vec2 | None, tool: Tool | None) -> Rejection | None:
        """Why no push of `region_id` around `asked` with `tool` (None: a drag) can set it apart, or None
        when one may: something lies on it (`Target.riders`), or no path frees it (`push.may_free`, on the
        window that push sees; never said of a tube, whose roll goes other ways). No plan is needed to know
        that it cannot: the object's path is every pusher's."""
        if not self.knows(region_id):
            return None  # no plan either
        t0 = time.perf_counter()
        try:
            scene = self.scene
            seen = drag_target(scene, region_id) if tool is None else push_target(scene, region_id, tool)
            if seen.riders:
                return Rejection.CARRIES
            if rollable(scene, region_id) or may_free(scene, seen, asked):
                return None
            return Rejection.NOT_FREED
        except PlanningError:
            return None  # a sliver with no pixel of its own: no plan either
        finally:
            self.seconds += time.perf_counter() - t0

    def _made(self, make: Callable[[], T], region_id: int) -> T | None:
        if not self.knows(region_id):
            return None
        _ = self.scene  # built and timed apart, once
        t0 = time.perf_counter()
        try:
            plan = make()
        except PlanningError:
            plan = None  # a sliver with no pixel of its own: nothing to plan on
        self.seconds += time.perf_counter() - t0
        self.plans += 1
        return plan


def _rounded(direction: Vec2 | None) -> Vec2 | None:
    """A direction as remembered and asked of the planner (to a thousandth)."""
    if direction is None:
        return None
    return round(direction[0], DIRECTION_DIGITS), round(direction[1], DIRECTION_DIGITS)
