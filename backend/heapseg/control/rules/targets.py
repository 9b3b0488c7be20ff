"""The rules that choose an action's target: 1 (no repeats), 2 (topological acquisition), 4 (non-graspable
objects are displaced), 7 (partially visible objects are displaced) and 8 (outermost first)."""

from __future__ import annotations

from collections.abc import Mapping

from heapseg.control.geometry import outermost_first, topological_generations
from heapseg.control.memory import nearest_first, same_target
from heapseg.control.rules.spec import Regions, RuleConfig, RuleSpec, Situation
from heapseg.control.rules.tools import best_pick_value, graspable, why_not_graspable
from heapseg.vocabulary import Pathological, Role

# ------------------------------------------------------------------ rule 1


def _no_repeat(cfg: RuleConfig, ordered: Regions, sit: Situation, notes: list[str]) -> tuple[Regions, str]:
    x = int(cfg.params["x"])
    last = sit.memory.last
    if last is None or last.kind != sit.kind or sit.memory.repeats < x:
        return ordered, ""
    kept = [r for r in ordered if not same_target(r, last, sit.tolerance)]
    if len(kept) == len(ordered):
        return ordered, ""
    notes.append(f"rule 1: not a {x + 1}th {sit.kind} on region {last.target}")
    if not kept:
        where = f" at ({last.centroid[0]:.3f}, {last.centroid[1]:.3f})" if last.centroid is not None else ""
        return (
            kept,
            f"rule 1 (no_repeat): {sit.kind} already repeated {x} times on region {last.target}{where}",
        )
    return kept, ""


NO_REPEAT = RuleSpec(
    "no_repeat",
    1,
    {"x": 3, "tolerance": 0.02},
    "No action is allowed to be repeated on the same object, consecutively, more than x number of times.",
    "A pick or push that would be the (x+1)-th consecutive one on the same target moves to the next "
    "candidate target, or is disabled when there is none. Two targets are the same when their "
    "centroids lie within `tolerance` m (or, without centroids, when their ids match). A pick that "
    "removed its object ends the chain (the next object at that place is another one): counters.repeats "
    "is 0 after it. Exposes counters.repeats. The verifier counts every pick and push as bounded by it.",
    exclude=_no_repeat,
    bounds=lambda source, role, targeted: targeted,
)


def same_object_tolerance(rules: Mapping[str, RuleConfig]) -> float:
    """Metres within which two centroids are the same object: rule 1's ``tolerance``, which the engine's
    repeat count and the recovery use too (switched on or not)."""
    return float(rules[NO_REPEAT.name].params["tolerance"])


# ------------------------------------------------------------------ rule 2


def _topological(cfg: RuleConfig, pool: Regions, sit: Situation, notes: list[str]) -> Regions | None:
    if sit.role is not Role.ACQUISITION:
        return None
    gens = topological_generations(sit.obs)
    notes.append("rule 2: topological order")
    if sit.obs.planner is None:
        return sorted(pool, key=lambda r: (gens.get(r.id, 0), -r.centroid[2], r.id))
    # Within a generation any order is topological: the likeliest pick first, with the tool in the hand.
    top = min(gens.get(r.id, 0) for r in pool)
    value = {r.id: round(best_pick_value(r, sit), 2) for r in pool if gens.get(r.id, 0) == top}
    return sorted(pool, key=lambda r: (gens.get(r.id, 0), -value.get(r.id, 0.0), -r.centroid[2], r.id))


TOPOLOGICAL_ACQUISITION = RuleSpec(
    "topological_acquisition",
    2,
    {},
    "Acquisition follows topological order.",
    "Pick candidates are ordered by the topological generations of the condensation of the on-top-of "
    "digraph (top-most first; inside a cycle, the whole strongly connected component counts as one); "
    "ties: with a range image, in the top generation the likeliest pick first (the planners' best score "
    "with the tools rules 9 and 10 allow, discounted for tool changes from the tool in the hand); then "
    "higher first, then by id.",
    order=_topological,
)

# ------------------------------------------------------------------ rule 4


def _graspable_only(cfg: RuleConfig, pool: Regions, sit: Situation, notes: list[str]) -> Regions:
    if sit.role is not Role.ACQUISITION:
        return pool
    kept = [r for r in pool if graspable(r, sit)]
    if len(kept) < len(pool):
        if sit.obs.planner is not None:
            dropped = "; ".join(why_not_graspable(r, sit) for r in pool if r not in kept)
            notes.append(
                f"rule 4: non-graspable regions are not picked (no feasible grasp or seal: {dropped})"
            )
        else:
            dropped = ", ".join(str(r.id) for r in pool if r not in kept)
            notes.append(f"rule 4: non-graspable regions are not picked (too wide for the tools: {dropped})")
    return kept


def _failed_pick_first(cfg: RuleConfig, ordered: Regions, sit: Situation, notes: list[str]) -> Regions:
    """Displace first the region a pick just failed on, else (with a range image) the top-most regions no
    tool has a feasible plan for: what blocks the acquisitions."""
    if sit.role is not Role.LOCAL_DISPLACEMENT:
        return ordered
    failed_pick = sit.memory.failed_pick
    if sit.memory.state == Pathological.UNABLE_TO_PICK and failed_pick is not None:
        failed = nearest_first(
            [r for r in ordered if same_target(r, failed_pick, sit.tolerance)], failed_pick
        )
        if failed:
            notes.append("rule 4: displacing the region the pick failed on")
            return failed + [r for r in ordered if r not in failed]
    if sit.obs.planner is None:
        return ordered
    stuck = [r for r in ordered if r.topmost and not graspable(r, sit)]
    if not stuck or len(stuck) == len(ordered):
        return ordered
    notes.append("rule 4: displacing the top-most regions no tool can take first")
    return stuck + [r for r in ordered if r not in stuck]


DISPLACE_NON_GRASPABLE = RuleSpec(
    "displace_non_graspable",
    4,
    {},
    "Non-graspable objects are displaced.",
    "Pick candidates exclude regions not judged graspable (with a range image: no feasible plan for a tool "
    "rules 9 and 10 allow; without: by the Look's size); a push is allowed from unable_to_pick "
    "(the loader rejects it otherwise) and then pushes the region the failed pick aimed at first; "
    "with a range image, pushes take the top-most regions no tool has a plan for first.",
    candidates=_graspable_only,
    prefer=_failed_pick_first,
    required_for=lambda source, role: (
        source == Pathological.UNABLE_TO_PICK and role is Role.LOCAL_DISPLACEMENT
    ),
)

# ------------------------------------------------------------------ rule 7


def _partially_visible(cfg: RuleConfig, pool: Regions, sit: Situation, notes: list[str]) -> Regions:
    if sit.role is not Role.LOCAL_DISPLACEMENT:
        return pool
    partial = [r for r in pool if r.partially_visible]
    if not partial and not cfg.params["strict"]:
        return pool
    notes.append("rule 7: partially visible regions")
    return partial


DISPLACE_PARTIALLY_VISIBLE = RuleSpec(
    "displace_partially_visible",
    7,
    {"strict": False},
    "Partially visible objects are displaced.",
    "Push candidates are restricted to partially visible regions when there are any (strict: only "
    "those; with none, the push is disabled).",
    candidates=_partially_visible,
)

# ------------------------------------------------------------------ rule 8


def _outermost(cfg: RuleConfig, pool: Regions, sit: Situation, notes: list[str]) -> Regions | None:
    if sit.role is not Role.LOCAL_DISPLACEMENT:
        return None
    notes.append("rule 8: outermost first")
    return outermost_first(pool, sit.obs)


OUTERMOST_FIRST = RuleSpec(
    "outermost_first",
    8,
    {},
    "Displacement proceeds in an outermost first order.",
    "Push candidates are ordered farthest from the heap centroid (mean of region centroids) first, "
    "and pushed radially outward.",
    order=_outermost,
)
