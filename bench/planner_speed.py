"""Planner speed: milliseconds per plan (median and p95) on real Looks of shipped heaps.

    .venv/bin/python bench/planner_speed.py [--seeds 0-2] [--repeats 5] [--show]

For each scene (scenes/paper-heap.yaml at each seed, scenes/families/packed-*.yaml) the cell is built, one
range image sensed and perceived; then every region is planned for by each planner, `--repeats` times:
the grasp, the suction seal, and the push (outward from the heap's centroid, as strategies ask). Figures
are wall time and this process's CPU time (the machine is shared: CPU time shows the cost without the
wait). The scene's height map, built once per Look, is timed apart. Target: <= 5 ms per plan. `--show`
prints what each planner chose for each region of each Look.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from heapseg.cell.cell import Cell
from heapseg.control.planners import PlanningScene, plan_grasp, plan_push, plan_suction
from heapseg.perception.look import LookResult, perceive
from heapseg.scene import load_scene


def percentile(values: list[float], q: float) -> float:
    return float(np.percentile(np.asarray(values), q)) if values else math.nan


def timed(fn: Callable[[], Any]) -> tuple[float, float, Any]:
    """(wall ms, CPU ms, result) of one call."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return (time.perf_counter() - w) * 1e3, (time.process_time() - c) * 1e3, out


def outward(look: LookResult, centroid: tuple[float, float, float]) -> tuple[float, float]:
    """The direction away from the heap's centroid (from the tray's centre when it sits on it)."""
    hx = sum(r.centroid[0] for r in look.regions) / len(look.regions)
    hy = sum(r.centroid[1] for r in look.regions) / len(look.regions)
    for dx, dy in ((centroid[0] - hx, centroid[1] - hy), (centroid[0], centroid[1])):
        n = math.hypot(dx, dy)
        if n > 1e-6:
            return dx / n, dy / n
    return 1.0, 0.0


def describe(region_id: int, shape: str, grasp: Any, seal: Any, push: Any) -> str:
    g = grasp.best
    text = f"  region {region_id:>2} {shape:<4} "
    text += (
        f"grasp yaw {g.yaw_deg:6.1f} open {g.opening * 1e3:4.0f} mm score {g.score:.2f}"
        if g
        else f"grasp none ({grasp.why_not})"
    )
    s = seal.best
    text += f" | seal score {s.score:.2f}" if s else f" | seal none ({seal.why_not})"
    p = push.best
    if p:
        heading = math.degrees(math.atan2(p.direction[1], p.direction[0]))
        clean = "clean" if p.clean else "shoves"
        text += f" | push {heading:5.0f} deg {p.length * 1e3:4.0f} mm {clean} score {p.score:.2f}"
    else:
        text += f" | push none ({push.why_not})"
    return text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="0-2", help="seeds of scenes/paper-heap.yaml")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--show", action="store_true", help="print each planner's choice per region")
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.seeds.split("-"))
    runs = [("scenes/paper-heap.yaml", seed) for seed in range(lo, hi + 1)]
    runs += [(str(p), None) for p in sorted(Path("scenes/families").glob("packed-*.yaml"))]
    planners: dict[str, list[tuple[float, float]]] = {"grasp": [], "suction": [], "push": []}
    builds: list[tuple[float, float]] = []
    regions = 0
    for path, seed in runs:
        with Cell(load_scene(path), seed=seed) as cell:
            image = cell.sense()
        look = perceive(image)
        if not look.regions:
            continue
        wall, cpu, scene = timed(lambda: PlanningScene.from_look(image, look))  # noqa: B023
        builds.append((wall, cpu))
        if a.show:
            print(f"{path} (seed {seed}): {len(look.regions)} regions, {look.state.value}")
        for region in look.regions:
            regions += 1
            u = outward(look, region.centroid)
            calls = {
                "grasp": lambda r=region: plan_grasp(scene, r.id),  # noqa: B023
                "suction": lambda r=region: plan_suction(scene, r.id),  # noqa: B023
                "push": lambda r=region, u=u: plan_push(scene, r.id, u),  # noqa: B023
            }
            chosen = {}
            for name, call in calls.items():
                call()  # warm: first calls allocate
                for _ in range(a.repeats):
                    w, c, chosen[name] = timed(call)
                    planners[name].append((w, c))
            if a.show:
                print(
                    describe(region.id, str(region.shape), chosen["grasp"], chosen["suction"], chosen["push"])
                )
    print(f"planner speed: {len(runs)} Looks, {regions} regions, {a.repeats} repeats each")
    print(
        f"{'':<22} {'plans':>6} {'wall median':>12} {'wall p95':>9} {'cpu median':>11} {'cpu p95':>8}  (ms)"
    )
    rows = [("height map (per Look)", builds), *((f"{k} (per plan)", v) for k, v in planners.items())]
    for name, samples in rows:
        walls, cpus = [s[0] for s in samples], [s[1] for s in samples]
        print(
            f"{name:<22} {len(samples):>6} {statistics.median(walls):>12.2f} {percentile(walls, 95):>9.2f} "
            f"{statistics.median(cpus):>11.2f} {percentile(cpus, 95):>8.2f}"
        )


if __name__ == "__main__":
    main()
