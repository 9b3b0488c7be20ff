"""Choosing a targeted action's region: the selector's pool, then the rules and the recovery, in this order.

1. The selector (`topmost`, `partially_visible`, `outermost`, `largest`, `any`, `another`, `last`,
   `on_top`) picks a pool of regions; the rules' ``candidates`` hooks narrow it (rules 4, 7).
2. The pool is ordered: by the selector when it says (`largest`, `outermost`), else by the first rule that
   orders for this action (rule 2 for acquisitions, rule 8 for displacements), else by id; ``last`` puts the
   region nearest where the previous action aimed first; the rules' ``prefer`` hooks move some first (rule 4).
3. After failures the recovery tries another target first: a region on which a pick with the tool it would
   get again, or a push, failed since the last pick (push) that did not goes after the others.
4. A push needs room inside the tray's walls (`heapseg.control.geometry.push_plan`); with the Look's range
   image, an edge push needs a feasible plan (`heapseg.control.rules.tools.planned_push`). Regions are
   tested in order only up to the first one the ``exclude`` hooks keep: what comes after the target is
   not planned for.
5. The rules' ``exclude`` hooks drop what they forbid (rule 1). The first remaining region is the target.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

from heapseg.control.geometry import outermost_first, push_plan, topological_generations
from heapseg.control.memory import nearest_first, same_target
from heapseg.control.observation import RegionInfo
from heapseg.control.requests import push_distance
from heapseg.control.rules.spec import Regions, Situation
from heapseg.control.rules.tools import at_edge, choose_tool, planned_push
from heapseg.control.vocabulary import (
    ANOTHER,
    ANY,
    LARGEST,
    LAST,
    ON_TOP,
    OUTERMOST,
    OUTWARD,
    PARTIALLY_VISIBLE,
    TOPMOST,
)
from heapseg.vocabulary import Role


def default_selector(role: Role) -> str:
    """The selector when a transition names none: the top-most region to pick, any region otherwise."""
    return TOPMOST if role is Role.ACQUISITION else ANY


def _pool(selector: str, regions: Regions, sit: Situation, notes: list[str]) -> Regions:
    if selector == TOPMOST:
        pool = [r for r in regions if r.topmost]
        if not pool:
            gens = topological_generations(sit.obs)
            pool = [r for r in regions if gens.get(r.id) == 0]
            notes.append("no region is top-most: using the top component of the condensation")
        return pool
    if selector == PARTIALLY_VISIBLE:
        return [r for r in regions if r.partially_visible]
    if selector == ANOTHER:
        return [r for r in regions if not same_target(r, sit.memory.last, sit.tolerance)]
    if selector == LAST:
        return [r for r in regions if same_target(r, sit.memory.last, sit.tolerance)]
    if selector == ON_TOP:
        tails = {u for u, v in sit.obs.edges if u != v}
        return [r for r in regions if r.id in tails]
    return regions


def _order(selector: str, pool: Regions, sit: Situation, notes: list[str]) -> Regions:
    if selector == LARGEST:
        return sorted(pool, key=lambda r: (-r.size[0] * r.size[1], r.id))
    if selector == OUTERMOST:
        return outermost_first(pool, sit.obs)
    for spec, cfg in sit.active:
        if spec.order is not None and (ordered := spec.order(cfg, pool, sit, notes)) is not None:
            return ordered
    return sorted(pool, key=lambda r: r.id)


def others_first(
    regions: Regions, failed: Callable[[RegionInfo], bool], notes: list[str], why: str
) -> Regions:
    """`regions` with those that `failed` after the others (stable), unless all failed: after a failure the
    recovery tries another target first instead of repeating what just failed the same way."""
    tried = [r for r in regions if failed(r)]
    if not tried or len(tried) == len(regions):
        return regions
    notes.append(f"{why}: other regions first")
    return [r for r in regions if r not in tried] + tried


def _recovery(ordered: Regions, args: Mapping[str, object], sit: Situation, notes: list[str]) -> Regions:
    failures = sit.memory.failures(sit.role)
    if not failures:
        return ordered
    if sit.role is Role.ACQUISITION:  # another tool may succeed where this one failed (rule 10)

        def failed_alike(r: RegionInfo) -> bool:
            tool = choose_tool(args, sit, r, [])
            return any(f.tool == tool and same_target(r, f, sit.tolerance) for f in failures)

        return others_first(ordered, failed_alike, notes, f"a {sit.kind} with this tool failed on it")
    return others_first(
        ordered,
        lambda r: any(same_target(r, f, sit.tolerance) for f in failures),
        notes,
        f"a {sit.kind} failed on it",
    )


def _roomy(
    ordered: Regions,
    args: Mapping[str, object],
    sit: Situation,
    notes: list[str],
    wanted: Callable[[RegionInfo], bool],
) -> Regions:
    """The regions of `ordered` with room to be pushed inside the walls (with a range image, with a feasible
    edge push), tested in order up to the first roomy one `wanted` accepts (all when none is): a push plan
    costs milliseconds and three tools may be weighed per region, so the regions after the target are not
    planned for (nor named in the notes)."""
    how = str(args.get("direction", OUTWARD))
    distance = push_distance(args, sit)
    unplanned: list[str] = []

    def room(r: RegionInfo) -> bool:
        tool = choose_tool(args, sit, r, [])
        plan = planned_push(r, sit, tool)
        if plan is not None:
            if plan.best is None:
                unplanned.append(f"region {r.id}: {plan.why_not}")
            return plan.best is not None
        return push_plan(r, sit.obs, how, distance, at_edge(tool, sit)) is not None

    roomy: list[RegionInfo] = []
    tested = 0
    for r in ordered:
        tested += 1
        if room(r):
            roomy.append(r)
            if wanted(r):
                break
    if unplanned:
        notes.append("no feasible push of " + "; ".join(unplanned))
    if len(roomy) + len(unplanned) < tested:
        notes.append("no room to push a region against the tray walls")
    return roomy


def _excluded(ordered: Regions, sit: Situation) -> set[int]:
    """Ids of the regions of `ordered` the rules' ``exclude`` hooks drop (rule 1), notes discarded."""
    kept = list(ordered)
    for spec, cfg in sit.active:
        if spec.exclude is not None:
            kept, _ = spec.exclude(cfg, kept, sit, [])
    ids = {r.id for r in kept}
    return {r.id for r in ordered if r.id not in ids}


def choose_target(args: Mapping[str, object], sit: Situation) -> tuple[RegionInfo | None, list[str], str]:
    """(target, notes, reason when there is none) for the targeted action of `sit` with `args`."""
    notes: list[str] = []
    selector = str(args.get("target", default_selector(sit.role)))
    what = selector.replace("_", " ")
    regions = list(sit.obs.regions)
    if not regions:
        return None, notes, "no regions in the scene"
    pool = _pool(selector, regions, sit, notes)
    for spec, cfg in sit.active:
        if spec.candidates is not None:
            pool = spec.candidates(cfg, pool, sit, notes)
    if not pool:
        why = f": {notes[-1]}" if notes else ""
        return None, notes, f"no {what} region to {sit.kind}{why}"
    ordered = _order(selector, pool, sit, notes)
    if selector == LAST:
        ordered = nearest_first(ordered, sit.memory.last)
    for spec, cfg in sit.active:
        if spec.prefer is not None:
            ordered = spec.prefer(cfg, ordered, sit, notes)
    ordered = _recovery(ordered, args, sit, notes)
    if sit.role is Role.LOCAL_DISPLACEMENT and sit.obs.workspace is not None:
        dropped = _excluded(ordered, sit)  # no planning: the first target they keep ends the search
        ordered = _roomy(ordered, args, sit, notes, lambda r: r.id not in dropped)
        if not ordered:
            why = f": {notes[-1]}" if notes else ""  # what each plan said (something lies on it, ...)
            return None, notes, f"no {what} region has room to be pushed{why}"
    for spec, cfg in sit.active:
        if spec.exclude is not None:
            ordered, why = spec.exclude(cfg, ordered, sit, notes)
            if not ordered:
                return None, notes, why
    return ordered[0], notes, ""
