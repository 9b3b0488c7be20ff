"""The one root exception of Heapseg and its kinds.

Every error a user can cause (a bad scene or strategy file, a bad argument) is one of these, and carries a
message that names what is wrong and where. The CLI prints the message, never a traceback.
"""

from __future__ import annotations


class HeapsegError(Exception):
    """Root of every error Heapseg raises on purpose."""


class InputFileError(HeapsegError):
    """A user file (scene or strategy) is malformed: names the file, the place in it and the field."""

    def __init__(self, path: str, where: str, message: str) -> None:
        self.path = path
        self.where = where
        self.detail = message
        location = f"{path}: {where}" if where else path
        super().__init__(f"{location}: {message}")


class SceneError(InputFileError):
    """A scene file (`heapseg-scene/1`) is malformed."""


class StrategyError(InputFileError):
    """A strategy file (`heapseg-strategy/1`) is malformed."""
