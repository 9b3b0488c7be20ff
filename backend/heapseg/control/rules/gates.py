"""The rules that choose between actions: 3 (acquisition before displacement), 5 and 6 (shake ambiguous and
unstable scenes first, at most ``max_shakes`` times in a row)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from heapseg.control.rules.spec import Bounds, Candidate, Gate, RuleConfig, RuleSpec
from heapseg.vocabulary import Role, SceneState

LOCAL = (Role.ACQUISITION, Role.LOCAL_DISPLACEMENT)
"""What the paper calls local actions, which a global displacement goes before."""

# ------------------------------------------------------------------ rule 3


def _acquisition_first(
    cfg: RuleConfig, state: str, counters: Mapping[str, int], alternatives: Sequence[Candidate]
) -> None:
    acquisition = next((a for a in alternatives if a.role is Role.ACQUISITION and a.enabled), None)
    if acquisition is None:
        return
    for a in alternatives:
        if a.role is Role.LOCAL_DISPLACEMENT and a.possible:
            a.disable(f"rule {cfg.number} ({cfg.name}): a {acquisition.kind} is enabled")


ACQUISITION_PRIORITY = RuleSpec(
    "acquisition_priority",
    3,
    {},
    "Acquisition has priority over [displacement].",
    "When a pick is enabled, every enabled push is disabled (reason recorded), in both choice modes.",
    prioritise=_acquisition_first,
)

# ------------------------------------------------------------------ rules 5 and 6


def _global_first(scene: SceneState) -> Gate:
    """In `scene`: shake first (at most max_shakes in a row), then act locally."""

    def gate(
        cfg: RuleConfig, state: str, counters: Mapping[str, int], alternatives: Sequence[Candidate]
    ) -> None:
        if state != scene:
            return
        limit = int(cfg.params["max_shakes"])
        shakes = [a for a in alternatives if a.role is Role.GLOBAL_DISPLACEMENT and a.enabled]
        until_changed = bool(cfg.params["until_changed"])
        done = counters["shakes_unchanged" if until_changed else "shakes"]
        if done >= limit:
            since = " since a pick or push last changed the scene state" if until_changed else ""
            for a in shakes:
                a.disable(f"rule {cfg.number} ({cfg.name}): {limit} shakes done{since}")
        elif shakes:
            for a in alternatives:
                if a.role in LOCAL and a.possible:
                    a.disable(f"rule {cfg.number} ({cfg.name}): displace globally (shake) first")

    return gate


def _bounds_shakes(scene: SceneState) -> Bounds:
    """The verifier's view of `_global_first`: shakes in `scene` are bounded by max_shakes."""
    return lambda source, role, targeted: source == scene and role is Role.GLOBAL_DISPLACEMENT


AMBIGUOUS_GLOBAL_THEN_LOCAL = RuleSpec(
    "ambiguous_global_then_local",
    5,
    {"max_shakes": 2, "until_changed": False},
    "Ambiguous scenes are first displaced globally then locally.",
    "In AMBIGUOUS, while counters.shakes < max_shakes and a shake is enabled, picks and pushes are "
    "disabled; at max_shakes, shakes are disabled. until_changed: count counters.shakes_unchanged "
    "instead (the shakes since a pick or push last changed the scene state): once shaking has failed, "
    "the picks and pushes go on without shaking again while the scene stays in that state. The verifier "
    "counts these shakes as bounded.",
    allow=_global_first(SceneState.AMBIGUOUS),
    bounds=_bounds_shakes(SceneState.AMBIGUOUS),
)

UNSTABLE_GLOBAL = RuleSpec(
    "unstable_global",
    6,
    {"max_shakes": 2, "until_changed": False},
    "Unstable scenes are displaced globally.",
    "The same as rule 5, in UNSTABLE.",
    allow=_global_first(SceneState.UNSTABLE),
    bounds=_bounds_shakes(SceneState.UNSTABLE),
)
