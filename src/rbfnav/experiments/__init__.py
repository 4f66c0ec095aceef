"""Experiments: the learning criterion, reproductions of the paper's figures, and parameter sweeps.

Jobs are independent (map, configuration, seed) runs, spread over processes
on this machine or over a Ray cluster (:mod:`rbfnav.experiments.backends`).
"""

from .protocol import Criterion, RunResult, run_to_criterion

__all__ = ["Criterion", "RunResult", "run_to_criterion"]
