"""`heapseg verify FILE`: the static convergence check of a strategy file."""

from __future__ import annotations

import argparse


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("file", help="a strategy file (heapseg-strategy/1)")


def run(args: argparse.Namespace) -> int:
    from heapseg.control.verify import verify_command

    return verify_command(args.file)
