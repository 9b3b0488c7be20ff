"""Episodes: a cell and an automaton, stepped transition by transition until the goal, a fatal state or
the action budget; every step is recorded and can be explained."""

from heapseg.episode.episode import Episode
from heapseg.episode.record import StepRecord
from heapseg.episode.summary import EpisodeSummary

__all__ = ["Episode", "EpisodeSummary", "StepRecord"]
