"""The paper's claims (Tsikos & Bajcsy, EXPERIMENTS and CONCLUSIONS) measured in the simulation, with 95 %
intervals and a verdict each.

    .venv/bin/python bench/paper_findings.py [--seeds 100-119] [--workers 2] [--out DIR]
        [--accels 2.5,5,10,20] [--no-sweep]

Runs strategy 1 on every scene family below and strategies 2-4 on the paper's heaps (families/paper.yaml,
the same seeds), each episode with the trail of what every action did (`heapseg.experiments.trail`), then
one shake of the rings and of the paper's heaps per stage acceleration in `--accels` (the stage's top speed
scaled so that its stroke stays 25 mm). Prints the table, and writes it as Markdown (DIR/findings.md) and a
plot (DIR/findings.png). Episodes are kept in DIR/episodes.jsonl and the
shakes in DIR/sweep.jsonl: run the same command again to resume. The claims, their lines and verdicts are
defined in `heapseg.experiments.findings`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
from functools import partial
from pathlib import Path
from typing import Any

from heapseg.cell.config import CellConfig
from heapseg.experiments import evaluate, make_backend, parse_seeds, plan
from heapseg.experiments.findings import findings
from heapseg.experiments.findings_report import write
from heapseg.experiments.plan import Job
from heapseg.experiments.trail import episode_trail, shake_trial

ROOT = Path(__file__).resolve().parents[1]
STRATEGY_1 = str(ROOT / "strategies/strategy-1.yaml")
OTHERS = [str(ROOT / f"strategies/strategy-{i}.yaml") for i in (2, 3, 4)]
FAMILIES = [
    "scenes/families/paper.yaml",
    "scenes/families/paper-porous.yaml",
    "scenes/families/paper-dispersed.yaml",
    "scenes/families/paper-overlapped.yaml",
    "scenes/families/paper-unstable.yaml",
    "scenes/families/paper-flats.yaml",
    "scenes/families/ring-3.yaml",
    "scenes/families/ring-4.yaml",
    "scenes/ambiguous.yaml",
]
"""Strategy 1 runs on all of them; `ambiguous` is the ring of rigid flats, against which ring-3's flexible
ones are compared."""
SWEPT = [
    "scenes/families/ring-3.yaml",
    "scenes/families/ring-4.yaml",
    "scenes/ambiguous.yaml",
    "scenes/families/paper.yaml",
]
"""The rings (does a shake break them?) and the paper's heaps (does it change what rests on what?)."""


def stage_speed(accel: float) -> float:
    """The top speed of a stage as much faster as it accelerates harder, so that its vibration keeps the
    cell's stroke (v^2 / a: 25 mm) and only its frequency grows (with the square root of the acceleration)."""
    base = CellConfig()
    return base.stage_max_speed * math.sqrt(accel / base.stage_max_accel)


def sweep(
    jobs: list[Job], accels: list[float], workers: int, path: Path, progress: bool = True
) -> list[dict[str, Any]]:
    """One shake per (acceleration, job), kept in `path` (a run resumes where it stopped)."""
    done: dict[tuple[float, str, int], dict[str, Any]] = {}
    if path.is_file():
        for line in path.read_text().splitlines():
            t = json.loads(line)
            done[(float(t["accel"]), t["scene"], int(t["seed"]))] = t
    backend = make_backend("local", workers)
    with path.open("a", encoding="utf-8") as log:
        for accel in accels:
            todo = [j for j in jobs if (accel, j.scene, j.seed) not in done]
            if progress and todo:
                print(f"shaking {len(todo)} heaps at {accel:g} m/s^2", flush=True)
            for t in backend.imap(partial(shake_trial, accel=accel, speed=stage_speed(accel)), todo):
                if not t.get("ok", True):
                    print(f"shake {t['scene']} / seed {t['seed']} failed: {t['error']}", flush=True)
                    continue
                t["accel"] = accel
                done[(accel, t["scene"], int(t["seed"]))] = t
                log.write(json.dumps(t) + "\n")
                log.flush()
    keys = {(a, j.scene, j.seed) for a in accels for j in jobs}
    return [t for k, t in done.items() if k in keys]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="100-119", help="seeds per family (report on seeds not tuned on)")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out", default=None, help="keep the results here (default: a temporary directory)")
    p.add_argument("--accels", default="2.5,5,10,20", help="stage accelerations of the shake sweep, m/s^2")
    p.add_argument("--sweep", action=argparse.BooleanOptionalAction, default=True)
    p.add_argument("--max-actions", type=int, default=None)
    a = p.parse_args()
    seeds = parse_seeds(a.seeds)
    scenes = [str(ROOT / f) for f in FAMILIES]
    # the four strategies on the paper's heaps first: a run cut short still compares them
    jobs = plan([STRATEGY_1, *OTHERS], scenes[:1], seeds, a.max_actions)
    jobs += plan([STRATEGY_1], scenes[1:], seeds, a.max_actions)
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(a.out) if a.out else Path(tmp)
        result = evaluate(jobs, out, make_backend("local", a.workers), fn=episode_trail, reports=False)
        trials: list[dict[str, Any]] = []
        if a.sweep:
            shakes = plan([STRATEGY_1], [str(ROOT / f) for f in SWEPT], seeds)
            trials = sweep(shakes, [float(x) for x in a.accels.split(",")], a.workers, out / "sweep.jsonl")
        runs: dict[tuple[str, str], list[dict[str, Any]]] = {}
        for r in result.records:
            runs.setdefault((r["strategy"], r["scene"]), []).append(r)
        found = findings(runs)
        title = (
            f"The paper's findings in the simulation: seeds {a.seeds} per family, {len(result.records)} "
            f"episodes ({result.failures} crashed), {len(trials)} shakes"
        )
        files = write(found, runs, trials, out, title)
        print("\n" + files["markdown"].read_text(encoding="utf-8"))
        if a.out:
            print(f"written: {files['markdown']}, {files['plot']}")


if __name__ == "__main__":
    main()
