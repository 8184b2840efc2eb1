#!/usr/bin/python3
"""Checks the scaling report of python/mixme_study.py (docs/SCALING.md) on synthetic scaling
studies written here in the layout `mixme study run` records (make_study.write_unit): one robot,
variants whose `partition: AxS` set the number of agents. The table numbers are checked against
values computed by hand, the trend test and its verdict on constructed gaps, the figure through
its JSON description, a partial study (pending units, cost estimate) and the errors.

    /usr/bin/python3 -m unittest discover -s tests/study -p 'test_*.py'
"""

import json
import math
import os
import re
import sys
import tempfile
import unittest

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "python"))
sys.path.insert(0, HERE)

import make_study as ms  # noqa: E402
import mixme_study as st  # noqa: E402
from test_study import run_in_process, run_report, section  # noqa: E402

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
    with open(os.path.join(root, "plan.yaml"), "w") as f:
        f.write("# a synthetic scaling study\n")
        yaml.safe_dump(plan, f, sort_keys=False)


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


class ScalingTwoCountsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="mixme-scaling-")
        cls.results = write_scaling_study(os.path.join(cls.tmp.name, "results", "toy-scaling"),
                                          TWO, [2, 4])
        cls.out = os.path.join(cls.tmp.name, "docs", "SCALING.md")
        cls.figures = os.path.join(cls.tmp.name, "docs", "figures", "scaling")
        code, err = run_in_process("--results", cls.results, "--out", cls.out, "--figures",
                                   cls.figures, figures=True)
        assert code == 0, err
        with open(cls.out) as f:
            cls.text = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_detected_as_scaling(self):
        study = st.read_study(self.results)
        self.assertTrue(st.is_scaling_study(study))
        self.assertFalse(study.is_policy_size)
        self.assertEqual(st.variant_agents(study), {"a2": 2, "a4": 4})
        self.assertTrue(self.text.startswith("# Mix-ME scaling study: toy-scaling"))
        self.assertIn("Finished units: 18 of 18 the plan lists.", self.text)

    def test_results_table(self):
        table = section(self.text, "## Final results per agent count")
        # Student t: 300 +- t(0.975, 2) x 20 / sqrt(3), t(0.975, 2) = 4.302652729911275
        half = 4.302652729911275 * 20 / math.sqrt(3)
        ci = st.t_interval([280, 300, 320])
        self.assertAlmostEqual(ci[0], 300 - half, places=6)
        self.assertAlmostEqual(ci[1], 300 + half, places=6)
        self.assertIn(f"| 4 (a4) | Mix-ME | 3 | 300 {st.fmt_ci(ci)} |", table)
        self.assertIn("| 2 (a2) | Naive MA-ME | 3 | 100 ", table)
        self.assertIn("| 2 (a2) | SA-ME | 3 | 80 ", table)
        # coverage = qd / 1000, max fitness = qd / 10
        cov = st.t_interval([0.28, 0.3, 0.32])
        self.assertIn(f"0.3 {st.fmt_ci(cov)}", table)

    def test_differences(self):
        rows = section(self.text, "### Differences in final QD score")
        d = st.welch([280, 300, 320], [180, 200, 220])
        self.assertEqual((d.diff, d.rel), (100.0, 0.5))
        # Welch: se = sqrt(400 / 3 + 400 / 3), df = 4, t(0.975, 4) = 2.7764451051977987
        se = math.sqrt(800 / 3)
        self.assertAlmostEqual(d.df, 4.0)
        self.assertAlmostEqual(d.diff_ci[1], 100 + 2.7764451051977987 * se, places=6)
        # fully separated 3 vs 3: U = 9, exact p = 2 / 20
        self.assertIn(f"| 4 | Mix-ME - Naive MA-ME | 300 (3) | 200 (3) | 100 "
                      f"{st.fmt_ci(d.diff_ci)} | +50.0% [{st.fmt_pct(d.rel_ci[0])}, "
                      f"{st.fmt_pct(d.rel_ci[1])}] | {d.p:.3g} | 9 | 0.1 | stable |", rows)
        # 2 agents: mixme [100, 110, 120] vs naive [90, 100, 110]: U = 3 + 2.5 + 1.5... ties
        d2 = st.welch([100, 110, 120], [90, 100, 110])
        t2 = st.mann_whitney_u([100, 110, 120], [90, 100, 110])
        self.assertEqual(t2.u, 7.0)  # 3 + 2.5 + 1.5 pairs above (two ties of 1/2)
        self.assertIn(f"| 2 | Mix-ME - Naive MA-ME | 110 (3) | 100 (3) | 10 "
                      f"{st.fmt_ci(d2.diff_ci)} | +10.0% [", rows)
        self.assertIn(f"| {d2.p:.3g} | 7 | {t2.p:.3g} (normal) |", rows)
        d3 = st.welch([280, 300, 320], [50, 60, 70])
        self.assertIn(f"| 4 | Mix-ME - SA-ME | 300 (3) | 60 (3) | 240 {st.fmt_ci(d3.diff_ci)} "
                      f"| +400.0% [", rows)

    def test_verdict_pending_with_two_counts(self):
        verdict = section(self.text, "## Verdict: does mixing elites pay more as agents grow?")
        self.assertIn("**Verdict: pending.** The trend test needs at least 3 agent counts", verdict)
        self.assertIn("2 have them so far (2 agents +10.0% [", verdict)
        self.assertIn("4 agents +50.0% [", verdict)
        self.assertIn("Caveats: 3 seeds per method and agent count in the plan. Per agent count "
                      "the Mann-Whitney test of 3 vs 3 seeds cannot go below p = 0.1", verdict)
        self.assertIn("| Mix-ME vs Naive MA-ME | 2, 4 | - | - | - | - | pending (need 3 agent "
                      "counts) |", self.text)

    def test_cost_and_commands(self):
        cost = section(self.text, "## Protocol and cost")
        # 18 units of 100 core-seconds
        self.assertIn("**0.50 core-hours** = 1,800 core-seconds (1,800 training, 0 "
                      "generalisation)", cost)
        self.assertIn("| 2 (a2) | 300.0 (3) | 300.0 (3) | 300.0 (3) | 900.0 |", cost)
        self.assertIn("The whole study took 0.50 core-hours, within the budget of 2 core-hours",
                      cost)
        self.assertIn("- Budget per robot: manyagent_swimmer: iterations = 40", cost)
        rerun = section(self.text, "## How to rerun")
        self.assertIn("mixme study run --plan studies/toy-scaling.yaml --only "
                      "manyagent_swimmer/single-a2/seed1", rerun)
        self.assertIn(f"mixme study report --plan studies/toy-scaling.yaml --out {self.out} "
                      f"--figures {self.figures}", rerun)
        self.assertIn("```yaml\n# a synthetic scaling study\nname: toy-scaling", self.text)

    def test_figure(self):
        with open(os.path.join(self.figures, "scaling.json")) as f:
            fig = json.load(f)
        self.assertEqual(fig["kind"], "study-scaling")
        text = json.dumps(fig)
        for label in ("final QD score", "final QD score vs naive MA-ME (%)", "final coverage",
                      "final max fitness", "number of agents", "Mix-ME", "SA-ME"):
            self.assertIn(label, text)
        for name in ("scaling", "scaling_curves"):
            for ext in ("png", "svg", "json"):
                self.assertTrue(os.path.isfile(os.path.join(self.figures, f"{name}.{ext}")))
        self.assertIn("![scaling](figures/scaling/scaling.png)", self.text)
        self.assertIn("![scaling_curves](figures/scaling/scaling_curves.png)", self.text)


class ScalingTrendTest(unittest.TestCase):
    def report(self, gaps, pending=()):
        tmp = tempfile.TemporaryDirectory(prefix="mixme-scaling-")
        self.addCleanup(tmp.cleanup)
        agents, qd = gap_study(gaps)
        results = write_scaling_study(os.path.join(tmp.name, "results", "toy-scaling"), qd,
                                      agents, pending)
        out = os.path.join(tmp.name, "SCALING.md")
        code, err = run_in_process("--results", results, "--out", out)
        self.assertEqual(code, 0, err)
        with open(out) as f:
            return f.read(), st.read_study(results)

    def test_growing_gap_supports(self):
        text, study = self.report([0.0, 0.1, 0.3, 0.6])
        trend = st.gap_trend(st.scaling_points(study), "mixme", "naive")
        self.assertEqual(trend.counts, [2, 4, 8, 16])
        self.assertEqual(len(trend.y), 12)
        self.assertAlmostEqual(trend.y[3], 0.09)   # 4 agents, seed 1: 109 / 100 - 1
        self.assertGreater(trend.rho, 0.9)
        self.assertLess(trend.p, 0.001)
        self.assertEqual(trend.verdict, "grows")
        self.assertAlmostEqual(trend.mean_rho, 1.0)
        self.assertAlmostEqual(trend.mean_p, 2 / 24)   # 4 counts, exact
        self.assertIn("**Verdict: supported** at this budget.", text)
        self.assertIn(f"is {trend.rho:+.2f} (two-sided permutation p = {trend.p:.3g})", text)
        self.assertIn(f"| Mix-ME vs Naive MA-ME | 2, 4, 8, 16 | {trend.rho:+.2f} | {trend.p:.3g} "
                      f"| +1.00 | 0.0833 |", text)
        self.assertRegex(text, r"\| Mix-ME vs Naive MA-ME \| 2, 4, 8, 16 \|[^\n]*\| grows \|")

    def test_shrinking_gap_contradicts(self):
        text, _ = self.report([0.6, 0.3, 0.1, 0.0])
        self.assertIn("**Verdict: contradicted** at this budget.", text)
        self.assertIn("shrinks with the number of agents", text)

    def test_flat_gap_not_shown(self):
        text, study = self.report([0.2, 0.25, 0.15, 0.2])
        trend = st.gap_trend(st.scaling_points(study), "mixme", "naive")
        self.assertGreater(trend.p, 0.05)
        self.assertIn("**Verdict: not shown** at this budget.", text)
        self.assertRegex(text, r"\| Mix-ME vs Naive MA-ME \|[^\n]*\| no significant trend \|")

    def test_partial_study(self):
        pending = {(16, "mixme", 1), (16, "mixme", 2), (16, "mixme", 3), (8, "naive", 3)}
        text, _ = self.report([0.0, 0.1, 0.3, 0.6], pending)
        self.assertIn("Finished units: 32 of 36 the plan lists; pending: 4.", text)
        self.assertIn("`manyagent_swimmer/mixme-a16/seed1`", section(text, "## Pending units"))
        self.assertIn("| 16 (a16) | Mix-ME | 0 | missing | missing | missing | 1, 2, 3 |", text)
        self.assertIn("| 8 (a8) | Naive MA-ME | 2 |", text)
        self.assertIn("| 16 | Mix-ME - Naive MA-ME | - (0) | 100 (3) | pending: 0 vs 3 seeds "
                      "(need 2) |", text)
        # three counts remain: the test runs on 9 points (more than 8: Monte Carlo p)
        self.assertIn("of the 9 per-seed relative gaps", text)
        self.assertIn("Provisional: 4 Mix-ME or naive MA-ME units are pending", text)
        # naive-a8/seed3 is estimated from its group's mean, mixme-a16 from the other methods
        # at 16 agents (100 core-s each)
        self.assertIn("Estimated cost of 4 of the 4 pending units (the mean of the finished "
                      "units of the same agent count and method, else of the same agent "
                      "count): 0.11 core-hours, so the study comes to about 1.00 core-hours, "
                      "against the budget of 2 core-hours", text)

    def test_deterministic(self):
        a, _ = self.report([0.0, 0.1, 0.3, 0.6])
        b, _ = self.report([0.0, 0.1, 0.3, 0.6])
        strip = lambda t: re.sub(r"/tmp/mixme-scaling-[^/ ]+", "TMP", t)  # noqa: E731
        self.assertEqual(strip(a), strip(b))


class ScalingStatisticsTest(unittest.TestCase):
    def test_partition_agents(self):
        self.assertEqual(st.partition_agents("16x2"), 16)
        self.assertEqual(st.partition_agents(" 4 x 2 "), 4)
        self.assertIsNone(st.partition_agents("8"))
        self.assertIsNone(st.partition_agents(None))

    def test_monte_carlo_permutation_p_matches_exact(self):
        # 6 points with ties in x: exact (720 permutations, p = 128 / 720); the Monte Carlo
        # estimate on the same data agrees within its noise (sd ~ 0.0012)
        x = [1, 1, 2, 2, 3, 3]
        y = [0.1, 0.3, 0.2, 0.5, 0.4, 0.7]
        exact = st.spearman_permutation_p(x, y)
        self.assertAlmostEqual(exact, 128 / 720)
        self.assertAlmostEqual(st.spearman_p(x, y), exact)
        saved = st.PERMUTATION_EXACT_MAX
        st.PERMUTATION_EXACT_MAX = 4
        try:
            mc = st.spearman_p(x, y)
        finally:
            st.PERMUTATION_EXACT_MAX = saved
        self.assertLess(abs(mc - exact), 0.005)
        # perfectly ordered 12 points: only the identity-like orderings are as extreme
        p = st.spearman_p(range(12), range(12))
        self.assertLess(p, 1e-4)
        self.assertGreaterEqual(p, 1 / (1 + st.PERMUTATION_RESAMPLES))

    def test_not_a_scaling_study(self):
        # the policy-size toy (variants without partition) keeps its report
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            _, policy = ms.main(tmp)
            study = st.read_study(policy)
            self.assertFalse(st.is_scaling_study(study))
            self.assertTrue(study.is_policy_size)

    def test_scaling_study_is_reported_alone(self):
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            toy, _ = ms.main(tmp)
            scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                          [2, 4])
            out = os.path.join(tmp, "SCALING.md")
            r = run_report("--results", toy, "--results", scaling, "--out", out)
            self.assertEqual(r.returncode, 2)
            self.assertIn("mixme: error: ", r.stderr)
            self.assertIn("is reported on its own", r.stderr)
            self.assertFalse(os.path.exists(out))

    def test_scaling_report_does_not_replace_results_md(self):
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                          [2, 4])
            out = os.path.join(tmp, "RESULTS.md")
            code, err = run_in_process("--results", scaling, "--out", out)
            self.assertEqual(code, 2)
            self.assertIn("is a scaling study: its report does not replace RESULTS.md; give "
                          "--out docs/SCALING.md", err)
            self.assertFalse(os.path.exists(out))

    def test_notes(self):
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                          [2, 4])
            os.makedirs(os.path.join(tmp, "studies"))
            with open(os.path.join(tmp, "studies", "toy-scaling-notes.md"), "w") as f:
                f.write("The a16 units ran on a loaded machine.\n")
            out = os.path.join(tmp, "SCALING.md")
            code, err = run_in_process("--results", scaling, "--out", out)
            self.assertEqual(code, 0, err)
            with open(out) as f:
                verdict = section(f.read(), "## Verdict")
            self.assertIn("Notes (studies/toy-scaling-notes.md):\n\nThe a16 units ran on a "
                          "loaded machine.", verdict)

    def test_one_seed_each_shows_the_gaps_without_tests(self):
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            pending = {(a, m, k) for a in (2, 4) for m in METHODS for k in (2, 3)}
            scaling = write_scaling_study(os.path.join(tmp, "results", "toy-scaling"), TWO,
                                          [2, 4], pending)
            out = os.path.join(tmp, "SCALING.md")
            code, err = run_in_process("--results", scaling, "--out", out)
            self.assertEqual(code, 0, err)
            with open(out) as f:
                text = f.read()
            # seed 1: mixme 100 vs naive 90 at 2 agents, 280 vs 180 at 4
            self.assertIn("0 have them so far. Mix-ME's relative gap over naive MA-ME in mean "
                          "final QD score so far, without CIs or tests: 2 agents +11.1% (1 vs 1 "
                          "seeds); 4 agents +55.6% (1 vs 1 seeds).", text)

    def test_study_without_finished_units(self):
        with tempfile.TemporaryDirectory(prefix="mixme-scaling-") as tmp:
            root = os.path.join(tmp, "results", "toy-scaling")
            write_scaling_plan(root, [2, 4, 8])
            out = os.path.join(tmp, "SCALING.md")
            code, err = run_in_process("--results", root, "--out", out)
            self.assertEqual(code, 0, err)
            with open(out) as f:
                text = f.read()
            self.assertIn("Finished units: 0 of 27 the plan lists; pending: 27.", text)
            self.assertIn("**scaling** — not drawn (no data yet).", text)
            self.assertIn("No unit has finished yet.", text)
            self.assertIn("**Verdict: pending.**", text)


if __name__ == "__main__":
    unittest.main()
