"""Look accuracy against simulation truth over many random heaps with fixed seeds.

    .venv/bin/python bench/look_accuracy.py [--scene scenes/paper-heap.yaml] [--seeds 0-49]

Prints region purity, over- and under-segmentation, shape-class accuracy, edge precision and recall on the
visible relations, state agreement, and lists the cases vision alone cannot get right (hidden objects).
Targets: shape class >= 95 %, edge F1 >= 0.9 on visible relations, state agreement >= 90 %.
"""

from __future__ import annotations

import argparse
import time

from heapseg.cell.cell import Cell
from heapseg.evaluation.accuracy import Totals, score
from heapseg.evaluation.look_report import look_at
from heapseg.scene import load_scene

TARGETS = {"shape_class_accuracy": 0.95, "edge_f1_visible": 0.90, "state_agreement": 0.90}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/paper-heap.yaml")
    ap.add_argument("--seeds", default="0-49", help="a range like 0-49")
    ap.add_argument("--verbose", action="store_true", help="list every shape error")
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.seeds.split("-"))
    scene = load_scene(a.scene)
    totals = Totals()
    shape_errors: list[str] = []
    t0 = time.perf_counter()
    for seed in range(lo, hi + 1):
        with Cell(scene, seed=seed) as cell:
            report = look_at(cell)
        s = score(report)
        totals.add(s, f"seed {seed}", report.look.state.name, report.truth.state.name)
        shape_errors += [f"seed {seed}: {e}" for e in s.shape_errors]
    elapsed = time.perf_counter() - t0
    print(f"Look accuracy: {scene.name}, seeds {lo}-{hi} ({totals.looks} heaps, {elapsed:.0f} s)")
    print(f"  regions {totals.regions}, visible objects {totals.visible_objects}, "
          f"perceived edges {totals.edges_found}, visible true edges {totals.visible_true_edges}")
    for name, value in totals.rates().items():
        target = TARGETS.get(name)
        mark = "" if target is None else (f"  (target >= {target:.0%}: " + ("met)" if value >= target else "MISSED)"))
        print(f"  {name:<22} {value:7.1%}{mark}")
    print(f"state disagreements ({len(totals.disagreements)}):")
    for line in totals.disagreements:
        print(f"  {line}")
    print(f"hidden objects, which vision alone cannot get right ({len(totals.hidden)}):")
    for line in totals.hidden:
        print(f"  {line}")
    print(f"shape errors ({len(shape_errors)}):")
    for line in shape_errors if a.verbose else shape_errors[:15]:
        print(f"  {line}")


if __name__ == "__main__":
    main()
