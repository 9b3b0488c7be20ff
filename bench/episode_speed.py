"""Episode speed: wall seconds per action kind and per episode, and the real-time factor.

    .venv/bin/python bench/episode_speed.py [--scene scenes/paper-heap.yaml] [--seeds 0-2] [--max-actions 150]

For every strategy in strategies/. An action's wall time includes the Look after it (park, sense, perceive);
the Look alone is shown beside it. Target: a 15-object heap cleared in under 30 s of wall time.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict
from pathlib import Path

from heapseg.control.loader import load_strategy
from heapseg.episode import Episode
from heapseg.scene import load_scene

KINDS = ("look", "pick", "push", "shake", "get_tool", "release_tool", "stop")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/paper-heap.yaml")
    ap.add_argument(
        "--strategies", nargs="*", default=sorted(str(p) for p in Path("strategies").glob("*.yaml"))
    )
    ap.add_argument("--seeds", default="0-2")
    ap.add_argument("--max-actions", type=int, default=150)
    a = ap.parse_args()
    lo, hi = (int(x) for x in a.seeds.split("-"))
    scene = load_scene(a.scene)
    print(f"episode speed: {scene.name}, seeds {lo}-{hi}, budget {a.max_actions} actions")
    header = (
        " ".join(f"{k:>7}" for k in ("look", "pick", "push", "shake")) + "  (mean wall s per action kind)"
    )
    print(
        f"{'strategy':<12} {'seed':>4} {'conv':>5} {'removed':>8} {'steps':>5} {'wall s':>7} {'sim s':>7} "
        f"{'RTF':>5} {'look-only':>9}  {header}"
    )
    for path in a.strategies:
        strategy = load_strategy(path)
        walls = []
        for seed in range(lo, hi + 1):
            per_kind: dict[str, list[float]] = defaultdict(list)
            looks: list[float] = []
            t0 = time.perf_counter()
            with Episode(scene, strategy, seed=seed, max_actions=a.max_actions) as ep:
                s = ep.run().to_dict()
                for r in ep.history:
                    per_kind[r.request.kind].append(r.wall_ms / 1e3)
                    if r.look_ms:
                        looks.append(r.look_ms / 1e3)
            wall = time.perf_counter() - t0
            walls.append(wall)
            cols = " ".join(
                f"{statistics.mean(per_kind[k]):7.2f}" if per_kind[k] else f"{'-':>7}"
                for k in ("look", "pick", "push", "shake")
            )
            rtf = s["sim_seconds"] / s["wall_seconds"] if s["wall_seconds"] else float("nan")
            look_only = statistics.mean(looks) if looks else float("nan")
            print(
                f"{strategy.name:<12} {seed:>4} {'yes' if s['converged'] else 'no':>5} "
                f"{s['objects_removed']:>3}/{s['objects']:<4} {s['steps']:>5} {wall:7.1f} "
                f"{s['sim_seconds']:7.1f} "
                f"{rtf:5.1f} {look_only:9.3f}  {cols}"
            )
        print(
            f"{strategy.name:<12} mean wall per episode {statistics.mean(walls):.1f} s "
            "(incl. building the heap)"
        )


if __name__ == "__main__":
    main()
