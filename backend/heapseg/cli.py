"""The `heapseg` command line: subcommands live in `heapseg.commands`, this module only dispatches.

Every error a user can cause prints one message naming what is wrong and where, and exits with status 2;
no traceback is shown.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from types import ModuleType

from heapseg import __version__
from heapseg.commands import evaluate, look, run, serve, verify
from heapseg.errors import HeapsegError

COMMANDS: dict[str, tuple[ModuleType, str]] = {
    "evaluate": (
        evaluate,
        "every (strategy, scene, seed) episode in parallel: episodes.jsonl, tables, plots",
    ),
    "look": (look, "one Look at a scene: regions, On-Top-Of digraph, scene state, and the truth"),
    "run": (run, "one episode, headless: look, act, look again until the goal, a fatal state or the budget"),
    "serve": (serve, "the browser workbench: 3D view, range image, digraph, automaton, strategy editor"),
    "verify": (verify, "check a strategy file statically (reachability, deadlocks, cycles, names)"),
}


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="heapseg", description="Active scene segmentation workbench.")
    p.add_argument("--version", action="version", version=f"heapseg {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, summary) in COMMANDS.items():
        sp = sub.add_parser(name, help=summary, description=summary)
        module.add_arguments(sp)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = parser().parse_args(argv)
    module, _ = COMMANDS[args.command]
    try:
        return int(module.run(args))
    except HeapsegError as exc:
        print(f"heapseg {args.command}: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
