"""Naming the threads Heapseg starts, so that /proc (and bench/ui_rates.py) tells their CPU apart."""

from __future__ import annotations

import contextlib


def name_os_thread(name: str) -> None:
    """Give the calling thread `name` (15 characters at most) in /proc; nothing where prctl is missing."""
    with contextlib.suppress(Exception):
        import ctypes

        libc = ctypes.CDLL(None)
        libc.prctl(15, name.encode()[:15], 0, 0, 0)  # PR_SET_NAME
