"""MAP-Elites over teams, configured exactly like `mixme train` (the same keys, defaults and
error messages as --config / --set): ask/tell in Python, or the whole run with train()."""

from __future__ import annotations

import weakref as _weakref
import os as _os
from typing import Callable as _Callable, Optional as _Optional, Union as _Union

import numpy as _np

from . import _check
from ._core import ext as _ext, not_found as _not_found
from .evaluation import Evaluation

__all__ = ["Archive", "MapElites", "train", "resume", "resolve_config", "config_keys",
           "ADD_REJECTED", "ADD_DISCARDED", "ADD_IMPROVED", "ADD_NEW"]

# tell()'s per-solution add status (row["add_status"], int8), pyribs' codes plus "rejected".
ADD_REJECTED = -1   # non-finite fitness (NaN: a failed evaluation, or +-inf) or descriptor
ADD_DISCARDED = 0   # not added: its cell's elite (or a better team of the batch) is as good
ADD_IMPROVED = 1    # replaced its cell's elite
ADD_NEW = 2         # filled an empty cell

ConfigLike = _Union[None, str, _os.PathLike, dict]
# The columns of a run with the paper's three operators (metrics.csv's but wall_time); a run
# that gives another operator (e.g. mix.gaussian) a share has its emitted_/added_ columns too
# (MapElites.metrics_columns, from the engine's operator table).
METRICS_COLUMNS = [
    "iteration", "evaluations", "env_steps", "qd_score", "qd_score_raw", "coverage",
    "max_fitness", "mean_fitness", "num_elites", "emitted_mutation", "emitted_isoline",
    "emitted_crossover", "added_mutation", "added_isoline", "added_crossover", "added_total",
]


def _yaml_value(value) -> str:
    import yaml
    if isinstance(value, _np.generic):
        value = value.item()
    if isinstance(value, tuple):
        value = list(value)
    return yaml.safe_dump(value, default_flow_style=True, width=1 << 30).strip().removesuffix(
        "\n...").strip()


def _config_args(config: ConfigLike, overrides) -> tuple:
    """(yaml_text, origin, path, sets) for the engine: config is a dict (nested or flat dotted
    keys), a YAML file or None (the defaults); overrides a dict key -> value or a list of
    "key=value" strings, applied last like --set."""
    yaml_text, origin, path = "", "config", ""
    if isinstance(config, dict):
        import yaml
        plain = {str(k): (list(v) if isinstance(v, tuple) else v) for k, v in config.items()}
        yaml_text = yaml.safe_dump(plain, sort_keys=False) if plain else ""
        origin = "config dict"
    elif isinstance(config, (str, _os.PathLike)):
        path = _os.fspath(config)
    elif config is not None:
        raise TypeError(f"config must be a dict, a YAML file path or None, got "
                        f"{type(config).__name__}")
    sets = []
    if isinstance(overrides, dict):
        sets = [f"{k}={_yaml_value(v)}" for k, v in overrides.items()]
    elif overrides is not None:
        if isinstance(overrides, str):
            overrides = [overrides]
        sets = [str(s) for s in overrides]
    return yaml_text, origin, path, sets


def _call(config: ConfigLike, call):
    if isinstance(config, (str, _os.PathLike)):
        return _not_found(_os.fspath(config), call)
    return call()


def resolve_config(config: ConfigLike = None, overrides=None) -> dict:
    """The validated config as `mixme train` would write config.yaml before resolving the task
    (defaults < config < overrides); ValueError with the CLI's message for a bad key/value."""
    import yaml
    args = _config_args(config, overrides)
    return yaml.safe_load(_call(config, lambda: _ext.resolve_config(*args)))


def config_keys() -> dict:
    """Every config key -> its one-line description (docs/USAGE.md)."""
    return {k: _ext.config_key_help(k) for k in _ext.config_keys()}


class Archive:
    """An archive's cells as read-only numpy arrays; empty cells hold NaN fitness and
    descriptors and 0 genes.

    fitness [cells], descriptors [cells, D], genes [cells, n_genes] float32 (the agents'
    blocks concatenated), centroids [cells, D], filled [cells] bool; agent_sizes (genes per
    agent), archive_type ("cvt" or "grid"). Each array is fetched from the engine the first
    time it is read and kept: reading `archive.fitness` does not copy the genes. Of a stored
    run (Run.archive) every array but a multi-agent team's genes is a view of the checkpoint
    in memory; of an ask/tell run (MapElites.archive) the centroids are a view and the other
    arrays a copy, and the Archive stays the snapshot it was when taken (a later tell()
    first fetches what it has not yet read)."""

    _FIELDS = ("fitness", "descriptors", "genes", "centroids", "filled")

    def __init__(self, load, agent_sizes, archive_type: str):
        self._load = load
        self._arrays: dict = {}
        self.agent_sizes = list(agent_sizes)
        self.archive_type = str(archive_type)

    @classmethod
    def _from(cls, d: dict) -> "Archive":
        return cls(lambda name: d[name], d["agent_sizes"], d["archive_type"])

    def _array(self, name: str) -> _np.ndarray:
        array = self._arrays.get(name)
        if array is None:
            array = _np.asarray(self._load(name))
            array.flags.writeable = False
            self._arrays[name] = array
        return array

    def _fetch_all(self):
        """Fetches every array not read yet (before the engine's archive changes)."""
        for name in self._FIELDS:
            self._array(name)
        self._load = None

    fitness = property(lambda self: self._array("fitness"),
                       doc="[cells] float64: each elite's fitness, NaN in an empty cell")
    descriptors = property(lambda self: self._array("descriptors"),
                           doc="[cells, D] float64: each elite's descriptor, NaN if empty")
    genes = property(lambda self: self._array("genes"),
                     doc="[cells, n_genes] float32: each elite's team, 0 in an empty cell")
    centroids = property(lambda self: self._array("centroids"),
                         doc="[cells, D] float64: the cells' centres")
    filled = property(lambda self: self._array("filled"),
                      doc="[cells] bool: which cells hold an elite")

    def __repr__(self):
        return (f"mixme.Archive({self.archive_type!r}, cells={self.num_cells}, "
                f"elites={self.num_elites}, agent_sizes={self.agent_sizes})")

    @property
    def num_cells(self) -> int:
        return len(self.filled)

    @property
    def num_elites(self) -> int:
        return int(self.filled.sum())

    @property
    def coverage(self) -> float:
        return self.num_elites / self.num_cells

    def best_cell(self) -> int:
        """The elite with the highest fitness (lowest cell on ties), as `mixme eval --best`."""
        if not self.filled.any():
            raise ValueError("the archive is empty")
        return int(_np.argmax(_np.where(self.filled, self.fitness, -_np.inf)))

    def team(self, cell: int) -> _np.ndarray:
        """The genes of the elite in cell (IndexError out of range, ValueError if empty)."""
        cell = _check.integer("cell", cell, -2**63, 2**63 - 1)
        if not 0 <= cell < self.num_cells:
            raise IndexError(f"cell {cell} is out of range [0, {self.num_cells})")
        if not self.filled[cell]:
            raise ValueError(f"cell {cell} is empty")
        return self.genes[cell].copy()

    def agents(self, cell: int) -> list:
        """The elite's genes split per agent."""
        return _np.split(self.team(cell), _np.cumsum(self.agent_sizes)[:-1])


class MapElites:
    """Ask/tell MAP-Elites built from a config like `mixme train --config F --set k=v`.

    algo = mixme.MapElites("configs/quick/hopper-mixme.yaml", overrides={"iterations": 20})
    while not algo.done:
        genes = algo.ask()                       # float32 [batch, n_genes]; first: iteration 0
        result = algo.evaluate(genes)            # or your own evaluation, written in Python
        algo.tell(result.fitness, result.descriptors, result.lengths)

    With the built-in evaluate() the archive and metrics equal `mixme train`'s bit for bit.
    """

    def __init__(self, config: ConfigLike = None, overrides=None):
        import yaml
        args = _config_args(config, overrides)
        self._core = _call(config, lambda: _ext.MapElitesCore(*args))
        self.config = yaml.safe_load(self._core.config_yaml)
        self.iterations = int(self.config["iterations"])
        self.seed = int(self.config["seed"])
        self.task_name = self._core.task_name
        self.agent_sizes = list(self._core.agent_sizes)
        self.n_genes = int(self._core.n_genes)
        self.descriptor_dim = int(self._core.descriptor_dim)
        self.qd_offset = float(self._core.qd_offset)
        self._rows: list = []
        self._archive_ref = None  # weakref to the Archive of the current content

    def __repr__(self):
        return (f"mixme.MapElites({self.task_name!r}, iteration={self.iteration}, "
                f"iterations={self.iterations})")

    @property
    def iteration(self) -> int:
        """The last completed iteration (-1 before the initial batch is told)."""
        return int(self._core.iteration) if self._core.initialised else -1

    @property
    def next_iteration(self) -> int:
        """The iteration the pending (or next) ask() belongs to; 0 = the initial batch."""
        return int(self._core.next_iteration)

    @property
    def done(self) -> bool:
        """True once the configured iterations are completed."""
        return self._core.initialised and self.iteration >= self.iterations

    def _require_not_done(self, call: str):
        if self.done:
            raise RuntimeError(f"{call} after the run is done: its {self.iterations} iterations "
                               f"are completed (a longer run: overrides={{'iterations': N}})")

    def ask(self) -> _np.ndarray:
        """The teams to evaluate: the random initial batch first, then each iteration's
        offspring (float32 [batch, n_genes], a copy). RuntimeError once done."""
        self._require_not_done("ask()")
        return self._core.ask()

    def tell(self, fitness, descriptors=None, lengths=None, env_steps: _Optional[int] = None) -> dict:
        """Inserts the evaluations of the last ask() and returns the iteration's metrics (a row
        of metrics.csv without wall_time) plus, per solution of the batch, "add_status"
        (int8: ADD_NEW 2, ADD_IMPROVED 1, ADD_DISCARDED 0, ADD_REJECTED -1) and "add_cell"
        (int32: the cell it competed for, -1 if rejected).

        fitness [batch]: a non-finite value (NaN = a failed evaluation, +-inf) is never
        archived and reported ADD_REJECTED, as is a descriptor with a non-finite entry;
        descriptors [batch, D]; lengths [batch] (whole numbers of control steps >= 0) and
        env_steps (an integer >= 0) only feed the env_steps counter (default: the sum of the
        lengths). fitness may also be an Evaluation. ValueError without a pending ask() or
        for a wrong shape or value, TypeError for a non-numeric array, RuntimeError once done."""
        self._require_not_done("tell()")
        if isinstance(fitness, Evaluation):
            result = fitness
            fitness, descriptors, lengths = result.fitness, result.descriptors, result.lengths
            env_steps = result.env_steps if env_steps is None else env_steps
        if descriptors is None:
            raise TypeError("tell() needs descriptors (or an Evaluation)")
        if env_steps is not None:
            env_steps = _check.integer("env_steps", env_steps)
        held = self._archive_ref() if self._archive_ref is not None else None
        if held is not None:  # an Archive taken before this tell stays what it was
            held._fetch_all()
        self._archive_ref = None
        row = self._core.tell(fitness, descriptors, lengths, env_steps)
        self._rows.append(row)
        return row

    def evaluate(self, genes) -> Evaluation:
        """The task's own evaluator (threads as configured) on genes, keyed as the training
        loop keys the pending batch (seed, next_iteration)."""
        return Evaluation._from(self._core.evaluate(genes))

    def step(self) -> dict:
        """ask + evaluate + tell."""
        return self.tell(self.evaluate(self.ask()))

    def run(self, progress: _Optional[_Callable[[dict], None]] = None) -> "MapElites":
        """Steps until done; progress(metrics row) after each iteration; returns self."""
        while not self.done:
            row = self.step()
            if progress is not None:
                progress(row)
        return self

    @property
    def archive(self) -> Archive:
        """The current archive: read-only arrays, each fetched once on first read (the same
        Archive until the next tell(); see Archive)."""
        held = self._archive_ref() if self._archive_ref is not None else None
        if held is not None:
            return held
        core = self._core
        archive = Archive(core.archive_field, core.agent_sizes, core.archive_type)
        self._archive_ref = _weakref.ref(archive)
        return archive

    @property
    def metrics(self):
        """A pandas DataFrame, one row per told iteration (metrics.csv's columns but
        wall_time)."""
        import pandas as pd
        return pd.DataFrame(self._rows, columns=self.metrics_columns)

    @property
    def metrics_columns(self) -> list:
        """The columns of metrics (metrics.csv's but wall_time): the fixed ones, then
        emitted_<op> and added_<op> for the paper's three operators and every other operator
        with a share in this run's mix."""
        header = _ext.metrics_header(self._core.config_yaml).split(",")
        return [c for c in header if c != "wall_time"]


def train(config: ConfigLike = None, out: _Optional[str] = None, overrides=None,
          progress: _Optional[_Callable[[dict], None]] = None, quiet: bool = True) -> dict:
    """`mixme train --config ... --set ... --out out`: the same run folder, bit for bit (wall
    times aside). progress(metrics row) is called after every iteration; Ctrl-C or an
    exception raised by progress stops the run cleanly (checkpoint, status "interrupted",
    resumable with resume()) and is then re-raised. quiet=False also prints the CLI's
    progress lines on stderr. Returns {"status", "iteration", "dir", "metrics"}."""
    if out is None:
        raise TypeError("train() needs out=DIR, the run folder to create")
    args = _config_args(config, overrides)
    out = _os.fspath(out)
    return _call(config, lambda: _ext.train(*args, out, progress, bool(quiet)))


def resume(run_dir: str, iterations: _Optional[int] = None,
           progress: _Optional[_Callable[[dict], None]] = None, quiet: bool = True) -> dict:
    """`mixme train --resume run_dir [--set iterations=N]`."""
    sets = [] if iterations is None else [f"iterations={_check.integer('iterations', iterations)}"]
    run_dir = _os.fspath(run_dir)
    return _not_found(run_dir, lambda: _ext.resume(run_dir, sets, progress, bool(quiet)))
