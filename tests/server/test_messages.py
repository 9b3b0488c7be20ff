"""The TypeScript messages are generated from the Python ones: the committed file must match."""

from __future__ import annotations

import pytest

from heapseg.server import messages as M
from heapseg.server.tsgen import DEFAULT_OUT, render


def test_generated_typescript_is_current() -> None:
    assert DEFAULT_OUT.read_text() == render(), "run: .venv/bin/python -m heapseg.server.tsgen"


def test_every_message_has_a_literal_type() -> None:
    types = [M.message_type(c) for c in (*M.SERVER_MESSAGES, *M.CLIENT_MESSAGES)]
    assert all(isinstance(t, str) for t in types)
    assert len(set(types)) == len(set(M.SERVER_MESSAGES) | set(M.CLIENT_MESSAGES))


@pytest.mark.parametrize(
    "bad",
    [
        [],
        {"type": 3},
        {"type": "nope"},
        {"type": "ping"},
        {"type": "ping", "t": "x"},
        {"type": "ping", "t": 1, "extra": 2},
    ],
)
def test_malformed_client_messages_are_refused(bad: object) -> None:
    with pytest.raises(M.MessageError):
        M.parse_client(bad)
