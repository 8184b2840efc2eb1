#!/usr/bin/python3
"""Checks the scaling report of python/mixme_study/ (scaling.py; docs/SCALING.md) on synthetic
scaling studies written here in the layout `mixme study run` records (make_study.write_unit):
one robot, variants whose `partition: AxS` set the number of agents. The table numbers are
checked against values computed by hand, the trend test and its verdict on constructed gaps,
the figure through its JSON description, a partial study (pending units, cost estimate) and the
errors. Each test in its own pytest tmp_path:

    PYTHONPATH=python /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/study
"""

import json
import math
import os
import re

import pytest

import make_study as ms
import mixme_study.scaling as scaling_module
from mixme_study.report import fmt_ci, fmt_pct
from mixme_study.scaling import (
    PERMUTATION_RESAMPLES, gap_trend, scaling_points, scaling_series, spearman_p)
from mixme_study.stats import mann_whitney_u, spearman_permutation_p, t_interval, welch
from mixme_study.units import is_scaling_study, partition_agents, read_study, variant_agents
from test_study import run_in_process, run_report, section, written_report

ROBOT = "manyagent_swimmer"
METHODS = ("single", "naive", "mixme")


def write_scaling_plan(root, agents, seeds=(1, 2, 3), name="toy-scaling"):
    """A plan shaped like studies/scaling-swimmer.yaml: variants a<A> = partition Ax2."""
    os.makedirs(root, exist_ok=True)
    plan = {"name": name, "robots": [ROBOT], "methods": list(METHODS), "seeds": list(seeds),
            "variants": {f"a{a}": {"partition": f"{a}x2"} for a in agents},
            "set": {"archive.cells": ms.CELLS},
            "budget": {ROBOT: {"iterations": ms.ITERATIONS, "batch_size": ms.BATCH,
                               "episode_length": ms.EPISODE}},
            "generalisation": None}
    ms.write_plan_files(root, plan, header="# a synthetic scaling study\n")


def write_scaling_study(root, qd, agents, pending=(), core=(100.0, 0.0)):
    """qd[(agents, method)] = the final QD score of seeds 1..3 (a list); the other metrics
    follow from it. pending: (agents, method, seed) left unfinished."""
    write_scaling_plan(root, agents)
    for a in agents:
        for m in METHODS:
            for seed, value in enumerate(qd[(a, m)], start=1):
                if (a, m, seed) in pending:
                    continue
                ms.write_unit(root, ROBOT, m, seed, variant=f"a{a}",
                              agents=1 if m == "single" else a, qd=value, coverage=value / 1000,
                              max_fitness=value / 10, core=core, plan="toy-scaling",
                              summary_extra={"cells": ms.CELLS})
    return root


# Two agent counts (the fake plan of the brief): Mix-ME 10% above naive at 2 agents, 50% at 4;
# SA-ME below both. Seed values chosen so the means are round.
TWO = {(2, "single"): [70, 80, 90], (2, "naive"): [90, 100, 110],
       (2, "mixme"): [100, 110, 120], (4, "single"): [50, 60, 70],
       (4, "naive"): [180, 200, 220], (4, "mixme"): [280, 300, 320]}


def gap_study(gaps):
    """Four agent counts; Mix-ME's seeds are naive's mean (100) times 1 + gap + jitter."""
    agents = [2, 4, 8, 16]
    qd = {}
    for a, g in zip(agents, gaps):
        qd[(a, "single")] = [80.0, 81.0, 82.0]
        qd[(a, "naive")] = [99.0, 100.0, 101.0]
        qd[(a, "mixme")] = [100 * (1 + g) + d for d in (-1.0, 0.0, 1.0)]
    return agents, qd


class TestScalingTwoCounts:
    @pytest.fixture(autouse=True, scope="class")
    def _set_up_class(self, request, tmp_path_factory):
        cls = request.cls
        cls.tmp = str(tmp_path_factory.mktemp("study"))
        cls.results = write_scaling_study(os.path.join(cls.tmp, "results", "toy-scaling"),
                                          TWO, [2, 4])
        cls.out = os.path.join(cls.tmp, "docs", "SCALING.md")
        cls.figures = os.path.join(cls.tmp, "docs", "figures", "scaling")
        # a plan's core-hour budget comes from the report's table of plans
        scaling_module.SCALING_BUDGETS["toy-scaling"] = (2.0, "issue 13")
        try:
            code, err = run_in_process("--results", cls.results, "--out", cls.out,
                                       "--figures", cls.figures, figures=True)
        finally:
            del scaling_module.SCALING_BUDGETS["toy-scaling"]
        assert code == 0, err
        with open(cls.out) as f:
            cls.text = f.read()

    def test_detected_as_scaling(self):
        study = read_study(self.results)
        assert is_scaling_study(study)
        assert not study.is_policy_size
        assert variant_agents(study) == {"a2": 2, "a4": 4}
        assert self.text.startswith("# Mix-ME scaling study: toy-scaling")
        assert "Finished units: 18 of 18 the plan lists." in self.text

    def test_results_table(self):
        table = section(self.text, "## Final results per agent count")
        # Student t: 300 +- t(0.975, 2) x 20 / sqrt(3), t(0.975, 2) = 4.302652729911275
        half = 4.302652729911275 * 20 / math.sqrt(3)
        ci = t_interval([280, 300, 320])
        assert round(ci[0] - (300 - half), 6) == 0
        assert round(ci[1] - (300 + half), 6) == 0
        assert f"| 4 (a4) | Mix-ME | 3 | 300 {fmt_ci(ci)} |" in table
        assert "| 2 (a2) | Naive MA-ME | 3 | 100 " in table
        assert "| 2 (a2) | SA-ME | 3 | 80 " in table
        # coverage = qd / 1000, max fitness = qd / 10
        cov = t_interval([0.28, 0.3, 0.32])
        assert f"0.3 {fmt_ci(cov)}" in table

    def test_differences(self):
        rows = section(self.text, "### Differences in final QD score")
        d = welch([280, 300, 320], [180, 200, 220])
        assert (d.diff, d.rel) == (100.0, 0.5)
        # Welch: se = sqrt(400 / 3 + 400 / 3), df = 4, t(0.975, 4) = 2.7764451051977987
        se = math.sqrt(800 / 3)
        assert round(d.df - 4.0, 7) == 0
        assert round(d.diff_ci[1] - (100 + 2.7764451051977987 * se), 6) == 0
        # fully separated 3 vs 3: U = 9, exact p = 2 / 20
        assert (f"| 4 (a4) | Mix-ME - Naive MA-ME | 300 (3) | 200 (3) | 100 "
                f"{fmt_ci(d.diff_ci)} | +50.0% [{fmt_pct(d.rel_ci[0])}, "
                f"{fmt_pct(d.rel_ci[1])}] | {d.p:.3g} | 9 | 0.1 | stable |") in rows
        # 2 agents: mixme [100, 110, 120] vs naive [90, 100, 110]: U = 3 + 2.5 + 1.5... ties
        d2 = welch([100, 110, 120], [90, 100, 110])
        t2 = mann_whitney_u([100, 110, 120], [90, 100, 110])
        assert t2.u == 7.0  # 3 + 2.5 + 1.5 pairs above (two ties of 1/2)
        assert (f"| 2 (a2) | Mix-ME - Naive MA-ME | 110 (3) | 100 (3) | 10 "
                f"{fmt_ci(d2.diff_ci)} | +10.0% [") in rows
        assert f"| {d2.p:.3g} | 7 | {t2.p:.3g} (normal) |" in rows
        d3 = welch([280, 300, 320], [50, 60, 70])
        assert (f"| 4 (a4) | Mix-ME - SA-ME | 300 (3) | 60 (3) | 240 {fmt_ci(d3.diff_ci)} "
                f"| +400.0% [") in rows

    def test_verdict_pending_with_two_counts(self):
        verdict = section(self.text, "## Verdict: does mixing elites pay more as agents grow?")
        assert "**Verdict: pending.** The trend test needs at least 3 agent counts" in verdict
        assert "2 have them so far (2 agents +10.0% [" in verdict
        assert "4 agents +50.0% [" in verdict
        assert ("Caveats: 3 seeds per method and agent count in the plan. Per agent count "
                "the Mann-Whitney test of 3 vs 3 seeds cannot go below p = 0.1") in verdict
        for version in ("QD score (offset)", "raw QD (sum of f)"):
            assert (f"| Mix-ME vs Naive MA-ME | {version} | 2, 4 | - | - | - | - | pending "
                    f"(need 3 agent counts) |") in self.text

    def test_cost_and_commands(self):
        cost = section(self.text, "## Protocol and cost")
        # 18 units of 100 core-seconds
        assert ("**0.50 core-hours** = 1,800 core-seconds (1,800 training, 0 "
                "generalisation, 0 corrected metrics)") in cost
        assert "| 2 (a2) | 300.0 (3) | 300.0 (3) | 300.0 (3) | 900.0 |" in cost
        assert "The whole study took 0.50 core-hours, within the budget of 2 core-hours" in cost
        assert "- Budget per robot: manyagent_swimmer: iterations = 40" in cost
        rerun = section(self.text, "## How to rerun")
        assert ("mixme study run --plan studies/toy-scaling.yaml --only "
                "manyagent_swimmer/single-a2/seed1") in rerun
        assert (f"mixme study report --plan studies/toy-scaling.yaml --out {self.out} "
                f"--figures {self.figures}") in rerun
        assert "```yaml\n# a synthetic scaling study\nname: toy-scaling" in self.text

    def test_figure(self):
        with open(os.path.join(self.figures, "scaling.json")) as f:
            fig = json.load(f)
        assert fig["kind"] == "study-scaling"
        text = json.dumps(fig)
        for label in ("final QD score", "final QD score vs naive MA-ME (%)", "final coverage",
                      "final max fitness", "number of agents", "Mix-ME", "SA-ME"):
            assert label in text
        for name in ("scaling", "scaling_curves"):
            for ext in ("png", "svg", "json"):
                assert os.path.isfile(os.path.join(self.figures, f"{name}.{ext}"))
        assert "![scaling](figures/scaling/scaling.png)" in self.text
        assert "![scaling_curves](figures/scaling/scaling_curves.png)" in self.text


class TestScalingTrend:
    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)

    def report(self, gaps, pending=(), folder="a"):
        tmp = os.path.join(self.tmp, folder)
        agents, qd = gap_study(gaps)
        results = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), qd,
                                      agents, pending)
        out = os.path.join(tmp, "SCALING.md")
        code, err = run_in_process("--results", results, "--out", out)
        assert code == 0, err
        with open(out) as f:
            return f.read(), read_study(results)

    def test_growing_gap_supports(self):
        text, study = self.report([0.0, 0.1, 0.3, 0.6])
        trend = gap_trend(scaling_points(study), "mixme", "naive")
        assert trend.counts == [2, 4, 8, 16]
        assert len(trend.y) == 12
        assert round(trend.y[3] - 0.09, 7) == 0   # 4 agents, seed 1: 109 / 100 - 1
        assert trend.rho > 0.9
        assert trend.p < 0.001
        assert trend.verdict == "grows"
        assert round(trend.mean_rho - 1.0, 7) == 0
        assert round(trend.mean_p - (2 / 24), 7) == 0   # 4 counts, exact
        # the raw sums are the scores - 1 here: both QD versions agree
        assert "**Verdict: supported** at this budget, on both QD scores." in text
        assert f"is {trend.rho:+.2f} (two-sided permutation p = {trend.p:.3g}, Holm" in text
        assert (f"| Mix-ME vs Naive MA-ME | QD score (offset) | 2, 4, 8, 16 | "
                f"{trend.rho:+.2f} | {trend.p:.3g} | +1.00 | 0.0833 |") in text
        assert re.search(r"\| Mix-ME vs Naive MA-ME \| QD score \(offset\) \| 2, 4, 8, 16 "
                         r"\|[^\n]*\| grows \|", text)

    def test_shrinking_gap_contradicts(self):
        text, _ = self.report([0.6, 0.3, 0.1, 0.0])
        assert "**Verdict: contradicted** at this budget, on both QD scores." in text
        assert "shrinks with the number of agents" in text

    def test_flat_gap_not_shown(self):
        text, study = self.report([0.2, 0.25, 0.15, 0.2])
        trend = gap_trend(scaling_points(study), "mixme", "naive")
        assert trend.p > 0.05
        assert "**Verdict: not shown** at this budget, on both QD scores." in text
        assert re.search(r"\| Mix-ME vs Naive MA-ME \|[^\n]*\| no significant trend \|", text)

    def test_partial_study(self, monkeypatch):
        monkeypatch.setitem(scaling_module.SCALING_BUDGETS, "toy-scaling", (2.0, "issue 13"))
        pending = {(16, "mixme", 1), (16, "mixme", 2), (16, "mixme", 3), (8, "naive", 3)}
        text, _ = self.report([0.0, 0.1, 0.3, 0.6], pending)
        assert "Finished units: 32 of 36 the plan lists; pending: 4." in text
        assert "`manyagent_swimmer/mixme-a16/seed1`" in section(text, "## Pending units")
        assert "| 16 (a16) | Mix-ME | 0 | - | - | - | - | - | - | - | 1, 2, 3 |" in text
        assert "| 8 (a8) | Naive MA-ME | 2 |" in text
        assert ("| 16 (a16) | Mix-ME - Naive MA-ME | - (0) | 100 (3) | pending: 0 vs 3 "
                "seeds (need 2) |") in text
        # three counts remain: the test runs on 9 points (more than 8: Monte Carlo p)
        assert "of the 9 per-seed relative gaps" in text
        assert "Provisional: 4 Mix-ME or naive MA-ME units are pending" in text
        # naive-a8/seed3 is estimated from its group's mean, mixme-a16 from the other methods
        # at 16 agents (100 core-s each)
        assert ("Estimated cost of 4 of the 4 pending units (the mean of the finished "
                "units of the same agent count and method, else of the same agent "
                "count): 0.11 core-hours, so the study comes to about 1.00 core-hours, "
                "against the budget of 2 core-hours") in text

    def test_deterministic(self):
        a, _ = self.report([0.0, 0.1, 0.3, 0.6], folder="a")
        b, _ = self.report([0.0, 0.1, 0.3, 0.6], folder="b")
        assert a.replace(os.path.join(self.tmp, "a"), "TMP") == \
            b.replace(os.path.join(self.tmp, "b"), "TMP")


class TestScalingStatistics:
    def test_partition_agents(self):
        assert partition_agents("16x2") == 16
        assert partition_agents(" 4 x 2 ") == 4
        assert partition_agents("8") is None
        assert partition_agents(None) is None

    def test_monte_carlo_permutation_p_matches_exact(self, monkeypatch):
        # 6 points with ties in x: exact (720 permutations, p = 128 / 720); the Monte Carlo
        # estimate on the same data agrees within its noise (sd ~ 0.0012)
        x = [1, 1, 2, 2, 3, 3]
        y = [0.1, 0.3, 0.2, 0.5, 0.4, 0.7]
        exact = spearman_permutation_p(x, y)
        assert round(exact - (128 / 720), 7) == 0
        assert round(spearman_p(x, y) - exact, 7) == 0
        monkeypatch.setattr(scaling_module, "PERMUTATION_EXACT_MAX", 4)
        mc = spearman_p(x, y)
        assert abs(mc - exact) < 0.005
        # perfectly ordered 12 points: only the identity-like orderings are as extreme
        p = spearman_p(range(12), range(12))
        assert p < 1e-4
        assert p >= 1 / (1 + PERMUTATION_RESAMPLES)

    def test_not_a_scaling_study(self, tmp_path):
        # the policy-size toy (variants without partition) keeps its report
        tmp = str(tmp_path)
        _, policy = ms.main(tmp)
        study = read_study(policy)
        assert not is_scaling_study(study)
        assert study.is_policy_size

    def test_scaling_study_is_reported_alone(self, tmp_path):
        tmp = str(tmp_path)
        toy, _ = ms.main(tmp)
        scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                      [2, 4])
        out = os.path.join(tmp, "SCALING.md")
        r = run_report("--results", toy, "--results", scaling, "--out", out)
        assert r.returncode == 2
        assert "mixme: error: " in r.stderr
        assert "is reported with other scaling studies only" in r.stderr
        assert not os.path.exists(out)

    def test_scaling_report_does_not_replace_results_md(self, tmp_path):
        tmp = str(tmp_path)
        scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                      [2, 4])
        out = os.path.join(tmp, "RESULTS.md")
        code, err = run_in_process("--results", scaling, "--out", out)
        assert code == 2
        assert ("is a scaling study: its report does not replace RESULTS.md; give "
                "--out docs/SCALING.md") in err
        assert not os.path.exists(out)

    def test_notes(self, tmp_path):
        tmp = str(tmp_path)
        scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                      [2, 4])
        os.makedirs(os.path.join(tmp, "studies"))
        with open(os.path.join(tmp, "studies", "toy-scaling-notes.md"), "w") as f:
            f.write("The a16 units ran on a loaded machine.\n")
        out = os.path.join(tmp, "SCALING.md")
        code, err = run_in_process("--results", scaling, "--out", out)
        assert code == 0, err
        with open(out) as f:
            verdict = section(f.read(), "## Verdict")
        assert ("Notes (studies/toy-scaling-notes.md):\n\nThe a16 units ran on a "
                "loaded machine.") in verdict

    def test_one_seed_each_shows_the_gaps_without_tests(self, tmp_path):
        tmp = str(tmp_path)
        pending = {(a, m, k) for a in (2, 4) for m in METHODS for k in (2, 3)}
        scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                      [2, 4], pending)
        out = os.path.join(tmp, "SCALING.md")
        text = written_report(out, "--results", scaling)
        # seed 1: mixme 100 vs naive 90 at 2 agents, 280 vs 180 at 4
        assert ("0 have them so far. Mix-ME's relative gap over naive MA-ME in mean "
                "final QD score so far, without CIs or tests: 2 agents +11.1% (1 vs 1 "
                "seeds); 4 agents +55.6% (1 vs 1 seeds).") in text

    def test_study_without_finished_units(self, tmp_path):
        tmp = str(tmp_path)
        root = os.path.join(tmp, "results", "toy-scaling")
        write_scaling_plan(root, [2, 4, 8])
        out = os.path.join(tmp, "SCALING.md")
        text = written_report(out, "--results", root)
        assert "Finished units: 0 of 27 the plan lists; pending: 27." in text
        assert "**scaling** — not drawn (no data yet)." in text
        assert "No unit has finished yet." in text
        assert "**Verdict: pending.**" in text


def write_series_study(root, gaps, discrete_gaps, name="toy-series", raw_of=None):
    """A particle-world-shaped scaling study: variants n<A> = {agents: A} (the main series at
    2, 4, 8 and 16 agents) and d<A> = {agents: A, particles.actions: discrete} at 2 and 8.
    Mix-ME's seeds are naive's mean (100) x (1 + gap) + jitter; raw_of(qd, agents, method)
    gives each unit's raw sum of fitnesses (default qd - 1)."""
    robot = "simple_spread"
    variants = {f"n{a}": {"agents": a} for a in (2, 4, 8, 16)}
    variants.update({f"d{a}": {"agents": a, "particles.actions": "discrete"} for a in (2, 8)})
    plan = {"name": name, "robots": [robot], "methods": list(METHODS), "seeds": [1, 2, 3],
            "variants": variants, "set": {"archive.cells": ms.CELLS},
            "budget": {robot: {"iterations": ms.ITERATIONS, "batch_size": ms.BATCH,
                               "episode_length": ms.EPISODE}},
            "generalisation": None}
    os.makedirs(root, exist_ok=True)
    ms.write_plan_files(root, plan, header="# a synthetic particle scaling study\n")
    series = [(f"n{a}", a, g) for a, g in zip((2, 4, 8, 16), gaps)]
    series += [(f"d{a}", a, g) for a, g in zip((2, 8), discrete_gaps)]
    for variant, a, g in series:
        values = {"single": [80.0, 81.0, 82.0], "naive": [99.0, 100.0, 101.0],
                  "mixme": [100 * (1 + g) + d for d in (-1.0, 0.0, 1.0)]}
        for m in METHODS:
            for seed, qd in enumerate(values[m], start=1):
                raw = raw_of(qd, a, m) if raw_of else qd - 1
                ms.write_unit(root, robot, m, seed, variant=variant,
                              agents=1 if m == "single" else a, qd=qd, coverage=qd / 1000,
                              max_fitness=qd / 10, core=(10.0, 0.0), plan=name,
                              summary_extra={"cells": ms.CELLS, "qd_score_raw": raw})
    return root


class TestScalingSeries:
    """Variants that change more than the agent count (the particle world's discrete actions)
    form their own series: the trend runs over the main series only, the others beside it."""

    def report(self, tmp_path, gaps, discrete_gaps, raw_of=None):
        tmp = str(tmp_path)
        results = write_series_study(os.path.join(tmp, "results", "toy-series"), gaps,
                                     discrete_gaps, raw_of=raw_of)
        out = os.path.join(tmp, "docs", "SCALING.md")
        figures = os.path.join(tmp, "docs", "figures")
        code, err = run_in_process("--results", results, "--out", out, "--figures", figures,
                                   figures=True)
        assert code == 0, err
        with open(out) as f:
            return f.read(), read_study(results), figures

    def test_series_and_agents_key(self, tmp_path):
        # the discrete series shrinks sharply: pooled with the main series it would drag
        # the trend down; kept apart, the main series' growing gap decides
        text, study, figures = self.report(tmp_path, [0.0, 0.1, 0.3, 0.6], [0.9, -0.5])
        assert variant_agents(study) == {"n2": 2, "n4": 4, "n8": 8, "n16": 16, "d2": 2, "d8": 8}
        points = scaling_points(study)
        assert scaling_series(points) == ["", "particles.actions=discrete"]
        main = gap_trend(points, "mixme", "naive")
        assert main.counts == [2, 4, 8, 16]
        assert main.verdict == "grows"
        side = gap_trend(points, "mixme", "naive", series="particles.actions=discrete")
        assert side.counts == [2, 8]
        verdict = section(text, "## Verdict: does mixing elites pay more as agents grow?")
        assert ("**Verdict: supported** at this budget (series: the plan's settings), on both "
                "QD scores.") in verdict
        assert ("Beside it, not counted in the verdict: the series particles.actions=discrete "
                "(2, 8 agents).") in verdict
        assert "2 agents +90.0% [" in verdict
        assert "With 2 agent counts it has no trend test (3 are needed)" in verdict
        assert "| 2 (d2) | Mix-ME | 3 | 190 " in text
        assert ("| Mix-ME vs Naive MA-ME | particles.actions=discrete | QD score (offset) | "
                "2, 8 | - | - | - | - | pending (need 3 agent counts) |") in text
        with open(os.path.join(figures, "scaling.json")) as f:
            assert "Mix-ME (particles.actions=discrete)" in json.dumps(json.load(f))

    def test_offset_and_raw_disagree(self, tmp_path):
        # the raw sums of Mix-ME fall behind naive's as agents grow (negative fitnesses and a
        # growing share of filled cells, say), while the offset score's gap grows
        def raw_of(qd, agents, method):
            return -qd * (1 + 0.2 * math.log2(agents)) if method == "mixme" else -qd
        text, _, _ = self.report(tmp_path, [0.0, 0.1, 0.3, 0.6], [0.1, 0.1], raw_of)
        verdict = section(text, "## Verdict: does mixing elites pay more as agents grow?")
        assert ("**Verdict: depends on the offset** (series: the plan's settings): supported "
                "on the QD score with the offset, contradicted on the raw sum of "
                "fitnesses.") in verdict
        assert "On the raw QD (sum of f), Mix-ME's relative gap" in verdict
        assert "Holm-adjusted over the two QD scores" in verdict
        assert "| offset share |" in text


class TestSeveralScalingStudies:
    def test_one_document_with_a_section_each(self, tmp_path):
        tmp = str(tmp_path)
        agents, qd = gap_study([0.0, 0.1, 0.3, 0.6])
        swim = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), qd, agents)
        particles = write_series_study(os.path.join(tmp, "results", "toy-series"),
                                       [0.2, 0.2, 0.2, 0.2], [0.1, 0.1])
        out = os.path.join(tmp, "docs", "SCALING.md")
        figures = os.path.join(tmp, "docs", "figures", "scaling")
        code, err = run_in_process("--results", swim, "--results", particles, "--out", out,
                                   "--figures", figures, figures=True)
        assert code == 0, err
        with open(out) as f:
            text = f.read()
        assert text.startswith("# Mix-ME scaling studies\n")
        assert ("Generated from the recorded files alone by `mixme study report --plan "
                "studies/toy-scaling.yaml --plan studies/toy-series.yaml") in text
        assert "- [toy-scaling](#mix-me-scaling-study-toy-scaling)" in text
        first = section(text, "## Mix-ME scaling study: toy-scaling")
        second = section(text, "## Mix-ME scaling study: toy-series")
        assert "**Verdict: supported** at this budget, on both QD scores." in first
        assert "**Verdict: not shown** at this budget (series: the plan's settings)" in second
        assert "### Verdict: does mixing elites pay more as agents grow?" in first
        # each study's figures in its own folder; the YAML comments inside the fenced plan
        # are not demoted
        for name in ("toy-scaling", "toy-series"):
            assert os.path.isfile(os.path.join(figures, name, "scaling.png"))
            assert f"![scaling](figures/scaling/{name}/scaling.png)" in text
        assert "```yaml\n# a synthetic scaling study\nname: toy-scaling" in text
