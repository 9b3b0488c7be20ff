"""Experiments at scale: every (strategy, scene, seed) episode, run on a process pool or Ray, resumable,
summarised into the paper's metrics and the grasping literature's."""

from heapseg.experiments.backends import Backend, LocalBackend, RayBackend, make_backend
from heapseg.experiments.grid import Evaluation, evaluate
from heapseg.experiments.metrics import Aggregate, aggregate
from heapseg.experiments.plan import Job, PlanError, parse_seeds, plan

__all__ = [
    "Aggregate",
    "Backend",
    "Evaluation",
    "Job",
    "LocalBackend",
    "PlanError",
    "RayBackend",
    "aggregate",
    "evaluate",
    "make_backend",
    "parse_seeds",
    "plan",
]
