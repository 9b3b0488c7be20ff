"""Turning a transition's arguments into a concrete `ActionRequest`, through the action catalogue.

A targeted kind (pick, push) first gets its region (`heapseg.control.targeting`: rules 1, 2, 4, 7, 8 and the
recovery); then the kind's request builder (`heapseg.control.requests`) fills in the tool (rules 9, 10), the
contact point and the strategy's parameters. Each rule acts only on the kinds that consult it.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from heapseg.control.catalogue import ACTIONS
from heapseg.control.memory import Context, LastAction
from heapseg.control.model import ActionRequest, Observation, RegionInfo, Strategy, Transition
from heapseg.control.rules import RULES, Situation
from heapseg.control.rules.targets import same_object_tolerance
from heapseg.control.targeting import choose_target

__all__ = ["Context", "LastAction", "request_for", "resolve", "situation"]


def situation(
    kind: str,
    strategy: Strategy,
    obs: Observation,
    ctx: Context,
    args: Mapping[str, object] | None = None,
) -> Situation:
    """What the rules and the builder of `kind` with `args` see in `obs`, with the engine's memory `ctx`."""
    spec = ACTIONS[kind]
    configs = strategy.rules
    active = tuple(
        (rule, configs[name])
        for name, rule in RULES.items()
        if name in spec.rules and name in configs and configs[name].enabled
    )
    tolerance = same_object_tolerance(configs)
    return Situation(kind, spec.role, obs, ctx, strategy.params, tolerance, active, args or {})


def resolve(
    t: Transition, strategy: Strategy, obs: Observation, ctx: Context
) -> tuple[ActionRequest | None, str]:
    """The request for `t` in this situation, or (None, why it cannot be done)."""
    spec = ACTIONS[t.action]
    sit = situation(t.action, strategy, obs, ctx, t.args)
    if not spec.targeted:
        return spec.build(t.args, sit, None, ()), ""
    region, notes, why = choose_target(t.args, sit)
    if region is None:
        return None, why
    return spec.build(t.args, sit, region, notes), ""


def request_for(
    action: str,
    args: Mapping[str, object],
    strategy: Strategy,
    obs: Observation,
    ctx: Context,
    region: RegionInfo | None = None,
    notes: Sequence[str] = (),
) -> ActionRequest:
    """The request for `action` with `args` (a transition's, or a user's), on `region` for a targeted kind:
    the tool by rules 9 and 10, the contact point, the strategy's defaults for what `args` leaves out."""
    return ACTIONS[action].build(args, situation(action, strategy, obs, ctx, args), region, notes)
