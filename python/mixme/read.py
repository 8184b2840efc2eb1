"""Read Mix-ME run folders (docs/FORMATS.md) from Python.

    from mixme import read as mr
    run = mr.read_run("runs/ant-mixme-s1")
    run.metrics            # pandas.DataFrame, one row per iteration
    run.config             # dict: the resolved config.yaml
    ckpt = run.checkpoint()  # Checkpoint: archive arrays and attributes

Needs numpy, pandas, h5py and PyYAML (Debian: python3-numpy python3-pandas python3-h5py
python3-yaml; run with /usr/bin/python3).
"""

from __future__ import annotations

import dataclasses as _dataclasses
import os as _os
from typing import Any, Iterable, Optional

import numpy as _np

__all__ = [
    "METRICS_FIXED_COLUMNS", "LEGACY_OPERATORS", "METRICS_COLUMNS", "CHECKPOINT_FORMAT",
    "TASK_KEYS", "METHOD_KEYS", "SEED_KEYS", "HIDDEN_KEYS", "PARTITION_KEYS",
    "metrics_columns", "metrics_operators", "RunError", "is_run_folder", "find_runs",
    "read_config", "find_config_value", "read_metrics", "Checkpoint", "read_checkpoint_attrs",
    "checkpoint_agent_sizes", "read_checkpoint", "read_status", "hidden_size", "RunRecord",
    "read_run", "read_runs",
]


def __dir__():
    return list(__all__)


# metrics.csv of a run with the paper's three operators (every run folder written before the
# operator table). A run that gives another operator a share (mix.gaussian, mix.sbx, ...)
# has emitted_<op> and added_<op> columns for it as well: see metrics_columns() and
# metrics_operators().
METRICS_FIXED_COLUMNS = [
    "iteration", "evaluations", "env_steps", "wall_time", "qd_score", "qd_score_raw",
    "coverage", "max_fitness", "mean_fitness", "num_elites",
]
LEGACY_OPERATORS = ("mutation", "isoline", "crossover")


def metrics_columns(operators: Iterable[str] = LEGACY_OPERATORS) -> list[str]:
    """The metrics.csv header of a run whose operator columns are `operators` (table order):
    the fixed columns, emitted_<op> for each, added_<op> for each, then added_total."""
    operators = list(operators)
    return (METRICS_FIXED_COLUMNS + [f"emitted_{op}" for op in operators]
            + [f"added_{op}" for op in operators] + ["added_total"])


def metrics_operators(frame) -> list[str]:
    """The operators a metrics DataFrame (or list of column names) has columns for, in
    column (= operator table) order: the names behind its emitted_<op> columns."""
    columns = list(getattr(frame, "columns", frame))
    return [c[len("emitted_"):] for c in columns if str(c).startswith("emitted_")]


METRICS_COLUMNS = metrics_columns()
CHECKPOINT_FORMAT = "mixme-checkpoint"

# Config keys looked up by last path component, in order of preference. The resolved
# config may nest them (e.g. task.robot, policy.hidden); find_config_value searches.
TASK_KEYS = ("env", "task", "robot")
METHOD_KEYS = ("method",)
SEED_KEYS = ("seed",)
HIDDEN_KEYS = ("policy.hidden", "hidden", "hidden_size", "hidden_sizes", "hidden_layers")
PARTITION_KEYS = ("partition",)


class RunError(Exception):
    """A path is not a readable run folder / file; the message names the path and what is
    wrong with it."""


def _require(path: str, what: str) -> str:
    if not _os.path.exists(path):
        raise RunError(f"{what} not found: {path}")
    return path


def is_run_folder(path: str) -> bool:
    """True if path is a directory holding config.yaml or metrics.csv."""
    return _os.path.isdir(path) and (
        _os.path.isfile(_os.path.join(path, "config.yaml"))
        or _os.path.isfile(_os.path.join(path, "metrics.csv")))


def find_runs(paths: Iterable[str], max_depth: int = 3) -> list[str]:
    """Expands each path into run folders: a run folder itself, or every run folder below a
    directory (up to max_depth levels, sorted). Raises RunError for a missing path or a
    directory without runs."""
    found: list[str] = []
    for path in paths:
        if not _os.path.exists(path):
            raise RunError(f"run folder not found: {path}")
        if is_run_folder(path):
            found.append(_os.path.normpath(path))
            continue
        if not _os.path.isdir(path):
            raise RunError(f"not a run folder (expected a directory with config.yaml and "
                           f"metrics.csv): {path}")
        below = []
        base_depth = _os.path.normpath(path).count(_os.sep)
        for root, dirs, _ in _os.walk(path):
            dirs.sort()
            if root.count(_os.sep) - base_depth >= max_depth:
                dirs[:] = []
            for d in dirs:
                full = _os.path.join(root, d)
                if is_run_folder(full):
                    below.append(_os.path.normpath(full))
        if not below:
            raise RunError(f"no run folders (directories with config.yaml and metrics.csv) "
                           f"in: {path}")
        found.extend(sorted(set(below)))
    return found


def read_config(run_dir: str) -> dict:
    """The resolved config.yaml of a run as a dict."""
    import yaml
    path = _require(_os.path.join(run_dir, "config.yaml"), "config.yaml")
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as e:
        raise RunError(f"config.yaml is not valid YAML: {path}: {e}") from e
    except (OSError, UnicodeDecodeError) as e:
        raise RunError(f"config.yaml cannot be read: {path}: {e}") from e
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise RunError(f"config.yaml is not a mapping: {path}")
    return data


def _present(value: Any) -> bool:
    return value is not None and value != ""


def find_config_value(config: dict, keys: Iterable[str], default: Any = None) -> Any:
    """First non-empty value whose key is one of keys, in the order of keys. A dotted key
    ("policy.hidden") is a path from the top (nested or spelled flat); a plain key matches at
    any nesting depth, shallowest first. Empty strings count as absent (the resolved config
    writes `task: ""` for robot runs)."""
    for key in keys:
        if "." in key:
            if _present(config.get(key)):
                return config[key]
            node: Any = config
            for part in key.split("."):
                if not isinstance(node, dict) or part not in node:
                    break
                node = node[part]
            else:
                if _present(node):
                    return node
            continue
        level = [config]
        while level:
            for node in level:
                if _present(node.get(key)):
                    return node[key]
            level = [v for node in level for v in node.values() if isinstance(v, dict)]
    return default


def read_metrics(run_dir: str):
    """metrics.csv as a pandas.DataFrame (one row per iteration). Raises RunError if the file
    is missing, empty or lacks the documented columns."""
    import pandas as pd
    path = _require(_os.path.join(run_dir, "metrics.csv"), "metrics.csv")
    try:
        frame = pd.read_csv(path, float_precision="round_trip")  # values exactly as written
    except pd.errors.EmptyDataError as e:
        raise RunError(f"metrics.csv is empty: {path}") from e
    except (pd.errors.ParserError, UnicodeDecodeError, OSError, ValueError) as e:
        raise RunError(f"metrics.csv is damaged: {path}: {e}") from e
    needed = ["iteration", "evaluations", "env_steps", "qd_score", "coverage", "max_fitness"]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise RunError(f"metrics.csv lacks columns {', '.join(missing)} "
                       f"(has: {', '.join(map(str, frame.columns))}): {path}")
    if frame.empty:
        raise RunError(f"metrics.csv has no rows: {path}")
    # Every column is a number (NaN written as "nan"): a row with text in it is damage.
    for column in frame.columns:
        values = pd.to_numeric(frame[column], errors="coerce")
        bad = values.isna() & frame[column].notna() & \
            (frame[column].astype(str).str.lower() != "nan")
        if bad.any():
            row = int(bad.to_numpy().nonzero()[0][0])
            raise RunError(f"metrics.csv row {row + 2}, column {column}: "
                           f"'{frame[column].iloc[row]}' is not a number: {path}")
        frame[column] = values
    return frame


@_dataclasses.dataclass
class Checkpoint:
    """The archive stored in checkpoint.h5 (empty cells: filled 0, fitness/descriptors NaN)."""
    path: str
    attrs: dict
    centroids: _np.ndarray    # [cells, D]
    filled: _np.ndarray       # [cells] bool
    fitness: _np.ndarray      # [cells]
    descriptors: _np.ndarray  # [cells, D]
    agents: list             # agent i -> float32 [cells, P_i]

    @property
    def archive_type(self) -> str:
        return str(self.attrs.get("archive_type", "cvt"))

    @property
    def descriptor_dim(self) -> int:
        return int(self.centroids.shape[1])

    @property
    def num_agents(self) -> int:
        return len(self.agents)

    @property
    def config(self) -> dict:
        import yaml
        text = self.attrs.get("config", "")
        return yaml.safe_load(text) if text else {}

    def best_cell(self) -> int:
        """Index of the filled cell with the highest fitness."""
        if not self.filled.any():
            raise RunError(f"archive is empty: {self.path}")
        return int(_np.nanargmax(_np.where(self.filled, self.fitness, -_np.inf)))

    def team(self, cell: int) -> list:
        """Per-agent parameter vectors of the elite in `cell`."""
        if not 0 <= cell < len(self.filled):
            raise RunError(f"cell {cell} out of range [0, {len(self.filled)}): {self.path}")
        if not self.filled[cell]:
            raise RunError(f"cell {cell} is empty: {self.path}")
        return [a[cell] for a in self.agents]


def _attr_value(value: Any) -> Any:
    if isinstance(value, bytes):
        return value.decode()
    if isinstance(value, _np.ndarray):
        return value.tolist() if value.size > 1 else value.reshape(-1)[0].item()
    if isinstance(value, _np.generic):
        return value.item()
    return value


def _open_checkpoint(path: str):
    import h5py
    if _os.path.isdir(path):
        path = _os.path.join(path, "checkpoint.h5")
    _require(path, "checkpoint.h5")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise RunError(f"not an HDF5 file: {path} ({e})") from e
    attrs = {k: _attr_value(v) for k, v in f.attrs.items()}
    if attrs.get("format") != CHECKPOINT_FORMAT:
        f.close()
        raise RunError(f"not a Mix-ME checkpoint (attribute /format is "
                       f"{attrs.get('format')!r}, expected {CHECKPOINT_FORMAT!r}): {path}")
    return path, f, attrs


def read_checkpoint_attrs(path: str) -> dict:
    """The attributes of checkpoint.h5 only (cheap: no arrays are read)."""
    _, f, attrs = _open_checkpoint(path)
    f.close()
    return attrs


def checkpoint_agent_sizes(path: str) -> list[int]:
    """P_i of each agent (attribute /agent_sizes)."""
    sizes = read_checkpoint_attrs(path).get("agent_sizes")
    if sizes is None:
        raise RunError(f"checkpoint lacks attribute /agent_sizes: {path}")
    return [int(s) for s in (sizes if isinstance(sizes, list) else [sizes])]


def read_checkpoint(path: str, with_agents: bool = True) -> Checkpoint:
    """Reads checkpoint.h5 (path to the file or to its run folder); with_agents=False skips
    the parameters (agents is then empty)."""
    path, f, attrs = _open_checkpoint(path)
    with f:
        for name in ("centroids", "filled", "fitness", "descriptors"):
            if name not in f:
                raise RunError(f"checkpoint lacks dataset /{name}: {path}")
        centroids = _np.asarray(f["centroids"][...], dtype=float)
        if centroids.ndim == 1:
            centroids = centroids[:, None]
        descriptors = _np.asarray(f["descriptors"][...], dtype=float).reshape(centroids.shape)
        agents = []
        if with_agents and "agents" in f:
            names = sorted(f["agents"].keys(), key=int)
            agents = [_np.asarray(f["agents"][n][...]) for n in names]
        return Checkpoint(path=path, attrs=attrs, centroids=centroids,
                          filled=_np.asarray(f["filled"][...]).astype(bool),
                          fitness=_np.asarray(f["fitness"][...], dtype=float),
                          descriptors=descriptors, agents=agents)


def read_status(run_dir: str) -> Optional[str]:
    """The status word (running, interrupted, finished, failed), or None without a file."""
    path = _os.path.join(run_dir, "status")
    if not _os.path.isfile(path):
        return None
    with open(path) as f:
        return f.read().strip()


def hidden_size(config: dict) -> Optional[int]:
    """Units per hidden layer (first layer if a list is given)."""
    value = find_config_value(config, HIDDEN_KEYS)
    if isinstance(value, (list, tuple)):
        value = value[0] if value else None
    return int(value) if value is not None else None


@_dataclasses.dataclass
class RunRecord:
    """One run folder as the plot readers see it: its config and metrics; the checkpoint is
    read on demand (mixme.load_run gives the engine's view, mixme.Run)."""
    path: str
    config: dict
    metrics: Any  # pandas.DataFrame

    @property
    def task(self) -> str:
        return str(find_config_value(self.config, TASK_KEYS, "task"))

    @property
    def method(self) -> str:
        return str(find_config_value(self.config, METHOD_KEYS, "method"))

    @property
    def seed(self) -> Optional[int]:
        value = find_config_value(self.config, SEED_KEYS)
        return int(value) if value is not None else None

    @property
    def hidden(self) -> Optional[int]:
        return hidden_size(self.config)

    def checkpoint(self, with_agents: bool = True) -> Checkpoint:
        return read_checkpoint(self.path, with_agents)

    def num_agents(self) -> int:
        return len(checkpoint_agent_sizes(self.path))

    def final(self, column: str) -> float:
        return float(self.metrics[column].iloc[-1])


def read_run(run_dir: str) -> RunRecord:
    """Config and metrics of one run folder (RunError if either is missing or malformed)."""
    if not _os.path.isdir(run_dir):
        raise RunError(f"run folder not found: {run_dir}")
    return RunRecord(path=run_dir, config=read_config(run_dir), metrics=read_metrics(run_dir))


def read_runs(paths: Iterable[str]) -> list[RunRecord]:
    """Every run folder found under paths (see find_runs)."""
    return [read_run(p) for p in find_runs(paths)]
