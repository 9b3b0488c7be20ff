"""`heapseg evaluate`: every (strategy, scene, seed) episode in parallel, resumable, with tables and plots."""

from __future__ import annotations

import argparse
import os
import signal
from pathlib import Path
from types import FrameType

PAPER_FAMILY = Path(__file__).resolve().parents[3] / "scenes" / "families" / "paper.yaml"
"""The experiments' default heaps: the paper's (15 pieces of the mail stream stacked to five layers)."""


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--strategies", nargs="+", required=True, metavar="FILE", help="strategy files")
    p.add_argument(
        "--scenes",
        nargs="+",
        default=[str(PAPER_FAMILY)],
        metavar="FILE_OR_DIR",
        help="scene files, or directories of *.yaml scene files (default: the paper's heaps, "
        "scenes/families/paper.yaml)",
    )
    p.add_argument("--seeds", default="0-99", help="seeds: 0-99, 7, or 0-4,10 (default 0-99)")
    p.add_argument(
        "--out", required=True, metavar="DIR", help="results directory (episodes.jsonl, tables, plots)"
    )
    p.add_argument(
        "--workers", type=int, default=None, metavar="N", help="parallel episodes (default: the cores)"
    )
    p.add_argument("--backend", default="local", help="local (a process pool, default) or ray")
    p.add_argument(
        "--address", default=None, metavar="ADDR", help="an existing Ray cluster (with --backend ray)"
    )
    p.add_argument(
        "--max-actions", type=int, default=None, metavar="K", help="stop each episode after K actions"
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def _terminate(signum: int, frame: FrameType | None) -> None:
    raise SystemExit(128 + signum)


def run(args: argparse.Namespace) -> int:
    from heapseg.experiments import evaluate, make_backend, parse_seeds, plan
    from heapseg.experiments.tables import markdown, rows

    seeds = parse_seeds(args.seeds)
    workers = args.workers if args.workers is not None else (os.cpu_count() or 1)
    backend = make_backend(args.backend, workers, args.address)
    jobs = plan(args.strategies, args.scenes, seeds, args.max_actions)
    previous = signal.signal(signal.SIGTERM, _terminate)
    try:
        result = evaluate(jobs, Path(args.out), backend, progress=not args.no_progress)
    finally:
        signal.signal(signal.SIGTERM, previous)
    header, body = rows(result.records, "strategy")
    print(markdown(header, body, 1), end="")
    print(
        f"\n{len(result.records)} episodes ({result.ran} run now, {result.skipped} already done, "
        f"{result.failures} failed) in {result.seconds:.0f} s; results in {args.out}"
    )
    return 0
