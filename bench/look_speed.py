"""Speed of the Look: ms per range image and per perception, and the settle time of a heap.

    .venv/bin/python bench/look_speed.py [--objects 30] [--repeats 30]

For a 30-object heap at 320x240 and 640x480, with each sensor backend this machine has (depth rendering
needs a GL context; ray casting needs nothing). Target: the whole Look (sense + perceive) at 320x240 under
15 ms. Figures are medians over the repeats, measured in this one run.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace

from heapseg.cell.cell import Cell
from heapseg.cell.config import SensorConfig
from heapseg.perception.look import perceive
from heapseg.scene.spec import RandomSpec, SceneSpec


def median_ms(fn, repeats: int) -> tuple[float, object]:  # type: ignore[no-untyped-def]
    times, out = [], None
    fn()  # warm-up: first render allocates buffers
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times), out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    scene = SceneSpec("bench", random=RandomSpec(a.objects, seed=a.seed))
    t = time.perf_counter()
    with Cell(scene) as cell:
        wall = time.perf_counter() - t
        r = cell.settle_report
        print(
            f"settle: {a.objects} objects poured in {r.waves} waves, {r.sim_seconds:.2f} s simulated in "
            f"{r.wall_seconds:.2f} s wall (cell build total {wall:.2f} s), re-dropped {r.redropped}, "
            f"at rest {r.at_rest}"
        )
        state = cell.d
        base = cell.config
    print(
        f"{'resolution':<11} {'backend':<8} {'sense ms':>9} {'perceive ms':>12} {'look ms':>8} {'regions':>8}"
    )
    for width, height in ((320, 240), (640, 480)):
        for backend in ("render", "raycast"):
            config = replace(
                base, sensor=replace(SensorConfig(), width=width, height_px=height, backend=backend)
            )
            try:
                cell = Cell(scene, config=config)
            except Exception as exc:  # no GL context here: say so and go on
                print(f"{width}x{height:<7} {backend:<8} unavailable: {exc}")
                continue
            with cell:
                if cell.sensor.backend != backend:
                    print(f"{width}x{height:<7} {backend:<8} unavailable (no GL context)")
                    continue
                sense_ms, image = median_ms(cell.sense, a.repeats)
                perceive_ms, look = median_ms(lambda: perceive(image), a.repeats)  # noqa: B023
                print(
                    f"{width}x{height:<7} {backend:<8} {sense_ms:9.2f} {perceive_ms:12.2f} "
                    f"{sense_ms + perceive_ms:8.2f} {len(look.regions):8d}"
                )  # type: ignore[attr-defined]
    del state


if __name__ == "__main__":
    main()
