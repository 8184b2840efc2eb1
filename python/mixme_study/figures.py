"""The main report's figures (learning curves, relative QD score, generalisation, policy
size), PNG and SVG, byte-identical from the same files."""

from __future__ import annotations

import os
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
# byte-identical figures from the same data: SVG ids from a fixed salt, the SVG date from
# SOURCE_DATE_EPOCH (matplotlib writes the current time otherwise)
matplotlib.rcParams["svg.hashsalt"] = "mixme-study"
os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import mixme_plot as mp  # noqa: E402

from .constants import METRICS, PERTURBATIONS, PERTURBATION_LABELS  # noqa: E402
from .curves import mean_band, seed_curves  # noqa: E402
from .groups import colour_of, group_label, group_sort_key  # noqa: E402
from .stats import t_interval, welch  # noqa: E402
from .units import Study  # noqa: E402
from .verdicts import finals  # noqa: E402


FIGURE_FORMATS = ["png", "svg"]


def _save(fig, out_dir: str, name: str, kind: str) -> list:
    return mp.save_figure(fig, out_dir, name, kind, formats=FIGURE_FORMATS)


def plot_mean_band(ax, units: list, x: str, metric: str, colour: str, label: str) -> None:
    """The units' mean curve of `metric` against `x` with its 95% t band (none for one unit),
    labelled "<label> (n=<units>)"."""
    grid, table = seed_curves(units, x, metric)
    mean, lo, hi = mean_band(table)
    ax.plot(grid, mean, color=colour, lw=1.5, label=f"{label} (n={len(units)})")
    if len(units) > 1:
        ax.fill_between(grid, lo, hi, color=colour, alpha=0.2, lw=0)


def style_curve_axes(ax, title: str, x_label: str, y_label: str) -> None:
    """Title, axis labels, a light grid and scientific tick labels of a learning-curve panel."""
    ax.set_title(title)
    ax.set_xlabel(x_label)
    ax.set_ylabel(y_label)
    ax.grid(alpha=0.3)
    ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))


def figure_learning_curves(study: Study, out_dir: str, x: str = "env_steps") -> list:
    robots = [r for r in study.robots() if study.select(r)]
    if not robots:
        return []
    if x == "env_steps" and any(u.metrics["env_steps"].iloc[-1] <= 0 for u in study.units):
        x = "evaluations"  # benchmark tasks simulate no environment steps
    groups = study.groups()
    fig, axes = plt.subplots(len(robots), len(METRICS), squeeze=False,
                             figsize=(4.2 * len(METRICS), 3.1 * len(robots)))
    x_label = {"env_steps": "environment steps", "evaluations": "evaluations"}[x]
    for row, robot in enumerate(robots):
        for col, (metric, label) in enumerate(METRICS):
            ax = axes[row][col]
            for g in groups:
                units = study.select(robot, g)
                if not units:
                    continue
                plot_mean_band(ax, units, x, metric, colour_of(g, groups), group_label(g))
            agents = study.agents(robot)
            style_curve_axes(ax, f"{robot} ({agents} agents): {label}" if agents else
                             f"{robot}: {label}", x_label, label)
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "learning_curves", "study-curves")


def relative_rows(study: Study, baseline: str = "single", key: str = "qd_score") -> list:
    """(agents, robot, method, relative mean %, CI low %, CI high %, n) per robot and
    multi-agent method with a baseline (Welch / delta-method t interval)."""
    rows = []
    for robot in study.robots():
        base = study.select(robot, baseline)
        agents = study.agents(robot)
        if not base or agents is None:
            continue
        for g in study.groups():
            if g == baseline or g.partition("-")[0] == baseline:
                continue
            units = study.select(robot, g)
            if not units:
                continue
            va, vb = finals(units, key), finals(base, key)
            if len(va) < 2 or len(vb) < 2 or vb.mean() == 0:
                if len(va) and len(vb) and vb.mean() != 0:
                    rel = (va.mean() - vb.mean()) / abs(vb.mean())
                    rows.append((agents, robot, g, 100 * rel, 100 * rel, 100 * rel, len(va)))
                continue
            d = welch(va, vb)
            rows.append((agents, robot, g, 100 * d.rel, 100 * d.rel_ci[0], 100 * d.rel_ci[1],
                         len(va)))
    rows.sort(key=lambda r: (r[0], r[1], group_sort_key(r[2])))
    return rows


def figure_relative(study: Study, out_dir: str) -> list:
    panels = [(key, title, relative_rows(study, key=key)) for key, title in (
        ("qd_score", "QD score (with offset)"), ("qd_score_raw", "raw sum of fitnesses"))]
    panels = [p for p in panels if p[2]]
    if not panels:
        return []
    width_keys = max(len({(r[0], r[1]) for r in p[2]}) for p in panels)
    fig, axes = plt.subplots(1, len(panels), squeeze=False,
                             figsize=(max(4.5, 1.6 * width_keys + 2) * len(panels), 3.6))
    for ax, (key, title, rows) in zip(axes[0], panels):
        _relative_panel(ax, rows, title)
    fig.tight_layout()
    return _save(fig, out_dir, "relative_qd", "study-relative")


def _relative_panel(ax, rows: list, title: str) -> None:
    keys = list(OrderedDict.fromkeys((r[0], r[1]) for r in rows))
    groups = sorted({r[2] for r in rows}, key=group_sort_key)
    width = 0.8 / len(groups)
    for j, g in enumerate(groups):
        xs, hs, errs = [], [], [[], []]
        for i, key in enumerate(keys):
            for agents, robot, gg, value, lo, hi, _ in rows:
                if (agents, robot) == key and gg == g:
                    xs.append(i + (j - (len(groups) - 1) / 2) * width)
                    hs.append(value)
                    errs[0].append(max(value - lo, 0))
                    errs[1].append(max(hi - value, 0))
        ax.bar(xs, hs, width, yerr=errs, capsize=3, color=colour_of(g, groups),
               label=group_label(g))
    ax.axhline(0.0, color="black", lw=0.8)
    ax.set_xticks(range(len(keys)), [f"{robot}\n({agents} agents)" for agents, robot in keys])
    ax.set_ylabel("final value vs SA-ME (%)")
    ax.set_title(f"Final {title} relative to SA-ME (95% t CI)")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)


def generalisation_table(units: list, perturbation: str) -> tuple[np.ndarray, np.ndarray]:
    """(multipliers, table[unit, multiplier]) over the multipliers every unit has."""
    gs = [u.generalisation[perturbation] for u in units if perturbation in u.generalisation]
    if not gs:
        return np.array([]), np.zeros((0, 0))
    common = sorted(set.intersection(*[set(np.round(g["multiplier"], 9)) for g in gs]))
    table = []
    for g in gs:
        lookup = dict(zip(np.round(g["multiplier"], 9), g["value"]))
        table.append([lookup[m] for m in common])
    return np.array(common, dtype=float), np.array(table, dtype=float)


def figure_generalisation(study: Study, out_dir: str) -> list:
    perts = [p for p in PERTURBATIONS if any(p in u.generalisation for u in study.units)]
    perts += sorted({p for u in study.units for p in u.generalisation} - set(perts))
    robots = [r for r in study.robots()
              if any(u.generalisation for u in study.select(r))]
    if not perts or not robots:
        return []
    groups = study.groups()
    fig, axes = plt.subplots(len(robots), len(perts), squeeze=False,
                             figsize=(4.4 * len(perts), 3.2 * len(robots)))
    for row, robot in enumerate(robots):
        for col, pert in enumerate(perts):
            ax = axes[row][col]
            for g in groups:
                mult, table = generalisation_table(study.select(robot, g), pert)
                if not len(mult):
                    continue
                finite = np.isfinite(table).all(axis=1)
                table = table[finite] if finite.any() else table
                mean, lo, hi = mean_band(table)
                colour = colour_of(g, groups)
                ax.plot(mult, mean, marker="o", ms=3, color=colour,
                        label=f"{group_label(g)} (n={len(table)})")
                if len(table) > 1:
                    ax.fill_between(mult, lo, hi, color=colour, alpha=0.2, lw=0)
            ax.axvline(1.0, color="0.5", ls=":", lw=1)
            ax.set_title(f"{robot}: {pert}")
            ax.set_xlabel(PERTURBATION_LABELS.get(pert, f"{pert} multiplier"))
            ax.set_ylabel("max of median fitness")
            ax.grid(alpha=0.3)
            ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "generalisation", "study-generalisation")


def figure_policy_size(policy: Study, out_dir: str) -> list:
    robots = [r for r in policy.robots() if any(u.hidden for u in policy.select(r))]
    if not robots:
        return []
    methods = sorted({u.method for u in policy.units}, key=group_sort_key)
    fig, axes = plt.subplots(1, len(robots), squeeze=False, figsize=(4.4 * len(robots), 3.4))
    for k, robot in enumerate(robots):
        ax = axes[0][k]
        for method in methods:
            units = [u for u in policy.select(robot) if u.method == method and u.hidden]
            sizes = sorted({u.hidden for u in units})
            if not sizes:
                continue
            means, errs = [], [[], []]
            for h in sizes:
                v = finals([u for u in units if u.hidden == h], "qd_score")
                lo, hi = t_interval(v)
                means.append(v.mean())
                errs[0].append(v.mean() - lo)
                errs[1].append(hi - v.mean())
            ax.errorbar(sizes, means, yerr=errs, marker="o", ms=4, capsize=3,
                        color=colour_of(method, methods), label=group_label(method))
        ax.set_xscale("log", base=2)
        sizes = sorted({u.hidden for u in policy.select(robot) if u.hidden})
        ax.set_xticks(sizes, [str(s) for s in sizes])
        ax.set_title(f"{robot}: final QD score")
        ax.set_xlabel("hidden units per layer")
        ax.set_ylabel("final QD score")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "policy_size", "study-policy-size")
