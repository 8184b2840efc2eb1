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

    def to_dataframe(self, genes: bool = False):
        """The elites as a pandas DataFrame, one row per filled cell in cell order (like
        pyribs' ArchiveDataFrame): columns cell (int), fitness, descriptor_0 ..
        descriptor_{D-1}, and with genes=True gene_0 .. gene_{n_genes-1} (float32; the
        agents' blocks concatenated, agent_sizes long each)."""
        import pandas as pd
        cells = _np.flatnonzero(self.filled)
        columns = {"cell": cells.astype(_np.int64), "fitness": self.fitness[cells]}
        descriptors = self.descriptors[cells]
        for d in range(descriptors.shape[1]):
            columns[f"descriptor_{d}"] = descriptors[:, d]
        frame = pd.DataFrame(columns)
        if genes:
            values = self.genes[cells]
            gene_frame = pd.DataFrame(values, columns=[f"gene_{g}" for g in range(values.shape[1])])
            frame = pd.concat([frame, gene_frame], axis=1)
        return frame


class MapElites:
    """Ask/tell MAP-Elites built from a config like `mixme train --config F --set k=v`.

    algo = mixme.MapElites("configs/quick/hopper-mixme.yaml", overrides={"iterations": 20})
    while not algo.done:
        genes = algo.ask()                       # float32 [batch, n_genes]; first: iteration 0
        result = algo.evaluate(genes)            # or your own evaluation, written in Python
        algo.tell(result.fitness, result.descriptors, result.lengths)

    With the built-in evaluate() the archive and metrics equal `mixme train`'s bit for bit.
    MapElites.for_problem(...) runs a problem of your own (you evaluate), save(dir) writes the
    run folder and MapElites.load(dir) continues it exactly; add() inserts given solutions.
    """

    def __init__(self, config: ConfigLike = None, overrides=None):
        args = _config_args(config, overrides)
        self._setup(_call(config, lambda: _ext.MapElitesCore(*args)))

    @classmethod
    def _wrap(cls, core) -> "MapElites":
        algo = cls.__new__(cls)
        algo._setup(core)
        return algo

    def _setup(self, core):
        import yaml
        self._core = core
        self.config = yaml.safe_load(self._core.config_yaml)
        self.iterations = int(self.config["iterations"])
        self.seed = int(self.config["seed"])
        self.task_name = self._core.task_name
        self.agent_sizes = list(self._core.agent_sizes)
        self.n_genes = int(self._core.n_genes)
        self.descriptor_dim = int(self._core.descriptor_dim)
        self.qd_offset = float(self._core.qd_offset)
        self.problem = self.config.get("problem")  # a problem of your own: its description
        self._archive_ref = None  # weakref to the Archive of the current content

    @classmethod
    def for_problem(cls, agent_sizes=None, *, observation_sizes=None, action_sizes=None,
                    hidden=(64, 64), ranges=None, descriptor_low=None, descriptor_high=None,
                    archive: _Optional[str] = None, cells: _Optional[int] = None,
                    grid_shape=None, qd_offset: float = 0.0, method: _Optional[str] = None,
                    seed: _Optional[int] = None, iterations: _Optional[int] = None,
                    batch_size: _Optional[int] = None, init: str = "auto",
                    init_low: float = -1.0, init_high: float = 1.0, init_sigma: float = 1.0,
                    name: str = "external", config: ConfigLike = None,
                    overrides=None) -> "MapElites":
        """Ask/tell MAP-Elites over a problem of your own, which you evaluate (the engine never
        does: evaluate() is a ValueError; see mixme.TeamEvaluator).

        The genome: agent_sizes=[10, 10, 10] (genes per agent; a team is their
        concatenation), or observation_sizes=[8, 9], action_sizes=[1, 2], hidden=(64, 64):
        one MLP per agent as the engine's policies (docs/FORMATS.md's parameter layout). With
        method "single" the team is one agent: the sum of agent_sizes, or one MLP from all
        observations (concatenated in agent order) to all actions.
        The descriptor space: ranges=[(low, high), ...] (pyribs' name; one pair per
        dimension) or descriptor_low / descriptor_high. qd_offset is added to every fitness
        in the QD score (pyribs' qd_score_offset).
        The archive: archive="cvt" (default) with cells (archive.cells, default 1024), or
        archive="grid" with grid_shape (cells per dimension; an int for every dimension).
        Initial teams: init "auto" (lecun_uniform for MLPs, as the engine's robots; uniform
        for agent sizes), "lecun_uniform", "uniform" (genes in [init_low, init_high)) or
        "normal" (init_sigma * N(0, 1)).
        method, seed, iterations, batch_size set those config keys; config (a dict or YAML
        file) and overrides (applied last) take any other key of the CLI: mix.<operator>,
        iso_sigma, line_sigma, eta, mutation_rate, gene_low, gene_high, gaussian.sigma,
        sbx.eta, initial_batch_size, archive.cvt_samples, ... (mixme.config_keys()). Robot
        keys (env, partition, episode_length, descriptor, ...) do not apply."""
        import yaml
        problem = {"name": _check.string("name", name)}
        if agent_sizes is not None:
            if observation_sizes is not None or action_sizes is not None:
                raise ValueError("give agent_sizes or observation_sizes with action_sizes, "
                                 "not both")
            problem["agent_sizes"] = _sizes("agent_sizes", agent_sizes)
        elif observation_sizes is not None or action_sizes is not None:
            if observation_sizes is None or action_sizes is None:
                raise ValueError("an MLP genome needs both observation_sizes and action_sizes "
                                 "(one entry per agent)")
            problem["observation_sizes"] = _sizes("observation_sizes", observation_sizes)
            problem["action_sizes"] = _sizes("action_sizes", action_sizes)
            problem["hidden"] = _check.hidden_layers(hidden)
        else:
            raise ValueError("for_problem() needs a genome: agent_sizes=[...] (genes per agent) "
                             "or observation_sizes=[...] with action_sizes=[...] (MLPs)")
        if ranges is not None:
            if descriptor_low is not None or descriptor_high is not None:
                raise ValueError("give ranges or descriptor_low / descriptor_high, not both")
            pairs = list(ranges)
            for d, pair in enumerate(pairs):
                if len(pair) != 2:
                    raise ValueError(f"ranges[{d}] must be a (low, high) pair, got {pair!r}")
            descriptor_low = [p[0] for p in pairs]
            descriptor_high = [p[1] for p in pairs]
        if descriptor_low is None or descriptor_high is None:
            raise ValueError("for_problem() needs the descriptor space: ranges=[(low, high), "
                             "...] (one pair per dimension) or descriptor_low and "
                             "descriptor_high")
        problem["descriptor_low"] = _reals("descriptor_low", descriptor_low)
        problem["descriptor_high"] = _reals("descriptor_high", descriptor_high)
        problem["qd_offset"] = _check.real("qd_offset", qd_offset)
        problem["init"] = _check.string("init", init)
        problem["init_low"] = _check.real("init_low", init_low)
        problem["init_high"] = _check.real("init_high", init_high)
        problem["init_sigma"] = _check.real("init_sigma", init_sigma)

        named = {}
        if grid_shape is not None and archive is None:
            archive = "grid"
        if archive is None and not _sets_archive_type(config, overrides):
            archive = "cvt"  # not the engine's "auto" (a grid of 100 per dimension)
        if archive is not None:
            named["archive.type"] = _check.string("archive", archive)
        if grid_shape is not None:
            dims = len(problem["descriptor_low"])
            if isinstance(grid_shape, (int, _np.integer)) and not isinstance(grid_shape, bool):
                grid_shape = [grid_shape] * dims
            named["archive.grid_shape"] = _sizes("grid_shape", grid_shape)
        if cells is not None:
            named["archive.cells"] = _check.integer("cells", cells, 1)
        for key, value in (("method", method), ("seed", seed), ("iterations", iterations),
                           ("batch_size", batch_size)):
            if value is not None:
                named[key] = value if key == "method" else _check.integer(key, value)
        yaml_text, origin, path, sets = _config_args(config, overrides)
        named_sets = _config_args(None, named)[3]
        problem_yaml = yaml.safe_dump({"problem": problem}, sort_keys=False)
        return cls._wrap(_call(config, lambda: _ext.MapElitesCore(
            yaml_text, origin, path, named_sets + sets, problem_yaml)))

    @classmethod
    def load(cls, run_dir, iterations: _Optional[int] = None) -> "MapElites":
        """The ask/tell run a run folder holds (written by save(), or by `mixme train` /
        mixme.train for a built-in task), continuing exactly where it stopped: the same
        archive, metrics, counters and random streams, so its next ask() equals that of the
        uninterrupted run. iterations raises (or lowers) the number of iterations; the rest
        of the config is the run's. FileNotFoundError for a missing folder, ValueError for a
        foreign, damaged or inconsistent one (the checks of `mixme train --resume`)."""
        run_dir = _os.fspath(run_dir)
        sets = [] if iterations is None else [
            f"iterations={_check.integer('iterations', iterations)}"]
        return cls._wrap(_not_found(run_dir, lambda: _ext.MapElitesCore.load(run_dir, sets)))

    def save(self, run_dir) -> str:
        """Writes the run folder of `mixme train` (docs/FORMATS.md): config.yaml (with the
        problem description for a problem of your own), metrics.csv, checkpoint.h5, run_id,
        status ("finished" once done, else "interrupted"), log.txt. A new folder gets a new
        run id; the folder the run was loaded from or last saved to is updated in place
        (atomically, file by file); any other used folder is a ValueError. MapElites.load
        continues the run bit for bit (a pending ask() is drawn again identically). Returns
        the folder."""
        run_dir = _os.fspath(run_dir)
        self._core.save(run_dir)
        return run_dir

    def add(self, genes, fitness, descriptors) -> dict:
        """Inserts solutions you give (genes float32 [n, n_genes], fitness [n], descriptors
        [n, D]) into the archive, as pyribs' archive.add: per cell the best of them competes
        and replaces the elite only if strictly better. Returns {"add_status" int8 [n],
        "add_cell" int32 [n]} (codes as tell()). Outside the loop: the iteration, the
        counters and metrics do not change (the next tell()'s row counts the archive as it
        is then); a pending ask() stays valid."""
        held = self._archive_ref() if self._archive_ref is not None else None
        if held is not None:
            held._fetch_all()
        self._archive_ref = None
        status, cells = self._core.add(genes, fitness, descriptors)
        return {"add_status": status, "add_cell": cells}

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

    def tell(self, fitness, descriptors=None, lengths=None,
             env_steps: _Optional[int] = None) -> dict:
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
        return self._core.tell(fitness, descriptors, lengths, env_steps)

    def evaluate(self, genes) -> Evaluation:
        """The task's own evaluator (threads as configured) on genes, keyed as the training
        loop keys the pending batch (seed, next_iteration). A problem of your own has none
        (ValueError): evaluate the teams yourself, e.g. with mixme.TeamEvaluator."""
        return Evaluation._from(self._core.evaluate(genes))

    def step(self, evaluator=None) -> dict:
        """ask + evaluate + tell; evaluator: anything with evaluate(genes, seed=,
        iteration=) returning an Evaluation (e.g. a mixme.TeamEvaluator), called with the
        run's seed and the pending iteration; default: the task's own evaluate()."""
        if self._core.uses_gradients:
            # PGA-ME methods (mix.pg > 0) learn from the episodes' transitions, which only
            # the task's own evaluator, run inside the engine, records.
            if evaluator is not None:
                raise ValueError(f"method {self.config.get('method')} learns from the transitions "
                                 "of the task's own rollouts: call step() without an evaluator")
            self._require_not_done("step()")
            held = self._archive_ref() if self._archive_ref is not None else None
            if held is not None:
                held._fetch_all()
            self._archive_ref = None
            return self._core.step()
        genes = self.ask()
        if evaluator is None:
            return self.tell(self.evaluate(genes))
        return self.tell(evaluator.evaluate(genes, seed=self.seed, iteration=self.next_iteration))

    def run(self, progress: _Optional[_Callable[[dict], None]] = None,
            evaluator=None) -> "MapElites":
        """Steps until done (step(evaluator)); progress(metrics row) after each iteration;
        returns self."""
        while not self.done:
            row = self.step(evaluator)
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
        wall_time, values exactly as save() writes them); a loaded run's rows include those
        before the load."""
        import io
        import pandas as pd
        text = self._core.metrics_header + "\n" + self._core.metrics_rows
        frame = pd.read_csv(io.StringIO(text), float_precision="round_trip")
        return frame[self.metrics_columns]

    @property
    def metrics_columns(self) -> list:
        """The columns of metrics (metrics.csv's but wall_time): the fixed ones, then
        emitted_<op> and added_<op> for the paper's three operators and every other operator
        with a share in this run's mix."""
        header = self._core.metrics_header.split(",")
        return [c for c in header if c != "wall_time"]


def _sets_archive_type(config: ConfigLike, overrides) -> bool:
    """Whether config (a dict or YAML file) or overrides give archive.type."""
    import yaml
    if isinstance(config, (str, _os.PathLike)) and _os.path.isfile(config):
        with open(config) as f:
            config = yaml.safe_load(f)
    sources = [config if isinstance(config, dict) else {}]
    if isinstance(overrides, dict):
        sources.append(overrides)
    elif overrides is not None:
        items = [overrides] if isinstance(overrides, str) else list(overrides)
        sources.append({str(o).split("=", 1)[0]: None for o in items})
    for d in sources:
        archive = d.get("archive")
        if "archive.type" in d or (isinstance(archive, dict) and "type" in archive):
            return True
    return False


def _sizes(name: str, values) -> list:
    """A non-empty list of integers >= 1 (genes, observation or action sizes, grid cells)."""
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise TypeError(f"{name} must be a sequence of integers, got {values!r} "
                        f"({type(values).__name__})")
    values = list(values)
    if not values:
        raise ValueError(f"{name} must list at least one size")
    return [_check.integer(f"{name}[{i}]", v, 1, _check.INT32_MAX) for i, v in enumerate(values)]


def _reals(name: str, values) -> list:
    if isinstance(values, (str, bytes)) or not hasattr(values, "__iter__"):
        raise TypeError(f"{name} must be a sequence of numbers, got {values!r} "
                        f"({type(values).__name__})")
    return [_check.real(f"{name}[{i}]", v) for i, v in enumerate(values)]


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
