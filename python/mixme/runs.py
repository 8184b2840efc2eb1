"""A finished (or checkpointed) run folder: its config, metrics, archive, and its elites
re-evaluated or replayed through Env."""

from __future__ import annotations

import os
from typing import Optional

import numpy as np

from . import read
from ._core import ext, not_found
from .algorithm import Archive
from .env import Env, TeamPolicy, make_env
from .evaluation import Evaluator


class Run:
    """run = mixme.load_run("runs/x"): run.config (dict), run.metrics (pandas DataFrame),
    run.archive (Archive), run.best_team(), run.team(cell), run.evaluate(cell, episodes)."""

    def __init__(self, path: str):
        path = os.fspath(path)
        self.path = path
        self._core = not_found(path, lambda: ext.StoredRunCore(path))
        self.config = read.read_config(path)
        self.metrics = read.read_metrics(path)
        self.status = read.read_status(path)
        self.iteration = int(self._core.iteration)
        self.seed = int(self._core.seed)
        self.qd_offset = float(self._core.qd_offset)
        self._archive: Optional[Archive] = None

    def __repr__(self):
        return f"mixme.Run({self.path!r}, iteration={self.iteration}, status={self.status!r})"

    @property
    def archive(self) -> Archive:
        if self._archive is None:
            self._archive = Archive._from(self._core.archive())
        return self._archive

    @property
    def is_robot(self) -> bool:
        return bool(self.config.get("env"))

    @property
    def hidden(self) -> tuple:
        return tuple(int(h) for h in self.config.get("policy", {}).get("hidden", [64, 64]))

    def best_cell(self) -> int:
        """The elite with the highest fitness (lowest cell on ties), as `mixme eval --best`."""
        cell = int(self._core.best_cell)
        if cell < 0:
            raise ValueError(f"the archive of {self.path} is empty")
        return cell

    def best_team(self) -> np.ndarray:
        """The genes (float32 [n_genes]) of the best elite."""
        return self.archive.team(self.best_cell())

    def team(self, cell: int) -> np.ndarray:
        return self.archive.team(cell)

    def evaluate(self, cell, episodes: int = 10, seed: Optional[int] = None,
                 gravity: float = 1.0, leg_strength: float = 1.0):
        """Re-evaluates the elite of cell (or of each cell of a list) over fresh episodes, as
        `mixme eval --cell C --episodes N` (seed defaults to the run's): a dict with cell,
        archived_fitness, archived_descriptor, fitness (mean, std, median, min, max),
        mean_descriptor, episodes, diverged; a list of them for a list of cells."""
        cells = [int(c) for c in cell] if isinstance(cell, (list, tuple, np.ndarray)) else [int(cell)]
        seed = self.seed if seed is None else int(seed)
        results = self._core.evaluate(cells, int(episodes), seed, float(gravity),
                                      float(leg_strength))
        return results if isinstance(cell, (list, tuple, np.ndarray)) else results[0]

    def _require_robot(self):
        if not self.is_robot:
            raise ValueError(f"{self.path} is a run of task '{self.config.get('task')}', "
                             f"not of a robot")

    def make_env(self, gravity: float = 1.0, leg_strength: float = 1.0) -> Env:
        """The run's robot, partition and episode length as an Env."""
        self._require_robot()
        c = self.config
        single = c.get("method") == "single"
        return make_env(c["env"], partition=None if single else (c.get("partition") or None),
                        episode_length=int(c.get("episode_length", 300)), gravity=gravity,
                        leg_strength=leg_strength,
                        contact_forces=bool(c.get("contact_forces", False)), single_agent=single,
                        descriptor=c.get("descriptor", "feet_contact"),
                        reward=c.get("reward", "forward"))

    def policy(self, cell: Optional[int] = None, env: Optional[Env] = None) -> TeamPolicy:
        """The team policy of an elite (default: the best) for env (default: make_env())."""
        env = env or self.make_env()
        genes = self.best_team() if cell is None else self.team(cell)
        return TeamPolicy(env, genes, self.hidden)

    def evaluator(self, threads: int = 0) -> Evaluator:
        """An Evaluator of the run's task."""
        self._require_robot()
        c = self.config
        single = c.get("method") == "single"
        return Evaluator(c["env"], partition=None if single else (c.get("partition") or None),
                         hidden=self.hidden, threads=threads,
                         episode_length=int(c.get("episode_length", 300)),
                         episodes=int(c.get("episodes", 1)), single_agent=single,
                         contact_forces=bool(c.get("contact_forces", False)),
                         descriptor=c.get("descriptor", "feet_contact"),
                         reward=c.get("reward", "forward"))


def load_run(path) -> Run:
    """A run folder written by `mixme train` or mixme.train(). FileNotFoundError if it does
    not exist, ValueError (the CLI's message) if it is not a Mix-ME run folder."""
    return Run(path)
