"""A finished (or checkpointed) run folder: its config, metrics, archive, and its elites
re-evaluated or replayed through Env."""

from __future__ import annotations

import os as _os
from typing import Optional as _Optional

import numpy as _np

from . import _check
from . import read as _read
from ._core import ext as _ext, not_found as _not_found
from .algorithm import Archive
from .env import Env, TeamPolicy, make_env as _make_env
from .evaluation import Evaluator

__all__ = ["Run", "load_run"]


class Run:
    """run = mixme.load_run("runs/x"): run.config (dict), run.metrics (pandas DataFrame),
    run.archive (Archive), run.best_team(), run.team(cell), run.evaluate(cell, episodes)."""

    def __init__(self, path: str):
        path = _os.fspath(path)
        self.path = path
        self._core = _not_found(path, lambda: _ext.StoredRunCore(path))
        self.config = _read.read_config(path)
        self.metrics = _read.read_metrics(path)
        self.status = _read.read_status(path)
        self.iteration = int(self._core.iteration)
        self.seed = int(self._core.seed)
        self.qd_offset = float(self._core.qd_offset)
        self._archive: _Optional[Archive] = None

    def __repr__(self):
        return f"mixme.Run({self.path!r}, iteration={self.iteration}, status={self.status!r})"

    @property
    def archive(self) -> Archive:
        """The run's archive (read-only arrays; views of the checkpoint in memory but a
        multi-agent team's genes, which are concatenated once on first read)."""
        if self._archive is None:
            info = self._core.archive_info
            self._archive = Archive(self._core.archive_field, info[0], info[1])
        return self._archive

    @property
    def is_robot(self) -> bool:
        """A run of a MuJoCo robot (not of the particle world, a benchmark or a problem)."""
        options = self._core.task_options
        return options is not None and "robot" in options

    @property
    def hidden(self) -> tuple:
        return tuple(int(h) for h in self.config.get("policy", {}).get("hidden", [64, 64]))

    def best_cell(self) -> int:
        """The elite with the highest fitness (lowest cell on ties), as `mixme eval --best`."""
        cell = int(self._core.best_cell)
        if cell < 0:
            raise ValueError(f"the archive of {self.path} is empty")
        return cell

    def best_team(self) -> _np.ndarray:
        """The genes (float32 [n_genes]) of the best elite."""
        return self.archive.team(self.best_cell())

    def team(self, cell: int) -> _np.ndarray:
        return self.archive.team(cell)

    def evaluate(self, cell, episodes: int = 10, seed: _Optional[int] = None,
                 gravity: float = 1.0, leg_strength: float = 1.0, csv=None):
        """Re-evaluates the elite of cell (or of each cell of a list) over fresh episodes, as
        `mixme eval --cell C --episodes N` (seed defaults to the run's): a dict with cell,
        archived_fitness, archived_descriptor, fitness (mean, std, median, min, max),
        mean_descriptor, episodes, diverged; a list of them for a list of cells. csv (a path)
        also writes them as the table of `mixme eval --csv` (docs/FORMATS.md)."""
        many = isinstance(cell, (list, tuple, _np.ndarray))
        cells = [_check.integer("cell", c, -_check.INT32_MAX - 1, _check.INT32_MAX)
                 for c in (cell if many else [cell])]
        seed = self.seed if seed is None else _check.integer("seed", seed)
        results = self._core.evaluate(cells, _check.integer("episodes", episodes, 1,
                                                            _check.INT32_MAX),
                                      seed, _check.real("gravity", gravity, low=0.0),
                                      _check.real("leg_strength", leg_strength, low=0.0),
                                      "" if csv is None else _os.fspath(csv))
        return results if many else results[0]

    def _require_robot(self):
        if not self.is_robot:
            what = "the particle world" if self.is_particles else \
                f"task '{self.config.get('task')}'"
            raise ValueError(f"{self.path} is a run of {what}, not of a robot")

    @property
    def is_particles(self) -> bool:
        """A run of the particle world (simple_spread, docs/TASKS.md)."""
        options = self._core.task_options
        return options is not None and "task" in options

    @property
    def task_options(self) -> dict:
        """The task options the run trained with, derived from its config as training
        derives them. A robot run: robot, single_agent, partition, episode_length, hidden,
        episodes, contact_forces, integrator, descriptor, reward. A particle run: task,
        agents, actions, local_ratio, single_agent, episode_length, hidden, episodes,
        descriptor, reset_states. ValueError for a benchmark or external-problem run."""
        options = self._core.task_options
        if options is None:
            raise ValueError(f"{self.path} is a run of task '{self.config.get('task')}', "
                             f"which has no robot or particle-world options")
        return dict(options)

    def make_env(self, gravity: float = 1.0, leg_strength: float = 1.0):
        """The run's task as an environment. A robot run: an Env with its partition, episode
        length, contact forces, integrator, descriptor and reward (Run.task_options), so a
        replay of an elite through it equals Run.evaluate's episodes and the training
        evaluation. A particle run: a ParticleEnv (PettingZoo parallel API) with its agents,
        actions, local_ratio and episode length; gravity and leg_strength apply to robots
        only."""
        o = self.task_options
        if "task" in o:
            if gravity != 1.0 or leg_strength != 1.0:
                raise ValueError("gravity and leg_strength apply to robot runs only; "
                                 f"{self.path} is a run of {o['task']}")
            from .particles import ParticleEnv
            return ParticleEnv(agents=o["agents"], actions=o["actions"],
                               local_ratio=o["local_ratio"], episode_length=o["episode_length"])
        return _make_env(o["robot"], partition=o["partition"] or None,
                         episode_length=o["episode_length"], gravity=gravity,
                         leg_strength=leg_strength, contact_forces=o["contact_forces"],
                         single_agent=o["single_agent"], descriptor=o["descriptor"],
                         reward=o["reward"], integrator=o["integrator"])

    def policy(self, cell: _Optional[int] = None, env: _Optional[Env] = None) -> TeamPolicy:
        """The team policy of an elite (default: the best) for env (default: make_env()).
        Robot runs only (a particle run's elites are scored by Run.evaluate)."""
        self._require_robot()
        env = env or self.make_env()
        genes = self.best_team() if cell is None else self.team(cell)
        return TeamPolicy(env, genes, self.hidden)

    def evaluator(self, threads: int = 0) -> Evaluator:
        """An Evaluator of the run's task (Run.task_options: partition, hidden, episode length
        and episodes, contact forces, integrator, descriptor, reward). Robot runs only (a
        particle run's elites are scored by Run.evaluate)."""
        self._require_robot()
        o = self.task_options
        return Evaluator(o["robot"], partition=o["partition"] or None, hidden=o["hidden"],
                         threads=threads, episode_length=o["episode_length"],
                         episodes=o["episodes"], single_agent=o["single_agent"],
                         contact_forces=o["contact_forces"], descriptor=o["descriptor"],
                         reward=o["reward"], integrator=o["integrator"])


def load_run(path) -> Run:
    """A run folder written by `mixme train` or mixme.train(). FileNotFoundError if it does
    not exist, ValueError (the CLI's message) if it is not a Mix-ME run folder."""
    return Run(path)
