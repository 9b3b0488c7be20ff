"""Messages out: text ones are standard JSON (a non-finite float, a diverged simulation's, travels as null
instead of failing the send: json.dumps with allow_nan=False raised, and the step or the broadcast with it);
binary ones are compressed msgpack."""

from __future__ import annotations

import json
import zlib

import msgpack
import numpy as np

from heapseg.server import messages as M
from heapseg.server import views


def test_a_non_finite_float_in_a_message_travels_as_null() -> None:
    text = views.encode(M.Pong(float("nan"), float("inf")))
    assert json.loads(text) == {"t": None, "server_time": None, "type": "pong"}
    assert "NaN" not in text and "Infinity" not in text


def test_a_finite_message_is_unchanged() -> None:
    assert json.loads(views.encode(M.Pong(1.5, 2.0))) == {"t": 1.5, "server_time": 2.0, "type": "pong"}


def test_a_binary_message_is_its_msgpack_map_compressed_once_for_every_tab() -> None:
    # A range image with its labels is mostly runs (a label image, a tray floor at one depth): the server
    # compresses it once (the websocket does not), and the page inflates it before decoding.
    depth = np.full((240, 320), 11_000, "<u2")
    depth[100:140, 100:200] = 10_500
    labels = np.zeros((240, 320), "<u2")
    labels[100:140, 100:200] = 1
    msg = M.RangeImageMsg(3, 320, 240, depth.tobytes(), labels.tobytes(), False, 0.0)
    sent = views.encode_binary(msg)
    decoded = msgpack.unpackb(zlib.decompress(sent))
    assert decoded["type"] == "range_image" and decoded["step"] == 3
    assert np.array_equal(np.frombuffer(decoded["depth"], "<u2").reshape(240, 320), depth)
    assert len(sent) < (depth.nbytes + labels.nbytes) / 10
