"""Plots of an evaluation (PNG, matplotlib's Agg backend, no display): one figure per question."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from heapseg.experiments.metrics import SCENE_STATES, Summary, aggregate
from heapseg.experiments.tables import group


def _bars(
    ax: Any, labels: list[str], classes: list[str], values: dict[tuple[str, str], float | None]
) -> None:
    width = 0.8 / max(len(classes), 1)
    x = np.arange(len(labels))
    for i, c in enumerate(classes):
        ys = [values.get((s, c)) for s in labels]
        ax.bar(
            x + i * width - 0.4 + width / 2,
            [np.nan if y is None else y for y in ys],
            width,
            label=c,
        )
    ax.set_xticks(x, labels)


def write_plots(records: Sequence[Summary], out: Path) -> dict[str, Path]:
    """convergence.png, actions-per-object.png, losses.png, look-share.png; returns the paths by name."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    strategies = sorted({str(r["strategy"]) for r in records})
    classes = sorted({str(r["scene_class"]) for r in records})
    by_pair = {(k[0], k[1]): aggregate(v) for k, v in group(records, "strategy", "scene_class").items()}
    by_strategy = {k[0]: aggregate(v) for k, v in group(records, "strategy").items()}
    written: dict[str, Path] = {}

    def save(fig: object, name: str) -> None:
        path = out / name
        fig.tight_layout()  # type: ignore[attr-defined]
        fig.savefig(path, dpi=110)  # type: ignore[attr-defined]
        plt.close(fig)  # type: ignore[arg-type]
        written[name] = path

    for name, title, ylabel, get in (
        (
            "convergence.png",
            "Convergence rate by strategy and scene class",
            "converged (share of episodes)",
            lambda a: a.converged_rate,
        ),
        (
            "actions-per-object.png",
            "Actions on the heap per object removed",
            "picks + pushes + shakes / object",
            lambda a: a.actions_per_object,
        ),
    ):
        fig, ax = plt.subplots(figsize=(max(6, 1.6 * len(strategies) + 0.3 * len(classes)), 4))
        _bars(ax, strategies, classes, {k: get(a) for k, a in by_pair.items()})
        ax.set_title(title)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=7, ncol=2, title="scene class", title_fontsize=7)
        save(fig, name)

    fig, ax = plt.subplots(figsize=(max(6, 1.5 * len(strategies)), 4))
    x = np.arange(len(strategies))
    for i, (label, get) in enumerate(
        (
            ("tool losses", lambda a: a.tool_losses),
            ("object losses", lambda a: a.object_losses),
            ("sensor damage", lambda a: a.sensor_damage),
        )
    ):
        ax.bar(x + (i - 1) * 0.27, [get(by_strategy[s]) or 0.0 for s in strategies], 0.27, label=label)
    ax.set_xticks(x, strategies)
    ax.set_ylabel("mean per episode")
    ax.set_title("Losses by strategy")
    ax.legend()
    save(fig, "losses.png")

    fig, ax = plt.subplots(figsize=(max(6, 1.5 * len(strategies)), 4))
    bottom = np.zeros(len(strategies))
    for state in SCENE_STATES:
        share = np.array([by_strategy[s].look_share[state] for s in strategies])
        ax.bar(strategies, share, bottom=bottom, label=state)
        bottom += share
    ax.set_ylabel("share of Looks")
    ax.set_ylim(0, 1)
    ax.set_title("Time in each scene state (share of Looks)")
    ax.legend(fontsize=8)
    save(fig, "look-share.png")
    return written
