"""The scaling report (docs/SCALING.md): one robot whose variants change the number of
agents; the methods at each agent count and whether Mix-ME's gap grows with it."""

from __future__ import annotations

import dataclasses
import math
import os
from typing import Optional

import numpy as np

from .constants import (
    ALPHA, BOOTSTRAP_SEED, END_WINDOW, EXTRA_COLOURS, METHOD_COLOURS, METHOD_ORDER, METRICS,
    MIN_SEEDS, PLAN_FILE, REPORT)
from .curves import pair_trend
from .figures import _save, plot_mean_band, plt, style_curve_axes
from .groups import group_label
from .report import (
    fmt, fmt_ci, fmt_pct, hours, pending_section, plan_summary_lines, plan_text_lines,
    rerun_lines, unit_core_seconds, unit_list)
from .stats import (
    _rng, holm, mann_whitney_u, min_exact_p, spearman_permutation_p, spearman_rho, t_interval,
    welch)
from .units import (
    Study, plan_methods, plan_seeds, plan_variant_series, plan_variants, unit_group,
    variant_agents)
from .verdicts import INCONCLUSIVE, QUANTITY_LABELS, finals


# The core-hour budget each scaling plan was given, and by which issue (a plan not listed is
# reported without a budget).
SCALING_BUDGETS = {"scaling-swimmer": (2.0, "issue 13"), "particles-scaling": (4.0, "issue 23")}


# The two QD scores every trend is tested on (issue 20: a verdict on QD names both).
QD_VERSIONS = ("qd_score", "qd_score_raw")


# The final values the results table shows per agent count and method (the report rules:
# what the QD score is made of, archived and corrected max fitness).
TABLE_KEYS = ("qd_score", "qd_score_raw", "mean_fitness", "offset_share", "coverage",
              "max_fitness", "corrected.max_fitness")


PERMUTATION_EXACT_MAX = 8  # up to 8! permutations exactly, more by Monte Carlo


PERMUTATION_RESAMPLES = 100_000


def spearman_p(x, y) -> float:
    """Two-sided permutation p-value of Spearman's rho: exact (every permutation of y) for up
    to PERMUTATION_EXACT_MAX points, else Monte Carlo over PERMUTATION_RESAMPLES random
    permutations (fixed seed), p = (1 + as extreme) / (1 + resamples)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if len(y) <= PERMUTATION_EXACT_MAX:
        return spearman_permutation_p(x, y)
    rho = spearman_rho(x, y)
    if math.isnan(rho):
        return math.nan

    def ranks(v):
        order = np.argsort(v, kind="stable")
        r = np.empty(len(v))
        r[order] = np.arange(1, len(v) + 1)
        for value in np.unique(v):
            r[v == value] = r[v == value].mean()
        return r - r.mean()
    rx, ry = ranks(x), ranks(y)
    perms = _rng().permuted(np.tile(ry, (PERMUTATION_RESAMPLES, 1)), axis=1)
    rhos = perms @ rx / math.sqrt((rx ** 2).sum() * (ry ** 2).sum())
    extreme = int(np.sum(np.abs(rhos) >= abs(rho) - 1e-12))
    return (1 + extreme) / (1 + PERMUTATION_RESAMPLES)


@dataclasses.dataclass
class ScalingPoint:
    """One agent count of a scaling study: the final values of each method's seeds."""
    agents: int
    variant: str
    series: str             # the variant's settings besides the agent count ("" for none)
    finals: dict            # (method, key) -> np.ndarray over seeds (seed order)
    seeds: dict             # method -> [seed]
    pending: dict           # method -> [seed] the plan lists without summary.json
    units: dict             # method -> [Unit]


def scaling_points(study: Study) -> list:
    """The agent counts of a scaling study in increasing order (variants with the same count
    are kept apart, ordered by name)."""
    agents = variant_agents(study)
    series = plan_variant_series(study.plan)
    variants = plan_variants(study.plan) + sorted({u.variant for u in study.units
                                                   if u.variant} - set(plan_variants(
                                                       study.plan)))
    robot = study.robots()[0]
    points = []
    for v in variants:
        if v not in agents:
            continue
        units = {m: study.select(robot, unit_group(m, v)) for m in METHOD_ORDER}
        finals_ = {(m, k): finals(us, k) for m, us in units.items()
                   for k in set(TABLE_KEYS) | {k for k, _ in METRICS}}
        pending = {m: [int(p.split("/")[2][4:]) for p in study.pending
                       if p.startswith(f"{robot}/{unit_group(m, v)}/")] for m in METHOD_ORDER}
        points.append(ScalingPoint(agents[v], v, series.get(v, ""), finals_,
                                   {m: [u.seed for u in us] for m, us in units.items()},
                                   pending, units))
    points.sort(key=lambda p: (p.agents, p.variant))
    return points


def scaling_series(points: list) -> list:
    """The series of a study's points (variants that differ only in their number of agents),
    the main one first: the series with the most agent counts (ties: fewer extra settings,
    then by name). The verdict rests on the main series; the others are shown beside it."""
    counts = {}
    for p in points:
        counts.setdefault(p.series, set()).add(p.agents)
    return sorted(counts, key=lambda k: (-len(counts[k]), k != "", k))


def series_label(series: str) -> str:
    return series if series else "the plan's settings"


def scaling_methods(study: Study) -> list:
    listed = plan_methods(study.plan)
    found = {u.method for u in study.units}
    return [m for m in METHOD_ORDER if m in listed or m in found]


@dataclasses.dataclass
class GapTrend:
    """Whether the relative gap (a - b) / |mean b| grows with log2(agents)."""
    a: str
    b: str
    metric: str             # qd_score (with the offset) or qd_score_raw (sum of fitnesses)
    series: str
    x: list                 # log2 agents, one per seed of a
    y: list                 # a's seed / mean of b's seeds at the same count - 1
    counts: list            # the agent counts that entered (>= MIN_SEEDS seeds on each side)
    rho: float = math.nan
    p: float = math.nan
    mean_rho: float = math.nan      # over the counts' relative gaps of means
    mean_p: float = math.nan
    verdict: str = INCONCLUSIVE


def gap_trend(points: list, a: str, b: str, alpha: float = ALPHA, metric: str = "qd_score",
              series: str = "") -> GapTrend:
    """Spearman's rho of the per-seed relative gap of a over b against log2(agents), with its
    permutation p-value; also rho of the relative gap of means per count (exact p). grows:
    rho > 0, p < alpha; shrinks: rho < 0, p < alpha; inconclusive otherwise or with fewer
    than 3 agent counts. Only the points of `series` enter."""
    xs, ys, counts, groups = [], [], [], []
    for pt in points:
        if pt.series != series:
            continue
        va, vb = pt.finals[(a, metric)], pt.finals[(b, metric)]
        if len(va) < MIN_SEEDS or len(vb) < MIN_SEEDS or vb.mean() == 0:
            continue
        counts.append(pt.agents)
        groups.append((va, vb))
        for v in va:
            xs.append(math.log2(pt.agents))
            ys.append(float(v / abs(vb.mean()) - np.sign(vb.mean())))
    t = GapTrend(a, b, metric, series, xs, ys, counts)
    if len(set(counts)) < 3:
        return t
    t.rho, t.p = spearman_rho(xs, ys), spearman_p(xs, ys)
    means = [va.mean() / abs(vb.mean()) - np.sign(vb.mean()) for va, vb in groups]
    logs = [math.log2(n) for n in counts]
    t.mean_rho, t.mean_p = spearman_rho(logs, means), spearman_p(logs, means)
    if t.rho > 0 and t.p < alpha:
        t.verdict = "grows"
    elif t.rho < 0 and t.p < alpha:
        t.verdict = "shrinks"
    return t


def figure_scaling(study: Study, out_dir: str) -> list:
    """Final QD score, QD score relative to naive MA-ME, coverage and max fitness against the
    number of agents (log2 axis): mean over seeds with 95% t CIs."""
    points = [p for p in scaling_points(study) if any(len(p.units[m]) for m in METHOD_ORDER)]
    if not points:
        return []
    methods = scaling_methods(study)
    robot = study.robots()[0]
    counts = sorted({p.agents for p in points})
    series_list = scaling_series(points)
    slots = len(methods) * len(series_list)
    panels = [("qd_score", "final QD score", "QD score"),
              ("relative", "final QD score vs naive MA-ME (%)", "QD score relative to naive"),
              ("coverage", "final coverage", "coverage"),
              ("max_fitness", "final max fitness", "max fitness")]
    fig, axes = plt.subplots(2, 2, figsize=(9.6, 7.0))
    for ax, (key, label, title) in zip(axes.flat, panels):
        for j, (si, series, m) in enumerate((si, series, m)
                                            for si, series in enumerate(series_list)
                                            for m in methods):
            xs, ys, errs = [], [], [[], []]
            for pt in points:
                if pt.series != series:
                    continue
                if key == "relative":
                    va, vb = pt.finals[(m, "qd_score")], pt.finals[("naive", "qd_score")]
                    if m == "naive" or not len(va) or not len(vb) or vb.mean() == 0:
                        continue
                    if len(va) > 1 and len(vb) > 1:
                        d = welch(va, vb)
                        value = 100 * d.rel
                        lo, hi = 100 * d.rel_ci[0], 100 * d.rel_ci[1]
                    else:
                        value = 100 * (va.mean() - vb.mean()) / abs(vb.mean())
                        lo, hi = value, value
                else:
                    v = pt.finals[(m, key)]
                    if not len(v):
                        continue
                    value = float(v.mean())
                    lo, hi = t_interval(v)
                # methods (and series) side by side around each count (log2 offsets of 0.06)
                xs.append(pt.agents * 2 ** (0.06 * (j - (slots - 1) / 2)))
                ys.append(value)
                errs[0].append(max(value - lo, 0))
                errs[1].append(max(hi - value, 0))
            if xs:
                ax.errorbar(xs, ys, yerr=errs, marker="os^D"[si % 4], ms=4, capsize=3,
                            ls="-" if si == 0 else "--",
                            color=METHOD_COLOURS.get(m, EXTRA_COLOURS[0]),
                            label=group_label(m) + (f" ({series})" if series else ""))
        if key == "relative":
            ax.axhline(0.0, color=METHOD_COLOURS["naive"], lw=1, ls="--",
                       label=f"{group_label('naive')} (= 0)")
        ax.set_xscale("log", base=2)
        ax.set_xticks(counts, [str(n) for n in counts])
        ax.minorticks_off()
        ax.set_xlabel("number of agents")
        ax.set_ylabel(label)
        ax.set_title(title)
        ax.grid(alpha=0.3)
        ax.ticklabel_format(axis="y", style="sci", scilimits=(-3, 4))
        ax.legend(fontsize="small")
    fig.suptitle(f"{robot}: final values against the number of agents (mean over seeds, 95% "
                 f"t CI)", fontsize="medium")
    fig.tight_layout()
    return _save(fig, out_dir, "scaling", "study-scaling")


def figure_scaling_curves(study: Study, out_dir: str, x: str = "env_steps") -> list:
    """Learning curves: rows agent counts, columns QD score / coverage / max fitness; one
    colour per method, mean over seeds with a 95% t band."""
    points = [p for p in scaling_points(study) if any(len(p.units[m]) for m in METHOD_ORDER)]
    if not points:
        return []
    if x == "env_steps" and any(u.metrics["env_steps"].iloc[-1] <= 0 for u in study.units):
        x = "evaluations"
    fig, axes = plt.subplots(len(points), len(METRICS), squeeze=False,
                             figsize=(4.2 * len(METRICS), 2.9 * len(points)))
    for row, pt in enumerate(points):
        for col, (metric, label) in enumerate(METRICS):
            ax = axes[row][col]
            for m in scaling_methods(study):
                units = pt.units[m]
                if not units:
                    continue
                plot_mean_band(ax, units, x, metric, METHOD_COLOURS.get(m, EXTRA_COLOURS[0]),
                               group_label(m))
            style_curve_axes(ax, f"{pt.agents} agents ({pt.variant}): {label}",
                             {"env_steps": "environment steps", "evaluations": "evaluations"}[x],
                             label)
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "scaling_curves", "study-curves")


def scaling_results_table(study: Study, points: list) -> list:
    """Per agent count and method, every final value of TABLE_KEYS: mean [95% t CI]."""
    methods = scaling_methods(study)
    lines = ["| agents | method | n | " + " | ".join(QUANTITY_LABELS[k] for k in TABLE_KEYS)
             + " | pending seeds |", "|---|---|---|" + "---|" * len(TABLE_KEYS) + "---|"]
    for pt in points:
        for m in methods:
            cells = []
            for key in TABLE_KEYS:
                v = pt.finals[(m, key)]
                show = (lambda x: f"{100 * x:.1f}%") if key == "offset_share" else fmt
                if len(v) == 0:
                    cells.append("-")
                elif len(v) == 1:
                    cells.append(f"{show(v[0])} (one seed)")
                else:
                    lo, hi = t_interval(v)
                    cells.append(f"{show(v.mean())} [{show(lo)}, {show(hi)}]")
            lines.append(f"| {pt.agents} ({pt.variant}) | {group_label(m)} | "
                         f"{len(pt.units[m])} | " + " | ".join(cells) +
                         f" | {', '.join(map(str, pt.pending[m])) or '-'} |")
    return lines


SCALING_PAIRS = (("mixme", "naive"), ("mixme", "single"), ("naive", "single"))


def scaling_difference_rows(points: list, metric: str = "qd_score") -> list:
    """Per agent count and pair (A, B): A - B and (A - B) / |B| with Welch / delta-method t
    CIs, the Welch p, the Mann-Whitney U test, and the end-of-budget trend of the mean
    curves."""
    lines = ["| agents (variant) | A - B | mean A (n) | mean B (n) | A - B [95% CI] | "
             "relative [95% CI] | "
             "Welch p | U | U p | end of budget |", "|---|---|---|---|---|---|---|---|---|---|"]
    for pt in points:
        for a, b in SCALING_PAIRS:
            va, vb = pt.finals[(a, metric)], pt.finals[(b, metric)]
            pair = f"{group_label(a)} - {group_label(b)}"
            ma = f"{fmt(va.mean())} ({len(va)})" if len(va) else "- (0)"
            mb = f"{fmt(vb.mean())} ({len(vb)})" if len(vb) else "- (0)"
            if len(va) < MIN_SEEDS or len(vb) < MIN_SEEDS:
                lines.append(f"| {pt.agents} ({pt.variant}) | {pair} | {ma} | {mb} | pending: "
                             f"{len(va)} vs "
                             f"{len(vb)} seeds (need {MIN_SEEDS}) | - | - | - | - | - |")
                continue
            d, t = welch(va, vb), mann_whitney_u(va, vb)
            trend = pair_trend(pt.units[a], pt.units[b], metric)
            p = f"{t.p:.3g}" + (" (normal)" if t.method == "normal" else "")
            lines.append(f"| {pt.agents} ({pt.variant}) | {pair} | {ma} | {mb} | {fmt(d.diff)} "
                         f"{fmt_ci(d.diff_ci)} | {fmt_pct(d.rel)} [{fmt_pct(d.rel_ci[0])}, "
                         f"{fmt_pct(d.rel_ci[1])}] | {d.p:.3g} | {t.u:g} | {p} | "
                         f"{trend.status} |")
    return lines


def scaling_cost_lines(study: Study, points: list) -> list:
    methods = scaling_methods(study)
    units = study.units
    total_train = sum(u.core_seconds("train") for u in units)
    total_gen = sum(u.core_seconds("generalise") for u in units)
    total_correct = sum(u.core_seconds("correct") for u in units)
    wall = sum((u.summary.get("wall_seconds") or {}).get(k) or 0.0 for u in units
               for k in ("train", "generalise", "correct"))
    recorded = total_train + total_gen + total_correct
    lines = [f"Cost of the {len(units)} finished units (summary.json core_seconds): "
             f"**{hours(recorded)} core-hours** = {recorded:,.0f} core-seconds "
             f"({total_train:,.0f} training, {total_gen:,.0f} generalisation, "
             f"{total_correct:,.0f} corrected metrics); wall-clock "
             f"hours: {hours(wall)}." if units else
             "No unit has finished yet.", "",
             "| agents | " + " | ".join(group_label(m) for m in methods) + " | total |",
             "|---|" + "---|" * (len(methods) + 1)]
    estimate, unknown = 0.0, 0
    for pt in points:
        cells = []
        for m in methods:
            us = pt.units[m]
            cells.append(f"{unit_core_seconds(us):,.1f} ({len(us)})" if us else "-")
            if pt.pending[m]:
                # physics dominates the cost: another method at the same count stands in
                same = us or [u for mm in methods for u in pt.units[mm]]
                if same:
                    estimate += len(pt.pending[m]) * unit_core_seconds(same) / len(same)
                else:
                    unknown += len(pt.pending[m])
        everyone = [u for m in methods for u in pt.units[m]]
        lines.append(f"| {pt.agents} ({pt.variant}) | " + " | ".join(cells) +
                     f" | {unit_core_seconds(everyone):,.1f} |")
    lines += ["", "Cells: core-seconds of the finished units (their number), training, "
                  "generalisation and correction."]
    limit, issue = SCALING_BUDGETS.get(study.name, (None, None))
    budget = (f"the budget of {limit:g} core-hours in total ({issue})" if limit else
              "no stated budget")
    if study.pending:
        known = len(study.pending) - unknown
        lines[-1] += (f" Estimated cost of {known} of the {len(study.pending)} pending units "
                      f"(the mean of the finished units of the same agent count and method, "
                      f"else of the same agent count): "
                      f"{hours(estimate)} core-hours, so the study comes to about "
                      f"{hours(recorded + estimate)} core-hours"
                      + (f" plus {unknown} units of agent counts and methods without a "
                         f"finished unit" if unknown else "")
                      + (f", against {budget}." if limit else "."))
    elif units:
        lines[-1] += (f" The whole study took {hours(recorded)} core-hours"
                      + ((", " + ("within" if recorded <= limit * 3600 else "over")
                          + f" {budget}.") if limit else "."))
    return lines


def _gap_rows(points: list, metric: str) -> list:
    """Mix-ME's relative gap over naive MA-ME per agent count, with its delta-method t CI."""
    rows = []
    for pt in points:
        va, vb = pt.finals[("mixme", metric)], pt.finals[("naive", metric)]
        if len(va) >= MIN_SEEDS and len(vb) >= MIN_SEEDS:
            d = welch(va, vb)
            rows.append(f"{pt.agents} agents {fmt_pct(d.rel)} [{fmt_pct(d.rel_ci[0])}, "
                        f"{fmt_pct(d.rel_ci[1])}]")
    return rows


def _trend_word(t: GapTrend, p_holm: float, alpha: float) -> str:
    if len(set(t.counts)) < 3 or not math.isfinite(p_holm) or p_holm >= alpha:
        return "not shown"
    return "supported" if t.rho > 0 else "contradicted"


def _trend_sentence(t: GapTrend, rows: list, p_holm: float, alpha: float) -> str:
    word = _trend_word(t, p_holm, alpha)
    direction = {"supported": "grows", "contradicted": "shrinks"}.get(
        word, "shows no significant trend")
    return (f"On the {QUANTITY_LABELS[t.metric]}, Mix-ME's relative gap over naive MA-ME "
            f"({'; '.join(rows)}) {direction} with the number of agents: Spearman's rho of the "
            f"{len(t.y)} per-seed relative gaps against log2(agents) is {t.rho:+.2f} "
            f"(two-sided permutation p = {t.p:.3g}, Holm-adjusted over the two QD scores "
            f"{p_holm:.3g}); over the {len(t.counts)} agent counts' gaps of means "
            f"rho = {t.mean_rho:+.2f}, exact p = {t.mean_p:.3g}.")


def trend_holm(trends: dict, series: str) -> dict:
    """Holm-adjusted p of the Mix-ME vs naive trend over the two QD scores of one series."""
    ts = [trends[(series, v, "mixme", "naive")] for v in QD_VERSIONS]
    ps = [t.p if len(set(t.counts)) >= 3 else math.nan for t in ts]
    return dict(zip(QD_VERSIONS, holm(ps)))


def scaling_verdict_lines(study: Study, points: list, trends: dict, alpha: float) -> list:
    """The verdict paragraph on 'mixing elites pays more as agents grow': decided on the main
    series, on both QD scores (with the offset and the raw sum of fitnesses); the other series
    are shown beside it, not counted."""
    series_list = scaling_series(points) or [""]
    main = series_list[0]
    main_points = [p for p in points if p.series == main]
    t = trends[(main, "qd_score", "mixme", "naive")]
    t_raw = trends[(main, "qd_score_raw", "mixme", "naive")]
    p_holm = trend_holm(trends, main)
    n_seeds = sorted({len(p.units[m]) for p in points for m in ("mixme", "naive")
                      if p.units[m]})
    waiting = [p for p in study.pending if p.split("/")[1].split("-")[0] in ("mixme", "naive")]
    rows = _gap_rows(main_points, "qd_score")
    on = f" (series: {series_label(main)})" if len(series_list) > 1 else ""
    L = []
    if len(set(t.counts)) < 3:
        # the gaps of means so far, without CIs or tests (too few seeds for them)
        early = [f"{pt.agents} agents {fmt_pct(va.mean() / abs(vb.mean()) - np.sign(vb.mean()))} "
                 f"({len(va)} vs {len(vb)} seeds)"
                 for pt in main_points
                 for va, vb in [(pt.finals[("mixme", "qd_score")],
                                 pt.finals[("naive", "qd_score")])]
                 if len(va) and len(vb) and vb.mean() != 0]
        L.append(f"**Verdict: pending.** The trend test needs at least 3 agent counts{on} with "
                 f">= {MIN_SEEDS} seeds of both Mix-ME and naive MA-ME; "
                 f"{len(set(t.counts))} have them so far"
                 + (f" ({'; '.join(rows)})" if rows else "") + "."
                 + (f" Mix-ME's relative gap over naive MA-ME in mean final QD score so far, "
                    f"without CIs or tests: {'; '.join(early)}." if early and not rows else ""))
    else:
        word = _trend_word(t, p_holm["qd_score"], alpha)
        raw_tested = len(set(t_raw.counts)) >= 3
        word_raw = _trend_word(t_raw, p_holm["qd_score_raw"], alpha) if raw_tested else None
        if word_raw is None:
            head = (f"**Verdict: {word}** at this budget{on}, on the QD score with the offset "
                    f"alone (the units record no raw sum of fitnesses).")
        elif word == word_raw:
            head = f"**Verdict: {word}** at this budget{on}, on both QD scores."
        else:
            head = (f"**Verdict: depends on the offset**{on}: {word} on the QD score with the "
                    f"offset, {word_raw} on the raw sum of fitnesses.")
        L.append(head + " " + _trend_sentence(t, rows, p_holm["qd_score"], alpha)
                 + (" " + _trend_sentence(t_raw, _gap_rows(main_points, "qd_score_raw"),
                                          p_holm["qd_score_raw"], alpha) if raw_tested else ""))
    for other in series_list[1:]:
        pts = [p for p in points if p.series == other]
        counts = sorted({p.agents for p in pts})
        gaps = "; ".join(f"{QUANTITY_LABELS[v]}: " + ("; ".join(_gap_rows(pts, v)) or "pending")
                         for v in QD_VERSIONS)
        tested = len(set(trends[(other, "qd_score", "mixme", "naive")].counts)) >= 3
        L += ["", f"Beside it, not counted in the verdict: the series {series_label(other)} "
                  f"({', '.join(map(str, counts))} agents). Mix-ME's relative gap over naive "
                  f"MA-ME per agent count: {gaps}."
                  + ("" if tested else f" With {len(counts)} agent count"
                     f"{'s' if len(counts) != 1 else ''} it has no trend test (3 are needed); "
                     f"its rows below are descriptive.")]
    L += ["", f"Rule: the hypothesis is *supported* if rho of the per-seed relative gaps "
              f"(Mix-ME seed / mean of naive MA-ME at the same agent count - 1) against "
              f"log2(agents) is > 0 with permutation p < {alpha:g}, *contradicted* if "
              f"rho < 0 with p < {alpha:g}, *not shown* otherwise; it needs >= 3 agent counts "
              f"with >= {MIN_SEEDS} seeds of both methods. It is applied to both QD scores "
              f"(with the offset, and the raw sum of fitnesses: the offset's share of the "
              f"score is in the tables) with Holm's correction over the two; where they "
              f"disagree the verdict says it depends on the offset. "
              + ("It rests on the main series (the one with the most agent counts); other "
                 "series are shown beside it. " if len(series_list) > 1 else "")
              + f"The permutation p is exact up to "
              f"{PERMUTATION_EXACT_MAX} points, else Monte Carlo over "
              f"{PERMUTATION_RESAMPLES:,} permutations (seed {BOOTSTRAP_SEED}).", ""]
    planned = len(plan_seeds(study.plan)) or (max(n_seeds) if n_seeds else 0)
    caveat = f"Caveats: {planned} seeds per method and agent count in the plan"
    caveat += (f" ({', '.join(map(str, n_seeds))} finished so far)"
               if n_seeds != [planned] else "")
    if planned >= 1:
        caveat += (f". Per agent count the Mann-Whitney test of {planned} vs {planned} seeds "
                   f"cannot go below p = {min_exact_p(planned, planned):.3g}"
                   + (f", so no single agent count can show a significant difference at "
                      f"alpha = {alpha:g}" if min_exact_p(planned, planned) >= alpha else ""))
    caveat += ("; the per-seed gaps of one agent count share naive's mean as their "
               "denominator, so they are not independent and the trend test's p is optimistic; "
               "the budget is CPU scale, far below the "
               "paper's, and the descriptor (one entry per agent) grows with the agents while "
               "the archive keeps its cells, so raw QD scores of different agent counts are "
               "not comparable (hence the relative gaps).")
    if waiting:
        caveat += (f" Provisional: {len(waiting)} Mix-ME or naive MA-ME units are pending "
                   f"({unit_list(waiting)}).")
    L.append(caveat)
    return L


def trend_rows(trends: dict) -> list:
    """One row per series, QD score version and pair: the trend of the relative gaps."""
    several = len({k[0] for k in trends}) > 1
    lines = ["| gap | " + ("series | " if several else "") + "QD score | agent counts | "
             "per-seed rho vs log2(agents) | permutation p | rho of means | exact p | trend |",
             "|---|" + ("---|" if several else "") + "---|---|---|---|---|---|---|"]
    for (series, metric, a, b), t in trends.items():
        head = (f"| {group_label(a)} vs {group_label(b)} | "
                + (f"{series_label(series)} | " if several else "")
                + f"{QUANTITY_LABELS[metric]} | {', '.join(map(str, t.counts)) or '-'} | ")
        if len(set(t.counts)) < 3:
            lines.append(head + "- | - | - | - | pending (need 3 agent counts) |")
            continue
        lines.append(head + f"{t.rho:+.2f} | {t.p:.3g} | {t.mean_rho:+.2f} | {t.mean_p:.3g} | "
                     f"{'no significant trend' if t.verdict == INCONCLUSIVE else t.verdict} |")
    return lines


def render_scaling_report(study: Study, figures: dict, out_path: str, command: str,
                          alpha: float = ALPHA, notes: Optional[str] = None) -> str:
    out_dir = os.path.dirname(os.path.abspath(out_path))

    def link(name: str) -> str:
        rel = os.path.relpath(figures[name], out_dir).replace(os.sep, "/")
        return f"![{name}]({rel})"

    points = scaling_points(study)
    trends = {(series, metric, a, b): gap_trend(points, a, b, alpha, metric, series)
              for series in (scaling_series(points) or [""]) for metric in QD_VERSIONS
              for a, b in SCALING_PAIRS}
    robot = study.robots()[0]
    plan_file = PLAN_FILE.format(plan=study.name)
    example_unit = next(iter(study.pending + study.expected + [u.unit_id for u in study.units]),
                        f"{robot}/mixme/seed1")
    latest = max((str(u.summary.get("finished_utc") or "") for u in study.units), default="")
    commits = sorted({str(u.summary["commit"]) for u in study.units if u.summary.get("commit")})
    counts = ", ".join(f"{p.agents} ({p.variant})" for p in points)
    L = [f"# Mix-ME scaling study: {study.name}", "",
         f"Final QD score of single-agent ME (SA-ME), naive MA-ME and Mix-ME on {robot} "
         f"against the number of agents ({counts}), and what it says about the paper's "
         f"hypothesis that mixing elites pays more as the number of agents grows.", "",
         f"Generated from the recorded files alone by `{command}`."
         + (f" Data as of the last finished unit, {latest}." if latest else ""),
         f"Finished units: {len(study.units)} of {len(study.expected)} the plan lists"
         + (f"; pending: {len(study.pending)}" if study.pending else "") + "."
         + (f" Commits: {', '.join(c[:12] for c in commits)}." if commits else ""), "",
         "## Verdict: does mixing elites pay more as agents grow?", "",
         *scaling_verdict_lines(study, points, trends, alpha), ""]
    if notes:
        L += [f"Notes (studies/{study.name}-notes.md):", "", notes.strip(), ""]
    L += ["## Figures", ""]
    if figures.get("scaling"):
        L += ["**scaling** — final QD score, QD score relative to naive MA-ME at the same "
              "agent count (the descriptor has one dimension per agent, so raw QD scores of "
              "different counts are not comparable), coverage and max fitness against the "
              "number of agents (log2 axis); mean over seeds with a 95% Student t CI (for "
              "the relative panel the delta-method t CI of the relative difference of "
              "means).", "", link("scaling"), ""]
    else:
        L += ["**scaling** — not drawn (no data yet).", ""]
    if figures.get("scaling_curves"):
        L += ["**scaling_curves** — learning curves per agent count (rows) of QD score, "
              "coverage and max fitness; mean over seeds with a 95% Student t band.", "",
              link("scaling_curves"), ""]
    L += ["## Final results per agent count", "",
          "Final values from summary.json; mean over seeds with its 95% Student t interval "
          "(n - 1 degrees of freedom); n = seeds finished. What the QD score is made of: the "
          "QD score with the offset (the number of filled cells x the offset, plus the raw "
          "sum of fitnesses), the raw sum, the mean elite fitness and the offset's share of "
          "the score; the archived max fitness is the best single episode an elite was kept "
          "for, the corrected one the best median over the re-evaluated elites (uncertain QD: "
          "docs/STUDY.md; '-' where the plan did not correct).",
          "", *scaling_results_table(study, points), "",
          "### Differences in final QD score", "",
          "A - B: difference of means with a 95% Welch t interval and relative difference "
          "(A - B) / |B| with a delta-method t interval; the two-sided Welch p; U and the "
          "two-sided Mann-Whitney p over seeds (exact without ties); no multiplicity "
          "correction (these rows are descriptive: the verdict rests on the trend test "
          "alone); end of budget: whether the mean "
          "curves' ordering is stable, converging or crossing over the last "
          f"{END_WINDOW:.0%} of the budget (docs/STUDY.md).", "",
          f"#### {QUANTITY_LABELS['qd_score']}", "", *scaling_difference_rows(points), "",
          f"#### {QUANTITY_LABELS['qd_score_raw']}", "",
          *scaling_difference_rows(points, "qd_score_raw"), "",
          "### Trend of the relative gaps with the number of agents", "",
          "Per pair: Spearman's rho of the per-seed relative gap (A seed / mean of B at the "
          "same count - 1) against log2(agents) with its permutation p; and rho of the "
          "relative gaps of means across agent counts with its exact permutation p (with k "
          "counts p >= 2 / k!: 0.083 for 4; no bootstrap interval of rho, which with 4 points "
          "takes a handful of values).", "", *trend_rows(trends), ""]
    L += pending_section(study)
    L += ["## Protocol and cost", "", *plan_summary_lines(study), "",
          *scaling_cost_lines(study, points), "",
          "## How to rerun", "",
          *rerun_lines(plan_file, example_unit, "<robot>/<method>-<variant>/seed<k>", command),
          *plan_text_lines(study, " (its comments give the budget estimate)")]
    return "\n".join(L)


def _scaling_figures(study: Study, figures_dir: str, x: str) -> dict:
    figures = {}
    for name, make in (("scaling", lambda: figure_scaling(study, figures_dir)),
                       ("scaling_curves", lambda: figure_scaling_curves(study, figures_dir, x))):
        written = make()
        shown = next((p for p in written if p.endswith(".png")), None)
        if shown:
            figures[name] = shown
    return figures


def _demote(text: str) -> str:
    """Every Markdown heading one level down (a study's report as a section of several)."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.startswith("```"):
            fenced = not fenced
        out.append("#" + line if not fenced and line.startswith("#") else line)
    return "\n".join(out)


def write_study_reports(studies, out: str, figures_dir: str, render, header) -> dict:
    """The report of one study or several: render(study, folder, command) -> (Markdown, figures
    written) for each, its figures in figures_dir (one study) or figures_dir/<plan>/; several
    become sections below header(command, studies) (lines). Writes `out`; returns the report
    and figure paths."""
    studies = studies if isinstance(studies, list) else [studies]
    command = REPORT.format(plans=" ".join(f"--plan {PLAN_FILE.format(plan=s.name)}"
                                           for s in studies), out=out, figures=figures_dir)
    written, texts = {}, []
    for study in studies:
        folder = figures_dir if len(studies) == 1 else os.path.join(figures_dir, study.name)
        text, figures = render(study, folder, command)
        written.update({(k if len(studies) == 1 else f"{study.name}/{k}"): v
                        for k, v in figures.items()})
        texts.append(text)
    text = texts[0] if len(studies) == 1 else "\n".join(
        header(command, studies) + [_demote(t) for t in texts])
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        f.write(text)
    return {"report": out, **written}


def report_scaling(studies, out: str, figures_dir: str, x: str = "env_steps",
                   alpha: float = ALPHA, notes: Optional[dict] = None) -> dict:
    """The scaling report of one study (a Study) or of several (a list: one section each, their
    figures in figures_dir/<plan>/); notes: plan name -> the text of studies/<plan>-notes.md."""
    notes = notes if isinstance(notes, dict) else {}

    def render(study, folder, command):
        figures = _scaling_figures(study, folder, x)
        return (render_scaling_report(study, figures, out, command, alpha,
                                      notes.get(study.name)), figures)

    def header(command, studies):
        return ["# Mix-ME scaling studies", "",
                "Each section below is the report of one scaling plan: the methods' final "
                "values against the number of agents and the test of the paper's hypothesis "
                "that mixing elites pays more as the number of agents grows. The sections share "
                "the report's rules (docs/STUDY.md); each plan's verdict is its own (different "
                "tasks, budgets and seeds, so no result is pooled across them).", "",
                f"Generated from the recorded files alone by `{command}`.", "",
                *[f"- [{s.name}](#mix-me-scaling-study-{s.name.replace('_', '-')})"
                  for s in studies], ""]
    return write_study_reports(studies, out, figures_dir, render, header)
