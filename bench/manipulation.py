"""Manipulation benchmark: how well the hand does, per strategy, over the scene families.

    .venv/bin/python bench/manipulation.py --out DIR [--seeds 0-49] [--workers 2] [--families mail packed]

Runs every (strategy, family file, seed) episode through `heapseg.experiments.evaluate` (a process pool,
resumable: run the same command again and only the missing episodes run), with a job function that also
judges each push by simulation truth and times the planners. Prints, per strategy, over mail, packed and
cavity heaps (porous and hole heaps apart, where suction is expected to fail):

- convergence (the automaton reached EMPTY) and completion (every object removed, at most 10 consecutive
  failures), per family;
- grasp success: objects removed / picks;
- push success: pushes that moved their object (its body by at least `MOVED` m) and left it separated
  (no other object within `SEPARATED` m of it), by simulation truth;
- tool changes and actions (picks, pushes, shakes) per object;
- wall time per episode, and the planners' cost per pick or push (all planning for a decision, the height
  map included) and per plan.

The targets (issue 11) are printed beside the figures; a figure short of its target is marked.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable
from pathlib import Path
from statistics import fmean, median
from typing import Any

import numpy as np

from heapseg.control.planners.plans import PushPlan
from heapseg.experiments import aggregate, evaluate, make_backend, parse_seeds, plan
from heapseg.experiments.plan import Job

ROOT = Path(__file__).resolve().parents[1]
STRATEGIES = tuple(sorted((ROOT / "strategies").glob("strategy-*.yaml")))
FAMILIES = ("mail", "packed", "cavity")
APART = ("porous", "hole")
MOVED = 0.01
"""m: a push moved its object when the object's body moved at least this far."""
SEPARATED = 0.003
"""m: a pushed object is separated when no other object's geometry is nearer than this."""
TARGETS = {
    "converged mail": 0.95,
    "converged packed": 0.90,
    "strategy-1 converged mail": 0.99,
    "grasp success": 0.90,
    "push success": 0.80,
    "tool changes per object": 0.5,
    "actions per object": 1.4,
    "planner ms per action": 5.0,
}


def _target_object(ep: Any, region_id: int | None) -> int | None:
    """The object most of the target region's pixels show (the sensor's truth labels of the same view)."""
    if region_id is None or ep.look is None:
        return None
    truth = ep.cell.label_image()
    ids = truth[ep.look.labels == region_id]
    ids = ids[ids > 0]
    if len(ids) == 0:
        return None
    return int(np.bincount(ids).argmax())


def _gap(ep: Any, object_id: int) -> float:
    """Metres from the object to the nearest other object in the tray (capped at 5 cm)."""
    import mujoco

    cell = ep.cell
    m, d = cell.m, cell.d
    mujoco.mj_forward(m, d)
    mine = [g for g in range(m.ngeom) if cell.geom_to_object[g] == object_id]
    in_tray = {e.id for e in cell.objects_in_tray()}
    others = [g for g in range(m.ngeom) if cell.geom_to_object[g] in in_tray - {object_id, 0}]
    best = 0.05
    fromto = np.zeros(6)
    for a in mine:
        for b in others:
            best = min(best, float(mujoco.mj_geomDistance(m, d, a, b, 0.05, fromto)))
    return best


def _promised(plan: Any) -> dict[str, Any] | None:
    """What a push's plan promised (None: the push followed no plan)."""
    if not isinstance(plan, PushPlan) or (push := plan.best) is None:
        return None
    return {
        "length": push.length,
        "separation": push.separation,
        "frees": push.frees,
        "rolls": push.rolls,
        "tool": str(plan.tool),
    }


def episode_with_pushes(job: Job) -> dict[str, Any]:
    """The episode's summary, plus each push judged by truth (moved, separated) and the planners' cost."""
    from heapseg.experiments.jobs import job_episode
    from heapseg.vocabulary import ActionKind

    pushes: list[dict[str, Any]] = []
    planner_ms: list[float] = []
    plans = 0
    with job_episode(job) as ep:
        while not ep.done:
            planner = ep.obs.planner
            spent, made = (planner.seconds, planner.plans) if planner is not None else (0.0, 0)
            state = ep.engine.snapshot()  # decide here to see the action coming, then let the step decide
            decision = ep.engine.decide(ep.obs)
            ep.engine.restore(state)
            kind = decision.request.kind
            obj = _target_object(ep, decision.request.target_region) if kind == ActionKind.PUSH else None
            before = ep.cell.d.xpos[ep.cell.body_ids[obj - 1]].copy() if obj else None
            if planner is not None and kind in (ActionKind.PICK, ActionKind.PUSH):
                planner_ms.append((planner.seconds - spent) * 1e3)
                plans += planner.plans - made
            record = ep.step()  # the same decision (the engine restored), its plans made already
            if kind == ActionKind.PUSH:
                row: dict[str, Any] = {"event": record.outcome.event if record.outcome else None}
                row["planned"] = _promised(decision.request.plan)
                if obj is not None and before is not None:
                    after = ep.cell.d.xpos[ep.cell.body_ids[obj - 1]]
                    row["moved"] = float(np.linalg.norm((after - before)[:2]))
                    row["gap"] = _gap(ep, obj)
                pushes.append(row)
        return {**ep.summary().to_dict(), "pushes": pushes, "planner_ms": planner_ms, "plans": plans}


def _moved(push: dict[str, Any]) -> bool:
    return bool(push.get("moved", 0.0) >= MOVED)


def _separated(push: dict[str, Any]) -> bool:
    """A push succeeded: it moved its object and left it apart from every other (by truth)."""
    return _moved(push) and push.get("gap", 0.0) >= SEPARATED


def push_success(records: Iterable[dict[str, Any]]) -> tuple[float | None, int]:
    rows = [p for r in records for p in r.get("pushes", [])]
    good = sum(1 for p in rows if _separated(p))
    return (good / len(rows) if rows else None), len(rows)


def promises(records: list[dict[str, Any]]) -> str:
    """Push success split by the plan's promise: a clean push to free space, a shove, or no plan."""
    names = ("clean, separated", "shove or not freed", "no plan")
    groups: dict[str, list[dict[str, Any]]] = {name: [] for name in names}
    for p in (p for r in records for p in r.get("pushes", [])):
        planned = p.get("planned")
        if planned is None:
            groups["no plan"].append(p)
        elif planned["frees"]:
            groups["clean, separated"].append(p)
        else:
            groups["shove or not freed"].append(p)
    parts = []
    for name, rows in groups.items():
        if rows:
            n = len(rows)
            moved, ok = sum(map(_moved, rows)), sum(map(_separated, rows))
            parts.append(f"{name} {n}: moved {pct(moved / n)}, separated {pct(ok / n)}")
    return "; ".join(parts) or "no pushes"


def per_object(records: list[dict[str, Any]], key: str) -> float | None:
    objects = sum(int(r["objects"]) for r in records if r.get("ok", True))
    n = sum(int(r["actions"].get(key, 0)) for r in records if r.get("ok", True))
    return n / objects if objects else None


def grasp_success(records: list[dict[str, Any]]) -> float | None:
    ok = [r for r in records if r.get("ok", True)]
    picks = sum(int(r["actions"].get("pick", 0)) for r in ok)
    return sum(int(r["objects_removed"]) for r in ok) / picks if picks else None


def pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f}%"


def num(x: float | None, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def mark(value: float | None, target: float, higher: bool = True) -> str:
    if value is None:
        return " "
    return " " if (value >= target if higher else value <= target) else "*"


def report(records: list[dict[str, Any]], seeds: str) -> str:
    by: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in records:
        by.setdefault((r["strategy"], r["scene_class"]), []).append(r)
    strategies = sorted({r["strategy"] for r in records})
    lines = [
        f"Manipulation benchmark: seeds {seeds}, {len(records)} episodes "
        f"({sum(1 for r in records if not r.get('ok', True))} crashed); * marks a figure short of its target",
        "",
        "strategy    | conv mail  packed cavity | compl mail packed cavity | grasp | push (n)   | "
        "tools/obj | acts/obj | wall s/ep | plan ms/act (p95) | ms/plan",
    ]
    for s in strategies:
        main = [r for f in FAMILIES for r in by.get((s, f), [])]
        if not main:
            continue
        conv = {f: aggregate(by.get((s, f), [])).converged_rate for f in FAMILIES}
        comp = {f: aggregate(by.get((s, f), [])).completion_rate for f in FAMILIES}
        mail_target = TARGETS["strategy-1 converged mail"] if s == "strategy-1" else TARGETS["converged mail"]
        grasp = grasp_success(main)
        push, n_push = push_success(main)
        tools = per_object(main, "tool_change")
        acts = aggregate(main).actions_per_object
        wall = fmean(float(r["wall_seconds"]) for r in main if r.get("ok", True))
        ms = [v for r in main for v in r.get("planner_ms", [])]
        plans = sum(int(r.get("plans", 0)) for r in main)
        per_plan = sum(ms) / plans if plans else None
        p95 = float(np.percentile(ms, 95)) if ms else None
        lines.append(
            f"{s:<11} | {pct(conv['mail']):>4}{mark(conv['mail'], mail_target)} "
            f"{pct(conv['packed']):>5}{mark(conv['packed'], TARGETS['converged packed'])} "
            f"{pct(conv['cavity']):>5}  | "
            f"{pct(comp['mail']):>9} {pct(comp['packed']):>6} {pct(comp['cavity']):>6} | "
            f"{pct(grasp):>4}{mark(grasp, TARGETS['grasp success'])}| "
            f"{pct(push):>4}{mark(push, TARGETS['push success'])} ({n_push:>3}) | "
            f"{num(tools):>8}{mark(tools, TARGETS['tool changes per object'], False)} | "
            f"{num(acts):>7}{mark(acts, TARGETS['actions per object'], False)} | "
            f"{wall:>9.1f} | {num(fmean(ms) if ms else None, 1):>6} ({num(p95, 1)}) "
            f"{mark(median(ms) if ms else None, TARGETS['planner ms per action'], False)}"
            f"   | {num(per_plan, 1)}"
        )
    lines += ["", "Pushes by what their plan promised (moved and separated, by truth):"]
    for s in strategies:
        lines.append(f"  {s}: {promises([r for f in FAMILIES for r in by.get((s, f), [])])}")
    lines += ["", "Apart (suction is expected to fail: strategy 1 should not converge on porous heaps):"]
    for s in strategies:
        parts = []
        for f in APART:
            rs = by.get((s, f), [])
            if rs:
                a = aggregate(rs)
                parts.append(f"{f}: converged {pct(a.converged_rate)}, removed {pct(a.objects_removed)}")
        if parts:
            lines.append(f"  {s}: " + "; ".join(parts))
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="results directory (episodes.jsonl; resumable)")
    ap.add_argument("--seeds", default="0-49")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--families", nargs="+", default=[*FAMILIES, *APART])
    ap.add_argument("--strategies", nargs="+", default=[str(p) for p in STRATEGIES])
    ap.add_argument("--max-actions", type=int, default=None)
    ap.add_argument("--report-only", action="store_true", help="print the figures of what DIR holds")
    a = ap.parse_args()
    scenes = [
        str(p)
        for p in sorted((ROOT / "scenes/families").glob("*.yaml"))
        if p.stem.rsplit("-", 1)[0] in a.families
    ]
    jobs = plan(a.strategies, scenes, parse_seeds(a.seeds), a.max_actions)
    if a.report_only:
        from heapseg.experiments.results import ResultsLog, key_of

        planned = {j.key for j in jobs}
        with ResultsLog(Path(a.out) / "episodes.jsonl") as log:
            records = [r for r in log if key_of(r) in planned]
    else:
        records = evaluate(
            jobs, Path(a.out), make_backend("local", a.workers), fn=episode_with_pushes
        ).records
    print(report(records, a.seeds))


if __name__ == "__main__":
    main()
