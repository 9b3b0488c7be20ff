"""How `heapseg evaluate` scales: episodes per minute with 1 and 2 workers, on the local pool and on Ray.

The same short real episodes (strategy 1 on small shipped scenes, a few seeds) run in each configuration; the
time counts from the start of the backend (pool spawn or Ray start) to the last episode. Target: 2 workers
do at least 1.8 times the episodes per minute of 1 worker. `load` is the machine's 1-minute load average
before each measurement: on a shared machine, figures taken under load above the core count are not
comparable.

    .venv/bin/python bench/evaluate_scaling.py [--seeds 0-2] [--synthetic MS]
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

from heapseg.experiments import evaluate, make_backend, parse_seeds, plan
from heapseg.experiments.jobs import JobFn, episode_summary
from heapseg.experiments.synthetic import Synthetic

ROOT = Path(__file__).resolve().parents[1]
SCENES = ("overlapped", "dispersed", "unstable", "flat-over-box")
TARGET = 1.8


def measure(backend: str, workers: int, fn: JobFn, seeds: tuple[int, ...]) -> tuple[int, float, int]:
    jobs = plan(
        [str(ROOT / "strategies/strategy-1.yaml")], [str(ROOT / f"scenes/{s}.yaml") for s in SCENES], seeds
    )
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        result = evaluate(
            jobs, Path(tmp), make_backend(backend, workers), fn=fn, progress=False, reports=False
        )
        seconds = time.perf_counter() - t0
    return len(result.records), seconds, result.failures


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="0-2", help="seeds per scene (default 0-2: 12 episodes)")
    p.add_argument("--backends", default="local,ray")
    p.add_argument(
        "--synthetic",
        type=float,
        default=None,
        metavar="MS",
        help="a stand-in episode burning MS ms of CPU instead of MuJoCo (the machinery alone)",
    )
    args = p.parse_args()
    fn: JobFn = Synthetic(work_ms=args.synthetic) if args.synthetic is not None else episode_summary
    seeds = parse_seeds(args.seeds)
    what = f"synthetic {args.synthetic:g} ms episodes" if args.synthetic is not None else "real episodes"
    print(f"evaluate scaling: strategy-1 on {', '.join(SCENES)} x {len(seeds)} seeds ({what})")
    print(
        f"{'backend':<8} {'workers':>7} {'episodes':>8} {'failed':>6} {'seconds':>8} {'ep/min':>8} "
        f"{'speedup':>8} {'load':>5}"
    )
    for backend in args.backends.split(","):
        base = None
        for workers in (1, 2):
            load = os.getloadavg()[0]
            n, seconds, failed = measure(backend, workers, fn, seeds)
            rate = 60 * n / seconds
            base = base or rate
            ok = "" if workers == 1 else ("  ok" if rate / base >= TARGET else f"  below {TARGET}x")
            speedup = f"{rate / base:.2f}x"
            print(
                f"{backend:<8} {workers:>7} {n:>8} {failed:>6} {seconds:>8.1f} {rate:>8.1f} {speedup:>8} "
                f"{load:>5.1f}{ok}",
                flush=True,
            )


if __name__ == "__main__":
    main()
