"""/api/strategies: list, read, validate, apply (to the session), save."""

from __future__ import annotations

from fastapi import APIRouter

from heapseg.server import files, reports
from heapseg.server.bodies import SaveBody, TextBody
from heapseg.server.deps import ClientId, SessionDep, SettingsDep, ShippedDep
from heapseg.server.errors import EXISTS, MISSING, NOT_HOLDER, REFUSED, InvalidStrategy, Responses
from heapseg.server.replies import Applied, FileEntry, SavedStrategy, StrategyText, ValidationReport

router = APIRouter(prefix="/api/strategies", tags=["strategies"], responses=REFUSED)
INVALID: Responses = {
    422: {"model": ValidationReport, "description": "The strategy is not valid (the report says why)"}
}


def _source(name: str) -> str:
    """Where the loader's messages say the text is from: strategies/NAME.yaml (the name checked)."""
    return f"strategies/{files.checked_name(name, 'strategy name')}{files.SUFFIX}"


@router.get("")
def list_strategies(settings: SettingsDep, shipped: ShippedDep) -> list[FileEntry]:
    return files.listing(settings.strategies_dir, shipped.strategies)


@router.get("/{name}", responses=MISSING)
def read_strategy(name: str, settings: SettingsDep) -> StrategyText:
    """The text of strategies/NAME.yaml (Revert reads it again)."""
    path = files.named(settings.strategies_dir, name, "strategy")
    return StrategyText(name=path.stem, file=path.name, text=files.read_text(path))


@router.post("/validate")
def validate(body: TextBody) -> ValidationReport:
    """Run the loader and the verifier on `text`: errors with their line, the verifier's checks."""
    _, report = reports.validate(body.text, _source(body.name))
    return report


@router.post("/apply", responses={**INVALID, **NOT_HOLDER})
def apply(body: TextBody, session: SessionDep, settings: SettingsDep, client: ClientId = None) -> Applied:
    """Validate `text` and swap it into the session at the next Look (refused, unchanged, when invalid)."""
    session.lease.check(client)
    strategy, report = reports.validate(body.text, _source(body.name))
    if strategy is None or not report.ok:
        raise InvalidStrategy(report)
    path = settings.strategies_dir / f"{files.checked_name(body.name)}{files.SUFFIX}"
    when = session.apply_strategy(strategy, path if path.is_file() else None)
    return Applied(**report.model_dump(), applied=when)


@router.post("/save", responses={**INVALID, **EXISTS})
def save(body: SaveBody, settings: SettingsDep, shipped: ShippedDep) -> SavedStrategy:
    """Write strategies/NAME.yaml atomically; an existing (or shipped) file needs `overwrite`."""
    strategy, report = reports.validate(body.text, _source(body.name))
    if strategy is None:
        raise InvalidStrategy(report)
    path = files.save(settings.strategies_dir, body.name, body.text, shipped.strategies, body.overwrite)
    return SavedStrategy(file=path.name, report=report)
