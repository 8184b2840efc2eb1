"""The main report (RESULTS.md): Markdown of one study, its variant and policy-size study."""

from __future__ import annotations

import math
import os
import re
from collections import OrderedDict
from typing import Optional, Sequence

import numpy as np

from .budget import budget_section
from .claims import PAPER, build_claims
from .constants import (
    ALPHA, CONFIDENCE, END_WINDOW, EQUIVALENCE_SD, MIN_SEEDS, PLAN_FILE, POWER_EFFECT,
    RERUN_BUDGET_CORE_HOURS, RUN_STUDY, RUN_UNIT)
from .groups import group_label
from .stats import t_interval, t_power, t_ppf
from .units import Study, plan_methods, plan_robots, plan_seeds, plan_variants
from .verdicts import Claim, DEPENDS, QUANTITY_LABELS, VERSION_LABELS, family_members, finals


def fmt(v: float, digits: int = 4) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    if abs(v) >= 1e9:
        return f"{v:.3e}"
    return f"{v:.0f}" if abs(v) >= 10 ** digits else f"{v:.{digits}g}"


def fmt_ci(ci: tuple, digits: int = 4) -> str:
    return f"[{fmt(ci[0], digits)}, {fmt(ci[1], digits)}]"


def fmt_pct(v: float) -> str:
    return f"{v:+.1%}" if math.isfinite(v) else "-"


def hours(seconds: float) -> str:
    h = seconds / 3600
    return f"{h:.2f}" if h >= 0.1 else f"{h:.2g}"


def plan_summary_lines(study: Study) -> list:
    plan = study.plan
    lines = [f"- Robots: {', '.join(plan_robots(plan)) or '(not listed)'}; methods: "
             f"{', '.join(plan_methods(plan)) or '(not listed)'}"
             + (f"; variants: {', '.join(plan_variants(plan))}" if plan_variants(plan) else "")
             + f"; seeds: {', '.join(map(str, plan_seeds(plan))) or '(not listed)'}."]
    if plan.get("description"):
        lines.insert(0, f"- {plan['description']}.")

    def listed(v) -> str:  # a list of the plan as written: [a, b]
        return "[" + ", ".join(map(str, v)) + "]" if isinstance(v, list) else str(v)

    def settings(mapping: dict) -> str:
        return ", ".join(f"{k} = {v}" for k, v in mapping.items())

    budget = plan.get("budget")
    if isinstance(budget, dict) and budget:
        if all(isinstance(v, dict) for v in budget.values()):  # per robot
            lines.append("- Budget per robot: " + "; ".join(
                f"{robot}: {settings(v)}" for robot, v in budget.items()) + ".")
        else:
            lines.append(f"- Budget: {settings(budget)}.")
    gen = plan.get("generalisation") or plan.get("generalization")
    if isinstance(gen, dict) and gen:
        parts = []
        for k, v in gen.items():
            if isinstance(v, dict):
                parts.append(f"{k}: " + "; ".join(f"{kk} = {listed(vv)}" for kk, vv in v.items()))
            elif isinstance(v, list):
                parts.append(f"{k} = {', '.join(map(str, v))}")
            else:
                parts.append(f"{k} = {v}")
        if "multipliers" not in gen:
            parts.append("multipliers = the defaults of `mixme generalise`")
        lines.append("- Generalisation: " + "; ".join(parts) + ".")
    recorded = sorted({(u.robot, u.summary.get("batch_size"), u.summary.get("episode_length"))
                       for u in study.units if u.summary.get("batch_size")})
    if recorded:
        lines.append("- Recorded batch size x episode length (summary.json): " + "; ".join(
            f"{r} {b} x {e}" for r, b, e in recorded) + ".")

    def hidden_text(v) -> str:
        return "x".join(map(str, v)) if isinstance(v, (list, tuple)) else str(v)

    configs = sorted({(str(u.summary.get("iterations")), str(u.summary.get("cells")),
                       hidden_text(u.summary.get("hidden"))) for u in study.units})
    if configs:
        lines.append("- Recorded per unit (summary.json): " + "; ".join(
            f"iterations {i}, cells {c}, hidden {h}" for i, c, h in configs) + ".")
    return lines


def unit_core_seconds(units: list) -> float:
    """Training, generalisation and corrected metrics (core_seconds train, generalise,
    correct)."""
    return sum(u.core_seconds("train") + u.core_seconds("generalise") + u.core_seconds("correct")
               for u in units)


def pending_estimate(study: Study) -> tuple:
    """(core-seconds, count without estimate) of the pending units: each costs the mean of
    the finished units of the same robot and method, else of the same robot, else of the same
    method (physics dominates the cost); a unit with none of these has no estimate."""
    est, unknown = 0.0, 0
    for pid in study.pending:
        robot, group, _ = pid.split("/")
        same = study.select(robot, group) or study.select(robot) or study.select(group=group)
        if same:
            est += unit_core_seconds(same) / len(same)
        else:
            unknown += 1
    return est, unknown


def rerun_lines(plan_file: str, example_unit: str, unit_form: str, command: str,
                more: Sequence = ()) -> list:
    """The "How to rerun" code block: the whole study, one unit (unit_form: how a unit is
    named), the lines of `more`, this report's command."""
    return ["```", f"{RUN_STUDY.format(plan_file=plan_file)}   # the whole study (finished units "
                   f"are kept)",
            f"{RUN_UNIT.format(plan_file=plan_file, unit=example_unit)}   # one unit: {unit_form}",
            *more, f"{command}   # this report", "```", ""]


def plan_text_lines(study: Study, note: str = "") -> list:
    """The plan verbatim in a collapsed block; note: what its comments hold."""
    return [f"<details><summary>plan.yaml{note}</summary>", "", "```yaml",
            study.plan_text.rstrip(), "```", "", "</details>", ""]


def cost_lines(study: Study) -> list:
    units = study.units
    if not units:
        return ["No unit has finished yet."]
    total_train = sum(u.core_seconds("train") for u in units)
    total_gen = sum(u.core_seconds("generalise") for u in units)
    total_cor = sum(u.core_seconds("correct") for u in units)
    wall = sum((u.summary.get("wall_seconds") or {}).get(k) or 0.0 for u in units
               for k in ("train", "generalise", "correct"))
    groups = [g for g in study.groups() if study.select(group=g)]
    lines = [f"Core-hours of the {len(units)} finished units (summary.json core_seconds): "
             f"**{hours(total_train + total_gen + total_cor)}** in total ({hours(total_train)} "
             f"training, {hours(total_gen)} generalisation"
             + (f", {hours(total_cor)} corrected metrics" if total_cor else "")
             + f"). Wall-clock hours: {hours(wall)}.",
             "", "| robot | " + " | ".join(group_label(g) for g in groups) + " | total |",
             "|---|" + "---|" * (len(groups) + 1)]
    for robot in study.robots():
        cells = []
        for g in groups:
            us = study.select(robot, g)
            cells.append(f"{hours(unit_core_seconds(us))} ({len(us)})" if us else "-")
        lines.append(f"| {robot} | " + " | ".join(cells) +
                     f" | {hours(unit_core_seconds(study.select(robot)))} |")
    per_unit = [hours(unit_core_seconds(study.select(group=g)) / len(study.select(group=g)))
                for g in groups]
    lines.append("| mean per unit | " + " | ".join(per_unit) + " | |")
    lines += ["", "Cells: core-hours of the finished units (their number). "]
    pending = study.pending
    if pending:
        est, unknown = pending_estimate(study)
        recorded = total_train + total_gen + total_cor
        lines[-1] += (f"Estimated cost of {len(pending) - unknown} of the {len(pending)} "
                      f"pending units (the mean of the finished units of the same robot and "
                      f"method, else of the same robot, else of the same method): "
                      f"{hours(est)} core-hours, so the study comes to about "
                      f"{hours(recorded + est)} core-hours"
                      + (f" plus {unknown} units without a finished unit to estimate from"
                         if unknown else "") + ".")
    return lines


TABLE_COLUMNS = (("qd_score", "QD score (offset)"), ("qd_score_raw", "raw QD (sum of f)"),
                 ("mean_fitness", "mean elite fitness"), ("offset_share", "offset share"),
                 ("coverage", "coverage"), ("max_fitness", "max fitness archived"),
                 ("corrected.max_fitness", "max fitness corrected"))


def value_cell(units: list, key: str) -> str:
    v = finals(units, key)
    if not units:
        return "missing"
    if len(v) == 0:
        return "—"
    pct = key == "offset_share"
    show = (lambda x: f"{x:.1%}") if pct else fmt
    part = f" ({len(v)} of {len(units)})" if len(v) < len(units) else ""
    if len(v) == 1:
        return f"{show(v[0])} (one seed){part}"
    lo, hi = t_interval(v)
    return f"{show(v.mean())} [{show(lo)}, {show(hi)}]{part}"


def results_table(study: Study, robot: str) -> list:
    lines = ["| method | n | " + " | ".join(label for _, label in TABLE_COLUMNS) +
             " | pending seeds |", "|---|---|" + "---|" * (len(TABLE_COLUMNS) + 1)]
    pending = study.pending
    for g in study.groups():
        units = study.select(robot, g)
        waiting = [p.split("/")[2][4:] for p in pending if p.startswith(f"{robot}/{g}/")]
        cells = [value_cell(units, key) for key, _ in TABLE_COLUMNS]
        lines.append(f"| {group_label(g)} | {len(units)} | " + " | ".join(cells) +
                     f" | {', '.join(waiting) or '-'} |")
    return lines


def commit_lines(study: Study, robot: str) -> list:
    """The commit of each unit, for the cells (robot x method) whose units differ in commit."""
    out = []
    for g in study.groups():
        units = study.select(robot, g)
        commits = {str(u.summary.get("commit") or "?")[:12] for u in units}
        if len(commits) > 1:
            by = OrderedDict()
            for u in units:
                by.setdefault(str(u.summary.get("commit") or "?")[:12], []).append(u.seed)
            out.append(f"- {group_label(g)}: units differ in commit: " + "; ".join(
                f"seed{'s' if len(s) > 1 else ''} {', '.join(map(str, s))} at `{c}`"
                for c, s in by.items()) + ".")
    return out


def _p(p: float) -> str:
    return f"{p:.3g}" if p is not None and math.isfinite(p) else "-"


def comparison_rows(comps: list) -> list:
    lines = ["| robot | quantity | claim | mean A (n) | mean B (n) | A - B [95% CI] | "
             "relative [95% CI] | margin | Welch p | Holm p | equiv. Holm p | U (p) | "
             "end of budget (not used) | verdict |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in comps:
        rel = {"greater": ">", "at least": ">=", "at most": "<="}.get(c.relation, "vs")
        claim = f"{group_label(c.a)} {rel} {group_label(c.b)}"
        na, nb = len(c.values_a), len(c.values_b)
        ma = fmt(c.values_a.mean()) if na else "-"
        mb = fmt(c.values_b.mean()) if nb else "-"
        if c.welch is not None:
            d = c.welch
            diff = f"{fmt(d.diff)} {fmt_ci(d.diff_ci)}"
            relative = f"{fmt_pct(d.rel)} [{fmt_pct(d.rel_ci[0])}, {fmt_pct(d.rel_ci[1])}]" \
                if c.relative else "n/a (a fraction already)"
            margin = f"+-{fmt(c.margin, 3)}"
            u = f"{c.test.u:g} ({_p(c.test.p)}{', normal' if c.test.method == 'normal' else ''})"
            p = _p(c.p_diff)
        else:
            diff = relative = margin = u = p = "-"
        holms = OrderedDict()
        for fam, (v, why, pd, pe) in c.outcomes.items():
            holms.setdefault((_p(pd), _p(pe)), []).append(fam)
        if len(holms) <= 1:
            hp, he = next(iter(holms), ("-", "-"))
        else:
            hp = " / ".join(f"{k[0]} ({'/'.join(f)})" for k, f in holms.items())
            he = " / ".join(f"{k[1]} ({'/'.join(f)})" for k, f in holms.items())
        verdicts = OrderedDict()
        for fam, (v, why, _, _) in c.outcomes.items():
            verdicts.setdefault((v, why), []).append(fam)
        if len(verdicts) <= 1:
            v, why = next(iter(verdicts), (c.verdict, c.pending))
            verdict = f"**{v}**: {why}"
        else:
            verdict = "; ".join(f"{'/'.join(f)} family: **{v}**: {why}"
                                for (v, why), f in verdicts.items())
        t = c.trend
        trend = "n/a" if t.status == "n/a" else (
            f"{t.status} (slopes per 10% budget: A {fmt(t.slope_a, 3)}, B {fmt(t.slope_b, 3)}"
            + ("; archived max-fitness curve" if c.quantity.startswith("corrected.")
               or ":" in c.quantity else "") + ")")
        label = c.label or QUANTITY_LABELS.get(c.quantity, c.quantity)
        lines.append(f"| {c.robot} | {label} | {claim} | {ma} ({na}) | {mb} ({nb}) | "
                     f"{diff} | {relative} | {margin} | {p} | {hp} | {he} | {u} | {trend} | "
                     f"{verdict} |")
    return lines


def read_notes(path: Optional[str]) -> dict:
    """'## Claim N' sections of a notes file: N -> the section text (heading excluded)."""
    if not path or not os.path.isfile(path):
        return {}
    with open(path) as f:
        text = f.read()
    notes, current, buf = {}, None, []
    for line in text.splitlines():
        m = re.match(r"^##\s+Claim\s+(\d+)\b", line)
        if m or re.match(r"^##\s", line):
            if current is not None:
                notes[current] = "\n".join(buf).strip()
            current, buf = (int(m.group(1)) if m else None), []
            continue
        if current is not None:
            buf.append(line)
    if current is not None:
        notes[current] = "\n".join(buf).strip()
    return notes


def claim_pending(claim: Claim, study: Study, policy: Optional[Study]) -> list:
    """Pending units of the robots and method groups a claim compares (in its scope)."""
    if claim.number == 9:
        return policy.pending if policy is not None else []
    if claim.number == 4:
        return [p for p in study.pending if p.split("/")[1] in ("single", "naive", "mixme")]
    pairs = {(c.robot, g) for c in claim.comparisons for g in (c.a, c.b)}
    pairs |= {(r, g) for r in claim.scope for g in ("single", "naive", "mixme")
              if not any(c.robot == r for c in claim.comparisons)}
    return [p for p in study.pending if tuple(p.split("/")[:2]) in pairs]


def pending_section(study) -> list:
    """The "## Pending units" section of a scaling or gradient report: every pending unit and
    every started, unfinished one ([] when there are none)."""
    if not (study.pending or study.unfinished):
        return []
    L = ["## Pending units", ""]
    if study.pending:
        L.append(f"{len(study.pending)} units have no summary.json yet: "
                 + ", ".join(f"`{p}`" for p in study.pending) + ".")
    if study.unfinished:
        L.append("Started, unfinished: " + ", ".join(f"`{p}`" for p in study.unfinished) + ".")
    return L + [""]


def unit_list(ids: list, limit: int = 12) -> str:
    shown = ", ".join(f"`{p}`" for p in ids[:limit])
    return shown + (f" and {len(ids) - limit} more" if len(ids) > limit else "")


def seed_counts(study: Study) -> list:
    """The number of recorded seeds of every robot x method (or variant) with any."""
    return [len(study.select(r, g)) for r in study.robots() for g in study.groups()
            if study.select(r, g)]


def seed_count(study: Study) -> int:
    """The most seeds of any robot x method recorded (the plan's count before any unit)."""
    ns = seed_counts(study)
    return max(ns) if ns else len(plan_seeds(study.plan))


def seed_range(study: Study) -> str:
    """'3' when every robot x method has 3 recorded seeds, '2-3' when they differ."""
    ns = seed_counts(study)
    if not ns or min(ns) == max(ns):
        return str(seed_count(study))
    return f"{min(ns)}-{max(ns)}"


def verdict_rule_lines(alpha: float, n: int) -> list:
    t = t_ppf(0.95, 2 * n - 2) if n >= 2 else math.nan
    reach = t * math.sqrt(2 / n) if n >= 2 else math.nan
    return [
        "Each claim is quoted from the paper (paper.tex, line numbers) and split into "
        "comparisons (robot x quantity x pair of methods) over the final values of the seeds "
        "of method A and method B. Only the robots the paper's sentence is about count in the "
        "verdict; the study's other robots are shown as *extensions*, decided the same way "
        "but not counted.",
        "",
        f"- **Effect**: A - B with a {CONFIDENCE:.0%} Welch t interval (Welch-Satterthwaite "
        "degrees of freedom) and (A - B) / |B| with a delta-method t interval; intervals of "
        "single means are Student t (n - 1 df). Their coverage at 5 and 10 seeds is checked by "
        "simulation (docs/STUDY.md, `python3 python/mixme_study.py coverage-check`): 95% for "
        "normal data, 92% for strongly skewed data; the percentile bootstrap used before "
        "covered 84% at 5 seeds.",
        "- **Test**: two-sided Welch t test of A - B. The Mann-Whitney U and its p are shown "
        "beside it for reference (at 5 vs 5 seeds its p cannot go below 0.0079, too coarse "
        "for a Holm correction). The test is on A - B alone; the relative interval also "
        "carries the uncertainty of the denominator |B|, so where B's seeds spread widely it "
        "can include 0 while A - B's interval and the test do not.",
        f"- **Multiplicity**: Holm's step-down correction within each claim, over the claim's "
        f"comparisons (the difference tests and the equivalence tests as two families). A "
        f"claim about QD score is decided twice, once on the QD score with its offset "
        f"(the archive's score, every filled cell adding episode length x -min reward per "
        f"step) and once on the raw sum of fitnesses (the paper's definition, QD = sum f), "
        f"each with its own Holm family; where the two verdicts differ the claim's verdict is "
        f"**{DEPENDS}**.",
        f"- **Equal** only by an equivalence test: two one-sided Welch t tests (TOST) within "
        f"+-margin, margin = {EQUIVALENCE_SD:g} pooled seed standard deviation of the two "
        f"methods (per robot and quantity). Why: a difference smaller than one seed's "
        f"spread is below what the paper's figures resolve (they shade +-1 standard deviation "
        f"across runs, so such means lie inside each other's bands), and the margin is in the "
        f"quantity's own unit, so it holds for the offset score, the raw sum, coverage and "
        f"the drops alike. 'Matches or beats' (at least) uses the one-sided non-inferiority "
        f"test at the same margin. Equivalence needs |A - B| + t(0.95) x se < margin; with "
        f"n = {n} seeds per method t x se alone is about {reach:.2f} standard deviations"
        + (", so equivalence cannot be established at this seed count." if reach >= 1 else
           ".") + " The margin is estimated from the same seeds, so the test is approximate; "
        "its simulated size at a true difference of one standard deviation is below 5%.",
        f"- **reproduced**: the claimed direction with Holm p < {alpha:g}; **not reproduced**: "
        f"the opposite direction with Holm p < {alpha:g}, or, where the paper claims a "
        f"difference, established equivalence (TOST Holm p < {alpha:g}); **inconclusive** "
        f"otherwise, and for any comparison with fewer than {MIN_SEEDS} seeds on a side "
        f"(pending units).",
        f"- **End of budget**: the mean curves over the last {END_WINDOW:.0%} of the budget are "
        f"*crossing* (the sign of A - B changes), *converging* (the gap would close within "
        f"another {END_WINDOW:.0%} at its linear rate) or *stable*; it is reported per "
        f"comparison and never changes a verdict.",
        "- A claim is reproduced when all its comparisons are, not reproduced when any is, "
        "inconclusive otherwise (claims 4, 8 and 9 state their own rule).",
    ]


def power_line(study: Study, claims: list, alpha: float) -> str:
    n = seed_count(study)
    if n < 2:
        return ""
    sizes = sorted({sum(1 for x in family_members(c.comparisons, f) if not x.pending)
                    for c in claims if c.comparisons for f in c.families(c.comparisons)} - {0})
    first = "; ".join(f"m = {m}: {t_power(POWER_EFFECT, n, alpha / m):.2f}" for m in sizes)
    fewer = ("" if seed_range(study) == str(n) else
             f"recorded seeds per robot and method: {seed_range(study)}, the power is for the "
             f"most; ")
    return (f"Power per comparison with n = {n} seeds per method ({fewer}two-sided t test, "
            f"normal data, true standardised effect d = {POWER_EFFECT:g}): "
            f"{t_power(POWER_EFFECT, n, alpha):.2f} at alpha = {alpha:g} (Holm's last step); "
            f"at Holm's first step alpha / m for the claims' family sizes m: {first}. With 10 "
            f"seeds: {t_power(POWER_EFFECT, 10, alpha):.2f} at alpha = {alpha:g}. A claim that "
            f"needs every one of m comparisons to be significant has at most the product of "
            f"their powers: an 'inconclusive' claim is what this seed count usually gives even "
            f"when the paper is right.")


def robot_tables(study: Study, robots: list, heading: str) -> list:
    """A `heading` "<robot> (<n> agents)" and its final-results table per robot."""
    L = []
    for robot in robots:
        agents = study.agents(robot)
        L += [f"{heading} {robot}" + (f" ({agents} agents)" if agents else ""), "",
              *results_table(study, robot), ""]
        commits = commit_lines(study, robot)
        if commits:
            L += commits + [""]
    return L


def prefix_duplicates(policy: Study, main: Optional[Study]) -> list:
    """Policy-size units whose metrics.csv repeats the first rows of a main-study unit of the
    same robot, method and seed bit for bit (the same run cut short: not independent data)."""
    if main is None or main is policy:
        return []
    out = []
    for u in policy.units:
        for m in main.select(u.robot, u.method):
            if m.seed != u.seed or len(m.metrics) < len(u.metrics):
                continue
            cols = [c for c in ("qd_score", "coverage", "max_fitness")]
            if np.array_equal(m.metrics[cols].to_numpy()[:len(u.metrics)],
                              u.metrics[cols].to_numpy()):
                out.append((u.unit_id, m.unit_id, len(u.metrics)))
    return out


def protocol_budget_lines(studies: list) -> list:
    """The cost of the studies under the paper's protocol (the rerun and its follow-ups)
    against the budget they share (RERUN_BUDGET_CORE_HOURS): measured plus estimated."""
    ours = [s for s in studies if protocol_of(s) == "per_slot"]
    if not ours:
        return []
    measured = sum(unit_core_seconds(s.units) for s in ours)
    estimates = [pending_estimate(s) for s in ours]
    est = sum(e for e, _ in estimates)
    unknown = sum(u for _, u in estimates)
    pending = sum(len(s.pending) for s in ours)
    names = ", ".join(f"`{s.name}`" for s in ours)
    line = (f"Under the paper's protocol ({names}): **{hours(measured)}** core-hours measured "
            f"for {sum(len(s.units) for s in ours)} units")
    if pending:
        line += (f", about {hours(est)} more for {pending - unknown} of the {pending} pending "
                 f"units (estimated as above)"
                 + (f", {unknown} with no finished unit to estimate from" if unknown else ""))
    line += (f": about {hours(measured + est)} core-hours in all"
             + (" without those" if unknown else "")
             + f", of the {RERUN_BUDGET_CORE_HOURS:g} these studies may spend (issue 20, "
               f"docs/STUDY.md).")
    return [line, ""]


def protocol_of(study: Study) -> str:
    """'per_slot' (the paper's: reset states drawn once per batch slot, reused) or
    'per_episode' (a fresh state per episode): the units' summary.json reset_states (absent:
    per_episode), else the plan's set.reset_states; 'mixed' when the units differ."""
    found = {str(u.summary.get("reset_states") or "per_episode") for u in study.units}
    if len(found) > 1:
        return "mixed"
    if found:
        return found.pop()
    s = study.plan.get("set") if isinstance(study.plan.get("set"), dict) else {}
    return str(s.get("reset_states") or "per_episode")


PROTOCOL_LABELS = {"per_slot": "the paper's evaluation protocol (reset states drawn once per "
                               "batch slot and reused every iteration)",
                   "per_episode": "fresh reset per episode (a new initial state for every "
                                  "evaluation)",
                   "mixed": "mixed (units differ in reset_states)"}


def offset_line(study: Study) -> str:
    """The QD offset per filled cell per robot: summary.json qd_offset, else derived as
    (qd_score - qd_score_raw) / num_elites."""
    per = {}
    for u in study.units:
        s = u.summary
        v = s.get("qd_offset")
        if not isinstance(v, (int, float)) and s.get("num_elites") and \
                isinstance(s.get("qd_score_raw"), (int, float)):
            v = (s["qd_score"] - s["qd_score_raw"]) / s["num_elites"]
        if isinstance(v, (int, float)):
            per.setdefault(u.robot, set()).add(round(float(v), 6))
    if not per:
        return ""
    return ("- QD offset per filled cell (summary.json qd_offset, else (qd_score - "
            "qd_score_raw) / num_elites): " + "; ".join(
                f"{r} {', '.join(fmt(v) for v in sorted(vs))}" for r, vs in per.items()) + ".")


def corrected_line(study: Study) -> str:
    """Which units have corrected metrics and the K (episodes per elite) each robot got."""
    have = [u for u in study.units if u.summary.get("corrected")]
    if not have:
        return ("- Corrected metrics: none recorded (max fitness is the archived value, the "
                "best single noisy episode; claims about max fitness use it).")
    per_robot = OrderedDict()
    for u in sorted(have, key=lambda u: u.robot):
        per_robot.setdefault(u.robot, set()).add(int(u.summary["corrected"]["episodes"]))
    shown = ", ".join(f"{r} {min(k)}" + (f"-{max(k)}" if len(k) > 1 else "")
                      for r, k in per_robot.items())
    single = [r for r, k in per_robot.items() if 1 in k]
    note = (f" K = 1 ({', '.join(single)}) is one fresh re-evaluation per elite, not a median: "
            f"its corrected QD is biased low (3% below K >= 2 on the first Hopper unit, "
            f"docs/STUDY.md \"choosing K\") and its corrected max fitness is the best of "
            f"single episodes.") if single else ""
    shares = [(u.core_seconds("correct") / u.core_seconds("train"), u.unit_id) for u in have
              if u.core_seconds("train") > 0]
    cost = ""
    if shares:
        top, where = max(shares)
        cost = (f" Their cost against the unit's training (core_seconds correct / train): "
                f"{np.mean([x for x, _ in shares]):.0%} on average, at most {top:.0%} "
                f"(`{where}`).")
    return (f"- Corrected metrics (every elite re-evaluated K times, re-inserted with its "
            f"median fitness and mean descriptor into an empty archive of the same cells): "
            f"{len(have)} of {len(study.units)} units; K per robot (summary.json "
            f"corrected.episodes): {shown}.{cost}{note}")


def claim_sections(claims: list, study: Study, policy: Optional[Study], notes: dict,
                   heading: str = "###") -> list:
    L = []
    waiting = {c.number: claim_pending(c, study, policy) for c in claims}
    for c in claims:
        L += [f"{heading} Claim {c.number}: {c.verdict}", "",
              f"> {c.quote} ({PAPER} {c.lines})", "",
              f"{c.text} Figure: {c.figure}. {c.scope_note}", ""]
        if len(c.by_version) > 1:
            L += ["Verdict per QD definition: " + "; ".join(
                f"{VERSION_LABELS[k]}: {v}" for k, v in c.by_version.items()) + ".", ""]
        if waiting[c.number]:
            L += [f"Provisional: {len(waiting[c.number])} units this claim needs are pending "
                  f"({unit_list(waiting[c.number])}).", ""]
        if c.rule:
            L += [f"Rule: {c.rule}", ""]
        if c.comparisons:
            fams = [f"{len([x for x in family_members(c.comparisons, f) if not x.pending])} "
                    f"({VERSION_LABELS[f]})" for f in c.families(c.comparisons)]
            L += [f"Comparisons in the verdict (Holm family size: {', '.join(fams)}):", "",
                  *comparison_rows(c.comparisons), ""]
        elif c.number != 4:
            L += [f"No comparison could be made.{c.note}", ""]
        if c.comparisons and c.note:
            L += [c.note.strip(), ""]
        if c.extra:
            L += c.extra + [""]
        if c.extensions:
            L += ["Extensions (robots outside the sentence's scope; not counted, Holm within "
                  "the extensions): " + (f"they would give **{c.extension_verdict}**."
                                         if c.extension_verdict else ""), "",
                  *comparison_rows(c.extensions), ""]
        nearest = sorted({x.label for x in c.comparisons + c.extensions
                          if "no f(1) recorded" in x.label})
        if nearest:
            L += ["No f(1) recorded: the generalisation grid of these units has no multiplier "
                  "1.0, so the drop is measured from the nearest multiplier (0.75 for "
                  "gravity), not from the unperturbed f(1) of the paper's protocol.", ""]
        changing = [x for x in c.comparisons if x.trend.status in ("crossing", "converging")]
        if c.comparisons:
            L += [("End of budget (reported, not used in the verdict): " + (
                f"every ordering is stable over the last {END_WINDOW:.0%} of the budget."
                if not changing else "still changing on " + "; ".join(
                    f"{x.robot} {x.label or QUANTITY_LABELS.get(x.quantity, x.quantity)}, "
                    f"{group_label(x.a)} vs {group_label(x.b)} "
                    f"({x.trend.status}: {x.trend.detail})" for x in changing) + ".")), ""]
        if c.number in notes:
            L += [f"Notes (studies/{study.name}-notes.md):", "", notes[c.number], ""]
    return L


def claim_table(claims: list, study: Study, policy: Optional[Study]) -> list:
    L = ["| claim | paper | verdict | pending units it needs | figure |", "|---|---|---|---|---|"]
    for c in claims:
        L.append(f"| {c.number}. {c.text} | {PAPER} {c.lines} | **{c.verdict}** | "
                 f"{len(claim_pending(c, study, policy))} | {c.figure} |")
    return L


def study_header_lines(study: Study) -> list:
    return [*plan_summary_lines(study),
            f"- Evaluation protocol: {PROTOCOL_LABELS.get(protocol_of(study), protocol_of(study))}"
            f" (summary.json `reset_states`; absent means per episode).",
            *([offset_line(study)] if offset_line(study) else []),
            corrected_line(study)]


def render_report(study: Study, policy: Optional[Study], figures: dict, out_path: str,
                  command: str, notes: dict, deviations: Optional[str],
                  alpha: float = ALPHA, variant: Optional[Study] = None,
                  variant_policy: Optional[Study] = None, variant_notes: Optional[dict] = None,
                  variant_deviations: Optional[str] = None,
                  budget_points: Sequence = ()) -> str:
    """budget_points: (study, budget_ratios) of the main study's budget points."""
    claims = build_claims(study, policy, alpha)
    out_dir = os.path.dirname(os.path.abspath(out_path))

    def link(name: str) -> str:
        path = figures.get(name)
        if not path:
            return ""
        rel = os.path.relpath(path, out_dir).replace(os.sep, "/")
        return f"![{name}]({rel})"

    plan_file = PLAN_FILE.format(plan=study.name)
    policies = []
    for p in (policy, variant_policy):
        if p is not None and p is not study and not any(p is q for q in policies):
            policies.append(p)
    example_unit = next(iter(study.pending + study.expected + [u.unit_id for u in study.units]),
                        "ant/mixme/seed3")
    points = [b for b, _ in budget_points]
    everything = [study] + ([variant] if variant else []) + policies + points
    latest = max((str(u.summary.get("finished_utc") or "") for s in everything
                  for u in s.units), default="")
    commits = sorted({str(u.summary["commit"]) for u in study.units if u.summary.get("commit")})
    done, expected = len(study.units), len(study.expected)
    L = [f"# Mix-ME study results: {study.name}", "",
         f"Generated from the recorded files alone by `{command}`."
         + (f" Data as of the last finished unit, {latest}." if latest else ""),
         f"Finished units: {done}" + (f" of {expected} the plan lists" if expected else "")
         + (f"; pending: {len(study.pending)}" if study.pending else "") + "."
         + (f" Commits: {', '.join(c[:12] for c in commits)}." if commits else ""), ""]
    if variant:
        main_p, var_p = protocol_of(study), protocol_of(variant)
        L += [f"Main study: `{study.name}`, {PROTOCOL_LABELS.get(main_p, main_p)}. "
              f"Variant: `{variant.name}`, {PROTOCOL_LABELS.get(var_p, var_p)}"
              f" ({len(variant.units)} of {len(variant.expected)} units); its verdicts are "
              f"shown beside the main ones (\"Verdicts under both protocols\") and in full at "
              f"the end.", ""]
    L += ["## How to rerun", "",
          *rerun_lines(plan_file, example_unit, "<robot>/<method>[-<variant>]/seed<k>", command, [
              *([f"{RUN_STUDY.format(plan_file=PLAN_FILE.format(plan=variant.name))}   # the "
                 f"variant study"] if variant else []),
              *[f"{RUN_STUDY.format(plan_file=PLAN_FILE.format(plan=p.name))}   # the "
                f"policy-size study" for p in policies],
              *[f"{RUN_STUDY.format(plan_file=PLAN_FILE.format(plan=p.name))}   # the "
                f"budget point" for p in points]]),
          "## Protocol and cost", ""]
    L += study_header_lines(study)
    L += ["", *cost_lines(study), ""]
    for p in policies:
        L += [f"Policy-size study `{p.name}`:", "", *study_header_lines(p), "",
              *cost_lines(p), ""]
    if variant:
        L += [f"Variant study `{variant.name}`:", "", *study_header_lines(variant), "",
              *cost_lines(variant), ""]
    for p in points:
        L += [f"Budget point `{p.name}`: its cost and protocol are in its section "
              f"(\"Budget point\"), {hours(unit_core_seconds(p.units))} core-hours so far.", ""]
    total = sum(unit_core_seconds(s.units) for s in everything)
    if len(everything) > 1:
        L += [f"All {len(everything)} studies together: {hours(total)} core-hours "
              f"(training, generalisation and corrected metrics, summary.json core_seconds).",
              ""]
    L += protocol_budget_lines(everything)
    L += plan_text_lines(study)
    pending = study.pending + [x for p in policies for x in p.pending]
    if pending or study.unfinished or study.generalisation_missing:
        L += ["## Pending units", ""]
        if pending:
            L.append(f"{len(pending)} units have no summary.json yet: " +
                     ", ".join(f"`{p}`" for p in pending) + ".")
        if study.unfinished:
            L.append("Started, unfinished: " + ", ".join(f"`{p}`" for p in study.unfinished)
                     + ".")
        if study.generalisation_missing:
            L.append("Finished but without the plan's generalisation CSV: " + ", ".join(
                f"`{u}` ({p})" for u, p in study.generalisation_missing) + ".")
        L.append("")
    table_intro = ("Final values from summary.json; mean over seeds with its 95% Student t "
                   "interval (n - 1 degrees of freedom); n = seeds finished. QD score (offset): "
                   "the archive's score, each filled cell counting its fitness plus the offset "
                   "(episode length x -min reward per step); raw QD: the sum of the elites' "
                   "fitnesses (the paper's QD = sum f); mean elite fitness = raw QD / elites; "
                   "offset share = (QD score - raw QD) / QD score; max fitness archived: the "
                   "best elite's recorded (single-episode) fitness; corrected: after "
                   "re-evaluating every elite (— where the unit has no corrected metrics).")
    L += ["## Final results per robot", "", table_intro, ""]
    L += robot_tables(study, study.robots(), "###")
    for p in policies:
        if not p.units:
            continue
        L += [f"### Policy-size study `{p.name}`", "",
              "Rows are method and hidden units per layer (two layers); same statistics.", ""]
        L += robot_tables(p, [r for r in p.robots() if p.select(r)], "####")
        dups = prefix_duplicates(p, variant if p is variant_policy and variant else study)
        dups += [d for d in prefix_duplicates(p, study) if d not in dups]
        if dups:
            L += [f"Not independent data: {len(dups)} units of this study repeat the first "
                  f"iterations of a main-study unit bit for bit (same robot, method, seed and "
                  f"configuration, a shorter budget): " + ", ".join(
                      f"`{a}` = the first {n} rows of `{b}`'s metrics.csv" for a, b, n in dups[:12])
                  + (f" and {len(dups) - 12} more" if len(dups) > 12 else "") + ".", ""]
    L += ["## Figures", ""]
    for name, caption in (
            ("learning_curves", "Learning curves: rows robots, columns QD score, coverage, max "
                                "fitness; mean over seeds with a 95% Student t band."),
            ("relative_qd", "Final QD score (with offset, and the raw sum of fitnesses) "
                            "relative to SA-ME, robots ordered by number of agents (95% "
                            "delta-method t CI)."),
            ("generalisation", "Generalisation: max of the per-elite median fitness against the "
                               "multiplier, per robot and perturbation; mean with a 95% t band."),
            ("policy_size", "Policy size: final QD score against hidden units per layer, per "
                            "method (95% t CI).")):
        if figures.get(name):
            L += [f"**{name}** — {caption}", "", link(name), ""]
        else:
            L += [f"**{name}** — not drawn (no data yet).", ""]
    n = seed_count(study)
    L += ["## The paper's claims", "", "### Verdict rule", "", *verdict_rule_lines(alpha, n)]
    note = power_line(study, claims, alpha)
    if note:
        L += ["", note]
    L += ["", *claim_table(claims, study, policy), ""]
    vclaims = build_claims(variant, variant_policy, alpha) if variant else None
    if variant:
        L += ["### Verdicts under both protocols", "",
              f"| claim | `{study.name}` ({protocol_of(study).replace('_', ' ')}, "
              f"{seed_range(study)} seeds) | `{variant.name}` "
              f"({protocol_of(variant).replace('_', ' ')}, {seed_range(variant)} seeds) |",
              "|---|---|---|"]
        for c, v in zip(claims, vclaims):
            L.append(f"| {c.number}. {c.text} | {c.verdict} | {v.verdict} |")
        L.append("")
    L += claim_sections(claims, study, policy, notes)
    for p, ratios in budget_points:
        L += budget_section(p, study, ratios, link(f"budget_{p.name}"), alpha)
    L += ["## Deviations the results depend on", ""]
    L += [deviations.strip() if deviations else
          f"No deviations file (studies/{study.name}-deviations.md) was found.", ""]
    if variant:
        L += [f"## Variant: `{variant.name}` ({protocol_of(variant).replace('_', ' ')})", "",
              f"The same report for the variant study: "
              f"{PROTOCOL_LABELS.get(protocol_of(variant), protocol_of(variant))}.", "",
              "### Final results per robot", "", table_intro, ""]
        L += robot_tables(variant, variant.robots(), "####")
        L += ["### Claims", "", *claim_table(vclaims, variant, variant_policy), "",
              "<details><summary>Every comparison of the variant</summary>", ""]
        L += claim_sections(vclaims, variant, variant_policy, variant_notes or {}, "####")
        L += ["</details>", ""]
        if variant_deviations:
            L += [f"### Deviations of `{variant.name}`", "", variant_deviations.strip(), ""]
    return "\n".join(L)
