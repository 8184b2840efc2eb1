"""Batched evaluation of teams at engine speed: the threaded MuJoCo rollout evaluator."""

from __future__ import annotations

import dataclasses as _dataclasses
from typing import Optional as _Optional

import numpy as _np

from . import _check
from ._core import ext as _ext
from .env import robot_task as _robot_task

__all__ = ["Evaluation", "Evaluator"]


@_dataclasses.dataclass
class Evaluation:
    """Results for a batch of n teams (the engine's Evaluations)."""
    fitness: _np.ndarray      # [n] float64; NaN = the simulation diverged (never archived)
    descriptors: _np.ndarray  # [n, dim] float64: feet contact fractions, or the final x-y
    lengths: _np.ndarray      # [n] int32: control steps taken (mean over episodes)
    terms: _np.ndarray        # [n, T] float64: each reward term summed over the episode
    term_names: list         # the T reward term names
    env_steps: int           # control steps simulated for the whole batch

    @property
    def reward_terms(self) -> dict:
        """Reward terms by name: name -> [n]."""
        return {name: self.terms[:, t] for t, name in enumerate(self.term_names)}

    def __len__(self):
        return len(self.fitness)

    @classmethod
    def _from(cls, d: dict) -> "Evaluation":
        return cls(fitness=d["fitness"], descriptors=d["descriptors"], lengths=d["lengths"],
                   terms=d["terms"], term_names=list(d["term_names"]),
                   env_steps=int(d["env_steps"]))


class Evaluator:
    """Scores batches of teams of a robot with the engine (all threads, GIL released).

    ev = mixme.Evaluator("hopper", partition="3x1", hidden=(64, 64), threads=0)
    result = ev.evaluate(genes, seed=1, iteration=3)   # genes: float32 [n_teams, ev.n_genes]

    Team b of the batch is offspring first_index + b of iteration `iteration` of a run seeded
    `seed`: its initial state is the one `mixme train` gives that offspring, so the numbers
    equal the engine's (and Env's, reset with the same seed and options). The options are
    make_env's (partition, single_agent, gravity, leg_strength, contact_forces, descriptor,
    reward, integrator) plus the policy's hidden layers, threads (0 = all cores) and episodes
    per team (the fitness is their mean)."""

    def __init__(self, env: str, partition: _Optional[str] = None, hidden=(64, 64),
                 threads: int = 0, episode_length: int = 300, episodes: int = 1,
                 single_agent: bool = False, gravity: float = 1.0, leg_strength: float = 1.0,
                 contact_forces: bool = False, descriptor: str = "feet_contact",
                 reward: str = "forward", integrator: str = "default"):
        task = _robot_task("env", env, partition, episode_length, gravity, leg_strength,
                           contact_forces, single_agent, descriptor, reward, integrator)
        hidden = _check.hidden_layers(hidden)
        task["hidden"] = hidden
        task["threads"] = _check.integer("threads", threads, 0, _check.INT32_MAX)
        task["episodes"] = episodes = _check.integer("episodes", episodes, 1, _check.INT32_MAX)
        episode_length = task["episode_length"]
        self._core = _ext.EvaluatorCore(task)
        self.env = env
        self.hidden = tuple(hidden)
        self.episode_length = int(episode_length)
        self.episodes = int(episodes)
        self.integrator = str(self._core.integrator)
        self.task_name = self._core.task_name
        self.partition = self.task_name.split("/", 1)[1]
        self.agent_sizes = list(self._core.agent_sizes)
        self.n_genes = int(self._core.n_genes)
        self.descriptor_dim = int(self._core.descriptor_dim)
        self.qd_offset = float(self._core.qd_offset)
        self.threads = int(self._core.threads)
        self.term_names = list(self._core.term_names)

    def __repr__(self):
        return (f"mixme.Evaluator({self.task_name!r}, hidden={self.hidden}, "
                f"n_genes={self.n_genes}, threads={self.threads})")

    def evaluate(self, genes, seed: int = 0, iteration: int = 0,
                 first_index: int = 0) -> Evaluation:
        """Scores genes (float32 [n_teams, n_genes]); TypeError for another dtype,
        ValueError for another shape. seed, iteration and first_index are integers in
        [0, 2**64 - 1]. Ctrl-C (SIGINT) stops the batch at the next team boundary (each
        thread finishes the episode it is running) and raises KeyboardInterrupt."""
        return Evaluation._from(self._core.evaluate(
            genes, _check.integer("seed", seed), _check.integer("iteration", iteration),
            _check.integer("first_index", first_index)))

    def initial_teams(self, n: int, seed: int = 0) -> _np.ndarray:
        """n random teams (lecun-uniform MLPs) as a run seeded `seed` draws its initial batch
        (float32 [n, n_genes])."""
        return self._core.initial_teams(_check.integer("n", n, 0, _check.INT32_MAX),
                                        _check.integer("seed", seed))
