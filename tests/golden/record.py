"""Record the pinned traces: `.venv/bin/python -m tests.golden.record` from the project root."""

from __future__ import annotations

import json

from tests.golden.episodes import EPISODES, TRACES, name, trace


def main() -> None:
    TRACES.mkdir(exist_ok=True)
    for scene, strategy, seed, budget in EPISODES:
        lines = trace(scene, strategy, seed, budget)
        path = TRACES / f"{name(scene, strategy, seed)}.jsonl"
        path.write_text("".join(json.dumps(line, sort_keys=True) + "\n" for line in lines))
        print(f"{path}: {len(lines)} steps")


if __name__ == "__main__":
    main()
