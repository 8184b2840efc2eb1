"""The gradient study's report (docs/PGA.md): Mix-ME against PGA-ME for teams (Mix-PGA-ME,
multi-agent and single-agent PGA-ME); three questions decided on both QD scores and on max
fitness, learning curves against environment steps and core-seconds, and the cost against the
issue's limits."""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from typing import Optional

import numpy as np

from .claims import metric_comparison
from .constants import (
    ALPHA, CONFIDENCE, EQUIVALENCE_SD, GRADIENT_METHODS, METRICS, MIN_SEEDS, PLAN_FILE,
    POWER_EFFECT)
from .figures import _save, plot_mean_band, plt, style_curve_axes
from .groups import colour_of, group_label
from .report import (
    PROTOCOL_LABELS, corrected_line, fmt, fmt_ci, fmt_pct, hours, offset_line,
    pending_section, plan_summary_lines, plan_text_lines, protocol_of, rerun_lines,
    robot_tables, unit_core_seconds)
from .scaling import write_study_reports
from .stats import holm, t_power, t_ppf, welch
from .units import Study
from .verdicts import QUANTITY_LABELS


# The limits each gradient plan was given, and by which issue: the study's total core-hours,
# and the most a PGA unit may cost relative to the Mix-ME unit of the same robot.
GRADIENT_BUDGETS = {"pga-cpu-scale": (8.0, 3.0, "issue 21")}


PAPER = "paper.tex"


# Where the Mix-ME paper speaks of policy gradients: PGA-ME for teams as future work.
PAPER_FUTURE_WORK = (
    "Another avenue to explore is multi-agent extensions of more sophisticated MAP-Elites "
    "variants, such as Policy gradient assisted MAP-Elites [PGA-ME, nilsson2021policy], which "
    "employs first-order optimisation techniques. This could potentially lead to better scaling "
    "and performance, making MAP-Elites methods more competitive with policy gradient methods "
    "in terms of maximum fitness. Our proposed methods extend easily to these variants, and "
    "therefore could be a good starting point for future work.", "L453-454")


PENDING, EQUAL, INCONCLUSIVE, DEPENDS = ("pending", "equal", "inconclusive",
                                         "depends on the offset")


def better(group: str) -> str:
    return f"{group_label(group)} better"


@dataclasses.dataclass
class Question:
    number: int
    title: str
    pairs: tuple            # (A, B): A - B is tested
    paper: str              # what the papers say about it


QUESTIONS = (
    Question(1, "Does adding policy gradients help Mix-ME?", (("pga-mixme", "mixme"),),
             f"The Mix-ME paper names multi-agent PGA-ME as future work and expects it \"could "
             f"potentially lead to better scaling and performance, ... more competitive with "
             f"policy gradient methods in terms of maximum fitness\" ({PAPER} "
             f"{PAPER_FUTURE_WORK[1]}): a conjecture, never tested there. It is the closest "
             f"any paper comes to this question, on max fitness above all."),
    Question(2, "Does Mix-ME's crossover help PGA-ME?", (("pga-mixme", "pga-naive"),),
             f"No paper claims it. The Mix-ME paper says only that its methods \"extend easily "
             f"to these variants\" ({PAPER} L454), a statement that the combination can be "
             f"built, not that it helps."),
    Question(3, "Multi-agent or single-agent PGA-ME?",
             (("pga-naive", "pga-single"), ("pga-mixme", "pga-single")),
             "No paper claims it. The Mix-ME paper's comparisons of multi-agent and "
             "single-agent policies (RESULTS.md) are of MAP-Elites without gradients; "
             "single-agent PGA-ME is QDax's algorithm, and single-agent MAP-Elites (SA-ME), "
             "the baseline a gradient method would be set against, is not in this plan."),
)


QD_FAMILIES = (("offset", "qd_score"), ("raw", "qd_score_raw"))


@dataclasses.dataclass
class PairResult:
    """One robot and pair (A, B) of a question: its three comparisons and their verdicts."""
    robot: str
    a: str
    b: str
    comps: dict                   # "qd_score", "qd_score_raw", "max" -> verdicts.Comparison
    waiting: list                 # pending units of A and B on the robot
    verdicts: dict = dataclasses.field(default_factory=dict)   # "qd_score", "qd_score_raw",
    # "qd", "max" -> (verdict, Holm p, equivalence Holm p)

    def ready(self, c) -> bool:
        """Decided: every planned seed of both methods finished, >= MIN_SEEDS values each."""
        return not self.waiting and not c.pending


def _ready_p(p: float, ready: bool) -> float:
    # a pending comparison keeps its place in the Holm family with p = 1: Holm's adjusted p
    # values only grow with any input, so what is decided now stays decided
    return p if ready and p is not None and math.isfinite(p) else 1.0


def _outcome(r: PairResult, c, pd: float, pe: float, alpha: float) -> tuple:
    if not r.ready(c):
        return (PENDING, math.nan, math.nan)
    if pd < alpha and c.welch.diff != 0:
        return (better(c.a) if c.welch.diff > 0 else better(c.b), pd, pe)
    if pe < alpha:
        return (EQUAL, pd, pe)
    return (INCONCLUSIVE, pd, pe)


def question_results(study: Study, q: Question, alpha: float = ALPHA) -> list:
    """The question's comparisons on every robot of the plan, decided: Holm within the question,
    once per QD definition over its QD comparisons and the max fitness comparisons (m = 2 x
    robots x pairs), for the difference tests and the TOST tests apart; a max fitness
    comparison is decided at the larger of its two Holm p-values."""
    results = []
    for robot in study.robots():
        for a, b in q.pairs:
            waiting = [p for p in study.pending
                       if p.split("/")[0] == robot and p.split("/")[1] in (a, b)]
            comps = {"qd_score": metric_comparison(study, robot, "qd_score", a, b, "direction"),
                     "qd_score_raw": metric_comparison(study, robot, "qd_score_raw", a, b,
                                                       "direction"),
                     "max": metric_comparison(study, robot, "max_fitness", a, b, "direction")}
            results.append(PairResult(robot, a, b, comps, waiting))
    for family, key in QD_FAMILIES:
        members = [(r, r.comps[key]) for r in results] + [(r, r.comps["max"]) for r in results]
        pd = holm([_ready_p(c.p_diff, r.ready(c)) for r, c in members])
        pe = holm([_ready_p(c.p_eq, r.ready(c)) for r, c in members])
        for (r, c), d, e in zip(members, pd, pe):
            c.outcomes[family] = (d, e)
    for r in results:
        for _, key in QD_FAMILIES:
            c = r.comps[key]
            d, e = c.outcomes["offset" if key == "qd_score" else "raw"]
            r.verdicts[key] = _outcome(r, c, d, e, alpha)
        m = r.comps["max"]
        d = max(m.outcomes["offset"][0], m.outcomes["raw"][0])
        e = max(m.outcomes["offset"][1], m.outcomes["raw"][1])
        r.verdicts["max"] = _outcome(r, m, d, e, alpha)
        v_off, v_raw = r.verdicts["qd_score"][0], r.verdicts["qd_score_raw"][0]
        r.verdicts["qd"] = (v_off if v_off == v_raw else PENDING if PENDING in (v_off, v_raw)
                            else DEPENDS, math.nan, math.nan)
    return results


def family_size(q: Question, study: Study) -> int:
    return 2 * len(q.pairs) * len(study.robots())


@functools.lru_cache(maxsize=None)
def _power(n: int, alpha: float) -> float:
    return t_power(POWER_EFFECT, n, alpha)


def _p(p: float) -> str:
    return f"{p:.3g}" if p is not None and math.isfinite(p) else "-"


def _units(n: int) -> str:
    return f"{n} unit{'s' if n != 1 else ''}"


def _seeds(r: PairResult, c) -> str:
    return f"{len(c.values_a)} vs {len(c.values_b)} seeds"


def verdict_cell(r: PairResult, key: str) -> str:
    """A verdict with its effect: relative difference of means [95% CI], Holm p."""
    v, pd, pe = r.verdicts[key]
    c = r.comps["max" if key == "max" else "qd_score" if key == "qd" else key]
    if v == PENDING:
        return (f"pending ({_seeds(r, c)}" + (f"; {_units(len(r.waiting))} pending"
                                              if r.waiting else "") + ")")
    if key == "qd":
        if v == DEPENDS:
            return (f"**{DEPENDS}** (offset: {r.verdicts['qd_score'][0]}; raw sum: "
                    f"{r.verdicts['qd_score_raw'][0]})")
        return f"**{v}** (on both QD scores)"
    d = c.welch
    effect = f"{fmt_pct(d.rel)} {_rel_ci(d)}"
    test = f"TOST Holm p = {_p(pe)}" if v == EQUAL else f"Holm p = {_p(pd)}"
    return f"**{v}**: {effect}, {test}"


def _rel_ci(d) -> str:
    return f"[{fmt_pct(d.rel_ci[0])}, {fmt_pct(d.rel_ci[1])}]"


def max_label(r: PairResult) -> str:
    return QUANTITY_LABELS.get(r.comps["max"].quantity, r.comps["max"].quantity)


def glance_rows(study: Study, results: dict) -> list:
    lines = ["| question | robot | A vs B | QD score (offset) | raw QD (sum of f) | QD verdict | "
             "max fitness |", "|---|---|---|---|---|---|---|"]
    for q in QUESTIONS:
        for r in results[q.number]:
            lines.append(f"| {q.number} | {r.robot} | {group_label(r.a)} vs {group_label(r.b)} | "
                         f"{verdict_cell(r, 'qd_score')} | {verdict_cell(r, 'qd_score_raw')} | "
                         f"{verdict_cell(r, 'qd')} | {verdict_cell(r, 'max')}"
                         + ("" if r.comps["max"].quantity.startswith("corrected.") or
                            r.verdicts["max"][0] == PENDING else " (archived: no corrected "
                            "metrics)") + " |")
    return lines


def comparison_rows(q: Question, rs: list, m: int, alpha: float) -> list:
    lines = ["| robot | quantity | A vs B | mean A (n) | mean B (n) | A - B [95% CI] | "
             "relative [95% CI] | margin (TOST) | Welch p | Holm p | TOST p | TOST Holm p | "
             "U (p) | power at alpha / m, alpha | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rs:
        for key in ("qd_score", "qd_score_raw", "max"):
            c = r.comps[key]
            v, pd, pe = r.verdicts[key]
            na, nb = len(c.values_a), len(c.values_b)
            ma = fmt(c.values_a.mean()) if na else "-"
            mb = fmt(c.values_b.mean()) if nb else "-"
            if c.welch is not None:
                d = c.welch
                stats = (f"{fmt(d.diff)} {fmt_ci(d.diff_ci)} | {fmt_pct(d.rel)} {_rel_ci(d)} | "
                         f"+-{fmt(c.margin, 3)} | {_p(c.p_diff)}")
                normal = ", normal" if c.test.method == "normal" else ""
                u = f"{c.test.u:g} ({_p(c.test.p)}{normal})"
                n = min(na, nb)
                power = f"{_power(n, alpha / m):.2f}, {_power(n, alpha):.2f} (n = {n})"
                tost = _p(c.p_eq)
            else:
                stats, u, power, tost = "- | - | - | -", "-", "-", "-"
            label = QUANTITY_LABELS.get(c.quantity, c.quantity)
            why = ("" if v != PENDING else
                   f" ({_units(len(r.waiting))} pending)" if r.waiting else f" ({c.pending})")
            lines.append(f"| {r.robot} | {label} | {group_label(r.a)} vs {group_label(r.b)} | "
                         f"{ma} ({na}) | {mb} ({nb}) | {stats} | {_p(pd)} | {tost} | {_p(pe)} | "
                         f"{u} | {power} | **{v}**{why} |")
    return lines


def summary_sentence(q: Question, rs: list) -> str:
    """The question's verdicts in one sentence, robots grouped by verdict."""
    parts = []
    for what, key in (("QD score", "qd"), ("max fitness", "max")):
        counts = {}
        for r in rs:
            counts.setdefault(r.verdicts[key][0], []).append(
                r.robot + (f" ({group_label(r.a)} vs {group_label(r.b)})" if len(q.pairs) > 1
                           else ""))
        parts.append(f"{what}: " + "; ".join(f"{v} on {', '.join(where)}"
                                             for v, where in counts.items()))
    waiting = any(r.waiting for r in rs)
    return ("So far: " if waiting else "Verdicts: ") + ". ".join(parts) + "."


def rule_lines(study: Study, alpha: float, n: int) -> list:
    t = t_ppf(0.95, 2 * n - 2) if n >= 2 else math.nan
    reach = t * math.sqrt(2 / n) if n >= 2 else math.nan
    sizes = ", ".join(f"question {q.number}: m = {family_size(q, study)}" for q in QUESTIONS)
    power = "; ".join(f"m = {m}: {_power(n, alpha / m):.2f}"
                      for m in sorted({family_size(q, study) for q in QUESTIONS}))
    L = ["Each question is split into comparisons: robot x quantity x a pair of methods A, B, "
         "over the final values of the seeds (summary.json). The quantities are the QD score "
         "with its offset (the archive's score), the raw sum of fitnesses (QD = sum f) and the "
         "max fitness, corrected (every elite re-evaluated: summary.json `corrected`) where "
         "every unit of both methods records it, else archived (the table says which).", "",
         f"- **Effect**: A - B with a {CONFIDENCE:.0%} Welch t interval and (A - B) / |B| with a "
         "delta-method t interval (docs/STUDY.md); single means with Student t intervals.",
         "- **Test**: two-sided Welch t test; the Mann-Whitney U and its p are shown beside it, "
         "not used (at 5 vs 5 seeds its p cannot go below 0.0079).",
         f"- **Multiplicity**: Holm's step-down correction within each question, once per QD "
         f"definition: the family is the question's QD comparisons on that definition plus its "
         f"max fitness comparisons, m = 2 x robots x pairs ({sizes}); the difference tests and "
         f"the equivalence tests are corrected apart. A max fitness comparison is in both "
         f"families and is decided at the larger of its two Holm p-values. A pending comparison "
         f"keeps its place in the family with p = 1, so m is the planned number and a decision "
         f"made on a partial study cannot be undone by the units still to come (Holm's "
         f"adjusted p-values only grow with any input).",
         f"- **Both QD scores**: the QD verdict is the verdict on the QD score with the offset "
         f"if the raw sum of fitnesses gives the same, else **{DEPENDS}** (both are named). "
         f"The offset was 60-98% of the QD score in RESULTS.md's studies (here: the table's offset "
         f"share), so a difference in filled cells weighs far more in it than one in fitness.",
         f"- **Equal** only by an equivalence test: two one-sided Welch t tests (TOST) within "
         f"+-margin, margin = {EQUIVALENCE_SD:g} pooled seed standard deviation of the two "
         f"methods per robot and quantity, the margin of RESULTS.md and for its reasons: a "
         f"difference below one seed's spread is below what +-1 standard deviation bands can "
         f"show, and the margin is in each quantity's own unit, so it serves the offset score, "
         f"the raw sum and max fitness alike, where a relative margin would mean different "
         f"things for a score that is mostly offset and one that is not. Equivalence needs "
         f"|A - B| + t(0.95) x se < margin; with n = {n} seeds per method t x se alone is "
         f"about {reach:.2f} standard deviations"
         + (", so equivalence cannot be established at this seed count." if reach >= 1 else
            ".") + " The margin is estimated from the same seeds, so the test is approximate "
         "(its simulated size is below 5%, docs/STUDY.md).",
         f"- **Verdicts**: *A better* (or *B better*): A - B of that sign with Holm p < "
         f"{alpha:g}; *equal*: TOST Holm p < {alpha:g}; *inconclusive* otherwise; *pending* "
         f"while a planned seed of either method is missing or a side has fewer than "
         f"{MIN_SEEDS} values (its statistics are shown, not decided)."]
    if n >= 2:
        L += ["", f"Power per comparison with n = {n} seeds per method (two-sided t test, normal "
                  f"data, true standardised effect d = {POWER_EFFECT:g}): "
                  f"{_power(n, alpha):.2f} at alpha = {alpha:g} (Holm's last step); at Holm's "
                  f"first step alpha / m: {power}. With 10 seeds: {_power(10, alpha):.2f} at "
                  f"alpha = {alpha:g}. An *inconclusive* verdict is what this seed count "
                  f"usually gives for an effect of that size; the tables give each "
                  f"comparison's power at its own seed count."]
    return L


def papers_lines() -> list:
    return [f"> {PAPER_FUTURE_WORK[0]} ({PAPER} {PAPER_FUTURE_WORK[1]})", "",
            "That is the only place the Mix-ME paper speaks of policy gradients: as future work, "
            "with a conjecture about performance and max fitness and no experiment. Every "
            "question of this report is therefore an **extension** of the paper, not a claim of "
            "it.",
            "",
            "The PGA-ME paper (Nilsson and Cully 2021, `nilsson2021policy` above) describes a "
            "single-agent method; its text is not among this project's references, so this "
            "report quotes none of its results. What is known (shared/reference/PGA-ME.md): "
            "QDax's PGA-ME, whose settings this implementation follows except for four scaled "
            "to CPU (docs/ALGORITHM-NOTES.md, \"PGA-ME at CPU scale\"), and the only public "
            "multi-agent attempt (a fork of MA-QDax), whose gradient offspring never change on "
            "a reading of its code: there is no published multi-agent PGA-ME result to compare "
            "with."]


# ---------------------------------------------------------------- learning curves

CORE_X = "_core_seconds"


def _numeric(frame, column: str) -> Optional[np.ndarray]:
    import pandas as pd
    if column not in frame.columns:
        return None
    return pd.to_numeric(frame[column], errors="coerce").to_numpy(dtype=float)


def spread_core_seconds(u) -> Optional[np.ndarray]:
    """The unit's training core-seconds (summary.json core_seconds.train) spread over its
    metrics rows in proportion to metrics.csv's wall_time (None without them)."""
    wall = _numeric(u.metrics, "wall_time")
    train = u.core_seconds("train")
    if wall is None or not train > 0 or not np.isfinite(wall).all() or not wall[-1] > 0:
        return None
    return train * wall / wall[-1]


def core_axis(units: list) -> tuple:
    """(units with the column CORE_X, source): metrics.csv's cpu_seconds when every unit of
    the curve has it, else spread_core_seconds (units without wall_time or core_seconds are
    left out)."""
    cpu = [_numeric(u.metrics, "cpu_seconds") for u in units]
    if units and all(v is not None and np.isfinite(v).all() for v in cpu):
        return ([dataclasses.replace(u, metrics=u.metrics.assign(**{CORE_X: v}))
                 for u, v in zip(units, cpu)], "cpu_seconds")
    out = []
    for u in units:
        v = spread_core_seconds(u)
        if v is not None:
            out.append(dataclasses.replace(u, metrics=u.metrics.assign(**{CORE_X: v})))
    return out, "spread"


def figure_curves(study: Study, out_dir: str, x: str = "env_steps") -> tuple:
    """Rows robots, columns QD score / coverage / max fitness, one colour per method, mean
    over seeds with a 95% t band; x = env_steps (or evaluations) or "core_seconds". Returns
    (written paths, {(robot, group): source of the core-seconds axis})."""
    robots = [r for r in study.robots() if study.select(r)]
    if not robots:
        return [], {}
    if x == "env_steps" and any(u.metrics["env_steps"].iloc[-1] <= 0 for u in study.units):
        x = "evaluations"
    groups = study.groups()
    sources = {}
    fig, axes = plt.subplots(len(robots), len(METRICS), squeeze=False,
                             figsize=(4.2 * len(METRICS), 3.1 * len(robots)))
    x_label = {"env_steps": "environment steps", "evaluations": "evaluations",
               "core_seconds": "core-seconds of training"}[x]
    for row, robot in enumerate(robots):
        for col, (metric, label) in enumerate(METRICS):
            ax = axes[row][col]
            for g in groups:
                units = study.select(robot, g)
                column = x
                if x == "core_seconds" and units:
                    units, sources[(robot, g)] = core_axis(units)
                    column = CORE_X
                if not units:
                    continue
                plot_mean_band(ax, units, column, metric, colour_of(g, groups), group_label(g))
            agents = study.agents(robot)
            style_curve_axes(ax, f"{robot} ({agents} agents): {label}" if agents else
                             f"{robot}: {label}", x_label, label)
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    name = "learning_curves_core_seconds" if x == "core_seconds" else "learning_curves"
    return _save(fig, out_dir, name, "study-curves"), sources


def core_caption(sources: dict) -> str:
    spread = [f"{robot} {group_label(g)}" for (robot, g), s in sources.items() if s == "spread"]
    text = ("Learning curves against the core-seconds of training (process CPU time, all "
            "threads), rows robots, columns QD score, coverage, max fitness; mean over seeds "
            "with a 95% Student t band, over the core-seconds every seed of a curve reached. ")
    if not spread:
        return text + "Every curve's x is metrics.csv's `cpu_seconds` (measured per iteration)."
    which = "every curve" if len(spread) == len(sources) else ", ".join(spread)
    return (text + f"Approximation for {which}: the units' metrics.csv has no `cpu_seconds` "
            f"column, so each unit's summary.json core_seconds.train is spread over its rows in "
            f"proportion to metrics.csv's wall_time; on a loaded machine the ratio of CPU to "
            f"wall time changes during a run, so the curve's shape along x is approximate "
            f"(its end point is exact)."
            + (" The other curves use `cpu_seconds`." if which != "every curve" else ""))


# ---------------------------------------------------------------- cost

def _methods(study: Study) -> list:
    return [g for g in study.groups()]


def _estimate(study: Study, pid: str) -> Optional[float]:
    """A pending unit's cost: the mean of the finished units of the same robot and method, else
    of the same robot and kind (gradient or not), else of the same robot, else of the same
    method on any robot."""
    robot, group, _ = pid.split("/")
    kind = group in GRADIENT_METHODS
    for same in (study.select(robot, group),
                 [u for u in study.select(robot) if (u.group in GRADIENT_METHODS) == kind],
                 study.select(robot), study.select(group=group)):
        if same:
            return unit_core_seconds(same) / len(same)
    return None


def cost_lines(study: Study) -> list:
    units = study.units
    limit, ratio_limit, issue = GRADIENT_BUDGETS.get(study.name, (None, None, None))
    groups = _methods(study)
    parts = {k: sum(u.core_seconds(k) for u in units)
             for k in ("train", "generalise", "correct")}
    recorded = sum(parts.values())
    wall = sum((u.summary.get("wall_seconds") or {}).get(k) or 0.0 for u in units
               for k in ("train", "generalise", "correct"))
    L = []
    if units:
        L.append(f"Cost of the {len(units)} finished units (summary.json core_seconds): "
                 f"**{hours(recorded)} core-hours** = {recorded:,.0f} core-seconds "
                 f"({parts['train']:,.0f} training, {parts['generalise']:,.0f} generalisation, "
                 f"{parts['correct']:,.0f} corrected metrics); wall-clock hours: {hours(wall)}.")
    else:
        estimate_text = plan_estimate(study.plan_text)
        L.append("No unit has finished yet, so there is no measured cost. The plan's own "
                 "estimate (its comments; the plan in full below):")
        if estimate_text:
            L += ["", "```", *estimate_text, "```"]
    L += ["", "Mean core-seconds per unit (training + generalisation + corrected metrics; "
              "the number of finished units):", "",
          "| robot | " + " | ".join(group_label(g) for g in groups) + " |",
          "|---|" + "---|" * len(groups)]
    for robot in study.robots():
        cells = []
        for g in groups:
            us = study.select(robot, g)
            cells.append(f"{unit_core_seconds(us) / len(us):,.1f} ({len(us)})" if us else "-")
        L.append(f"| {robot} | " + " | ".join(cells) + " |")
    L += ["", *ratio_lines(study, ratio_limit, issue), ""]
    pending = study.pending
    estimate, unknown = 0.0, 0
    for pid in pending:
        e = _estimate(study, pid)
        if e is None:
            unknown += 1
        else:
            estimate += e
    budget = f"the limit of {limit:g} core-hours ({issue})" if limit else "no stated limit"
    if not units and limit:
        L.append(f"The issue's limits ({issue}): at most {limit:g} core-hours for the whole "
                 f"study, a PGA unit at most {ratio_limit:g}x the Mix-ME unit of the same "
                 f"robot.")
    if pending and units:
        total = recorded + estimate
        L.append(f"Estimated cost of {len(pending) - unknown} of the {len(pending)} pending "
                 f"units (the mean of the finished units of the same robot and method, else "
                 f"of the same robot and kind, gradient or not, else of the same robot, else of "
                 f"the same method): {hours(estimate)} core-hours, so the study comes to about "
                 f"**{hours(total)} core-hours**"
                 + (f" plus {unknown} units without a finished unit to estimate from"
                    if unknown else "")
                 + (f", {'within' if total <= limit * 3600 else 'over'} {budget}." if limit
                    else "."))
    elif units:
        L.append(f"The whole study took **{hours(recorded)} core-hours**"
                 + (f", {'within' if recorded <= limit * 3600 else 'over'} {budget}." if limit
                    else "."))
    return L


def plan_estimate(plan_text: str) -> list:
    """The plan's comment lines from the one that names "Estimated cost" to the last one that
    names core-hours ([] when the plan has none)."""
    lines = plan_text.splitlines()
    start = next((k for k, x in enumerate(lines)
                  if x.lstrip().startswith("#") and "estimated cost" in x.lower()), None)
    if start is None:
        return []
    block = []
    for x in lines[start:]:
        if not x.lstrip().startswith("#"):
            break
        block.append(x)
    last = max((k for k, x in enumerate(block) if "core-hour" in x), default=len(block) - 1)
    return block[:last + 1]


def ratio_lines(study: Study, ratio_limit: Optional[float], issue: Optional[str]) -> list:
    """Per robot and PGA method: its mean unit cost over Mix-ME's on the same robot, on training
    core-seconds (the part the gradients add to) and on the whole unit, against the limit."""
    L = []
    for robot in study.robots():
        base = study.select(robot, "mixme")
        for g in [g for g in _methods(study) if g in GRADIENT_METHODS]:
            units = study.select(robot, g)
            if not units or not base:
                continue
            ratios = []
            for what, cost in (("training", lambda u: u.core_seconds("train")),
                               ("whole unit", lambda u: unit_core_seconds([u]))):
                a = np.array([cost(u) for u in units])
                b = np.array([cost(u) for u in base])
                if not b.mean() > 0:
                    ratios.append((what, math.nan, ""))
                    continue
                ratio = a.mean() / b.mean()
                ci = ""
                if len(a) >= 2 and len(b) >= 2:
                    d = welch(a, b)
                    ci = f" [{1 + d.rel_ci[0]:.2f}, {1 + d.rel_ci[1]:.2f}]"
                ratios.append((what, ratio, ci))
            train = ratios[0][1]
            verdict = ""
            if ratio_limit and math.isfinite(train):
                verdict = (f": {'within' if train <= ratio_limit else 'over'} the limit of "
                           f"{ratio_limit:g}x ({issue})")
            L.append(f"- {robot}: {group_label(g)} / {group_label('mixme')} = "
                     + "; ".join(f"{r:.2f}x{ci} {what}" for what, r, ci in ratios
                                 if math.isfinite(r))
                     + f" core-seconds ({len(units)} vs {len(base)} units){verdict}.")
    if not L:
        limit = f" (limit: {ratio_limit:g}x, {issue})." if ratio_limit else "."
        return ["Cost of a PGA unit relative to the Mix-ME unit of the same robot: no robot has "
                "finished units of both yet" + limit]
    return ["Cost of a PGA unit relative to the Mix-ME unit of the same robot: ratio of the mean "
            "unit costs with a 95% delta-method t interval (training core-seconds decide "
            "against the limit: the policy gradients add to training only):", "", *L]


def unit_cost_rows(study: Study) -> list:
    lines = ["| unit | training | generalisation | corrected metrics | total | wall-clock s | "
             "evaluations | env steps |", "|---|---|---|---|---|---|---|---|"]
    for robot in study.robots():
        for g in _methods(study):
            for u in study.select(robot, g):
                wall = sum((u.summary.get("wall_seconds") or {}).get(k) or 0.0
                           for k in ("train", "generalise", "correct"))
                lines.append(f"| `{u.unit_id}` | {u.core_seconds('train'):,.1f} | "
                             f"{u.core_seconds('generalise'):,.1f} | "
                             f"{u.core_seconds('correct'):,.1f} | "
                             f"{unit_core_seconds([u]):,.1f} | {wall:,.1f} | "
                             f"{u.summary.get('evaluations', '-')} | "
                             f"{u.summary.get('env_steps', '-')} |")
    return lines


def evaluations_line(study: Study) -> str:
    """Whether every method of a robot had the same evaluations (the issue's equal budget)."""
    parts = []
    for robot in study.robots():
        evals = {}
        for u in study.select(robot):
            evals.setdefault(u.summary.get("evaluations"), []).append(u.group)
        if not evals:
            continue
        if len(evals) == 1:
            parts.append(f"{robot} {next(iter(evals))} (every finished unit)")
        else:
            parts.append(f"{robot} NOT EQUAL: " + ", ".join(
                f"{e} ({', '.join(sorted(set(gs)))})" for e, gs in evals.items()))
    if not parts:
        return ""
    return "- Evaluations per unit (summary.json; the issue asks the same per robot): " + \
        "; ".join(parts) + "."


# ---------------------------------------------------------------- the document

def render_gradient_report(study: Study, figures: dict, sources: dict, out_path: str,
                           command: str, alpha: float = ALPHA,
                           notes: Optional[str] = None) -> str:
    out_dir = os.path.dirname(os.path.abspath(out_path))

    def link(name: str) -> str:
        rel = os.path.relpath(figures[name], out_dir).replace(os.sep, "/")
        return f"![{name}]({rel})"

    results = {q.number: question_results(study, q, alpha) for q in QUESTIONS}
    plan_file = PLAN_FILE.format(plan=study.name)
    example_unit = next(iter(study.pending + study.expected + [u.unit_id for u in study.units]),
                        "hopper/pga-mixme/seed1")
    latest = max((str(u.summary.get("finished_utc") or "") for u in study.units), default="")
    commits = sorted({str(u.summary["commit"]) for u in study.units if u.summary.get("commit")})
    ns = [len(study.select(r, g)) for r in study.robots() for g in study.groups()
          if study.select(r, g)]
    n = max(ns) if ns else len(study.plan.get("seeds") or [])
    labels = ", ".join(f"{group_label(g)} (`{g}`)" for g in study.groups())
    L = [f"# PGA-ME for teams: {study.name}", "",
         f"Mix-ME with and without policy gradients on {', '.join(study.robots())}: {labels}; "
         f"the same evaluations for every method of a robot (issue 21, item 7; the methods: "
         f"README.md, docs/ALGORITHM-NOTES.md \"PGA-ME for teams\"). An extension of the "
         f"Mix-ME paper, not a claim of it (below).", "",
         f"Generated from the recorded files alone by `{command}`."
         + (f" Data as of the last finished unit, {latest}." if latest else ""),
         f"Finished units: {len(study.units)} of {len(study.expected)} the plan lists"
         + (f"; pending: {len(study.pending)}" if study.pending else "") + "."
         + (f" Commits: {', '.join(c[:12] for c in commits)}." if commits else "")]
    if not study.units:
        L += ["", "**No unit has run yet**: every verdict below is pending and no figure is "
                  "drawn. This document shows the questions, the rules that will decide them "
                  "and the plan with its cost estimate; `mixme study run --plan "
                  f"{plan_file} --commit` records the units and the command above rebuilds "
                  "it."]
    L += ["", "## The questions", ""]
    for q in QUESTIONS:
        pairs = " and ".join(f"{group_label(a)} vs {group_label(b)}" for a, b in q.pairs)
        L += [f"{q.number}. **{q.title}** {pairs}, on each robot ({len(study.robots())}): QD "
              f"score with the offset and the raw sum of fitnesses (one QD verdict), and max "
              f"fitness: {3 * len(q.pairs) * len(study.robots())} comparisons, Holm over m = "
              f"{family_size(q, study)} comparisons per QD definition (its QD comparisons on "
              f"that definition and the max fitness ones). {q.paper}"]
    L += ["", "### Verdicts", "",
          "Each cell: the verdict, the relative difference of means (A - B) / |B| with its 95% "
          "delta-method t interval and the Holm-adjusted p (the rule below; every comparison "
          "in full further down).", "", *glance_rows(study, results), ""]
    for q in QUESTIONS:
        L.append(f"- Question {q.number}: {summary_sentence(q, results[q.number])}")
    L += ["", "### What the papers say", "", *papers_lines(), "",
          "### Verdict rule", "", *rule_lines(study, alpha, n), ""]
    if notes:
        L += [f"Notes (studies/{study.name}-notes.md):", "", notes.strip(), ""]
    L += ["## Final results per robot", "",
          "Final values from summary.json; mean over seeds with its 95% Student t interval "
          "(n - 1 degrees of freedom); n = seeds finished. What the QD score is made of: QD "
          "score (offset) = raw QD + filled cells x the offset (episode length x -min reward "
          "per step); raw QD = the sum of the elites' fitnesses; mean elite fitness = raw QD / "
          "elites; offset share = (QD score - raw QD) / QD score; max fitness archived: the "
          "best elite's recorded single-episode fitness; corrected: the best median after "
          "every elite was re-evaluated (— where the unit has none).", "",
          *robot_tables(study, study.robots(), "###")]
    L += ["## Learning curves", ""]
    if figures.get("learning_curves"):
        L += ["**learning_curves** — QD score, coverage and max fitness against environment "
              "steps, rows robots; mean over seeds with a 95% Student t band. The methods of a "
              "robot have the same evaluations, not the same steps (episodes end when the "
              "robot falls).", "", link("learning_curves"), ""]
    else:
        L += ["**learning_curves** — not drawn (no data yet).", ""]
    if figures.get("learning_curves_core_seconds"):
        L += [f"**learning_curves_core_seconds** — {core_caption(sources)}", "",
              link("learning_curves_core_seconds"), ""]
    else:
        L += ["**learning_curves_core_seconds** — not drawn (no data yet).", ""]
    for q in QUESTIONS:
        m = family_size(q, study)
        L += [f"## Question {q.number}: {q.title}", "",
              f"{summary_sentence(q, results[q.number])} Holm families: m = {m} per QD "
              f"definition. Power: at Holm's first step (alpha / m = {alpha / m:.3g}) and last "
              f"(alpha = {alpha:g}) for d = {POWER_EFFECT:g} at the comparison's seed count.",
              "", *comparison_rows(q, results[q.number], m, alpha), ""]
    L += ["## Cost", "", *cost_lines(study), ""]
    if study.units:
        L += ["<details><summary>Cost of every finished unit (core-seconds)</summary>", "",
              *unit_cost_rows(study), "", "</details>", ""]
    L += pending_section(study)
    protocol = protocol_of(study)
    L += ["## Protocol", "", *plan_summary_lines(study),
          f"- Evaluation protocol: {PROTOCOL_LABELS.get(protocol, protocol)} (summary.json "
          f"`reset_states`; before any unit, the plan's `set`)."]
    L += [x for x in (offset_line(study), corrected_line(study) if study.units else "",
                      evaluations_line(study)) if x]
    L += ["", "## How to rerun", "",
          *rerun_lines(plan_file, example_unit, "<robot>/<method>/seed<k>", command),
          *plan_text_lines(study, " (its comments give the cost estimate)")]
    return "\n".join(L)


def _gradient_figures(study: Study, figures_dir: str, x: str) -> tuple:
    figures, sources = {}, {}
    for name, kind in (("learning_curves", x),
                       ("learning_curves_core_seconds", "core_seconds")):
        written, found = figure_curves(study, figures_dir, kind)
        sources.update(found)
        shown = next((p for p in written if p.endswith(".png")), None)
        if shown:
            figures[name] = shown
    return figures, sources


def report_gradient(studies, out: str, figures_dir: str, x: str = "env_steps",
                    alpha: float = ALPHA, notes: Optional[dict] = None) -> dict:
    """The gradient report of one study or several (a section each, their figures in
    figures_dir/<plan>/); notes: plan name -> the text of studies/<plan>-notes.md."""
    notes = notes if isinstance(notes, dict) else {}

    def render(study, folder, command):
        figures, sources = _gradient_figures(study, folder, x)
        return (render_gradient_report(study, figures, sources, out, command, alpha,
                                       notes.get(study.name)), figures)

    def header(command, studies):
        return ["# PGA-ME for teams: several studies", "",
                "Each section is the report of one gradient plan; each plan's "
                "verdicts are its own (no result is pooled across them).", "",
                f"Generated from the recorded files alone by `{command}`.", ""]
    return write_study_reports(studies, out, figures_dir, render, header)
