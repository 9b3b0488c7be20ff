"""The findings as tables (Markdown) and one plot: the claims, the strategies side by side, the shake against
the stage's acceleration."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from heapseg.experiments.findings import (
    PAPER,
    STRATEGIES,
    Finding,
    Record,
    Runs,
    converged,
    manipulations_per_object,
    rate_of,
    runs_of,
)
from heapseg.experiments.intervals import Mean, Rate
from heapseg.vocabulary import ActionKind, SceneState

Row = list[str]


def strategy_rows(runs: Runs) -> list[Row]:
    """Strategies 1-4 on the same heaps (the paper family, the same seeds)."""
    rows = []
    for st in STRATEGIES:
        rs = runs_of(runs, st, (PAPER,))
        if not rs:
            continue
        per = {k: Mean(tuple(float(r["actions"].get(k, 0)) for r in rs)) for k in ActionKind}
        losses = Mean(tuple(float(r["tool_losses"] + r["objects_lost"]) for r in rs))
        rows.append(
            [
                st,
                str(converged(rs)),
                str(manipulations_per_object(rs)),
                *(f"{per[k].value:.1f}" for k in (ActionKind.PICK, ActionKind.PUSH, ActionKind.SHAKE)),
                str(losses),
            ]
        )
    return rows


STRATEGY_HEADER = [
    "strategy",
    "converged",
    "actions per object",
    "picks",
    "pushes",
    "shakes",
    "tool + object losses per episode",
]


def sweep_rows(trials: Sequence[Record]) -> list[Row]:
    """Per stage acceleration and scene: shakes that broke a true ring, changed what rests on what, and left
    an AMBIGUOUS Look."""
    rows = []
    keys = sorted({(float(t["accel"]), str(t["scene"])) for t in trials})
    for accel, scene in keys:
        ts = [t for t in trials if float(t["accel"]) == accel and t["scene"] == scene]
        ringed = [t for t in ts if t["rings_before"]]
        ambiguous = [t for t in ts if t["look_before"] == SceneState.AMBIGUOUS]
        rows.append(
            [
                f"{accel:g}",
                scene,
                str(rate_of(ringed, lambda t: t["rings_broken"] > 0)),
                str(rate_of(ts, lambda t: t["support_changed"])),
                str(rate_of(ambiguous, lambda t: t["look_after"] != SceneState.AMBIGUOUS)),
            ]
        )
    return rows


SWEEP_HEADER = [
    "stage acceleration (m/s^2)",
    "scene",
    "broke a true ring",
    "changed what rests on what",
    "left an AMBIGUOUS Look",
]


def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(c.replace("|", "/") for c in row) + " |" for row in rows]
    return "\n".join(lines)


def markdown(found: Sequence[Finding], runs: Runs, trials: Sequence[Record], title: str) -> str:
    claims = table(
        ["claim (paper)", "measured", "count, 95 % interval", "verdict"],
        [[f.claim, f.measured, f.count, f.verdict] for f in found],
    )
    parts = [f"# {title}", "", claims, "", "## Strategies 1-4 on the same heaps", ""]
    parts += [table(STRATEGY_HEADER, strategy_rows(runs)), ""]
    if trials:
        parts += [
            "## The shake against the stage's acceleration",
            "",
            table(SWEEP_HEADER, sweep_rows(trials)),
        ]
    return "\n".join(parts) + "\n"


def plot(found: Sequence[Finding], runs: Runs, trials: Sequence[Record], path: Path) -> Path:
    """findings.png: each claim's rate with its interval and its line; the strategies' convergence; the
    share of shakes breaking a ring against the stage's acceleration."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(17, 5.5), gridspec_kw={"width_ratios": [2.2, 1, 1.2]})
    rated = [(f, f.rate) for f in found if f.rate is not None and f.rate.n]
    _bars(a1, [f"C{i + 1}" for i in range(len(rated))], [r for _, r in rated])
    for i, (f, _) in enumerate(rated):
        if f.line is not None:
            a1.hlines(f.line, i - 0.4, i + 0.4, colors="k", linestyles="dashed")
    a1.set_title("claims: measured rate, 95 % interval, the claim's line (dashed)")
    strategies = [st for st in STRATEGIES if runs_of(runs, st, (PAPER,))]
    _bars(a2, strategies, [converged(runs_of(runs, st, (PAPER,))) for st in strategies])
    a2.set_title("converged on the paper's heaps")
    by_scene: dict[str, list[tuple[float, Rate]]] = {}
    for t_accel, scene in sorted({(float(t["accel"]), str(t["scene"])) for t in trials}):
        ringed = [
            t for t in trials if float(t["accel"]) == t_accel and t["scene"] == scene and t["rings_before"]
        ]
        if ringed:
            by_scene.setdefault(scene, []).append((t_accel, rate_of(ringed, lambda t: t["rings_broken"] > 0)))
    for scene, points in by_scene.items():
        xs = [x for x, _ in points]
        ys = [r.value or 0.0 for _, r in points]
        err = _errors([r for _, r in points])
        a3.errorbar(xs, ys, yerr=err, marker="o", capsize=3, label=scene)
    a3.set_xscale("log")
    a3.set_xlabel("stage acceleration, m/s^2")
    a3.set_title("shakes that broke a true ring")
    if by_scene:
        a3.legend()
    for ax in (a1, a2, a3):
        ax.set_ylim(0, 1.05)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _errors(rates: Sequence[Rate]) -> list[list[float]]:
    lows, highs = [], []
    for r in rates:
        lo, hi = r.interval or (0.0, 0.0)
        v = r.value or 0.0
        lows.append(v - lo)
        highs.append(hi - v)
    return [lows, highs]


def _bars(ax: Any, labels: Sequence[str], rates: Sequence[Rate]) -> None:
    ax.bar(range(len(rates)), [r.value or 0.0 for r in rates], yerr=_errors(rates), capsize=3)
    ax.set_xticks(range(len(rates)), labels)


def write(
    found: Sequence[Finding], runs: Runs, trials: Sequence[Record], out: Path, title: str
) -> Mapping[str, Path]:
    out.mkdir(parents=True, exist_ok=True)
    md = out / "findings.md"
    md.write_text(markdown(found, runs, trials, title), encoding="utf-8")
    return {"markdown": md, "plot": plot(found, runs, trials, out / "findings.png")}
