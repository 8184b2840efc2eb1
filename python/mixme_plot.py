#!/usr/bin/python3
"""Figures from Mix-ME run folders (learning curves, final archives, QD score relative to the
single-agent baseline, generalisation, policy size). `mixme plot` runs this script; it can also
be run directly:

    /usr/bin/python3 python/mixme_plot.py --kind curves --runs runs/ --out figures/

Every figure is written as <name>.png, <name>.svg and <name>.json; the JSON sidecar describes
the axes (title, labels, series, images) so tests and scripts can check a figure's content.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections import OrderedDict, defaultdict
from typing import Callable, Iterable, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mixme import read as mr  # noqa: E402

KINDS = ("curves", "archive", "relative", "generalisation", "policy-size")
CURVE_METRICS = (("qd_score", "QD score"), ("coverage", "Coverage"),
                 ("max_fitness", "Max fitness"))
METHOD_LABELS = {"single": "SA-ME", "sa": "SA-ME", "naive": "Naive MA-ME", "mixme": "Mix-ME"}
METHOD_ORDER = ("single", "sa", "naive", "mixme")
CURVE_POINTS = 200


class PlotError(Exception):
    """Bad input to a plot (no runs, missing columns, unknown names)."""


def metric_label(metric: str) -> str:
    return {"qd_score": "QD score", "qd_score_raw": "raw QD score", "coverage": "coverage",
            "max_fitness": "max fitness"}.get(metric, metric.replace("_", " "))


def method_label(method: str) -> str:
    return METHOD_LABELS.get(method, method)


def _method_sort_key(method: str):
    return (METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER), method)


def _colour_of(methods: Iterable[str]) -> dict:
    cycle = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    ordered = sorted(set(methods), key=_method_sort_key)
    return {m: cycle[i % len(cycle)] for i, m in enumerate(ordered)}


def group_runs(runs: list, key: Callable) -> "OrderedDict":
    """Runs grouped by key(run), groups and members in a stable order."""
    groups: dict = defaultdict(list)
    for run in runs:
        groups[key(run)].append(run)
    return OrderedDict((k, groups[k]) for k in sorted(groups, key=lambda k: tuple(
        _method_sort_key(x) if isinstance(x, str) else (0, str(x)) for x in
        (k if isinstance(k, tuple) else (k,)))))


# ---------------------------------------------------------------------------------------------
# Learning curves


def _curve_x(runs: list, x: str) -> tuple[str, str]:
    """Column and axis label of the x axis: env steps, or evaluations when no run simulated
    any environment step (benchmark tasks)."""
    if x == "auto":
        x = "env_steps" if all(r.metrics["env_steps"].iloc[-1] > 0 for r in runs) else \
            "evaluations"
    labels = {"env_steps": "Environment steps", "evaluations": "Evaluations",
              "iteration": "Iteration", "wall_time": "Wall time (s)"}
    if x not in labels:
        raise PlotError(f"unknown x axis '{x}' (valid: auto, {', '.join(labels)})")
    return x, labels[x]


def seed_statistics(runs: list, x: str,
                    metric: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(x grid, mean, std) of metric across runs. Runs sharing their x values are averaged
    point by point; otherwise each run is interpolated linearly onto CURVE_POINTS points over
    the x range every run covers."""
    xs = [r.metrics[x].to_numpy(dtype=float) for r in runs]
    ys = [r.metrics[metric].to_numpy(dtype=float) for r in runs]
    if all(len(a) == len(xs[0]) and np.array_equal(a, xs[0]) for a in xs):
        grid, table = xs[0], np.vstack(ys)
    else:
        lo, hi = max(a[0] for a in xs), min(a[-1] for a in xs)
        if hi <= lo:
            lo, hi = min(a[0] for a in xs), max(a[-1] for a in xs)
        grid = np.linspace(lo, hi, CURVE_POINTS)
        table = np.vstack([np.interp(grid, a, b) for a, b in zip(xs, ys)])
    return grid, table.mean(axis=0), table.std(axis=0)


def plot_curves(runs: list, x: str = "auto", group_by: str = "method") -> plt.Figure:
    """One row per task, one panel per metric (QD score, coverage, max fitness); one line per
    group (mean across its seeds) with a +-1 std band."""
    if not runs:
        raise PlotError("no runs to plot")
    tasks = group_runs(runs, lambda r: r.task)
    fig, axes = plt.subplots(len(tasks), len(CURVE_METRICS), squeeze=False,
                             figsize=(4.2 * len(CURVE_METRICS), 3.2 * len(tasks)))
    colours = _colour_of(_group_value(r, group_by) for r in runs)
    for row, (task, task_runs) in enumerate(tasks.items()):
        x_col, x_label = _curve_x(task_runs, x)
        groups = group_runs(task_runs, lambda r: _group_value(r, group_by))
        for col, (metric, metric_label) in enumerate(CURVE_METRICS):
            ax = axes[row][col]
            for name, members in groups.items():
                grid, mean, std = seed_statistics(members, x_col, metric)
                label = f"{method_label(name)} (n={len(members)})"
                ax.plot(grid, mean, color=colours[name], label=label, lw=1.6)
                if len(members) > 1:
                    ax.fill_between(grid, mean - std, mean + std, color=colours[name],
                                    alpha=0.2, lw=0)
            ax.set_title(f"{task}: {metric_label}")
            ax.set_xlabel(x_label)
            ax.set_ylabel(metric_label)
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return fig


def _group_value(run, group_by: str) -> str:
    if group_by == "method":
        return run.method
    value = mr.find_config_value(run.config, [group_by])
    if value is None:
        raise PlotError(f"config key '{group_by}' not found in {run.path}/config.yaml")
    return str(value)


# ---------------------------------------------------------------------------------------------
# Final archives


def descriptor_bounds(ckpt, config: dict) -> tuple[np.ndarray, np.ndarray]:
    """Descriptor box: from the config (archive.low/high) if given, else [0, 1]^D when every
    centroid lies in it (feet contact), else the centroids' range."""
    dim = ckpt.descriptor_dim
    low = mr.find_config_value(config, ["archive.low", "descriptor_low"])
    high = mr.find_config_value(config, ["archive.high", "descriptor_high"])
    if isinstance(low, list) and isinstance(high, list) and len(low) == len(high) and \
            len(low) in (1, dim):
        # one value = every dimension
        return (np.broadcast_to(np.asarray(low, float), (dim,)).copy(),
                np.broadcast_to(np.asarray(high, float), (dim,)).copy())
    c = ckpt.centroids
    if np.all(c >= 0.0) and np.all(c <= 1.0):
        return np.zeros(dim), np.ones(dim)
    return c.min(axis=0), c.max(axis=0)


def _grid_shape(centroids: np.ndarray) -> list[np.ndarray]:
    """Per-dimension sorted cell centres of a grid archive."""
    return [np.unique(np.round(centroids[:, d], 12)) for d in range(centroids.shape[1])]


def archive_image(ckpt, config: dict, resolution: int = 300,
                  nested_bins: int = 5) -> tuple[np.ndarray, list, str]:
    """The archive as an image of fitness (NaN = empty), its extent [x0, x1, y0, y1] and a
    layout name: strip (1-D), voronoi / grid (2-D), nested (4-D: outer grid over dims 0, 1,
    inner grid over dims 2, 3, Cully et al. 2015)."""
    low, high = descriptor_bounds(ckpt, config)
    dim = ckpt.descriptor_dim
    fitness = np.where(ckpt.filled, ckpt.fitness, np.nan)
    if ckpt.archive_type == "grid" and dim in (1, 2):
        centres = _grid_shape(ckpt.centroids)
        idx = [np.searchsorted(centres[d], np.round(ckpt.centroids[:, d], 12))
               for d in range(dim)]
        shape = [len(c) for c in centres] + ([1] if dim == 1 else [])
        image = np.full(shape, np.nan)
        image[tuple(idx) if dim == 2 else (idx[0], np.zeros_like(idx[0]))] = fitness
        extent = [low[0], high[0]] + ([low[1], high[1]] if dim == 2 else [0, 1])
        return image.T, extent, "grid" if dim == 2 else "strip"
    if dim == 1:
        points = np.linspace(low[0], high[0], resolution * 3)[:, None]
        nearest = _nearest_centroid(points, ckpt.centroids)
        return fitness[nearest][None, :], [low[0], high[0], 0, 1], "strip"
    if dim == 2:
        gx = np.linspace(low[0], high[0], resolution)
        gy = np.linspace(low[1], high[1], resolution)
        px, py = np.meshgrid(gx, gy)
        nearest = _nearest_centroid(np.column_stack([px.ravel(), py.ravel()]), ckpt.centroids)
        return fitness[nearest].reshape(resolution, resolution), \
            [low[0], high[0], low[1], high[1]], "voronoi"
    if dim == 4:
        # Each filled cell's descriptor (its centroid for grid archives) falls in one nested
        # bin; a bin shows the best elite it holds.
        points = ckpt.centroids if ckpt.archive_type == "grid" else ckpt.descriptors
        b = nested_bins
        unit = np.nan_to_num((points - low) / np.where(high > low, high - low, 1.0))
        bins = np.clip((unit * b).astype(int), 0, b - 1)
        image = np.full((b * b, b * b), np.nan)
        for cell in np.flatnonzero(ckpt.filled):
            x0, x1, x2, x3 = bins[cell]
            col, row = x0 * b + x2, x1 * b + x3
            if np.isnan(image[row, col]) or fitness[cell] > image[row, col]:
                image[row, col] = fitness[cell]
        return image, [0, b, 0, b], "nested"
    raise PlotError(f"cannot draw a {dim}-D archive (supported: 1, 2 or 4 descriptor "
                    f"dimensions): {ckpt.path}")


def _nearest_centroid(points: np.ndarray, centroids: np.ndarray) -> np.ndarray:
    try:
        from scipy.spatial import cKDTree
        return cKDTree(centroids).query(points)[1]
    except ImportError:
        out = np.empty(len(points), dtype=int)
        for start in range(0, len(points), 4096):
            chunk = points[start:start + 4096]
            d = ((chunk[:, None, :] - centroids[None, :, :]) ** 2).sum(axis=2)
            out[start:start + 4096] = d.argmin(axis=1)
        return out


def plot_archives(runs: list, nested_bins: int = 5) -> plt.Figure:
    """One panel per run: its final archive coloured by fitness (empty cells white). Panels of
    the same task share one colour scale."""
    if not runs:
        raise PlotError("no runs to plot")
    ckpts = [r.checkpoint(with_agents=False) for r in runs]
    images = [archive_image(c, r.config, nested_bins=nested_bins) for c, r in zip(ckpts, runs)]
    cols = min(3, len(runs))
    rows = math.ceil(len(runs) / cols)
    # rows of 1-D strips only need a low panel
    heights = [2.0 if all(layout == "strip" for _, _, layout in images[r * cols:(r + 1) * cols])
               else 4.0 for r in range(rows)]
    fig, axes = plt.subplots(rows, cols, squeeze=False, figsize=(4.6 * cols, sum(heights)),
                             gridspec_kw={"height_ratios": heights})
    ranges: dict = {}
    for run, (image, _, _) in zip(runs, images):
        if np.isfinite(image).any():
            lo, hi = ranges.get(run.task, (np.inf, -np.inf))
            ranges[run.task] = (min(lo, np.nanmin(image)), max(hi, np.nanmax(image)))
    cmap = plt.get_cmap("viridis").copy()
    cmap.set_bad("white")
    for k, (run, ckpt, (image, extent, layout)) in enumerate(zip(runs, ckpts, images)):
        ax = axes[k // cols][k % cols]
        vmin, vmax = ranges.get(run.task, (0.0, 1.0))
        mesh = ax.imshow(np.ma.masked_invalid(image), origin="lower", extent=extent,
                         cmap=cmap, vmin=vmin, vmax=vmax, aspect="auto",
                         interpolation="nearest")
        seed = f" s{run.seed}" if run.seed is not None else ""
        ax.set_title(f"{run.task}: {method_label(run.method)}{seed} "
                     f"({int(ckpt.filled.sum())}/{len(ckpt.filled)} cells)", fontsize="medium")
        if layout == "strip":
            ax.set_yticks([])
            ax.set_xlabel("descriptor 0")
        elif layout == "nested":
            b = nested_bins
            for i in range(1, b):
                ax.axvline(i, color="0.3", lw=0.8)
                ax.axhline(i, color="0.3", lw=0.8)
            ticks = np.arange(b) + 0.5
            ax.set_xticks(ticks, [f"{(i + 0.5) / b:.1f}" for i in range(b)])
            ax.set_yticks(ticks, [f"{(i + 0.5) / b:.1f}" for i in range(b)])
            ax.set_xlabel("descriptor 0 (outer), 2 (inner)")
            ax.set_ylabel("descriptor 1 (outer), 3 (inner)")
            ax.set_aspect("equal")
        else:
            if layout == "voronoi":
                filled = ckpt.filled
                ax.scatter(ckpt.centroids[~filled, 0], ckpt.centroids[~filled, 1], s=1,
                           c="0.75", lw=0)
            ax.set_xlabel("descriptor 0")
            ax.set_ylabel("descriptor 1")
            ax.set_aspect("equal")
        fig.colorbar(mesh, ax=ax, label="fitness", fraction=0.046, pad=0.04)
    for k in range(len(runs), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Final QD score relative to the single-agent baseline


def run_num_agents(run) -> int:
    """Agents of a run's team (attribute /agent_sizes of its checkpoint)."""
    try:
        return run.num_agents()
    except mr.RunError as e:
        raise PlotError(f"the number of agents comes from checkpoint.h5: {e}") from e


def plot_relative(runs: list, baseline: str = "single", metric: str = "qd_score") -> plt.Figure:
    """Per task (ordered by the multi-agent methods' number of agents), one bar per
    multi-agent method: 100 x (mean final metric / baseline's mean final metric - 1), with
    error bars of one std across seeds (relative to the baseline mean)."""
    if not runs:
        raise PlotError("no runs to plot")
    tasks = group_runs(runs, lambda r: r.task)
    rows = []
    for task, task_runs in tasks.items():
        by_method = group_runs(task_runs, lambda r: r.method)
        if baseline not in by_method:
            raise PlotError(f"task '{task}' has no runs of the baseline method '{baseline}' "
                            f"(methods: {', '.join(by_method)}); pass --baseline")
        base = np.mean([r.final(metric) for r in by_method[baseline]])
        if base == 0:
            raise PlotError(f"baseline final {metric} of task '{task}' is 0")
        agents = max(run_num_agents(r) for m, rs in by_method.items() if m != baseline
                     for r in rs) if len(by_method) > 1 else 1
        for method, members in by_method.items():
            if method == baseline:
                continue
            finals = np.array([r.final(metric) for r in members])
            rows.append((agents, task, method, 100.0 * (finals.mean() / base - 1.0),
                         100.0 * finals.std() / abs(base)))
    if not rows:
        raise PlotError(f"no multi-agent runs to compare with the baseline '{baseline}'")
    rows.sort(key=lambda r: (r[0], r[1]))
    task_order = list(OrderedDict.fromkeys((r[0], r[1]) for r in rows))
    methods = sorted({r[2] for r in rows}, key=_method_sort_key)
    colours = _colour_of(methods)
    width = 0.8 / len(methods)
    fig, ax = plt.subplots(figsize=(max(4.5, 1.6 * len(task_order) + 2), 3.6))
    for j, method in enumerate(methods):
        xs, heights, errs = [], [], []
        for i, key in enumerate(task_order):
            for agents, task, m, value, err in rows:
                if (agents, task) == key and m == method:
                    xs.append(i + (j - (len(methods) - 1) / 2) * width)
                    heights.append(value)
                    errs.append(err)
        ax.bar(xs, heights, width, yerr=errs, capsize=3, color=colours[method],
               label=method_label(method))
    ax.axhline(0.0, color="black", lw=0.8)
    ax.set_xticks(range(len(task_order)),
                  [f"{task}\n({agents} agents)" for agents, task in task_order])
    ax.set_ylabel(f"final {metric_label(metric)} vs {method_label(baseline)} (%)")
    ax.set_title(f"Final {metric_label(metric)} relative to {method_label(baseline)}")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Generalisation


GENERALISATION_VALUE_COLUMNS = ("max_median_fitness", "max_median", "value", "fitness")
GENERALISATION_X_COLUMNS = ("multiplier", "factor", "scale")


def _column(frame, choices, path) -> str:
    for c in choices:
        if c in frame.columns:
            return c
    raise PlotError(f"{path}: no column {' / '.join(choices)} "
                    f"(has: {', '.join(map(str, frame.columns))})")


def find_generalisation_csvs(paths: Iterable[str]) -> list[str]:
    """CSV files given directly, or every *.csv below a directory whose name mentions
    generalis(ation/e)."""
    found = []
    for path in paths:
        if os.path.isfile(path):
            found.append(path)
        elif os.path.isdir(path):
            for root, dirs, files in os.walk(path):
                dirs.sort()
                found.extend(os.path.join(root, f) for f in sorted(files)
                             if f.endswith(".csv") and "generalis" in f)
        else:
            raise PlotError(f"generalisation CSV or folder not found: {path}")
    if not found:
        raise PlotError(f"no generalisation CSVs (files named *generalis*.csv) in: "
                        f"{', '.join(paths)}")
    return found


def read_generalisation(paths: Iterable[str]):
    """All generalisation rows as one DataFrame with columns task, method, seed,
    perturbation, multiplier, value. task / method / seed come from the CSV's own columns or,
    if absent, from the config.yaml of the run folder holding the CSV (or its parent)."""
    import pandas as pd
    frames = []
    for path in find_generalisation_csvs(paths):
        frame = pd.read_csv(path)
        x = _column(frame, GENERALISATION_X_COLUMNS, path)
        value = _column(frame, GENERALISATION_VALUE_COLUMNS, path)
        config = {}
        for folder in (os.path.dirname(path), os.path.dirname(os.path.dirname(path))):
            if os.path.isfile(os.path.join(folder, "config.yaml")):
                config = mr.read_config(folder)
                break
        out = pd.DataFrame({"multiplier": frame[x].astype(float),
                            "value": frame[value].astype(float)})
        for column, keys, fallback in (("task", mr.TASK_KEYS, "task"),
                                       ("method", mr.METHOD_KEYS, os.path.basename(path)),
                                       ("seed", mr.SEED_KEYS, path)):
            source = next((k for k in keys if k in frame.columns), None)
            out[column] = frame[source].astype(str) if source else \
                str(mr.find_config_value(config, keys, fallback))
        pert = next((k for k in ("perturbation", "scenario", "kind") if k in frame.columns),
                    None)
        out["perturbation"] = frame[pert].astype(str) if pert else "gravity"
        frames.append(out)
    return pd.concat(frames, ignore_index=True)


PERTURBATION_LABELS = {"gravity": "gravity multiplier", "leg": "leg strength multiplier",
                       "leg_strength": "leg strength multiplier",
                       "dysfunction": "leg strength multiplier"}


def plot_generalisation(table) -> plt.Figure:
    """One panel per (task, perturbation): max of the per-elite median fitness against the
    multiplier, one line per method (mean across seeds, +-1 std band)."""
    if table.empty:
        raise PlotError("no generalisation rows to plot")
    panels = sorted({(t, p) for t, p in zip(table["task"], table["perturbation"])})
    cols = min(len(panels), 3)
    rows = math.ceil(len(panels) / cols)
    fig, axes = plt.subplots(rows, cols, squeeze=False, figsize=(4.4 * cols, 3.3 * rows))
    colours = _colour_of(table["method"])
    for k, (task, pert) in enumerate(panels):
        ax = axes[k // cols][k % cols]
        sub = table[(table["task"] == task) & (table["perturbation"] == pert)]
        for method in sorted(sub["method"].unique(), key=_method_sort_key):
            per_seed = sub[sub["method"] == method].groupby(["multiplier", "seed"])["value"] \
                .mean().reset_index()
            stats = per_seed.groupby("multiplier")["value"].agg(["mean", "std", "count"])
            stats["std"] = stats["std"].fillna(0.0)
            xs = stats.index.to_numpy(dtype=float)
            n = int(stats["count"].max())
            ax.plot(xs, stats["mean"], marker="o", ms=3, color=colours[method],
                    label=f"{method_label(method)} (n={n})")
            if n > 1:
                ax.fill_between(xs, stats["mean"] - stats["std"], stats["mean"] + stats["std"],
                                color=colours[method], alpha=0.2, lw=0)
        ax.axvline(1.0, color="0.5", ls=":", lw=1)
        ax.set_title(f"{task}: {pert}")
        ax.set_xlabel(PERTURBATION_LABELS.get(pert, f"{pert} multiplier"))
        ax.set_ylabel("max of median fitness")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    for k in range(len(panels), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Policy size


def confidence_halfwidth(values: np.ndarray, level: float = 0.95) -> float:
    """Half-width of the Student-t confidence interval of the mean (0 for one value)."""
    n = len(values)
    if n < 2:
        return 0.0
    try:
        from scipy.stats import t
        q = t.ppf(0.5 + level / 2, n - 1)
    except ImportError:
        q = 1.959963984540054
    return float(q * np.std(values, ddof=1) / math.sqrt(n))


def plot_policy_size(runs: list, metric: str = "qd_score") -> plt.Figure:
    """One panel per task: final metric against hidden-layer size (log2 axis), one line per
    method, mean across seeds with 95% confidence intervals."""
    if not runs:
        raise PlotError("no runs to plot")
    missing = [r.path for r in runs if r.hidden is None]
    if missing:
        raise PlotError(f"no hidden size ({'/'.join(mr.HIDDEN_KEYS)}) in config.yaml of: "
                        f"{', '.join(missing)}")
    tasks = group_runs(runs, lambda r: r.task)
    fig, axes = plt.subplots(1, len(tasks), squeeze=False, figsize=(4.4 * len(tasks), 3.4))
    colours = _colour_of(r.method for r in runs)
    for k, (task, task_runs) in enumerate(tasks.items()):
        ax = axes[0][k]
        for method, members in group_runs(task_runs, lambda r: r.method).items():
            sizes = sorted({r.hidden for r in members})
            means, errs = [], []
            for h in sizes:
                finals = np.array([r.final(metric) for r in members if r.hidden == h])
                means.append(finals.mean())
                errs.append(confidence_halfwidth(finals))
            ax.errorbar(sizes, means, yerr=errs, marker="o", ms=4, capsize=3,
                        color=colours[method], label=method_label(method))
        ax.set_xscale("log", base=2)
        all_sizes = sorted({r.hidden for r in task_runs})
        ax.set_xticks(all_sizes, [str(s) for s in all_sizes])
        ax.set_title(f"{task}: final {metric_label(metric)}")
        ax.set_xlabel("hidden units per layer")
        ax.set_ylabel(f"final {metric_label(metric)}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------------
# Output


def describe_figure(fig: plt.Figure) -> dict:
    """What a figure shows: per visible axes its title, labels, line series (label, points),
    bar count, image shapes and filled bands."""
    axes = []
    for ax in fig.axes:
        if not ax.get_visible() or ax.get_label() == "<colorbar>":
            continue
        lines = [{"label": ln.get_label(), "points": int(len(ln.get_xdata()))}
                 for ln in ax.get_lines() if not ln.get_label().startswith("_")]
        containers = [c for c in ax.containers if hasattr(c, "patches")]
        bars = [{"label": c.get_label(), "heights": [float(p.get_height()) for p in c.patches]}
                for c in containers]
        errorbars = [c.get_label() for c in ax.containers if not hasattr(c, "patches")]
        images = [{"shape": list(np.shape(im.get_array())),
                   "filled": int(np.isfinite(np.ma.filled(im.get_array().astype(float),
                                                          np.nan)).sum())}
                  for im in ax.get_images()]
        bands = sum(1 for c in ax.collections
                    if type(c).__name__ in ("PolyCollection", "FillBetweenPolyCollection"))
        axes.append({"title": ax.get_title(), "xlabel": ax.get_xlabel(),
                     "ylabel": ax.get_ylabel(), "lines": lines, "bars": bars,
                     "errorbars": errorbars, "images": images, "bands": bands,
                     "xticklabels": [t.get_text() for t in ax.get_xticklabels()]})
    return {"axes": axes}


def save_figure(fig: plt.Figure, out_dir: str, name: str, kind: str,
                formats: Iterable[str] = ("png", "svg")) -> list[str]:
    """Writes name.<format> for each format and name.json (describe_figure + kind)."""
    os.makedirs(out_dir, exist_ok=True)
    written = []
    for fmt in formats:
        path = os.path.join(out_dir, f"{name}.{fmt}")
        fig.savefig(path, dpi=110)
        written.append(path)
    path = os.path.join(out_dir, f"{name}.json")
    with open(path, "w") as f:
        json.dump({"kind": kind, **describe_figure(fig)}, f, indent=1)
    written.append(path)
    plt.close(fig)
    return written


def make_figures(kind: str, inputs: list[str], out_dir: str, name: Optional[str] = None,
                 x: str = "auto", group_by: str = "method", baseline: str = "single",
                 metric: str = "qd_score", nested_bins: int = 5,
                 formats: Iterable[str] = ("png", "svg")) -> list[str]:
    """Builds the figure of `kind` from input run folders (or generalisation CSVs) and saves
    it under out_dir; returns the written paths."""
    if kind not in KINDS:
        raise PlotError(f"unknown kind '{kind}' (valid: {', '.join(KINDS)})")
    if kind == "generalisation":
        fig = plot_generalisation(read_generalisation(inputs))
    else:
        runs = mr.read_runs(inputs)
        if kind == "curves":
            fig = plot_curves(runs, x=x, group_by=group_by)
        elif kind == "archive":
            fig = plot_archives(runs, nested_bins=nested_bins)
        elif kind == "relative":
            fig = plot_relative(runs, baseline=baseline, metric=metric)
        else:
            fig = plot_policy_size(runs, metric=metric)
    return save_figure(fig, out_dir, name or kind.replace("-", "_"), kind, formats)


def main(argv: Optional[list[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--kind", required=True, choices=KINDS)
    parser.add_argument("--runs", nargs="+", required=True,
                        help="run folders or folders of runs (generalisation: CSV files or "
                             "folders holding *generalis*.csv)")
    parser.add_argument("--out", required=True, help="output folder")
    parser.add_argument("--name", help="file name stem (default: the kind)")
    parser.add_argument("--x", default="auto",
                        help="curves: x axis (auto, env_steps, evaluations, iteration, "
                             "wall_time)")
    parser.add_argument("--group-by", default="method", help="curves: config key to group by")
    parser.add_argument("--baseline", default="single", help="relative: baseline method")
    parser.add_argument("--metric", default="qd_score",
                        help="relative, policy-size: metrics.csv column")
    parser.add_argument("--nested-bins", type=int, default=5,
                        help="archive: bins per dimension of the 4-D nested grid")
    parser.add_argument("--formats", default="png,svg", help="comma-separated formats")
    args = parser.parse_args(argv)
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        print(f"mixme plot: --out '{args.out}' exists and is not a folder", file=sys.stderr)
        return 2
    try:
        written = make_figures(args.kind, args.runs, args.out, name=args.name, x=args.x,
                               group_by=args.group_by, baseline=args.baseline,
                               metric=args.metric, nested_bins=args.nested_bins,
                               formats=[f for f in args.formats.split(",") if f])
    except (PlotError, mr.RunError) as e:
        print(f"mixme plot: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # an input or output the user named cannot be read or written
        print(f"mixme plot: {e.strerror or e}: {e.filename or ''}".rstrip(": "), file=sys.stderr)
        return 2
    except (ValueError, TypeError, KeyError, IndexError) as e:
        # Damaged inputs the readers did not catch: name it, with the traceback on request.
        if os.environ.get("MIXME_PLOT_DEBUG"):
            raise
        print(f"mixme plot: the inputs cannot be plotted ({type(e).__name__}: {e}); "
              f"set MIXME_PLOT_DEBUG=1 for the traceback", file=sys.stderr)
        return 2
    for path in written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
