"""A budget point of the main study (issue 20, item 4): a plan whose units are the main
study's units of some robots with more iterations and nothing else changed (the protocol,
methods, seeds, batch, episode length, network and the plan's other settings are the main
study's). Its question: does any ordering of the methods move with budget?

The two budgets are paired by seed: a unit's change from the main budget to the larger one is
one number per run, and a gap A - B moves with budget when A's changes differ from B's (a Welch
test on the two methods' changes; the runs of different seeds are independent)."""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Optional

import numpy as np

from .claims import max_fitness_key
from .constants import ALPHA, CONFIDENCE, EQUIVALENCE_SD, MIN_SEEDS, PLAN_FILE, POWER_EFFECT
from .curves import Trend
from .groups import colour_of, group_label, group_sort_key
from .stats import best_tost_p, holm, t_interval, t_power
from .units import Study, plan_methods, plan_robots, plan_seeds, plan_variants
from .verdicts import (
    A_HIGHER, B_HIGHER, EQUAL, INCONCLUSIVE, QUANTITY_LABELS, Comparison, finals, measure,
    unit_value)


# the quantities whose ordering is tested (max fitness: corrected where every unit of both
# budgets and both methods records it, else archived)
TESTED = ("qd_score", "qd_score_raw", "coverage", "max_fitness")


# the quantities shown at both budgets (what the score is made of)
SHOWN = ("qd_score", "qd_score_raw", "mean_fitness", "offset_share", "coverage", "max_fitness",
         "corrected.max_fitness", "corrected.qd_score")


# the plan settings that must equal the main study's besides iterations
UNIT_SETTINGS = ("batch_size", "episode_length", "hidden", "reset_states")


PENDING = "pending"


NO_CHANGE = "no change"


NO_TREND = Trend("n/a", math.nan, math.nan, math.nan, "not used")


def _budget_without_iterations(plan: dict, robot: str) -> dict:
    b = (plan.get("budget") or {}).get(robot) or {}
    return {k: v for k, v in b.items() if k != "iterations"} if isinstance(b, dict) else {}


def budget_ratios(point: Study, main: Study) -> Optional[dict]:
    """robot -> (main iterations, point iterations) when `point` is a budget point of `main`
    (same protocol settings, its robots, methods and seeds among main's, every planned unit's
    settings main's but for more iterations), else None."""
    if point is main or plan_variants(point.plan) or plan_variants(main.plan):
        return None
    if not (set(plan_robots(point.plan)) <= set(plan_robots(main.plan))
            and set(plan_methods(point.plan)) <= set(plan_methods(main.plan))
            and set(plan_seeds(point.plan)) <= set(plan_seeds(main.plan))):
        return None
    if (point.plan.get("set") or {}) != (main.plan.get("set") or {}):
        return None
    rows = {(u["robot"], u["method"], int(u["seed"])): u for u in main.plan["units"]}
    out = {}
    for u in point.plan["units"]:
        m = rows.get((u["robot"], u["method"], int(u["seed"])))
        if m is None or any(u.get(k) != m.get(k) for k in UNIT_SETTINGS):
            return None
        if _budget_without_iterations(point.plan, u["robot"]) != \
                _budget_without_iterations(main.plan, u["robot"]):
            return None
        a, b = m.get("iterations"), u.get("iterations")
        if not isinstance(a, int) or not isinstance(b, int) or b <= a:
            return None
        if out.setdefault(u["robot"], (a, b)) != (a, b):
            return None
    return out or None


def budget_label(ratio: tuple) -> str:
    """'4x' for (100, 400); '2.5x' for (100, 250)."""
    k = ratio[1] / ratio[0]
    return f"{k:g}x"


@dataclasses.dataclass
class Movement:
    """One robot, quantity and pair A, B at both budgets."""
    robot: str
    quantity: str               # TESTED key ("max_fitness" may be decided on corrected)
    key: str                    # the summary value used
    a: str
    b: str
    at_main: Comparison         # A vs B on the main study's units (the point's seeds)
    at_point: Comparison        # A vs B on the budget point's units
    change: Comparison          # A's per-seed changes vs B's
    ready: bool                 # every planned unit of A and B at both budgets recorded
    outcomes: dict = dataclasses.field(default_factory=dict)   # "main", "point", "change"
    # -> (outcome, Holm p, equivalence Holm p)
    verdict: str = PENDING
    detail: str = ""


def _direction(c: Comparison, pd: float, pe: float, alpha: float) -> str:
    if c.welch is None:
        return PENDING
    if pd < alpha and c.welch.diff != 0:
        return A_HIGHER if c.welch.diff > 0 else B_HIGHER
    if pe < alpha:
        return EQUAL
    return INCONCLUSIVE


def changes(point_units: list, main_units: list, key: str) -> np.ndarray:
    """Per seed recorded at both budgets (seed order): the point's value minus the main's."""
    at_main = {u.seed: unit_value(u, key) for u in main_units}
    out = [unit_value(u, key) - at_main[u.seed] for u in point_units if u.seed in at_main]
    v = np.array(out, dtype=float)
    return v[np.isfinite(v)]


def method_pairs(methods: list) -> list:
    """(A, B) with A the later method of METHOD_ORDER: naive vs single, mixme vs single, mixme
    vs naive."""
    ordered = sorted(methods, key=group_sort_key)
    return [(b, a) for a, b in itertools.combinations(ordered, 2)]


def main_units(main: Study, point: Study, robot: str, method: str) -> list:
    seeds = set(plan_seeds(point.plan))
    return [u for u in main.select(robot, method) if u.seed in seeds]


def _waiting(study: Study, robot: str, methods: tuple, seeds: set) -> list:
    return [p for p in study.pending if p.split("/")[0] == robot and p.split("/")[1] in methods
            and int(p.split("/")[2][4:]) in seeds]


def movements(point: Study, main: Study, alpha: float = ALPHA) -> list:
    """Every robot x tested quantity x pair, decided: Holm within each of the three families
    (the ordering at the main budget, at the point's budget, and the change of the gap), each
    over the robot's quantities x pairs; a comparison not yet ready keeps its place with
    p = 1."""
    seeds = set(plan_seeds(point.plan))
    out = []
    for robot in plan_robots(point.plan):
        for a, b in method_pairs(plan_methods(point.plan)):
            pa, pb = point.select(robot, a), point.select(robot, b)
            ma, mb = main_units(main, point, robot, a), main_units(main, point, robot, b)
            ready = not _waiting(point, robot, (a, b), seeds) and \
                not _waiting(main, robot, (a, b), seeds)
            for q in TESTED:
                key = max_fitness_key(pa + pb, ma + mb) if q == "max_fitness" else q
                label = QUANTITY_LABELS.get(key, key)
                at_main = measure(Comparison(robot, key, a, b, "direction", finals(ma, key),
                                             finals(mb, key), NO_TREND, label=label))
                at_point = measure(Comparison(robot, key, a, b, "direction", finals(pa, key),
                                              finals(pb, key), NO_TREND, label=label))
                change = measure(Comparison(robot, key, a, b, "direction",
                                            changes(pa, ma, key), changes(pb, mb, key),
                                            NO_TREND, relative=False,
                                            label=f"change of {label}"))
                out.append(Movement(robot, q, key, a, b, at_main, at_point, change, ready))
    for robot in plan_robots(point.plan):
        members = [m for m in out if m.robot == robot]
        for family in ("main", "point", "change"):
            comps = [getattr(m, {"main": "at_main", "point": "at_point",
                                 "change": "change"}[family]) for m in members]
            usable = [m.ready and c.welch is not None for m, c in zip(members, comps)]
            pd = holm([c.p_diff if ok else 1.0 for c, ok in zip(comps, usable)])
            pe = holm([c.p_eq if ok and math.isfinite(c.p_eq) else 1.0
                       for c, ok in zip(comps, usable)])
            for m, c, ok, d, e in zip(members, comps, usable, pd, pe):
                m.outcomes[family] = ((_direction(c, d, e, alpha) if ok else PENDING), d, e)
    for m in out:
        m.verdict, m.detail = _verdict(m)
    return out


def _side(outcome: str, m: Movement) -> str:
    return {A_HIGHER: f"{group_label(m.a)} higher", B_HIGHER: f"{group_label(m.b)} higher",
            EQUAL: "equal", INCONCLUSIVE: "no significant order"}.get(outcome, outcome)


def _verdict(m: Movement) -> tuple:
    o1, o2, og = (m.outcomes[f][0] for f in ("main", "point", "change"))
    if PENDING in (o1, o2, og):
        return PENDING, ""
    orders = f"{_side(o1, m)} at the main budget, {_side(o2, m)} at the larger one"
    if {o1, o2} == {A_HIGHER, B_HIGHER}:
        return "reverses", orders
    if og in (A_HIGHER, B_HIGHER):
        gains = group_label(m.a if og == A_HIGHER else m.b)
        if o1 == o2:
            gap = m.at_main.welch.diff
            wider = (gap > 0) == (og == A_HIGHER)
            return (f"gap {'widens' if wider else 'narrows'}",
                    f"{gains} gains more; the order holds ({orders})")
        return "moves", f"{gains} gains more ({orders})"
    if og == EQUAL:
        return NO_CHANGE, f"equal changes within the margin ({orders})"
    return INCONCLUSIVE, orders


# ---------------------------------------------------------------- the report section


def _fmt(v: float) -> str:
    if v is None or not math.isfinite(v):
        return "-"
    return f"{v:.0f}" if abs(v) >= 1e4 else f"{v:.4g}"


def _pct(v: float) -> str:
    return f"{v:.1%}" if math.isfinite(v) else "-"


def _p(p: float) -> str:
    return f"{p:.3g}" if p is not None and math.isfinite(p) else "-"


def value_cell(v: np.ndarray, pct: bool = False) -> str:
    show = _pct if pct else _fmt
    if len(v) == 0:
        return "—"
    if len(v) == 1:
        return f"{show(v[0])} (n = 1)"
    lo, hi = t_interval(v)
    return f"{show(v.mean())} [{show(lo)}, {show(hi)}] (n = {len(v)})"


def prefix_check(point: Study, main: Study) -> tuple:
    """(continuing, compared, differing ids): point units whose metrics rows at the main unit's
    iterations equal the main unit's rows (QD score, coverage, max fitness, evaluations)."""
    cols = ["evaluations", "qd_score", "coverage", "max_fitness"]
    same, compared, differ = 0, 0, []
    for u in point.units:
        m = next((x for x in main.select(u.robot, u.method) if x.seed == u.seed), None)
        if m is None:
            continue
        compared += 1
        last = float(m.metrics["iteration"].iloc[-1])
        pm = u.metrics[u.metrics["iteration"] <= last].set_index("iteration")
        mm = m.metrics.set_index("iteration")
        common = [i for i in pm.index if i in mm.index]
        if len(common) >= 2 and np.array_equal(pm.loc[common, cols].to_numpy(),
                                               mm.loc[common, cols].to_numpy()):
            same += 1
        else:
            differ.append(u.unit_id)
    return same, compared, differ


def rule_lines(point: Study, alpha: float, m: int) -> list:
    n = len(plan_seeds(point.plan))
    return [
        "Each comparison is a robot, a quantity and a pair of methods A, B over the final values "
        "of the seeds. Three tests per comparison, each a two-sided Welch t test: A vs B at the "
        "main study's budget (its units of the same seeds), A vs B at the larger budget, and "
        "**the change of the gap**: A's per-seed changes (value at the larger budget minus the "
        "same seed's value at the main budget) against B's. The third is the test of the "
        "question; the orderings at each budget are shown beside it (a difference significant "
        "at one budget and not at the other is not by itself a change).",
        "",
        f"- **Multiplicity**: Holm's correction within each of the three families, over the "
        f"robot's {len(TESTED)} quantities x {len(method_pairs(plan_methods(point.plan)))} "
        f"pairs: m = {m} per family; the difference and the equivalence tests apart. A "
        f"comparison whose units are not all recorded keeps its place with p = 1, so a "
        f"decision made on a partial study stands.",
        f"- **Equal** (and *no change*) only by TOST within +-{EQUIVALENCE_SD:g} pooled seed "
        f"standard deviation, the margin of the claims above and for their reasons.",
        "- **Verdicts**: *reverses*: opposite significant orders at the two budgets; *moves*: "
        "the change of the gap is significant and the orders at the two budgets differ; *gap "
        "widens* / *gap narrows*: the change is significant and the order is the same at both "
        "budgets; *no change*: equal changes (TOST); *inconclusive* otherwise; *pending* while "
        "a unit of A or B at either budget is missing.",
        f"- Power per test at n = {n} seeds per method (d = {POWER_EFFECT:g}, normal data): "
        f"{t_power(POWER_EFFECT, n, alpha):.2f} at alpha = {alpha:g}, "
        f"{t_power(POWER_EFFECT, n, alpha / m):.2f} at alpha / m.",
        tost_reach_line(n, alpha, m),
    ]


def tost_reach_line(n: int, alpha: float, m: int) -> str:
    best = best_tost_p(n)
    if best < alpha / m:
        return (f"- *No change* is reachable at n = {n}: an equal change gives a TOST p as low "
                f"as {best:.3g}, below Holm's first threshold alpha / m = {alpha / m:.3g}.")
    return (f"- *No change* cannot be established at n = {n} seeds: even an observed change of "
            f"exactly zero gives a TOST p of {best:.3g} (t = 1 / sqrt(2 / n) at the margin of "
            f"one SD), above Holm's first threshold alpha / m = {alpha / m:.3g}, and Holm "
            f"stops at its first non-rejection. So the answer can be *yes* (an ordering moves) "
            f"or *inconclusive*, never *no*, at this seed count.")


def values_rows(point: Study, main: Study, robot: str, label: str) -> list:
    L = [f"| quantity | method | main budget | {label} | change (paired by seed) |",
         "|---|---|---|---|---|"]
    for key in SHOWN:
        for g in sorted(plan_methods(point.plan), key=group_sort_key):
            pu, mu = point.select(robot, g), main_units(main, point, robot, g)
            pct = key == "offset_share"
            L.append(f"| {QUANTITY_LABELS.get(key, key)} | {group_label(g)} | "
                     f"{value_cell(finals(mu, key), pct)} | "
                     f"{value_cell(finals(pu, key), pct)} | "
                     f"{value_cell(changes(pu, mu, key), pct)} |")
    return L


def _diff(c: Comparison) -> str:
    if c.welch is None:
        return "-"
    lo, hi = c.welch.diff_ci
    return f"{_fmt(c.welch.diff)} [{_fmt(lo)}, {_fmt(hi)}]"


def _order_cell(c: Comparison, outcome: tuple, m: Movement) -> str:
    if outcome[0] == PENDING:
        return f"{_diff(c)} (pending)"
    return f"{_diff(c)} ({_side(outcome[0], m)}, Holm p {_p(outcome[1])})"


def movement_rows(ms: list) -> list:
    L = ["| quantity | A vs B | A - B, main budget | A - B, larger budget | "
         "change of A - B [95% CI] | margin | Welch p | Holm p | TOST Holm p | verdict |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for m in ms:
        o = m.outcomes
        g = m.change
        L.append(f"| {QUANTITY_LABELS.get(m.key, m.key)} | {group_label(m.a)} vs "
                 f"{group_label(m.b)} | {_order_cell(m.at_main, o['main'], m)} | "
                 f"{_order_cell(m.at_point, o['point'], m)} | {_diff(g)} | "
                 f"{('+-' + _fmt(g.margin)) if g.welch is not None else '-'} | "
                 f"{_p(g.p_diff)} | {_p(o['change'][1])} | {_p(o['change'][2])} | "
                 f"**{m.verdict}**" + (f": {m.detail}" if m.detail else "") + " |")
    return L


def answer_line(ms: list) -> str:
    verdicts = [m.verdict for m in ms]
    moved = [m for m in ms if m.verdict in ("reverses", "moves")]
    gaps = [m for m in ms if m.verdict.startswith("gap ")]
    so_far = "So far" if PENDING in verdicts else "Answer"

    def named(xs):
        return "; ".join(f"{QUANTITY_LABELS.get(m.key, m.key)}, {group_label(m.a)} vs "
                         f"{group_label(m.b)} ({m.verdict})" for m in xs)
    if moved:
        return f"{so_far}: **yes**, an ordering moves with budget: {named(moved)}."
    if gaps and all(v in ("gap widens", "gap narrows", NO_CHANGE) for v in verdicts):
        rest = len(verdicts) - len(gaps)
        return (f"{so_far}: **no ordering moves**: every order is the same at both budgets; "
                f"gaps that change: {named(gaps)}"
                + (f"; the other {rest} change equally (TOST)" if rest else "") + ".")
    if verdicts and all(v == NO_CHANGE for v in verdicts):
        return f"{so_far}: **no**: every gap changes equally with budget (TOST)."
    counts = {v: verdicts.count(v) for v in dict.fromkeys(verdicts)}
    return (f"{so_far}: **inconclusive**: no ordering is shown to move and not every gap is "
            f"shown unchanged ({', '.join(f'{n} {v}' for v, n in counts.items())}"
            + (f"; gaps that change: {named(gaps)}" if gaps else "") + ").")


def figure_budget(point: Study, main: Study, out_dir: str, ratios: dict) -> list:
    """The point's learning curves against evaluations, the main budget marked."""
    from .figures import _save, plot_mean_band, plt, style_curve_axes
    robots = [r for r in plan_robots(point.plan) if point.select(r)]
    if not robots:
        return []
    metrics = [("qd_score", "QD score"), ("qd_score_raw", "raw QD (sum of f)"),
               ("coverage", "coverage"), ("max_fitness", "max fitness (archived)")]
    fig, axes = plt.subplots(len(robots), len(metrics), squeeze=False,
                             figsize=(4.2 * len(metrics), 3.1 * len(robots)))
    groups = sorted(plan_methods(point.plan), key=group_sort_key)
    for row, robot in enumerate(robots):
        mains = [u for g in groups for u in main_units(main, point, robot, g)]
        at = float(np.median([u.metrics["evaluations"].iloc[-1] for u in mains])) \
            if mains else None
        for col, (metric, label) in enumerate(metrics):
            ax = axes[row][col]
            for g in groups:
                units = [u for u in point.select(robot, g) if metric in u.metrics.columns]
                if not units:
                    continue
                plot_mean_band(ax, units, "evaluations", metric, colour_of(g, groups),
                               group_label(g))
            if at is not None:
                ax.axvline(at, color="k", ls="--", lw=0.8,
                           label="main budget" if col == 0 else None)
            style_curve_axes(ax, f"{robot} at {budget_label(ratios[robot])}: {label}",
                             "evaluations", label)
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, f"budget_{point.name}", "study-budget")


def budget_section(point: Study, main: Study, ratios: dict, figure_link: str,
                   alpha: float = ALPHA) -> list:
    """The section of RESULTS.md for one budget point."""
    from .report import cost_lines, study_header_lines, unit_list
    robots = ", ".join(f"{r} at {budget_label(ratios[r])} ({ratios[r][0]} -> {ratios[r][1]} "
                       f"iterations)" for r in plan_robots(point.plan))
    ms = movements(point, main, alpha)
    m = len(TESTED) * len(method_pairs(plan_methods(point.plan)))
    L = [f"## Budget point: {robots}", "",
         f"Plan [{PLAN_FILE.format(plan=point.name)}](" + PLAN_FILE.format(plan=point.name)
         + f"), the first follow-up of the `{main.name}` rerun (issue 20, item 4): its units "
         f"are `{main.name}`'s of the same robot, method and seed with more iterations and "
         f"nothing else changed. The question: **does any ordering of the methods move with "
         f"budget?** Not a claim of the paper (it reports one budget per robot); an "
         f"extension, decided by the rule below.", "",
         f"Finished units: {len(point.units)} of {len(point.expected)}"
         + (f"; pending: {len(point.pending)}" if point.pending else "") + ".", "",
         *study_header_lines(point), "", *cost_lines(point), ""]
    same, compared, differ = prefix_check(point, main)
    if compared:
        L += [f"Continuation check: {same} of {compared} units with a recorded `{main.name}` "
              f"unit of the same method and seed repeat its metrics rows (evaluations, QD "
              f"score, coverage, max fitness) at every iteration both record, to the last "
              f"digit: the larger budget continues the same runs"
              + (f"; they differ for {', '.join(f'`{d}`' for d in differ)}" if differ else "")
              + ".", ""]
    L += ["### Rule", "", *rule_lines(point, alpha, m), ""]
    for robot in plan_robots(point.plan):
        rm = [x for x in ms if x.robot == robot]
        label = budget_label(ratios[robot])
        L += [f"### {robot}: the values at both budgets", "",
              f"Mean over seeds with its {CONFIDENCE:.0%} Student t interval; the change is "
              f"per seed, {label} value minus the same seed's main-budget value (seeds at "
              f"both budgets only).", "", *values_rows(point, main, robot, label), "",
              f"### {robot}: does an ordering move?", "", answer_line(rm), "",
              *movement_rows(rm), ""]
        if any(x.verdict == PENDING for x in rm):
            L += [f"Pending: {unit_list(point.pending, 6) if point.pending else 'main-study units'}"
                  f" (a comparison is decided once every seed of both methods is recorded at "
                  f"both budgets, at least {MIN_SEEDS} each).", ""]
    L += [figure_link or ("Figure: not drawn (no PNG written)." if point.units else
                          "Figure: not drawn (no unit recorded yet)."), ""]
    return L
