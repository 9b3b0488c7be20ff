"""The hub's flow control: once a client acknowledges, at most WINDOW messages are in flight, and the
newest-wins slots hand it the latest state when it catches up."""

from __future__ import annotations

import asyncio

from heapseg.server import hub as H


def test_unacknowledged_messages_are_capped_and_newest_wins() -> None:
    async def scenario() -> tuple[list[str | bytes], list[str | bytes]]:
        hub = H.Hub()
        hub.bind(asyncio.get_running_loop())
        c = hub.add()
        c.ack(0)  # this client acknowledges
        c.sent = H.WINDOW  # ... and has a full window in flight
        for i in range(20):
            hub.deliver("frame", f"frame {i}", None)
        waiter = asyncio.create_task(c.credit())
        await asyncio.sleep(0.05)
        blocked = not waiter.done()
        c.ack(H.WINDOW)
        await asyncio.wait_for(waiter, 1.0)
        assert blocked, "a full window waits for an acknowledgement"
        first = c.take()
        hub.deliver("log", "a log line", None)
        return first, c.take()

    first, second = asyncio.run(scenario())
    assert first == ["frame 19"]
    assert second == ["a log line"]


def test_a_client_that_never_acknowledges_is_not_throttled() -> None:
    async def scenario() -> bool:
        c = H.Client("c1")
        c.sent = 10 * H.WINDOW
        await asyncio.wait_for(c.credit(), 0.1)
        return True

    assert asyncio.run(scenario())
