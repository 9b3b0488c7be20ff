"""Look accuracy against simulation truth over many random heaps with fixed seeds.

    .venv/bin/python bench/look_accuracy.py [--scene scenes/paper-heap.yaml] [--seeds 0-49[,100-349]]
    .venv/bin/python bench/look_accuracy.py --mix parcel=0.5,flat=0.5 [--count 15] [--spread 0.45]

Prints region purity, over- and under-segmentation, shape-class accuracy, edge precision and recall on the
visible relations, state agreement, and lists the cases vision alone cannot get right (hidden objects).
Targets: shape class >= 95 %, edge F1 >= 0.9 on visible relations, state agreement >= 90 %.

`--mix` builds the random heap in code instead of reading `--scene` (the scene file's other settings are
not used): with no tubes in the mix the state is not trivially UNSTABLE, so state agreement is measured on
OVERLAPPED, AMBIGUOUS and DISPERSED heaps too. The true states met are tallied. Fifteen objects poured onto
the middle of the tray always overlap; a few objects over a wider `--spread` (e.g. `--count 4 --spread 0.9`)
give dispersed heaps as well.
"""

from __future__ import annotations

import argparse
import time
from collections import Counter

from heapseg.cell.cell import Cell
from heapseg.evaluation.accuracy import Totals, score
from heapseg.evaluation.look_report import look_at
from heapseg.scene import load_scene
from heapseg.scene.spec import CLASSES, MailClass, RandomSpec, SceneSpec

TARGETS = {"shape_class_accuracy": 0.95, "edge_f1_visible": 0.90, "state_agreement": 0.90}


def parse_mix(text: str) -> tuple[tuple[MailClass, float], ...]:
    """'parcel=0.5,flat=0.5' -> (("parcel", 0.5), ("flat", 0.5))."""
    out: list[tuple[MailClass, float]] = []
    for item in text.split(","):
        name, _, share = item.partition("=")
        name = name.strip()
        if name not in CLASSES:
            raise SystemExit(f"--mix: unknown class {name!r} (one of {', '.join(CLASSES)})")
        out.append((name, float(share)))  # type: ignore[arg-type]
    return tuple(out)


def parse_seeds(text: str) -> list[int]:
    """'0-49,100-149' -> [0, ..., 49, 100, ..., 149]; a single number is a range of one."""
    out: list[int] = []
    for part in text.split(","):
        lo, _, hi = part.strip().partition("-")
        try:
            out += range(int(lo), int(hi or lo) + 1)
        except ValueError:
            raise SystemExit(f"--seeds: {part!r} is not a range like 0-49") from None
    return out


def build_scene(a: argparse.Namespace) -> SceneSpec:
    if a.mix is None:
        return load_scene(a.scene)
    mix = parse_mix(a.mix)
    name = "mix " + ",".join(f"{c}={s:g}" for c, s in mix) + f" x{a.count} spread {a.spread:g}"
    return SceneSpec(
        name=name,
        description="random heap built by bench/look_accuracy.py --mix",
        random=RandomSpec(count=a.count, mix=mix, spread=a.spread),
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/paper-heap.yaml")
    ap.add_argument(
        "--mix", default=None, help="build the heap in code with this class mix, e.g. parcel=0.5,flat=0.5"
    )
    ap.add_argument("--count", type=int, default=15, help="objects per heap with --mix")
    ap.add_argument(
        "--spread",
        type=float,
        default=RandomSpec(1).spread,
        help="with --mix: share of the tray (per axis) the objects are poured over",
    )
    ap.add_argument("--seeds", default="0-49", help="ranges like 0-49 or 0-49,100-149")
    ap.add_argument("--verbose", action="store_true", help="list every shape error")
    a = ap.parse_args()
    seeds = parse_seeds(a.seeds)
    scene = build_scene(a)
    totals = Totals()
    shape_errors: list[str] = []
    true_states: Counter[str] = Counter()
    t0 = time.perf_counter()
    for seed in seeds:
        with Cell(scene, seed=seed) as cell:
            report = look_at(cell)
        s = score(report)
        totals.add(s, f"seed {seed}", report.look.state.name, report.truth.state.name)
        true_states[report.truth.state.name] += 1
        shape_errors += [f"seed {seed}: {e}" for e in s.shape_errors]
    elapsed = time.perf_counter() - t0
    print(f"Look accuracy: {scene.name}, seeds {a.seeds} ({totals.looks} heaps, {elapsed:.0f} s)")
    print(
        f"  regions {totals.regions}, visible objects {totals.visible_objects}, "
        f"perceived edges {totals.edges_found}, visible true edges {totals.visible_true_edges}"
    )
    print("  true states: " + ", ".join(f"{k} {v}" for k, v in sorted(true_states.items())))
    for name, value in totals.rates().items():
        target = TARGETS.get(name)
        mark = (
            ""
            if target is None
            else (f"  (target >= {target:.0%}: " + ("met)" if value >= target else "MISSED)"))
        )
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
