"""A fuzz worker: runs `heapseg` command lines in-process, one per line of stdin, under a memory limit.

Started by `tests/fuzz/harness.py` as ``python worker.py LIMIT_BYTES``. Each request is a JSON line
``{"argv": [...], "seconds": N}``; each answer is a JSON line with the exit status, what the command wrote to
stderr, whether an exception escaped it (the traceback a user would see), whether it ran out of time or
memory, its wall and CPU seconds and the process's peak resident memory so far. The limit on the address
space bounds what one case can take from a machine others share: past it an allocation fails (a
MemoryError, or the worker dies), which the harness reports as that case's failure.
"""

from __future__ import annotations

import contextlib
import io
import json
import resource
import signal
import sys
import time
import traceback
from types import FrameType


class CaseTimeout(BaseException):
    """The case ran past its seconds (a BaseException, which no `except Exception` under test hides)."""


def _alarm(_signum: int, _frame: FrameType | None) -> None:
    raise CaseTimeout


def run_case(argv: list[str], seconds: int) -> dict[str, object]:
    from heapseg.cli import main

    out, err = io.StringIO(), io.StringIO()
    answer: dict[str, object] = {"code": None, "traceback": None, "timeout": False, "memory": False}
    wall, cpu = time.perf_counter(), time.process_time()
    signal.alarm(seconds)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            answer["code"] = main(argv)
    except CaseTimeout:
        answer["timeout"] = True
    except MemoryError:
        answer["memory"] = True
    except SystemExit as exc:  # argparse's own errors exit 2 with a usage message
        answer["code"] = exc.code
    except BaseException:
        answer["traceback"] = traceback.format_exc(limit=12)
    finally:
        signal.alarm(0)
    answer["stderr"] = err.getvalue()[-2000:]
    answer["wall"] = time.perf_counter() - wall
    answer["cpu"] = time.process_time() - cpu
    answer["max_rss"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    return answer


def main() -> None:
    limit = int(sys.argv[1])
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    signal.signal(signal.SIGALRM, _alarm)
    import heapseg.cli  # noqa: F401  (imported before the first case: its time is no case's)

    requests, answers = sys.stdin, sys.__stdout__
    assert answers is not None
    answers.write(json.dumps({"ready": True}) + "\n")
    answers.flush()
    for line in requests:
        request = json.loads(line)
        answer = run_case(request["argv"], int(request["seconds"]))
        answers.write(json.dumps(answer) + "\n")
        answers.flush()


if __name__ == "__main__":
    main()
