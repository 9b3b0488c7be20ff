"""`heapseg run SCENE --strategy FILE`: one episode, headless, to the goal, a fatal state or the budget."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from heapseg.episode.summary import EpisodeSummary


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("scene", help="a scene file (heapseg-scene/1)")
    p.add_argument("--strategy", required=True, help="a strategy file (heapseg-strategy/1)")
    p.add_argument("--seed", type=int, default=0, help="seed of the heap, the sensor noise and the automaton")
    p.add_argument("--max-actions", type=int, default=None, metavar="K", help="stop after K actions")
    p.add_argument("--json", action="store_true", help="print one summary object")
    p.add_argument("--trace", metavar="PATH", help="write every step as a JSON line to PATH")


def run(args: argparse.Namespace) -> int:
    from heapseg.control.loader import load_strategy
    from heapseg.episode import Episode
    from heapseg.errors import HeapsegError
    from heapseg.scene import load_scene

    scene = load_scene(args.scene)
    strategy = load_strategy(args.strategy)
    if args.max_actions is not None and args.max_actions < 1:
        raise HeapsegError(f"--max-actions must be at least 1, got {args.max_actions}")
    trace = None
    if args.trace:
        path = Path(args.trace)
        path.parent.mkdir(parents=True, exist_ok=True)
        trace = path.open("w", encoding="utf-8")
    try:
        with Episode(scene, strategy, seed=args.seed, max_actions=args.max_actions) as ep:
            while not ep.done:
                record = ep.step()
                if trace is not None:
                    trace.write(json.dumps(record.to_json()) + "\n")
                if not args.json:
                    print(_line(record.to_json()), flush=True)
            summary = ep.summary()
    finally:
        if trace is not None:
            trace.close()
    if args.json:
        print(json.dumps(summary.to_dict()))
    else:
        print(_summary_text(summary))
    if not summary.converged:
        print(f"heapseg run: did not converge: {summary.why}", file=sys.stderr)
    return 0


def _line(step: dict[str, Any]) -> str:
    action = step["action"]
    target = f" region {action['target_region']}" if action.get("target_region") is not None else ""
    tool = f" with {action['tool']}" if action.get("tool") else ""
    event = f" -> {step['outcome']['event']}" if step["outcome"] else ""
    patho = f" [{step['pathological']}]" if step["pathological"] else ""
    return (
        f"{step['step']:>3} {step['state']:<14} {action['kind']}{target}{tool}{event}{patho}"
        f" => {step['next_state']}"
    )


def _summary_text(s: EpisodeSummary) -> str:
    acts = ", ".join(f"{k} {v}" for k, v in s.actions.items())
    patho = ", ".join(f"{k} {v}" for k, v in s.pathological.items()) or "none"
    return "\n".join(
        [
            f"{'converged' if s.converged else 'did not converge'}: {s.why}",
            f"actions: {acts}",
            f"objects removed {s.objects_removed} of {s.objects}, lost {s.objects_lost}, "
            f"tool losses {s.tool_losses}; pathological: {patho}",
            f"{s.steps} steps, {s.sim_seconds:.1f} s simulated in {s.wall_seconds:.1f} s",
        ]
    )
