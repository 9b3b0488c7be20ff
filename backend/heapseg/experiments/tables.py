"""Summary tables of an evaluation, per strategy and per (strategy, scene class), as CSV and Markdown."""

from __future__ import annotations

import csv
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from heapseg.experiments.metrics import ACTION_KINDS, SCENE_STATES, Aggregate, Summary, aggregate

Column = tuple[str, Callable[[Aggregate], float | int | None], str]
"""(header, value, format)."""

COLUMNS: tuple[Column, ...] = (
    ("episodes", lambda a: a.episodes, "d"),
    ("crashed", lambda a: a.crashed, "d"),
    ("converged", lambda a: a.converged_rate, "%"),
    ("completion", lambda a: a.completion_rate, "%"),
    ("grasp_success", lambda a: a.grasp_success, "%"),
    ("action_efficiency", lambda a: a.action_efficiency, ".2f"),
    ("actions_per_object", lambda a: a.actions_per_object, ".2f"),
    *((kind, (lambda a, k=kind: a.actions[k]), ".1f") for kind in ACTION_KINDS),
    ("tool_losses", lambda a: a.tool_losses, ".2f"),
    ("object_losses", lambda a: a.object_losses, ".2f"),
    ("sensor_damage", lambda a: a.sensor_damage, ".2f"),
    ("removed", lambda a: a.objects_removed, "%"),
    *((f"entered_{s}", (lambda a, s=s: a.entered.get(s, 0.0)), "%") for s in SCENE_STATES),
)
"""Means are per finished episode; rates are over finished episodes; see `heapseg.experiments.metrics`."""


def group(records: Iterable[Summary], *fields: str) -> dict[tuple[str, ...], list[Summary]]:
    out: dict[tuple[str, ...], list[Summary]] = defaultdict(list)
    for r in records:
        out[tuple(str(r[f]) for f in fields)].append(r)
    return dict(sorted(out.items()))


def rows(records: Iterable[Summary], *fields: str) -> tuple[list[str], list[list[Any]]]:
    """Header and rows: the grouping fields, then `COLUMNS` (raw values, None for undefined)."""
    header = [*fields, *(c[0] for c in COLUMNS)]
    body = []
    for key, recs in group(records, *fields).items():
        agg = aggregate(recs)
        body.append([*key, *(c[1](agg) for c in COLUMNS)])
    return header, body


def _cell(value: Any, fmt: str) -> str:
    if value is None:
        return "-"
    if isinstance(value, str):
        return value
    if fmt == "%":
        return f"{100 * value:.0f}%"
    return format(value, fmt)


def markdown(header: list[str], body: list[list[Any]], n_keys: int) -> str:
    fmts = ["s"] * n_keys + [c[2] for c in COLUMNS]
    lines = [
        "| " + " | ".join(header) + " |",
        "|" + "|".join(["---"] * n_keys + ["---:"] * len(COLUMNS)) + "|",
    ]
    lines += ["| " + " | ".join(_cell(v, f) for v, f in zip(row, fmts, strict=True)) + " |" for row in body]
    return "\n".join(lines) + "\n"


def write_tables(records: Sequence[Summary], out: Path) -> dict[str, Path]:
    """``by-strategy.{csv,md}`` and ``by-scene-class.{csv,md}`` in `out`; returns the paths by name."""
    written = {}
    for name, fields in (("by-strategy", ("strategy",)), ("by-scene-class", ("strategy", "scene_class"))):
        header, body = rows(records, *fields)
        with (out / f"{name}.csv").open("w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(
                [
                    ["" if v is None else (round(v, 4) if isinstance(v, float) else v) for v in row]
                    for row in body
                ]
            )
        (out / f"{name}.md").write_text(markdown(header, body, len(fields)), encoding="utf-8")
        written[f"{name}.csv"] = out / f"{name}.csv"
        written[f"{name}.md"] = out / f"{name}.md"
    return written
