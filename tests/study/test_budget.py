#!/usr/bin/python3
"""Checks the budget point of the main report (python/mixme_study/budget.py, RESULTS.md's
"Budget point" section) on synthetic results folders: a plan that repeats the main study's
units with more iterations is recognised as its budget point (and one that changes anything
else is not), its units are checked to continue the main units, and the question "does any
ordering move with budget?" is decided by the change of each gap, paired by seed: a reversal,
a widening gap, equal changes (with enough seeds for TOST to reach), pending units. Every test
writes only into its own pytest tmp_path. Run with Debian's python:

    PYTHONPATH=python /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/study/test_budget.py
"""

import json
import os

import numpy as np
import pytest

import make_study as ms
from test_study import section, written_report
from mixme_study.budget import budget_ratios, movements, tost_reach_line
from mixme_study.claims import metric_comparison
from mixme_study.report import cost_lines, hours, protocol_budget_lines
from mixme_study.stats import best_tost_p
from mixme_study.units import read_study

METHODS = ["single", "naive", "mixme"]
MAIN_IT = 40
POINT_IT = 160


def plan(name, iterations, seeds, batch=ms.BATCH, reset="per_slot"):
    return {"name": name, "description": f"synthetic {name}", "robots": ["ant"],
            "methods": METHODS, "seeds": seeds, "base": "../configs/paper/{robot}-{method}.yaml",
            "set": {"checkpoint_every": 10, "reset_states": reset},
            "budget": {"ant": {"iterations": iterations, "batch_size": batch,
                               "episode_length": ms.EPISODE}},
            "correction": {"episodes": 8, "max_step_share": 0.45}}


def curve(final_main, final_point, iterations):
    """Rows 0..iterations: final_main * shape(i / MAIN_IT) up to MAIN_IT, then linear to
    final_point: a longer run continues the shorter one row for row."""
    i = np.arange(iterations + 1, dtype=float)
    head = final_main * ms.shape("saturating", np.minimum(i, MAIN_IT) / MAIN_IT)
    tail = final_main + (final_point - final_main) * (i - MAIN_IT) / max(POINT_IT - MAIN_IT, 1)
    return np.where(i <= MAIN_IT, head, tail)


def metrics_text(values_main, values_point, iterations):
    """A metrics.csv of the make_study columns; values_*: column -> final value."""
    cols = {k: curve(values_main[k], values_point[k], iterations)
            for k in ("qd_score", "qd_score_raw", "coverage", "max_fitness")}
    rows = [",".join(ms.COLUMNS)]
    for i in range(iterations + 1):
        row = [i, (i + 1) * ms.BATCH, (i + 1) * ms.BATCH * ms.EPISODE, 0.5 * i,
               cols["qd_score"][i], cols["qd_score_raw"][i], cols["coverage"][i],
               cols["max_fitness"][i], cols["max_fitness"][i] / 2,
               int(ms.CELLS * cols["coverage"][i]), ms.BATCH, 0, 0, 1, 0, 0, 1]
        rows.append(",".join(f"{v:.10g}" for v in row))
    return "\n".join(rows) + "\n"


def write_pair(root_main, root_point, values, seeds, skip=()):
    """values(method, seed, budget) -> {qd_score, qd_score_raw, coverage, max_fitness,
    corrected_max}: the main study (MAIN_IT iterations) and its budget point (POINT_IT)."""
    ms.write_plan_files(_mk(root_main), plan("main", MAIN_IT, seeds))
    ms.write_plan_files(_mk(root_point), plan("main-4x", POINT_IT, seeds))
    for method in METHODS:
        for seed in seeds:
            v1, v4 = values(method, seed, "main"), values(method, seed, "point")
            for root, name, v, its in ((root_main, "main", v1, MAIN_IT),
                                       (root_point, "main-4x", v4, POINT_IT)):
                if (name, method, seed) in skip:
                    continue
                ms.write_unit(root, "ant", method, seed, plan=name,
                              agents=1 if method == "single" else 4, qd=v["qd_score"],
                              coverage=v["coverage"], max_fitness=v["max_fitness"],
                              metrics_text=metrics_text(v1, v4, its),
                              core=(60.0 * its / MAIN_IT, 0.0),
                              summary_extra={
                                  "qd_score_raw": v["qd_score_raw"], "iterations": its,
                                  "reset_states": "per_slot",
                                  "core_seconds": {"train": 60.0 * its / MAIN_IT,
                                                   "generalise": 0.0, "correct": 10.0},
                                  "corrected": {"episodes": 8, "max_fitness": v["corrected_max"],
                                                "qd_score": 0.6 * v["qd_score"],
                                                "coverage": 0.8 * v["coverage"]}})


def _mk(root):
    os.makedirs(root, exist_ok=True)
    return root


def values_from(final, spread=0.01):
    """final(method, budget) -> (qd, coverage, max fitness): the seed's values with a
    deterministic per-seed jitter of `spread` (relative)."""
    def values(method, seed, budget):
        qd, cov, fit = final(method, budget)
        j = 1 + spread * np.sin(seed * 1.7 + METHODS.index(method) + (budget == "point"))
        return {"qd_score": qd * j, "qd_score_raw": 0.5 * qd * j, "coverage": cov * j,
                "max_fitness": fit * j, "corrected_max": 0.9 * fit * j}
    return values


class TestBudgetPoint:
    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)
        self.main = os.path.join(self.tmp, "results", "main")
        self.point = os.path.join(self.tmp, "results", "main-4x")

    def report(self, *roots):
        args = [x for r in roots for x in ("--results", r)]
        return written_report(os.path.join(self.tmp, "RESULTS.md"), *args, "--figures",
                              os.path.join(self.tmp, "figures"))

    def rows(self, text, pair):
        part = section(text, "### ant: does an ordering move?")
        return [line for line in part.splitlines() if f"| {pair} |" in line]

    def test_reversal_is_found_and_the_point_is_no_variant(self):
        # Mix-ME leads at 40 iterations, SA-ME at 160 in every tested quantity
        def final(method, budget):
            lead = {"single": 1.0, "naive": 1.2, "mixme": 1.6}[method]
            if budget == "point":
                lead = {"single": 3.0, "naive": 2.0, "mixme": 2.0}[method]
            return 100 * lead, 0.2 * lead, 10 * lead
        write_pair(self.main, self.point, values_from(final), [1, 2, 3, 4, 5])
        ratios = budget_ratios(read_study(self.point), read_study(self.main))
        assert ratios == {"ant": (MAIN_IT, POINT_IT)}
        text = self.report(self.main, self.point)
        assert "## Budget point: ant at 4x (40 -> 160 iterations)" in text
        assert "Variant:" not in text   # a budget point is not the other protocol's study
        assert "mixme study run --plan studies/main-4x.yaml   # the budget point" in text
        bp = section(text, "## Budget point: ")
        assert ("Continuation check: 15 of 15 units with a recorded `main` unit of the same "
                "method and seed repeat its metrics rows") in bp
        assert "m = 12 per family" in bp
        rows = self.rows(text, "Mix-ME vs SA-ME")
        assert len(rows) == 4
        assert all("**reverses**" in r for r in rows), rows
        # max fitness is decided on the corrected values (every unit records them)
        assert any(r.startswith("| max fitness (corrected) |") for r in rows)
        assert "Answer: **yes**, an ordering moves with budget" in bp
        # both budgets' values and the paired change: SA-ME's QD 100 -> 300 (+200)
        table = section(text, "### ant: the values at both budgets")
        qd_single = next(r for r in table.splitlines() if r.startswith("| QD score (offset) | "
                                                                       "SA-ME |"))
        cells = [c.strip() for c in qd_single.split("|")[3:6]]
        assert [round(float(c.split(" [")[0]), -1) for c in cells] == [100, 300, 200]
        assert all("(n = 5)" in c for c in cells)
        # the figure is drawn from the point's curves, the main budget marked
        with open(os.path.join(self.tmp, "figures", "budget_main-4x.json")) as f:
            fig = json.load(f)
        assert fig["kind"] == "study-budget"
        # the cost of both studies, correction included
        assert "All 2 studies together: " in text

    def test_a_widening_gap_keeps_its_order(self):
        def final(method, budget):
            base = {"single": 100, "naive": 130, "mixme": 160}[method]
            gain = {"single": 10, "naive": 40, "mixme": 100}[method] if budget == "point" else 0
            v = base + gain
            return v, v / 500, v / 10
        write_pair(self.main, self.point, values_from(final, spread=0.002), [1, 2, 3, 4, 5])
        text = self.report(self.main, self.point)
        row = next(r for r in self.rows(text, "Mix-ME vs SA-ME")
                   if r.startswith("| QD score (offset) |"))
        assert ("**gap widens**: Mix-ME gains more; the order holds (Mix-ME higher at the main "
                "budget, Mix-ME higher at the larger one)") in row
        bp = section(text, "## Budget point: ")
        # n = 5 with m = 12: equal changes can never be shown
        assert "*No change* cannot be established at n = 5 seeds" in bp
        # every gap widens with its order held at both budgets: no ordering moves
        assert "Answer: **no ordering moves**: every order is the same at both budgets" in bp
        assert "the other" not in bp.split("Answer: ")[1].splitlines()[0]

    def test_equal_changes_decide_no_with_enough_seeds(self):
        # every method gains the same; per seed jitters are permutations of one set, so the
        # changes of the methods have equal means and spreads
        seeds = list(range(1, 41))
        z = np.linspace(-1, 1, len(seeds))

        def values(method, seed, budget):
            base = {"single": 100.0, "naive": 130.0, "mixme": 160.0}[method]
            perm = np.roll(z, 7 * METHODS.index(method))
            v = base + (perm[seed - 1] + 50.0 if budget == "point" else 0.0)
            return {"qd_score": v, "qd_score_raw": v / 2, "coverage": v / 1000,
                    "max_fitness": v / 10, "corrected_max": v / 11}
        write_pair(self.main, self.point, values, seeds)
        ms_ = movements(read_study(self.point), read_study(self.main))
        assert len(ms_) == 12
        assert {m.verdict for m in ms_} == {"no change"}, [(m.key, m.a, m.b, m.verdict)
                                                           for m in ms_]
        text = self.report(self.main, self.point)
        bp = section(text, "## Budget point: ")
        assert "Answer: **no**: every gap changes equally with budget (TOST)." in bp
        assert "*No change* is reachable at n = 40" in bp

    def test_pending_units_keep_the_answer_open(self):
        def final(method, budget):
            lead = {"single": 1.0, "naive": 1.2, "mixme": 1.6}[method]
            return 100 * lead * (3 if budget == "point" and method == "single" else 1), 0.2, 10
        write_pair(self.main, self.point, values_from(final), [1, 2, 3, 4, 5],
                   skip={("main-4x", "mixme", 5), ("main-4x", "naive", 4)})
        text = self.report(self.main, self.point)
        bp = section(text, "## Budget point: ")
        assert "Finished units: 13 of 15; pending: 2." in bp
        assert "So far: " in bp
        rows = self.rows(text, "Mix-ME vs SA-ME")
        assert all("**pending**" in r and "(pending)" in r for r in rows)
        # SA-ME vs nobody pending: naive vs single still waits on naive seed 4
        assert all("**pending**" in r for r in self.rows(text, "Naive MA-ME vs SA-ME"))

    def test_a_plan_that_changes_more_than_iterations_is_no_budget_point(self):
        write_pair(self.main, self.point, values_from(lambda m, b: (100, 0.2, 10)), [1, 2])
        other = os.path.join(self.tmp, "results", "other")
        ms.write_plan_files(_mk(other), plan("other", POINT_IT, [1, 2], batch=2 * ms.BATCH))
        fresh = os.path.join(self.tmp, "results", "fresh")
        ms.write_plan_files(_mk(fresh), plan("fresh", POINT_IT, [1, 2], reset="per_episode"))
        shorter = os.path.join(self.tmp, "results", "shorter")
        ms.write_plan_files(_mk(shorter), plan("shorter", 20, [1, 2]))
        main = read_study(self.main)
        for folder in (other, fresh, shorter):
            assert budget_ratios(read_study(folder), main) is None, folder
        assert budget_ratios(read_study(self.point), main) == {"ant": (MAIN_IT, POINT_IT)}

    def test_reach_of_tost(self):
        # the smallest TOST p at a margin of one SD: t = sqrt(n / 2), 2n - 2 df
        assert round(best_tost_p(10), 4) == 0.0191
        assert "cannot be established at n = 10" in tost_reach_line(10, 0.05, 12)
        assert "is reachable at n = 20" in tost_reach_line(20, 0.05, 12)

    def test_cost_estimate_counts_the_correction(self):
        # 2 of 4 units finished: 60 + 10 core-s each; the estimate of the 2 pending ones and
        # the total both include the correction's 10 core-s
        write_pair(self.main, self.point, values_from(lambda m, b: (100, 0.2, 10)), [1, 2],
                   skip={("main", "mixme", 1), ("main", "mixme", 2), ("main", "naive", 1),
                         ("main", "naive", 2)})
        lines = "\n".join(cost_lines(read_study(self.main)))
        assert "Core-hours of the 2 finished units" in lines
        assert (f"{hours(4 * 70)} core-hours, so the study comes to about "
                f"{hours(6 * 70)} core-hours.") in lines

    def test_protocol_budget_sums_the_paper_protocol_studies(self):
        # main: 6 finished units of 70 core-s; its budget point: 5 of 6 finished at 250
        # (240 training + 10 correction), the pending one estimated from its own units; a
        # study under the per-episode protocol is not counted
        write_pair(self.main, self.point, values_from(lambda m, b: (100, 0.2, 10)), [1, 2],
                   skip={("main-4x", "mixme", 2)})
        fresh = os.path.join(self.tmp, "results", "fresh")
        ms.write_plan_files(_mk(fresh), plan("fresh", POINT_IT, [1], reset="per_episode"))
        ms.write_unit(fresh, "ant", "single", 1, plan="fresh", agents=1, core=(500.0, 0.0))
        studies = [read_study(f) for f in (self.main, fresh, self.point)]
        line = "\n".join(protocol_budget_lines(studies))
        assert line.startswith("Under the paper's protocol (`main`, `main-4x`): "
                               f"**{hours(6 * 70 + 5 * 250)}** core-hours measured for 11 "
                               f"units, about {hours(250)} more for 1 of the 1 pending units")
        assert (f"about {hours(6 * 70 + 6 * 250)} core-hours in all, of the 18 these "
                f"studies may spend") in line
        assert protocol_budget_lines(studies[1:2]) == []

    def test_raw_qd_trend_reads_the_raw_curve(self):
        # Mix-ME's QD score with offset leads SA-ME's from the start, its raw sum only
        # overtakes in the last rows: each quantity's end-of-budget trend reads its own curve,
        # and the corrected max fitness (no curve) reads the archived one
        ms.write_plan_files(_mk(self.main), plan("main", MAIN_IT, [1, 2]))
        for method, late in (("single", 0.0), ("mixme", 1.0)):
            for seed in (1, 2):
                rows = [",".join(ms.COLUMNS)]
                for i in range(MAIN_IT + 1):
                    t = i / MAIN_IT
                    qd = (100 + 10 * late + seed) * t
                    raw = 50 * t + (-5 + 20 * max(0.0, t - 0.9) * 10) * late * t
                    rows.append(",".join(f"{v:.10g}" for v in (
                        i, (i + 1) * ms.BATCH, (i + 1) * ms.BATCH * ms.EPISODE, 0.5 * i, qd,
                        raw, 0.5 * t, 10 * t, 5 * t, int(ms.CELLS * 0.5 * t), ms.BATCH, 0, 0,
                        1, 0, 0, 1)))
                ms.write_unit(self.main, "ant", method, seed, plan="main", metrics_text=(
                    "\n".join(rows) + "\n"), summary_extra={
                        "corrected": {"episodes": 8, "max_fitness": 9.0, "qd_score": 1.0,
                                      "coverage": 0.1}})
        study = read_study(self.main)
        offset = metric_comparison(study, "ant", "qd_score", "mixme", "single")
        raw = metric_comparison(study, "ant", "qd_score_raw", "mixme", "single")
        best = metric_comparison(study, "ant", "max_fitness", "mixme", "single")
        assert offset.trend.status == "stable"
        assert raw.trend.status == "crossing"
        assert best.quantity == "corrected.max_fitness"
        assert best.trend.status != "n/a"   # the archived max fitness curve
