"""The strategy editor's verdict: load strategy text, verify it, and say what is wrong and on which line."""

from __future__ import annotations

import re

from heapseg.control import parse_strategy, verify
from heapseg.control.model import Strategy
from heapseg.control.vocabulary import KNOWN_PARAMS
from heapseg.errors import StrategyError
from heapseg.server.replies import Check, ReportError, ValidationReport

LINE = re.compile(r"line (\d+)")
ERRORS_SHOWN = 3
"""Details of a failed check quoted in its error (the checks list has them all)."""


def line_of(where: str) -> int | None:
    m = LINE.search(where or "")
    return int(m.group(1)) if m else None


def validate(text: str, path: str) -> tuple[Strategy | None, ValidationReport]:
    """Load `text` as the strategy file `path` and verify it: the strategy (None when it does not load)
    and the report."""
    try:
        strategy = parse_strategy(text, path)
    except StrategyError as exc:
        error = ReportError(line=line_of(exc.where), where=exc.where, message=exc.detail)
        return None, ValidationReport(ok=False, loaded=False, errors=[error], checks=[])
    report = verify(strategy)
    checks = [
        Check(name=c.name, ok=c.ok, warning=c.warning, summary=c.summary, details=list(c.details))
        for c in report.checks
    ]
    errors = [
        ReportError(
            line=None,
            where=c.name,
            message=c.summary + (": " + "; ".join(c.details[:ERRORS_SHOWN]) if c.details else ""),
        )
        for c in report.checks
        if not c.ok and not c.warning
    ]
    return strategy, ValidationReport(
        ok=report.ok,
        loaded=True,
        errors=errors,
        checks=checks,
        name=strategy.name,
        params=dict(strategy.params),
        param_help={k: KNOWN_PARAMS[k] for k in strategy.params if k in KNOWN_PARAMS},
    )
