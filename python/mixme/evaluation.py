"""Batched evaluation of teams at engine speed: the threaded MuJoCo rollout evaluator."""

from __future__ import annotations

import dataclasses
from typing import Optional

import numpy as np

from ._core import ext


@dataclasses.dataclass
class Evaluation:
    """Results for a batch of n teams (the engine's Evaluations)."""
    fitness: np.ndarray      # [n] float64; NaN = the simulation diverged (never archived)
    descriptors: np.ndarray  # [n, dim] float64: feet contact fractions, or the final x-y
    lengths: np.ndarray      # [n] int32: control steps taken (mean over episodes)
    terms: np.ndarray        # [n, T] float64: each reward term summed over the episode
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
    equal the engine's (and Env's, reset with the same seed and options)."""

    def __init__(self, env: str, partition: Optional[str] = None, hidden=(64, 64),
                 threads: int = 0, episode_length: int = 300, episodes: int = 1,
                 single_agent: bool = False, gravity: float = 1.0, leg_strength: float = 1.0,
                 contact_forces: bool = False, descriptor: str = "feet_contact",
                 reward: str = "forward"):
        if not isinstance(env, str):
            raise TypeError(f"env must be a robot name (str), got {type(env).__name__}")
        if single_agent and partition:
            raise ValueError("single_agent drives every actuator with one agent: give no "
                             "partition")
        hidden = [int(h) for h in hidden]
        if int(threads) < 0:
            raise ValueError(f"threads must be >= 0 (0 = all cores), got {threads}")
        self._core = ext.EvaluatorCore(env, partition or "", bool(single_agent), hidden,
                                       int(threads), int(episode_length), int(episodes),
                                       float(gravity), float(leg_strength), bool(contact_forces),
                                       str(descriptor), str(reward))
        self.env = env
        self.hidden = tuple(hidden)
        self.episode_length = int(episode_length)
        self.episodes = int(episodes)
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
        ValueError for another shape."""
        return Evaluation._from(self._core.evaluate(genes, int(seed), int(iteration),
                                                    int(first_index)))

    def initial_teams(self, n: int, seed: int = 0) -> np.ndarray:
        """n random teams (lecun-uniform MLPs) as a run seeded `seed` draws its initial batch."""
        return self._core.initial_teams(int(n), int(seed))
