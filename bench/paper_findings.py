"""The paper's claims (Tsikos & Bajcsy, EXPERIMENTS), each checked against the simulation.

Runs small evaluations of strategy 1 (a few seeds per scene, a few minutes on 2 cores) through
`heapseg.experiments.evaluate`, with a job function that also keeps what each shake and each pick did
(the state before and after it), and prints one row per claim: the paper's words, the measured figures,
and whether the simulation reproduces it. Where it does not, the row says so.

    .venv/bin/python bench/paper_findings.py [--seeds 0-2] [--workers 2] [--out DIR]
"""

from __future__ import annotations

import argparse
import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

from heapseg.experiments import aggregate, evaluate, make_backend, parse_seeds, plan
from heapseg.experiments.plan import Job

ROOT = Path(__file__).resolve().parents[1]
STRATEGY = ROOT / "strategies/strategy-1.yaml"
SCENES = {
    "dispersed": "scenes/dispersed.yaml",
    "overlapped": "scenes/overlapped.yaml",
    "unstable": "scenes/unstable.yaml",
    "ambiguous": "scenes/ambiguous.yaml",
    "porous": "scenes/porous.yaml",
    "porous-01": "scenes/families/porous-01.yaml",
    "mail-01": "scenes/families/mail-01.yaml",
    "paper-heap": "scenes/paper-heap.yaml",
}
LOSSES = (
    "lost_tool",
    "tool_and_object_lost",
    "lost_object_above_workspace",
    "lost_object_away_from_workspace",
)
SCENE_STATES = ("EMPTY", "DISPERSED", "OVERLAPPED", "AMBIGUOUS", "UNSTABLE")


def episode_with_steps(job: Job) -> dict[str, Any]:
    """The episode's summary, plus per action kind and state before it: how often, how often it led out of
    that state, how often it lost a tool or an object (``acts[kind][state] = [n, left, losses]``)."""
    from heapseg.control.loader import load_strategy
    from heapseg.episode import Episode
    from heapseg.scene import load_scene

    acts: dict[str, dict[str, list[int]]] = {}
    with Episode(
        load_scene(job.scene_file),
        load_strategy(job.strategy_file),
        seed=job.seed,
        max_actions=job.max_actions,
    ) as ep:
        last_scene_state = None
        while not ep.done:
            rec = ep.step()
            kind = rec.request.kind
            if kind in ("pick", "push", "shake") and last_scene_state is not None:
                row = acts.setdefault(kind, {}).setdefault(last_scene_state, [0, 0, 0])
                row[0] += 1
                after = rec.look.state.value if rec.look is not None else None
                row[1] += int(after is not None and after != last_scene_state)
                row[2] += int(rec.pathological in LOSSES)
            if rec.look is not None:
                last_scene_state = rec.look.state.value
        return {**ep.summary().to_dict(), "acts": acts}


def acts(records: list[dict[str, Any]], kind: str, states: tuple[str, ...]) -> list[int]:
    total = [0, 0, 0]
    for r in records:
        for state, row in r.get("acts", {}).get(kind, {}).items():
            if state in states:
                total = [a + b for a, b in zip(total, row, strict=True)]
    return total


def pct(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f}%"


Claim = tuple[str, Callable[[dict[str, list[dict[str, Any]]]], tuple[str, bool | None, str]]]


def _well(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    rates = {s: aggregate(by[s]).converged_rate for s in ("unstable", "overlapped", "dispersed")}
    comp = {s: aggregate(by[s]).completion_rate for s in rates}
    ok = all(v is not None and v >= 0.8 for v in rates.values())
    fig = ", ".join(f"{s} {pct(v)} (complete {pct(comp[s])})" for s, v in rates.items())
    return f"converged: {fig}", ok, "" if ok else "converges on fewer than 80% of these heaps"


def _ambiguous(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    easy = aggregate(by["unstable"] + by["overlapped"] + by["dispersed"])
    amb = aggregate(by["ambiguous"])
    worse_conv = (amb.converged_rate or 0) < (easy.converged_rate or 0) - 0.1
    worse_eff = (amb.actions_per_object or 99) > 1.3 * (easy.actions_per_object or 0)
    fig = (
        f"ambiguous: converged {pct(amb.converged_rate)}, {amb.actions_per_object or 0:.1f} actions/object; "
        f"easy heaps: {pct(easy.converged_rate)}, {easy.actions_per_object or 0:.1f}"
    )
    ok = worse_conv or worse_eff
    return fig, ok, "" if ok else "the ambiguous ring is no harder than the easy heaps here"


def _shake(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    recs = [r for rs in by.values() for r in rs]
    n, left, _ = acts(recs, "shake", ("AMBIGUOUS",))
    if n == 0:
        return (
            "no shake from AMBIGUOUS was made",
            None,
            "not measurable: strategy 1 never shook an ambiguous heap",
        )
    share = left / n
    ok = share < 0.5
    return (
        f"{left} of {n} shakes from AMBIGUOUS left it ({pct(share)})",
        ok,
        "" if ok else "shaking removes the ambiguity more often than not",
    )


def _pick_losses(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    recs = [r for rs in by.values() for r in rs]
    na, _, la = acts(recs, "pick", ("AMBIGUOUS", "UNSTABLE"))
    nc, _, lc = acts(recs, "pick", ("DISPERSED", "OVERLAPPED"))
    if na == 0 or nc == 0:
        return f"picks through ambiguity {na}, clear picks {nc}", None, "not measurable: too few picks"
    ra, rc = la / na, lc / nc
    ok = ra > rc
    return (
        (
            f"tool/object losses per pick: {pct(ra)} through AMBIGUOUS/UNSTABLE ({la}/{na}) vs {pct(rc)} "
            f"on DISPERSED/OVERLAPPED ({lc}/{nc})"
        ),
        ok,
        "" if ok else "picking through ambiguity loses no more",
    )


def _porous(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    por = aggregate(by["porous"] + by["porous-01"])
    plain = aggregate(by["mail-01"] + by["overlapped"])
    ok = (por.converged_rate or 0) < 0.5 and (por.converged_rate or 0) < (plain.converged_rate or 0)
    fig = (
        f"porous heaps: converged {pct(por.converged_rate)}, removed {pct(por.objects_removed)}; "
        f"non-porous (mail-01, overlapped): {pct(plain.converged_rate)}"
    )
    return fig, ok, "" if ok else "strategy 1 converges on porous heaps about as often as on others"


def _five(by: dict[str, list[dict[str, Any]]]) -> tuple[str, bool | None, str]:
    recs = by["paper-heap"] + by["mail-01"]
    full = [r for r in recs if r.get("ok") and all(r["scene_states_seen"].get(s, 0) for s in SCENE_STATES)]
    seen = aggregate(recs).look_share
    ok = bool(full)
    fig = f"{len(full)} of {len(recs)} random-heap runs saw all five; Looks: " + ", ".join(
        f"{s[:4]} {pct(v)}" for s, v in seen.items()
    )
    return fig, ok, "" if ok else "no run of a random heap passed through all five scene states"


CLAIMS: tuple[Claim, ...] = (
    ("Strategy 1 performs well on unstable, overlapped and dispersed heaps", _well),
    ("Difficulties with ambiguous configurations", _ambiguous),
    ("Shaking rarely removes the ambiguity (of flats)", _shake),
    ("Picking through ambiguity raises tool and object losses", _pick_losses),
    ("Strategy 1 fails to converge with porous objects", _porous),
    ("During a run the heap enters all five scene states", _five),
)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--seeds", default="0-2")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    p.add_argument("--out", default=None, help="keep the results here (default: a temporary directory)")
    args = p.parse_args()
    jobs = plan([str(STRATEGY)], [str(ROOT / f) for f in SCENES.values()], parse_seeds(args.seeds))
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(args.out) if args.out else Path(tmp)
        result = evaluate(
            jobs,
            out,
            make_backend("local", args.workers),
            fn=episode_with_steps,
            progress=True,
            reports=args.out is not None,
        )
    by: dict[str, list[dict[str, Any]]] = {s: [] for s in SCENES}
    for r in result.records:
        by[r["scene"]].append(r)
    print(
        f"\nPaper findings (EXPERIMENTS) against the simulation: strategy 1, seeds {args.seeds}, "
        f"{len(result.records)} episodes ({result.failures} crashed)\n"
    )
    print("| claim (paper) | measured | reproduced |")
    print("|---|---|---|")
    for claim, check in CLAIMS:
        fig, ok, why = check(by)
        verdict = "yes" if ok else ("n/a" if ok is None else "NO")
        print(f"| {claim} | {fig} | {verdict}{(': ' + why) if why else ''} |")


if __name__ == "__main__":
    main()
