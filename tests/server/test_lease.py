"""The control lease: one connected client controls; others are refused until they take control."""

from __future__ import annotations

import pytest

from heapseg.server.errors import LeaseError
from heapseg.server.lease import ControlLease, UnknownClient


def _lease(connected: frozenset[str] = frozenset({"c1", "c2"})) -> tuple[ControlLease, list[str | None]]:
    told: list[str | None] = []
    return ControlLease(told.append, connected.__contains__), told


def test_the_first_client_to_control_takes_the_lease() -> None:
    lease, told = _lease()
    lease.check("c1")
    assert lease.controller == "c1" and told == ["c1"]
    lease.check("c1")  # the holder goes on
    with pytest.raises(LeaseError, match="'c2' does not hold the control lease"):
        lease.check("c2")
    with pytest.raises(LeaseError, match="a control without a client id does not hold"):
        lease.check(None)
    assert lease.controller == "c1"


def test_taking_control_needs_force_and_release_only_frees_ones_own() -> None:
    lease, told = _lease()
    lease.acquire("c1")
    with pytest.raises(LeaseError, match="c1 controls the session"):
        lease.acquire("c2")
    lease.acquire("c2", force=True)
    lease.release("c1")  # not c1's any more: nothing happens
    assert lease.controller == "c2"
    lease.release("c2")
    assert lease.controller is None and told == ["c1", "c2", None]


def test_with_nobody_in_control_a_control_without_an_id_passes_and_takes_nothing() -> None:
    lease, told = _lease()
    lease.check(None)
    lease.check("")  # an empty id is no id
    assert lease.controller is None and told == []


@pytest.mark.parametrize("client", ["", "tester", "c3", "c1\n"])
def test_only_a_connected_client_takes_the_lease(client: str) -> None:
    """An empty or made-up id held the lease for ever: nothing released it but force."""
    lease, told = _lease()
    with pytest.raises(UnknownClient, match="is not connected"):
        lease.acquire(client, force=True)
    if client:
        with pytest.raises(UnknownClient):
            lease.check(client)
    assert lease.controller is None and told == []
