"""The paper's claims (Tsikos & Bajcsy, EXPERIMENTS and CONCLUSIONS), each measured on episode trails
(`heapseg.experiments.trail`) with a 95 % interval and a verdict.

A verdict is "reproduced" when the claim holds at 95 % (its interval lies on the claim's side of the line),
"not reproduced" when its opposite does, "not shown" when the interval straddles the line; a claim that is
not reproduced says why, from measured figures, as "explained: ..."; one not shown says that its interval
reaches the line, or that the episodes held no such case.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from heapseg.experiments.intervals import Mean, Rate, difference
from heapseg.vocabulary import ActionKind, MailClass, SceneState

Record = Mapping[str, Any]
Runs = Mapping[tuple[str, str], Sequence[Record]]
"""Episode lines (with their trails) by (strategy, scene)."""

S1 = "strategy-1"
EASY = ("paper-unstable", "paper-overlapped", "paper-dispersed")
RINGS = ("ring-3", "ring-4")
RIGID_RING = "ambiguous"
PAPER = "paper"
POROUS = "paper-porous"
STRATEGIES = ("strategy-1", "strategy-2", "strategy-3", "strategy-4")
REPRODUCED, NOT_REPRODUCED, NOT_SHOWN = "reproduced", "not reproduced", "not shown"


@dataclass(frozen=True)
class Finding:
    """One row of the table."""

    claim: str
    """The paper's words."""
    measured: str
    count: str
    """k of n (or the means) the verdict rests on, with the 95 % interval."""
    verdict: str
    rate: Rate | None = None
    """The rate the verdict is read from, for the plot (None when it rests on means)."""
    line: float | None = None
    """The line that rate is held against."""


def ok(records: Iterable[Record]) -> list[Record]:
    return [r for r in records if r.get("ok", True)]


def runs_of(runs: Runs, strategy: str, scenes: Iterable[str]) -> list[Record]:
    return [r for s in scenes for r in ok(runs.get((strategy, s), ()))]


def every_s1(runs: Runs) -> list[Record]:
    """Strategy 1's episodes on every scene it ran."""
    return runs_of(runs, S1, [s for st, s in runs if st == S1])


def converged(records: Sequence[Record]) -> Rate:
    return Rate(sum(1 for r in records if r["converged"]), len(records))


def manipulations_per_object(records: Sequence[Record]) -> Mean:
    """Picks, pushes and shakes per object in the heap, one value per episode."""
    kinds = (ActionKind.PICK, ActionKind.PUSH, ActionKind.SHAKE)
    return Mean(tuple(sum(r["actions"].get(k, 0) for k in kinds) / max(1, r["objects"]) for r in records))


def acts(records: Iterable[Record], kind: str, keep: Callable[[Record], bool]) -> list[Record]:
    return [a for r in records for a in r.get("acts", ()) if a["kind"] == kind and keep(a)]


def rate_of(items: Sequence[Record], hit: Callable[[Record], bool]) -> Rate:
    return Rate(sum(1 for a in items if hit(a)), len(items))


def above(rate: Rate, line: float) -> str:
    """The verdict on "the rate is above `line`"."""
    if rate.interval is None:
        return NOT_SHOWN
    lo, hi = rate.interval
    return REPRODUCED if lo > line else NOT_REPRODUCED if hi < line else NOT_SHOWN


def below(rate: Rate, line: float) -> str:
    if rate.interval is None:
        return NOT_SHOWN
    lo, hi = rate.interval
    return REPRODUCED if hi < line else NOT_REPRODUCED if lo > line else NOT_SHOWN


def more(a: Rate, b: Rate) -> tuple[str, str]:
    """The verdict on "a's rate is higher than b's", and Newcombe's interval of the difference."""
    d = difference(a, b)
    if d is None:
        return NOT_SHOWN, "difference: -"
    text = f"difference {100 * (a.k / a.n - b.k / b.n):+.0f} points [{100 * d[0]:+.0f}, {100 * d[1]:+.0f}]"
    return (REPRODUCED if d[0] > 0 else NOT_REPRODUCED if d[1] < 0 else NOT_SHOWN), text


def explained(verdict: str, why: str, *evidence: Rate) -> str:
    """The verdict with its reason: `why` (measured) explains a claim not reproduced; a claim not shown
    says that its interval reaches the line, or that the episodes held no such case at all."""
    if verdict == REPRODUCED:
        return verdict
    if verdict == NOT_SHOWN:
        if evidence and all(r.n == 0 for r in evidence):
            return f"{NOT_SHOWN}: not measured, these episodes hold no such case"
        return f"{NOT_SHOWN}: the 95 % interval reaches the claim's line (too few cases to tell)"
    return f"{verdict}; explained: {why}"


def well(runs: Runs) -> Finding:
    per = {s: converged(runs_of(runs, S1, (s,))) for s in EASY}
    pooled = converged(runs_of(runs, S1, EASY))
    verdict = above(pooled, 0.75)
    fails = [r for r in runs_of(runs, S1, EASY) if not r["converged"]]
    why = ", ".join(sorted({str(r.get("why", "")) for r in fails})) or "-"
    return Finding(
        "Strategy 1 performs well on unstable, overlapped and dispersed heaps (converges in more than 3 "
        "of 4)",
        "converged: " + "; ".join(f"{s.removeprefix('paper-')} {rate}" for s, rate in per.items()),
        f"pooled {pooled}",
        explained(verdict, f"the episodes that did not converge ended: {why}", pooled),
        pooled,
        0.75,
    )


def ambiguous(runs: Runs) -> Finding:
    rings, easy = runs_of(runs, S1, RINGS), runs_of(runs, S1, EASY)
    a, e = converged(rings), converged(easy)
    conv, diff = more(e, a)
    ma, me = manipulations_per_object(rings), manipulations_per_object(easy)
    ia, ie = ma.interval, me.interval
    harder = ia is not None and ie is not None and ia[0] > ie[1]
    verdict = REPRODUCED if conv == REPRODUCED or harder else conv
    return Finding(
        "Difficulties were observed with ambiguous configurations (rings of flexible flats, against the "
        "heaps above)",
        f"converged: rings {a}, other heaps {e}; actions per object: rings {ma}, other heaps {me}",
        f"{diff} (other heaps minus rings)",
        explained(
            verdict, "the rings converge as often, in as few actions per object, as the other heaps", a
        ),
        a,
    )


def shake_ambiguity(runs: Runs) -> Finding:
    shakes = acts(every_s1(runs), ActionKind.SHAKE, _from_ambiguous)
    left = rate_of(shakes, lambda a: a["look_after"] != SceneState.AMBIGUOUS)
    return Finding(
        "The shake action was not very effective in removing ambiguities (shakes from an AMBIGUOUS Look "
        "after which the Look is no longer AMBIGUOUS: fewer than half)",
        f"{left.k} of {left.n} shakes from AMBIGUOUS left it",
        str(left),
        explained(below(left, 0.5), "shakes remove the ambiguity more often than not", left),
        left,
        0.5,
    )


def shake_flats(runs: Runs) -> Finding:
    shakes = acts(every_s1(runs), ActionKind.SHAKE, _flat_ring)
    broke = rate_of(shakes, lambda a: a["rings_broken"] > 0)
    return Finding(
        "The shake action failed to eliminate the ambiguities caused by configurations of flats (shakes that "
        "broke a true ring of flats: fewer than half)",
        f"{broke.k} of {broke.n} shakes of a heap holding a ring of flats broke it",
        str(broke),
        explained(below(broke, 0.5), "the rings of flats come apart under the shake", broke),
        broke,
        0.5,
    )


def pick_losses(runs: Runs) -> Finding:
    records = every_s1(runs)
    through = rate_of(acts(records, ActionKind.PICK, _from_ambiguous), _loss)
    clear = rate_of(acts(records, ActionKind.PICK, _from_clear), _loss)
    verdict, diff = more(through, clear)
    return Finding(
        "Using the pick action to remove ambiguities resulted in an increased number of tool and object "
        "losses (losses per pick from AMBIGUOUS against from DISPERSED or OVERLAPPED)",
        f"losses per pick: through ambiguity {through}; clear heaps {clear}",
        diff,
        explained(
            verdict, "picks from AMBIGUOUS lose tools and objects no more often than the others", through
        ),
        through,
        clear.value,
    )


def flexible_cycles(runs: Runs) -> Finding:
    records = every_s1(runs)
    flexible = rate_of(
        acts(records, ActionKind.PICK, lambda a: _ringed(a) and a["target"]["flexible"]), _loss
    )
    rigid = rate_of(acts(runs_of(runs, S1, (RIGID_RING,)), ActionKind.PICK, _ringed), _loss)
    _, diff = more(rigid, flexible)
    return Finding(
        "Because flats are lightweight and flexible, picking broke up cyclic configurations without many "
        "tool or object losses (losses per pick of a flexible flat in a true ring: under a quarter)",
        f"flexible flats in a ring {flexible}; rigid flats in a ring ({RIGID_RING}) {rigid}",
        f"{flexible}; rigid minus flexible: {diff}",
        explained(
            below(flexible, 0.25), "picks of flexible flats out of a ring lose as many as others", flexible
        ),
        flexible,
        0.25,
    )


def porous(runs: Runs) -> Finding:
    por, plain = converged(runs_of(runs, S1, (POROUS,))), converged(runs_of(runs, S1, (PAPER,)))
    _, diff = more(plain, por)
    return Finding(
        "Strategy 1 failed to converge when the heap contained porous objects (converged on fewer than half)",
        f"converged: {POROUS} {por}; the same heaps without porous objects ({PAPER}) {plain}",
        f"{por}; {diff}",
        explained(below(por, 0.5), "strategy 1 converges on porous heaps more often than not", por),
        por,
        0.5,
    )


def five_states(runs: Runs) -> Finding:
    records = runs_of(runs, S1, (PAPER,))
    every = rate_of(records, lambda r: all(r["scene_states_seen"].get(s, 0) for s in SceneState))
    looks = [pair for r in records for pair in r.get("looks", ())]
    seen = {s: sum(1 for p, _ in looks if p == s) for s in SceneState}
    true_amb = sum(1 for _, t in looks if t == SceneState.AMBIGUOUS)
    ringed = sum(1 for r in records for a in r.get("acts", ()) if a["rings_before"])
    why = (
        f"{seen[SceneState.AMBIGUOUS]} of {len(looks)} Looks read AMBIGUOUS and {true_amb} were truly so; "
        f"{ringed} of {sum(len(r.get('acts', ())) for r in records)} actions started from a heap with a true "
        "ring: a heap stacked layer by layer from above has no ring (each object rests only on lower ones), "
        "and a ring with a tube anywhere in the heap reads UNSTABLE"
    )
    return Finding(
        "During all experiments the heap was observed to transform and to enter all five states (episodes on "
        "the paper's heaps whose Looks saw all five: more than half)",
        "Looks: " + ", ".join(f"{s.value} {seen[s]}" for s in SceneState),
        str(every),
        explained(above(every, 0.5), why, every),
        every,
        0.5,
    )


def recover(runs: Runs) -> Finding:
    rows, pooled = [], Rate(0, 0)
    for st in STRATEGIES:
        hit = [r for r in runs_of(runs, st, (PAPER,)) if sum(r["pathological"].values())]
        rate = converged(hit)
        rows.append(f"{st} {rate}")
        pooled = Rate(pooled.k + rate.k, pooled.n + rate.n)
    return Finding(
        "The strategies recover from pathological states (episodes that entered one and still converged: "
        "more than half)",
        "; ".join(rows),
        f"pooled {pooled}",
        explained(
            above(pooled, 0.5), "most episodes that entered a pathological state did not converge", pooled
        ),
        pooled,
        0.5,
    )


def tolerate(runs: Runs) -> Finding:
    records = [r for st in STRATEGIES for r in runs_of(runs, st, (PAPER,))]
    looks = [pair for r in records for pair in r.get("looks", ())]
    wrong = Rate(sum(1 for p, t in looks if p != t), len(looks))
    erred = [r for r in records if any(p != t for p, t in r.get("looks", ()))]
    rate = converged(erred)
    return Finding(
        "The strategies tolerate errors in the sensory data (episodes with a Look that disagreed with the "
        "truth that still converged: more than half)",
        f"Looks that disagreed with the truth: {wrong}",
        str(rate),
        explained(above(rate, 0.5), "episodes with a wrong Look mostly failed", rate),
        rate,
        0.5,
    )


def converge(runs: Runs) -> Finding:
    rows = [f"{st} {converged(runs_of(runs, st, (PAPER,)))}" for st in STRATEGIES]
    pooled = converged([r for st in STRATEGIES for r in runs_of(runs, st, (PAPER,))])
    return Finding(
        "The strategies converge (on the paper's heaps: more than 3 in 4)",
        "; ".join(rows),
        f"pooled {pooled}",
        explained(above(pooled, 0.75), "fewer episodes converge", pooled),
        pooled,
        0.75,
    )


CLAIMS: tuple[Callable[[Runs], Finding], ...] = (
    well,
    ambiguous,
    shake_ambiguity,
    shake_flats,
    pick_losses,
    flexible_cycles,
    porous,
    five_states,
    recover,
    tolerate,
    converge,
)


def findings(runs: Runs) -> list[Finding]:
    return [claim(runs) for claim in CLAIMS]


def _from_ambiguous(a: Record) -> bool:
    return bool(a["look_before"] == SceneState.AMBIGUOUS)


def _from_clear(a: Record) -> bool:
    return a["look_before"] in (SceneState.DISPERSED, SceneState.OVERLAPPED)


def _flat_ring(a: Record) -> bool:
    return bool(a["flat_ring_before"])


def _ringed(a: Record) -> bool:
    return bool(a["target_in_ring"]) and a["target"] is not None and a["target"]["kind"] == MailClass.FLAT


def _loss(a: Record) -> bool:
    return bool(a["loss"])
