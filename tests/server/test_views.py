"""Messages out are standard JSON: a non-finite float (a diverged simulation's) travels as null instead of
failing the send (json.dumps with allow_nan=False raised, and the step or the broadcast with it)."""

from __future__ import annotations

import json

from heapseg.server import messages as M
from heapseg.server import views


def test_a_non_finite_float_in_a_message_travels_as_null() -> None:
    text = views.encode(M.Pong(float("nan"), float("inf")))
    assert json.loads(text) == {"t": None, "server_time": None, "type": "pong"}
    assert "NaN" not in text and "Infinity" not in text


def test_a_finite_message_is_unchanged() -> None:
    assert json.loads(views.encode(M.Pong(1.5, 2.0))) == {"t": 1.5, "server_time": 2.0, "type": "pong"}
