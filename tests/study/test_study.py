#!/usr/bin/python3
"""Checks python/mixme_study.py (the study report) on synthetic results folders written by
make_study.py: the statistics against hand-computed values, the verdict rule on constructed
cases, the tables of a partial study, the figures (through their JSON descriptions), notes and
deviations, and the errors on bad input. Run with Debian's python (unittest; pytest runs these
too where it is installed):

    /usr/bin/python3 -m unittest discover -s tests/study -p 'test_*.py'
"""

import contextlib
import io
import json
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(SOURCE, "python"))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import make_study as ms  # noqa: E402
import mixme_study as st  # noqa: E402

SCRIPT = os.path.join(SOURCE, "python", "mixme_study.py")


def run_report(*args):
    return subprocess.run([sys.executable, SCRIPT, "report", *args], capture_output=True,
                          text=True)


def run_in_process(*args, figures=False):
    """st.main in this process (faster than a subprocess); figures=False writes only the
    JSON descriptions. Returns (exit code, stderr)."""
    saved = list(st.FIGURE_FORMATS)
    if not figures:
        st.FIGURE_FORMATS[:] = []
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = st.main(["report", *args])
            except SystemExit as e:
                code = e.code
    finally:
        st.FIGURE_FORMATS[:] = saved
    return code, err.getvalue()


def section(text, heading):
    """The Markdown from `heading` to the next heading of the same or a higher level."""
    level = len(heading) - len(heading.lstrip("#"))
    start = text.index(heading)
    rest = text[start + len(heading):]
    m = re.search(r"^#{1,%d} " % level, rest, flags=re.M)
    return heading + (rest[:m.start()] if m else rest)


class StatisticsTest(unittest.TestCase):
    def test_exact_u_without_ties(self):
        # all 20 orderings of 3 vs 3 equally likely; U = 0 is the single most extreme one
        t = st.mann_whitney_u([1, 2, 3], [4, 5, 6])
        self.assertEqual((t.u, t.method), (0.0, "exact"))
        self.assertAlmostEqual(t.p, 2 / 20)
        t = st.mann_whitney_u([6, 5, 4], [1, 2, 3])
        self.assertEqual(t.u, 9.0)
        self.assertAlmostEqual(t.p, 0.1)
        # 5 vs 5 fully separated: 2 / C(10, 5)
        self.assertAlmostEqual(st.mann_whitney_u(range(5), range(5, 10)).p, 2 / 252)
        # a = [1, 4], b = [2, 3]: U = 2 = the mean, p = 1
        t = st.mann_whitney_u([1, 4], [2, 3])
        self.assertEqual(t.u, 2.0)
        self.assertAlmostEqual(t.p, 1.0)
        # a = [1, 2, 5], b = [3, 4, 6]: U = 2; P(U <= 2) = (1 + 1 + 2) / 20
        t = st.mann_whitney_u([1, 2, 5], [3, 4, 6])
        self.assertEqual(t.u, 2.0)
        self.assertAlmostEqual(t.p, 2 * 4 / 20)

    def test_exact_null_distribution(self):
        self.assertEqual(list(st._exact_u_counts(2, 2)), [1, 1, 2, 1, 1])
        counts = st._exact_u_counts(4, 6)
        self.assertEqual(sum(counts), math.comb(10, 4))
        self.assertEqual(list(counts), list(counts[::-1]))
        self.assertAlmostEqual(st.min_exact_p(3, 3), 0.1)
        self.assertAlmostEqual(st.min_exact_p(4, 4), 2 / 70)

    def test_normal_u_with_ties(self):
        # a = [1, 2, 2], b = [2, 3, 3]: U = 0 + 0.5 + 0.5 = 1; ties: 2 (x3), 3 (x2)
        # var = 9/12 * (7 - (24 + 6) / 30) = 4.5, mu = 4.5, z = (3.5 - 0.5) / sqrt(4.5) = sqrt 2
        # p = 2 * (1 - Phi(sqrt 2)) = erfc(1)
        t = st.mann_whitney_u([1, 2, 2], [2, 3, 3])
        self.assertEqual((t.u, t.method), (1.0, "normal"))
        self.assertAlmostEqual(t.p, math.erfc(1.0), places=12)
        t = st.mann_whitney_u([5, 5], [5, 5])
        self.assertEqual((t.u, t.p), (2.0, 1.0))

    def test_t_distribution(self):
        # hand-checkable: df = 1 is Cauchy, df = 2 has a closed form
        self.assertAlmostEqual(st.t_cdf(0.0, 5), 0.5, places=12)
        self.assertAlmostEqual(st.t_cdf(1.0, 1), 0.75, places=12)
        self.assertAlmostEqual(st.t_cdf(2.0, 2), 0.5 + 2 / (2 * math.sqrt(6)), places=12)
        self.assertAlmostEqual(st.t_cdf(-2.0, 2), 0.5 - 2 / (2 * math.sqrt(6)), places=12)
        # table quantiles
        self.assertAlmostEqual(st.t_ppf(0.975, 2), 4.302652729911275, places=9)
        self.assertAlmostEqual(st.t_ppf(0.975, 8), 2.3060041350333704, places=9)
        self.assertAlmostEqual(st.t_ppf(0.025, 8), -2.3060041350333704, places=9)
        self.assertAlmostEqual(st.t_cdf(st.t_ppf(0.9, 3.7), 3.7), 0.9, places=10)

    def test_t_interval(self):
        lo, hi = st.t_interval([1.0, 2.0, 3.0])   # mean 2, s = 1, n = 3
        half = 4.302652729911275 / math.sqrt(3)
        self.assertAlmostEqual(lo, 2 - half, places=9)
        self.assertAlmostEqual(hi, 2 + half, places=9)
        self.assertEqual(st.t_interval([3.0, 3.0, 3.0]), (3.0, 3.0))
        self.assertEqual(st.t_interval([5.0]), (5.0, 5.0))
        self.assertTrue(all(math.isnan(v) for v in st.t_interval([])))

    def test_welch(self):
        # a = 1, 2, 3 (s^2 = 1); b = 4, 6, 8 (s^2 = 4): se^2 = 1/3 + 4/3, df = 50 / 17
        w = st.welch([1, 2, 3], [4, 6, 8])
        self.assertEqual(w.diff, -4.0)
        self.assertAlmostEqual(w.se, math.sqrt(5 / 3), places=12)
        self.assertAlmostEqual(w.df, 50 / 17, places=12)
        self.assertAlmostEqual(w.t, -3.0983866769659336, places=10)
        self.assertAlmostEqual(w.p, 0.05478676604107639, places=9)
        half = st.t_ppf(0.975, 50 / 17) * math.sqrt(5 / 3)
        self.assertAlmostEqual(w.diff_ci[0], -4 - half, places=9)
        # relative: -4 / 6 with delta-method se sqrt(1 / (3 * 36) + 4 * 4 / (3 * 6 ** 4))
        self.assertAlmostEqual(w.rel, -2 / 3, places=12)
        rse = math.sqrt(1 / 108 + 16 / 3888)
        rdf = (1 / 108 + 16 / 3888) ** 2 / ((1 / 108) ** 2 / 2 + (16 / 3888) ** 2 / 2)
        self.assertAlmostEqual(w.rel_ci[1], -2 / 3 + st.t_ppf(0.975, rdf) * rse, places=9)
        self.assertAlmostEqual(w.sd_pooled, math.sqrt(2.5), places=12)
        # no spread: the difference is exact
        w = st.welch([12.0, 12.0], [10.0, 10.0])
        self.assertEqual((w.diff, w.diff_ci, w.p), (2.0, (2.0, 2.0), 0.0))
        self.assertTrue(math.isnan(st.welch([1.0, 3.0], [0.0, 0.0]).rel))

    def test_tost_and_one_sided(self):
        # 9, 10, 11 against itself: diff 0, se = sqrt(2 / 3), df = 4; margin 2:
        # TOST p = P(T4 > 2 / se) = 0.0352...
        w = st.welch([9, 10, 11], [9, 10, 11])
        self.assertAlmostEqual(w.df, 4.0)
        self.assertAlmostEqual(st.tost_p(w, 2.0), 0.03524199845510997, places=9)
        self.assertEqual(st.tost_p(w, 0.0), 1.0)
        # one-sided: H1 diff > -2 has the same p here; H1 diff < 2 too
        self.assertAlmostEqual(st.one_sided_p(w, -2.0, upper=False), 0.03524199845510997,
                               places=9)
        self.assertAlmostEqual(st.one_sided_p(w, 2.0, upper=True), 0.03524199845510997,
                               places=9)

    def test_holm(self):
        # sorted 0.01, 0.03, 0.04: 3 x 0.01, max(0.03, 2 x 0.03), max(0.06, 1 x 0.04)
        self.assertEqual(st.holm([0.01, 0.04, 0.03]), [0.03, 0.06, 0.06])
        adj = st.holm([0.02, math.nan, 0.5])
        self.assertEqual(adj[0], 0.04)
        self.assertTrue(math.isnan(adj[1]))
        self.assertEqual(adj[2], 0.5)
        self.assertEqual(st.holm([0.6, 0.9]), [1.0, 1.0])

    def test_coverage_check_runs(self):
        # a tiny run of the simulation docs/STUDY.md quotes (2,000 studies per row there)
        rows = st.coverage_check(reps=30, boot=40)
        self.assertEqual(len(rows), 24)
        self.assertTrue(all(0.0 <= r[3] <= 1.0 for r in rows))
        self.assertEqual({(r[0], r[1]) for r in rows},
                         {(d, n) for d in ("normal", "skewed") for n in (5, 10)})

    def test_power(self):
        # against the noncentral t (scipy.stats.nct): 0.549385597..., 0.886970202...
        self.assertAlmostEqual(st.t_power(1.5, 5), 0.5493855978, places=6)
        self.assertAlmostEqual(st.t_power(1.5, 10), 0.8869702023, places=6)
        self.assertAlmostEqual(st.t_power(0.0, 5), 0.05, places=6)

    def test_spearman(self):
        self.assertAlmostEqual(st.spearman_rho([2, 3, 4, 6], [0.1, 0.2, 0.5, 0.9]), 1.0)
        self.assertAlmostEqual(st.spearman_rho([1, 2, 3], [3, 2, 1]), -1.0)
        self.assertAlmostEqual(st.spearman_permutation_p([2, 3, 4, 6], [1, 2, 3, 4]), 2 / 24)
        self.assertAlmostEqual(st.spearman_permutation_p(range(5), range(5)), 2 / 120)
        # tied agent counts (2, 2, 3, 4, 6): rho of a perfect order is below 1, and the
        # exact p counts every permutation of y
        rho = st.spearman_rho([2, 2, 3, 4, 6], [1, 2, 3, 4, 5])
        self.assertAlmostEqual(rho, 0.9746794344808963, places=9)
        self.assertAlmostEqual(st.spearman_permutation_p([2, 2, 3, 4, 6], [1, 2, 3, 4, 5]),
                               4 / 120)


class TrendTest(unittest.TestCase):
    t = np.linspace(0, 1, 101)

    def test_stable(self):
        tr = st.curve_trend(self.t, 2 * (1 - np.exp(-5 * self.t)), 1 - np.exp(-5 * self.t))
        self.assertEqual(tr.status, "stable")
        self.assertGreater(tr.gap_end, 0)
        self.assertGreater(tr.slope_a, tr.slope_b)

    def test_crossing(self):
        tr = st.curve_trend(self.t, 10 * self.t ** 4, 9 * (1 - np.exp(-8 * self.t)))
        self.assertEqual(tr.status, "crossing")

    def test_converging(self):
        # a leads by 0.1 at the end, b gains 0.1 per 10% of the budget: closes in one window
        tr = st.curve_trend(self.t, np.full_like(self.t, 5.0), 4.9 - (1 - self.t) * 1.0)
        self.assertEqual(tr.status, "converging")
        self.assertAlmostEqual(tr.slope_b, 0.1)
        self.assertAlmostEqual(tr.slope_a, 0.0)
        # the same gap closing ten times slower stays stable
        tr = st.curve_trend(self.t, np.full_like(self.t, 5.0), 4.9 - (1 - self.t) * 0.1)
        self.assertEqual(tr.status, "stable")


def comparison(a, b, relation="greater", trend="stable"):
    tr = st.Trend(trend, 0.0, 0.0, 0.0, "")
    return st.decide(st.Comparison("ant", "qd_score", "mixme", "naive", relation,
                                   np.asarray(a, float), np.asarray(b, float), tr))


class VerdictTest(unittest.TestCase):
    win = [110, 111, 112, 113, 114]
    base = [100, 101, 102, 103, 104]
    # ten seeds whose means are equal: TOST at one pooled SD can establish equivalence
    ten = [100.0, 101.0, 99.0, 100.5, 99.5, 100.2, 99.8, 100.9, 99.1, 100.0]
    ten_b = ten[::-1]

    def test_clear_win(self):
        c = comparison(self.win, self.base)
        self.assertEqual(c.verdict, st.REPRODUCED)
        self.assertAlmostEqual(c.test.p, 2 / 252)   # U is shown beside the Welch test
        self.assertAlmostEqual(c.welch.diff, 10.0)
        self.assertLess(c.p_diff, 1e-5)
        self.assertGreater(c.welch.diff_ci[0], 0)
        self.assertAlmostEqual(c.margin, math.sqrt(2.5))   # one pooled seed SD

    def test_clear_loss(self):
        c = comparison(self.base, self.win)
        self.assertEqual(c.verdict, st.NOT_REPRODUCED)
        self.assertIn("opposite direction", c.reason)

    def test_end_of_budget_never_changes_a_verdict(self):
        for trend in ("crossing", "converging"):
            self.assertEqual(comparison(self.win, self.base, trend=trend).verdict,
                             st.REPRODUCED)
            self.assertEqual(comparison(self.base, self.win, trend=trend).verdict,
                             st.NOT_REPRODUCED)

    def test_missing_units(self):
        c = comparison([110], self.base)
        self.assertEqual(c.verdict, st.INCONCLUSIVE)
        self.assertIn("pending", c.reason)
        self.assertIsNone(c.test)
        self.assertEqual(comparison([], []).verdict, st.INCONCLUSIVE)

    def test_three_seeds_decide_with_the_t_test(self):
        # fully separated 3 vs 3: U's p cannot go below 0.1, Welch's t = 12.2 on 4 df can
        c = comparison([110, 111, 112], [100, 101, 102])
        self.assertAlmostEqual(c.test.p, 0.1)
        self.assertEqual(c.verdict, st.REPRODUCED)

    def test_equal_needs_tost(self):
        # five seeds: t x se alone exceeds one SD, so equivalence cannot be shown
        a, b = [100.0, 100.5, 101.0, 99.5, 100.2], [100.1, 100.4, 99.8, 100.9, 99.9]
        c = comparison(a, b)
        self.assertEqual(c.verdict, st.INCONCLUSIVE)
        self.assertGreater(c.p_eq, 0.05)
        self.assertEqual(comparison(a, b, "direction").verdict, st.INCONCLUSIVE)
        # ten seeds, equal means: TOST p = P(T18 > 1 / sqrt(2 / 10)) < 0.05 -> equal
        c = comparison(self.ten, self.ten_b)
        self.assertEqual(c.welch.diff, 0.0)
        self.assertAlmostEqual(c.p_eq, 1 - st.t_cdf(1 / math.sqrt(0.2), 18), places=9)
        self.assertEqual(c.verdict, st.NOT_REPRODUCED)
        self.assertIn("equal: TOST", c.reason)
        self.assertEqual(comparison(self.ten, self.ten_b, "direction").verdict, st.EQUAL)

    def test_noisy_overlap_is_inconclusive(self):
        c = comparison([80, 130, 95, 120, 105], [90, 125, 100, 85, 110])
        self.assertEqual(c.verdict, st.INCONCLUSIVE)

    def test_at_least_and_at_most(self):
        self.assertEqual(comparison(self.ten, self.ten_b, "at least").verdict, st.REPRODUCED)
        self.assertIn("non-inferior", comparison(self.ten, self.ten_b, "at least").reason)
        self.assertEqual(comparison(self.base, self.win, "at least").verdict,
                         st.NOT_REPRODUCED)
        self.assertEqual(comparison(self.win, self.base, "at least").verdict, st.REPRODUCED)
        self.assertEqual(comparison(self.ten, self.ten_b, "at most").verdict, st.REPRODUCED)
        self.assertEqual(comparison(self.win, self.base, "at most").verdict,
                         st.NOT_REPRODUCED)
        self.assertEqual(comparison(self.base, self.win, "at most").verdict, st.REPRODUCED)
        # four seeds, equal means: non-inferiority p = P(T6 > 1 / sqrt(1 / 2)) = 0.103
        four = [100.0, 100.5, 101.0, 100.3]
        c = comparison(four, four[::-1], "at least")
        self.assertAlmostEqual(c.p_eq, 1 - st.t_cdf(math.sqrt(2), 6), places=9)
        self.assertEqual(c.verdict, st.INCONCLUSIVE)

    def test_direction(self):
        self.assertEqual(comparison(self.win, self.base, "direction").verdict, st.A_HIGHER)
        self.assertEqual(comparison(self.base, self.win, "direction").verdict, st.B_HIGHER)

    def test_holm_within_a_family(self):
        # Welch p = 0.0369 alone (t = 2.5 on 8 df): reproduced; two such in one family:
        # Holm p = 2 x 0.0369 = 0.0739 for both, inconclusive
        a, b = [2.5, 3.5, 4.5, 5.5, 6.5], [0.0, 1.0, 2.0, 3.0, 4.0]
        self.assertAlmostEqual(comparison(a, b).p_diff, 0.03694203771362407, places=9)
        self.assertEqual(comparison(a, b).verdict, st.REPRODUCED)
        tr = st.Trend("stable", 0.0, 0.0, 0.0, "")
        comps = [st.measure(st.Comparison("ant", "qd_score", "mixme", "naive", "greater",
                                          np.asarray(a, float), np.asarray(b, float), tr))
                 for _ in range(2)]
        st.decide_family(comps)
        for c in comps:
            self.assertEqual(c.verdict, st.INCONCLUSIVE)
            self.assertAlmostEqual(c.outcomes["all"][2], 2 * 0.03694203771362407, places=9)

    def test_combine(self):
        R, N, I = st.REPRODUCED, st.NOT_REPRODUCED, st.INCONCLUSIVE
        self.assertEqual(st.combine([R, R]), R)
        self.assertEqual(st.combine([R, I]), I)
        self.assertEqual(st.combine([R, I, N]), N)
        self.assertEqual(st.combine([]), I)
        self.assertEqual(st.join_versions({"offset": R, "raw": R}), R)
        self.assertEqual(st.join_versions({"offset": R, "raw": I}), st.DEPENDS)


class ToyStudyTest(unittest.TestCase):
    """The partial toy study (3 seeds planned, 3 units pending) and its policy-size plan."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="mixme-study-")
        cls.toy, cls.policy = ms.main(cls.tmp)
        studies = os.path.join(cls.tmp, "studies")
        os.makedirs(studies)
        cls.note3 = "The toy study has 3 seeds.\n\n- a *list* item\n\n#### sub-heading kept"
        with open(os.path.join(studies, "toy-notes.md"), "w") as f:
            f.write(f"# Notes\n\nIntro.\n\n## Claim 3\n\n{cls.note3}\n\n## Claim 5\n\nFive.\n")
        with open(os.path.join(studies, "toy-deviations.md"), "w") as f:
            f.write("- 40 iterations instead of 1000.\n")
        cls.out = os.path.join(cls.tmp, "RESULTS.md")
        cls.figures = os.path.join(cls.tmp, "results", "figures")
        cls.result = run_report("--results", cls.toy, "--results", cls.policy, "--out",
                                cls.out, "--figures", cls.figures)
        with open(cls.out) as f:
            cls.text = f.read()

    def figure(self, name):
        for ext in ("png", "svg"):
            path = os.path.join(self.figures, f"{name}.{ext}")
            self.assertGreater(os.path.getsize(path), 1000, path)
        with open(os.path.join(self.figures, f"{name}.json")) as f:
            return json.load(f)["axes"]

    def test_runs(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertIn(self.out, self.result.stdout)

    def test_results_table(self):
        ant = section(self.text, "### ant (4 agents)")
        # seeds 1-3 scale by 0.99, 1.00, 1.01: mean 100, s = 1, 100 +- 4.3027 / sqrt(3)
        row = next(l for l in ant.splitlines() if l.startswith("| SA-ME |"))
        self.assertTrue(row.startswith("| SA-ME | 3 | 100 [97.52, 102.5] | 99 [96.52, 101.5] |"),
                        row)
        # offset share (qd - raw) / qd = 1 / qd; no corrected metrics: a dash
        self.assertIn("| 1.0% [1.0%, 1.0%] |", row)
        self.assertTrue(row.endswith("| — | - |"), row)
        # two seeds 158.4, 160: 159.2 +- 12.706 x 1.1314 / sqrt(2)
        row = next(l for l in ant.splitlines() if l.startswith("| Mix-ME |"))
        self.assertTrue(row.startswith("| Mix-ME | 2 | 159.2 [149, 169.4] |"), row)
        self.assertTrue(row.endswith("| 3 |"), row)  # pending seed
        self.assertIn("| method | n | QD score (offset) | raw QD (sum of f) | mean elite fitness | "
                      "offset share | coverage | max fitness archived | max fitness corrected | "
                      "pending seeds |", ant)
        walker = section(self.text, "### walker2d (2 agents)")
        row = next(l for l in walker.splitlines() if l.startswith("| Naive MA-ME |"))
        self.assertIn("| 2 |", row)
        # the policy-size plan gets its own table per robot, one row per method and size
        policy = section(self.text, "### Policy-size study `toy-policy`")
        rows = [l for l in section(policy, "#### ant (4 agents)").splitlines()
                if l.startswith("| SA-ME h") or l.startswith("| Mix-ME h")]
        self.assertEqual([r.split(" | ")[0] for r in rows],
                         ["| SA-ME h16", "| SA-ME h64", "| Mix-ME h16", "| Mix-ME h64"])
        self.assertTrue(all(r.split(" | ")[1] == "2" for r in rows), rows)

    def test_pending_units(self):
        pending = section(self.text, "## Pending units")
        for unit in ("ant/mixme/seed3", "walker2d/single/seed3", "walker2d/naive/seed3"):
            self.assertIn(f"`{unit}`", pending)
        self.assertIn("Started, unfinished: `walker2d/naive/seed3`", pending)
        self.assertNotIn("tmp-4242", self.text)  # a unit folder still being recorded
        self.assertIn("Finished units: 15 of 18 the plan lists; pending: 3.", self.text)

    def test_protocol_and_cost(self):
        cost = section(self.text, "## Protocol and cost")
        # 15 finished units of 60 + 6 core-seconds
        self.assertEqual((st.hours(15 * 66), st.hours(15 * 6), st.hours(3 * 66)),
                         ("0.28", "0.025", "0.055"))
        self.assertIn("**0.28** in total (0.25 training, 0.025 generalisation)", cost)
        self.assertIn("| ant | 0.055 (3) | 0.055 (3) | 0.037 (2) | 0.15 |", cost)
        self.assertIn("multipliers: gravity = [0.5, 1.0, 1.5]", cost)
        self.assertIn("mixme study run --plan studies/toy.yaml --only ant/mixme/seed3",
                      self.text)
        self.assertIn("mixme study run --plan studies/toy-policy.yaml   # the policy-size study",
                      section(self.text, "## How to rerun"))
        self.assertIn("Policy-size study `toy-policy`", cost)
        # the 3 pending units stand in for their group's finished units (66 core-s each)
        self.assertIn("Estimated cost of 3 of the 3 pending units (the mean of the finished "
                      "units of the same robot and method, else of the same robot, else of the "
                      f"same method): 0.055 core-hours, so the study comes to about "
                      f"{st.hours(18 * 66)} core-hours.", cost)
        self.assertIn("- Budget per robot: ant: iterations = 40, batch_size = 32, "
                      "episode_length = 100; walker2d: ", cost)
        self.assertIn("iterations 40, cells 128, hidden 16x16; iterations 40, cells 128, "
                      "hidden 64x64", cost)
        self.assertIn("mixme study report --plan studies/toy.yaml --plan "
                      "studies/toy-policy.yaml --out", self.text)

    def test_cost_estimate_of_groups_without_a_finished_unit(self):
        # a policy-size plan whose Mix-ME sizes have not started: their units are estimated
        # from the same robot's finished units, not left out of the estimate
        with tempfile.TemporaryDirectory(prefix="mixme-study-cost-") as tmp:
            folder = os.path.join(tmp, "toy-policy")
            shutil.copytree(self.policy, folder)
            for h in (16, 64):
                shutil.rmtree(os.path.join(folder, "ant", f"mixme-h{h}"))
            lines = "\n".join(st.cost_lines(st.read_study(folder)))
        self.assertIn("Core-hours of the 4 finished units", lines)
        self.assertIn("Estimated cost of 4 of the 4 pending units", lines)
        self.assertIn(f"{st.hours(4 * 66)} core-hours, so the study comes to about "
                      f"{st.hours(8 * 66)} core-hours.", lines)

    def test_claims(self):
        for n in range(1, 10):
            self.assertIn(f"### Claim {n}: ", self.text)
        self.assertIn("Power per comparison with n = 3 seeds per method", self.text)
        # the Welch t test decides from 2-3 seeds when the spread is small (1%)
        claim1 = section(self.text, "### Claim 1: ")
        self.assertTrue(claim1.startswith("### Claim 1: reproduced"), claim1)
        self.assertIn("> First, we see that across environments with more than 2 agents (Ant, "
                      "HalfCheetah, Hopper), Mix-ME consistently outperforms the naive "
                      "multi-agent baseline on every metric. (paper.tex L350-352)", claim1)
        self.assertIn("Scope (counted in the verdict): ant; not in this study: halfcheetah, "
                      "hopper.", claim1)
        self.assertIn("Provisional: 1 units this claim needs are pending (`ant/mixme/seed3`)",
                      claim1)
        self.assertEqual(claim1.count("| ant | "), 4)   # QD offset, raw QD, coverage, max
        # each QD definition's family: its QD score, coverage and max fitness
        self.assertIn("Holm family size: 3 (QD score with offset), 3 (raw sum of fitnesses)",
                      claim1)
        # claim 2 is Walker2d's; claim 5 Ant's: walker2d's max fitness is an extension
        claim5 = section(self.text, "### Claim 5: ")
        self.assertIn("Extensions (robots outside the sentence's scope", claim5)
        self.assertIn("| walker2d | max fitness (archived) |",
                      claim5.split("Extensions")[1])
        self.assertNotIn("| walker2d |", claim5.split("Extensions")[0])
        # claim 9: SA-ME's QD at the larger size against the smaller one (L438)
        claim9 = section(self.text, "### Claim 9: ")
        self.assertIn("SA-ME h64 <= SA-ME h16", claim9)
        self.assertIn("(paper.tex L438)", claim9)

    def test_notes_and_deviations(self):
        claim3 = section(self.text, "### Claim 3: ")
        self.assertIn(self.note3, claim3)
        self.assertNotIn("Five.", claim3)
        self.assertIn("Five.", section(self.text, "### Claim 5: "))
        self.assertNotIn("Intro.", self.text)
        self.assertIn("- 40 iterations instead of 1000.",
                      section(self.text, "## Deviations the results depend on"))

    def test_figures_linked(self):
        for name in ("learning_curves", "relative_qd", "generalisation", "policy_size"):
            self.assertIn(f"![{name}](results/figures/{name}.png)", self.text)

    def test_learning_curves_figure(self):
        axes = self.figure("learning_curves")
        titles = [a["title"] for a in axes]
        self.assertEqual(titles, [f"{r}: {m}" for r in ("ant (4 agents)", "walker2d (2 agents)")
                                  for m in ("QD score", "coverage", "max fitness")])
        for a in axes:
            self.assertEqual(a["xlabel"], "environment steps")
            self.assertEqual(a["bands"], 3)
            self.assertEqual([ln["points"] for ln in a["lines"]], [st.CURVE_POINTS] * 3)
        self.assertEqual([ln["label"] for ln in axes[0]["lines"]],
                         ["SA-ME (n=3)", "Naive MA-ME (n=3)", "Mix-ME (n=2)"])

    def test_relative_figure(self):
        ax, raw = self.figure("relative_qd")
        self.assertIn("QD score (with offset)", ax["title"])
        self.assertIn("raw sum of fitnesses", raw["title"])
        # ordered by agents: walker2d (2) before ant (4)
        self.assertEqual(ax["xticklabels"], ["walker2d\n(2 agents)", "ant\n(4 agents)"])
        heights = {b["label"]: b["heights"] for b in ax["bars"]}
        self.assertAlmostEqual(heights["Naive MA-ME"][1], 30.0, places=6)
        self.assertAlmostEqual(heights["Mix-ME"][0], 100 * (110 / 89.55 - 1), places=6)

    def test_generalisation_figure(self):
        axes = self.figure("generalisation")
        self.assertEqual([a["title"] for a in axes],
                         ["ant: gravity", "ant: leg", "walker2d: gravity", "walker2d: leg"])
        self.assertEqual([ln["points"] for ln in axes[0]["lines"]], [3, 3, 3])
        self.assertEqual(axes[1]["xlabel"], "leg strength multiplier")

    def test_policy_size_figure(self):
        (ax,) = self.figure("policy_size")
        self.assertEqual(ax["title"], "ant: final QD score")
        self.assertEqual(ax["errorbars"], ["SA-ME", "Mix-ME"])
        self.assertEqual(ax["xticklabels"], ["16", "64"])

    def test_deterministic(self):
        out = os.path.join(self.tmp, "again.md")
        r = run_report("--results", self.toy, "--results", self.policy, "--out", out,
                       "--figures", self.figures)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            again = f.read()
        strip = lambda t: re.sub(r"--out \S+", "", t)  # noqa: E731
        self.assertEqual(strip(again), strip(self.text))


def clear_study(root, mixme_ant=160.0, mixme_kind="saturating", seeds=5, skip=(), extra=None,
                plan="clear"):
    """ant (4), hopper (3), walker2d (2) with 5 seeds where the paper's claims 1-3 and 5 hold;
    Mix-ME's final QD on ant and its curve shape are parameters."""
    ms.write_plan(root, plan, ["ant", "hopper", "walker2d"], ["single", "naive", "mixme"],
                  list(range(1, seeds + 1)), generalisation=False)
    qd = {"ant": (100, 130, mixme_ant), "hopper": (100, 120, 140), "walker2d": (100, 130, 128)}
    cov = {"ant": (0.2, 0.3, 0.4), "hopper": (0.2, 0.3, 0.35), "walker2d": (0.2, 0.4, 0.3)}
    fit = {"ant": (20, 12, 14), "hopper": (20, 12, 14), "walker2d": (20, 16, 12)}
    agents = {"ant": 4, "hopper": 3, "walker2d": 2}
    for robot in qd:
        for k, method in enumerate(("single", "naive", "mixme")):
            for seed in range(1, seeds + 1):
                if (robot, method, seed) in skip:
                    continue
                j = 1 + 0.004 * (seed - 3)
                kind = mixme_kind if (robot, method) == ("ant", "mixme") else "saturating"
                ms.write_unit(root, robot, method, seed, plan=plan,
                              agents=1 if method == "single" else agents[robot],
                              qd=qd[robot][k] * j, coverage=cov[robot][k] * j,
                              max_fitness=fit[robot][k] * j, kind=kind,
                              summary_extra=extra(robot, method, seed, fit[robot][k] * j)
                              if extra else None)


def claim_verdict(text, n):
    return re.search(rf"^### Claim {n}: (.+)$", text, flags=re.M).group(1)


class VerdictEndToEndTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mixme-study-")

    def report(self, **kw):
        root = os.path.join(self.tmp, "results", "clear")
        clear_study(root, **kw)
        out = os.path.join(self.tmp, "RESULTS.md")
        code, err = run_in_process("--results", root, "--out", out, "--figures",
                                   os.path.join(self.tmp, "figures"))
        self.assertEqual(code, 0, err)
        with open(out) as f:
            return f.read()

    def test_clear_win(self):
        text = self.report()
        for n in (1, 2, 3, 5):
            self.assertEqual(claim_verdict(text, n), "reproduced", section(
                text, f"### Claim {n}: "))
        # 3 robots: the permutation test of rho cannot reach 0.05
        self.assertEqual(claim_verdict(text, 4), "inconclusive")
        self.assertIn("No comparison could be made. The plan has no generalisation",
                      section(text, "### Claim 6: "))
        self.assertIn("No policy-size study under this protocol", section(text, "### Claim 9: "))

    def test_x_axis_evaluations(self):
        root = os.path.join(self.tmp, "results", "clear")
        clear_study(root, seeds=2)
        code, err = run_in_process("--results", root, "--out", os.path.join(self.tmp, "R.md"),
                                   "--figures", os.path.join(self.tmp, "figures"), "--x",
                                   "evaluations")
        self.assertEqual(code, 0, err)
        with open(os.path.join(self.tmp, "figures", "learning_curves.json")) as f:
            axes = json.load(f)["axes"]
        self.assertEqual(len(axes), 9)
        self.assertEqual({a["xlabel"] for a in axes}, {"evaluations"})

    def test_clear_loss(self):
        text = self.report(mixme_ant=110.0)
        self.assertEqual(claim_verdict(text, 1), "not reproduced")
        claim1 = section(text, "### Claim 1: ")
        row = next(l for l in claim1.splitlines() if l.startswith("| ant | QD score (offset)"))
        self.assertIn("**not reproduced**: opposite direction", row)

    def test_crossing_curves(self):
        # Mix-ME ends above naive MA-ME on ant, but only overtakes it in the last 10%: the
        # trend is reported and does not change the verdict
        text = self.report(mixme_kind="late")
        self.assertEqual(claim_verdict(text, 1), "reproduced")
        claim1 = section(text, "### Claim 1: ")
        row = next(l for l in claim1.splitlines() if l.startswith("| ant | QD score (offset)"))
        self.assertIn("crossing", row)
        self.assertIn("**reproduced**", row)
        self.assertIn("End of budget (reported, not used in the verdict): still changing on ant "
                      "QD score (offset) (crossing", claim1)

    def test_missing_units(self):
        skip = {("hopper", "mixme", s) for s in range(1, 6)} | {("ant", "naive", 5)}
        text = self.report(skip=skip)
        # hopper's Mix-ME has no seed: its comparisons are pending, so claim 1 cannot hold
        self.assertEqual(claim_verdict(text, 1), "inconclusive")
        claim1 = section(text, "### Claim 1: ")
        self.assertIn("pending: 0 vs 5 seeds", claim1)
        self.assertIn("`hopper/mixme/seed1`", claim1)
        hopper = section(text, "### hopper (3 agents)")
        self.assertIn("| Mix-ME | 0 | " + "missing | " * 7 + "1, 2, 3, 4, 5 |", hopper)

    def test_robot_without_units_blocks_reproduced(self):
        skip = {("hopper", m, s) for m in ("single", "naive", "mixme") for s in range(1, 6)}
        text = self.report(skip=skip)
        self.assertEqual(claim_verdict(text, 1), "inconclusive")
        self.assertIn("| hopper | QD score (offset) | Mix-ME > Naive MA-ME | - (0) | - (0) |",
                      section(text, "### Claim 1: "))
        self.assertIn("pending: 0 vs 0 seeds", section(text, "### Claim 1: "))


class ClaimRulesEndToEndTest(unittest.TestCase):
    """Claims 4, 6, 7 and 8 on studies built to make them hold."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mixme-study-")

    def report(self, root):
        out = os.path.join(self.tmp, "RESULTS.md")
        code, err = run_in_process("--results", root, "--out", out, "--figures",
                                   os.path.join(self.tmp, "figures"))
        self.assertEqual(code, 0, err)
        with open(out) as f:
            return f.read()

    def test_advantage_grows_with_agents(self):
        root = os.path.join(self.tmp, "results", "agents")
        robots = {f"r{n}": n for n in (2, 3, 4, 5, 6)}
        ms.write_plan(root, "agents", list(robots), ["single", "naive", "mixme"],
                      [1, 2, 3, 4, 5], generalisation=False)
        for robot, n in robots.items():
            for method, gain in (("single", 0.0), ("naive", 0.05), ("mixme", 0.1)):
                for seed in range(1, 6):
                    ms.write_unit(root, robot, method, seed, plan="agents",
                                  agents=1 if method == "single" else n,
                                  qd=100 * (1 + gain * n) * (1 + 0.002 * seed))
        text = self.report(root)
        self.assertEqual(claim_verdict(text, 4), "reproduced", section(text, "### Claim 4: "))
        claim4 = section(text, "### Claim 4: ")
        self.assertIn("| +1.00 | 0.0167 | 0.0333 | stable on every robot | **reproduced**",
                      claim4)
        self.assertIn("r2 (2: +10.0%)", claim4)

    def test_generalisation_claims(self):
        root = os.path.join(self.tmp, "results", "gen")
        ms.write_plan(root, "gen", ["ant", "walker2d"], ["single", "naive", "mixme"],
                      [1, 2, 3, 4, 5])
        agents = {"ant": 4, "walker2d": 2}
        # multipliers: gravity 0.5, 1, 1.5; leg 0, 0.5, 1
        for robot in agents:
            for method in ("single", "naive", "mixme"):
                for seed in range(1, 6):
                    j = 1 + 0.01 * seed
                    # Mix-ME ahead of naive on ant, behind on walker2d (claim 6)
                    f1 = {"single": 20, "naive": 12 if robot == "ant" else 14,
                          "mixme": 14 if robot == "ant" else 12}[method] * j
                    leg_keep = 0.2 if method == "single" else 0.7
                    # gravity: SA-ME drops more on ant, less on walker2d
                    sa_drops_more = (robot == "ant") == (method == "single")
                    g_keep = 0.5 if sa_drops_more else 0.9
                    gen = {"gravity": [g_keep * f1, f1, g_keep * f1],
                           "leg": [leg_keep * f1, leg_keep * f1, f1]}
                    ms.write_unit(root, robot, method, seed, plan="gen",
                                  agents=1 if method == "single" else agents[robot],
                                  max_fitness=f1, generalisation=gen)
        text = self.report(root)
        for n in (6, 7, 8):
            self.assertEqual(claim_verdict(text, n), "reproduced",
                             section(text, f"### Claim {n}: "))
        claim8 = section(text, "### Claim 8: ")
        self.assertIn("ant: SA-ME drops more; walker2d: SA-ME drops less", claim8)
        # drops: SA-ME (1 - (0.2 + 0.2) / 2) = 0.8, MA 0.3
        row = next(l for l in section(text, "### Claim 7: ").splitlines()
                   if l.startswith("| ant | leg") and "Naive" in l)
        self.assertIn("| ant | leg: relative drop from f(1) |", row)
        self.assertIn("| 0.8 (5) | 0.3 (5) | 0.5 [0.5, 0.5] |", row)
        self.assertNotIn("No f(1) recorded", text)


class OffsetAndProtocolTest(unittest.TestCase):
    """QD claims on both QD definitions, f(1) provenance, and a paper-protocol main study with
    the fresh-reset study as its variant."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mixme-study-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def run_report(self, *roots):
        out = os.path.join(self.tmp, "RESULTS.md")
        args = [x for r in roots for x in ("--results", r)]
        code, err = run_in_process(*args, "--out", out, "--figures",
                                   os.path.join(self.tmp, "figures"))
        self.assertEqual(code, 0, err)
        with open(out) as f:
            return f.read()

    def test_depends_on_the_offset(self):
        # Mix-ME fills more cells (higher QD with offset) but its elites are worse (lower raw
        # sum): claim 1 holds on one definition and fails on the other
        root = os.path.join(self.tmp, "results", "offset")
        ms.write_plan(root, "offset", ["ant"], ["naive", "mixme"], [1, 2, 3, 4, 5],
                      generalisation=False)
        for seed in range(1, 6):
            j = 1 + 0.004 * (seed - 3)
            for method, qd, raw, cov, fit in (("naive", 130, 40, 0.3, 12),
                                              ("mixme", 160, 20, 0.4, 14)):
                ms.write_unit(root, "ant", method, seed, plan="offset", agents=4, qd=qd * j,
                              coverage=cov * j, max_fitness=fit * j,
                              summary_extra={"qd_score_raw": raw * j})
        text = self.run_report(root)
        self.assertEqual(claim_verdict(text, 1), st.DEPENDS)
        claim1 = section(text, "### Claim 1: ")
        self.assertIn("Verdict per QD definition: QD score with offset: reproduced; raw sum of "
                      "fitnesses: not reproduced.", claim1)
        row = next(l for l in claim1.splitlines() if l.startswith("| ant | raw QD (sum of f)"))
        self.assertIn("**not reproduced**: opposite direction", row)
        # offset share (160 - 20) / 160 = 87.5%
        self.assertIn("| 87.5% [", section(text, "### ant (4 agents)"))

    def test_drop_from_the_nearest_multiplier_is_said(self):
        def unit(mult, values):
            return st.Unit("u", {}, None, {"gravity": {"multiplier": np.array(mult, float),
                                                       "value": np.array(values, float)}})
        # no 1.0 in the grid: f(1) taken at 0.75 and reported as such
        v, nearest = st.generalisation_values([unit([0.25, 0.75, 1.25], [5, 10, 6])],
                                              "gravity", "drop")
        self.assertEqual(nearest, [0.75])
        self.assertAlmostEqual(v[0], (10 - 5.5) / 10)
        # the unperturbed row present: used, nothing to report
        v, nearest = st.generalisation_values([unit([0.25, 0.75, 1.0, 1.25], [5, 9, 10, 6])],
                                              "gravity", "drop")
        self.assertEqual(nearest, [])
        self.assertAlmostEqual(v[0], (10 - 20 / 3) / 10)

    def test_prefix_units_are_not_independent(self):
        toy, policy = ms.main(self.tmp)
        with open(os.path.join(toy, "ant", "single", "seed1", "metrics.csv")) as f:
            head = f.read().splitlines()[:11]   # header and 10 rows
        with open(os.path.join(policy, "ant", "single-h64", "seed1", "metrics.csv"), "w") as f:
            f.write("\n".join(head) + "\n")
        text = self.run_report(toy, policy)
        self.assertIn("Not independent data: 1 units of this study repeat the first iterations "
                      "of a main-study unit bit for bit", text)
        self.assertIn("`ant/single-h64/seed1` = the first 10 rows of `ant/single/seed1`'s "
                      "metrics.csv", text)

    def test_paper_protocol_main_and_fresh_reset_variant(self):
        old = os.path.join(self.tmp, "results", "clear")
        clear_study(old)
        new = os.path.join(self.tmp, "results", "paper")

        def extra(robot, method, seed, fit):
            e = {"reset_states": "per_slot",
                 "corrected": {"episodes": 8, "max_fitness": 0.5 * fit, "qd_score": 1.0,
                               "coverage": 0.1},
                 "core_seconds": {"train": 60.0, "generalise": 6.0, "correct": 3.0}}
            if (robot, method, seed) == ("ant", "mixme", 4):
                e["commit"] = "fedcba9876543210fedc"
            return e
        # partially recorded: hopper's Mix-ME seed 5 pending
        clear_study(new, extra=extra, plan="paper", skip={("hopper", "mixme", 5)})
        text = self.run_report(old, new)   # order does not matter: per_slot is the main study
        self.assertTrue(text.startswith("# Mix-ME study results: paper"), text[:80])
        self.assertIn("Variant: `clear`, fresh reset per episode", text)
        self.assertIn("- Evaluation protocol: the paper's evaluation protocol (reset states "
                      "drawn once per batch slot and reused every iteration)", text)
        both = section(text, "### Verdicts under both protocols")
        self.assertIn("| claim | `paper` (per slot, 5 seeds) | `clear` (per episode, 5 seeds) |",
                      both)
        self.assertEqual(len([l for l in both.splitlines() if re.match(r"^\| \d\. ", l)]), 9)
        self.assertIn("## Variant: `clear` (per episode)", text)
        self.assertIn("`hopper/mixme/seed5`", section(text, "## Pending units"))
        # corrected max fitness: shown in the table and used by claim 5
        ant = section(text, "### ant (4 agents)")
        self.assertIn("| 10 [", next(l for l in ant.splitlines() if l.startswith("| SA-ME |")))
        claim5 = section(text, "### Claim 5: ")
        self.assertIn("| ant | max fitness (corrected) |", claim5)
        variant5 = section(text.split("## Variant: ")[1], "#### Claim 5: ")
        self.assertIn("| ant | max fitness (archived) |", variant5)
        # one unit at another commit: the cell's commits are listed
        self.assertIn("- Mix-ME: units differ in commit: seeds 1, 2, 3, 5 at `0123456789ab`; "
                      "seed 4 at `fedcba987654`.", ant)
        self.assertIn("K = 8", text)
        # the old folders alone still make the old main report
        text = self.run_report(old)
        self.assertTrue(text.startswith("# Mix-ME study results: clear"))
        self.assertNotIn("Verdicts under both protocols", text)


class ErrorTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="mixme-study-")
        self.root = os.path.join(self.tmp, "results", "toy")
        ms.make_toy(os.path.join(self.tmp, "results"))

    def assertError(self, fragment, *args, root=None):
        code, err = run_in_process("--results", root or self.root, "--out",
                                   os.path.join(self.tmp, "R.md"), "--figures",
                                   os.path.join(self.tmp, "f"), *args)
        self.assertEqual(code, 2, err)
        self.assertIn("mixme: error: ", err)
        self.assertIn(fragment, err)
        self.assertNotIn("Traceback", err)

    def test_error_from_the_command_line(self):
        with open(self.unit_file("metrics.csv"), "wb") as f:
            f.write(b"\x00\x01garbage\xff\n\x02,\x03\n")
        r = run_report("--results", self.root, "--out", os.path.join(self.tmp, "R.md"),
                       "--figures", os.path.join(self.tmp, "f"))
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertTrue(r.stderr.startswith("mixme: error: "), r.stderr)
        self.assertIn("metrics.csv", r.stderr)
        self.assertNotIn("Traceback", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "R.md")))

    def unit_file(self, name, unit=("ant", "single", "seed1")):
        return os.path.join(self.root, *unit, name)

    def test_missing_folder(self):
        self.assertError("results folder not found", root=os.path.join(self.tmp, "nope"))

    def test_missing_plan(self):
        os.remove(os.path.join(self.root, "plan.yaml"))
        self.assertError("lacks plan.yaml")

    def test_bad_plan(self):
        with open(os.path.join(self.root, "plan.yaml"), "w") as f:
            f.write("robots: [ant\n  - : :\n")
        self.assertError("is not valid YAML")
        with open(os.path.join(self.root, "plan.yaml"), "w") as f:
            f.write("robots: [ant]\nseeds: one-two\n")
        self.assertError("bad seed 'one-two'")

    def test_garbage_metrics(self):
        with open(self.unit_file("metrics.csv"), "wb") as f:
            f.write(b"\x00\x01garbage\xff\n\x02,\x03\n")
        self.assertError("metrics.csv")
        with open(self.unit_file("metrics.csv"), "w") as f:
            f.write(",".join(ms.COLUMNS) + "\n" + ",".join(["abc"] * len(ms.COLUMNS)) + "\n")
        self.assertError("column 'iteration' is not numeric")
        with open(self.unit_file("metrics.csv"), "w") as f:
            f.write("")
        self.assertError("metrics.csv is empty")

    def test_missing_metrics(self):
        os.remove(self.unit_file("metrics.csv"))
        self.assertError("finished unit lacks metrics.csv")

    def test_bad_summary(self):
        with open(self.unit_file("summary.json"), "w") as f:
            f.write("{not json")
        self.assertError("summary.json is not valid JSON")
        with open(self.unit_file("summary.json"), "w") as f:
            json.dump({"robot": "ant", "method": "single", "seed": 1}, f)
        self.assertError("lacks qd_score, coverage, max_fitness")

    def test_summary_in_wrong_folder(self):
        with open(self.unit_file("summary.json")) as f:
            summary = json.load(f)
        summary["seed"] = 7
        with open(self.unit_file("summary.json"), "w") as f:
            json.dump(summary, f)
        self.assertError("describes unit ant/single/seed7, but the folder is ant/single/seed1")

    def test_garbage_generalisation(self):
        with open(self.unit_file("generalise_leg.csv"), "w") as f:
            f.write("multiplier,value\n1,2\n")
        self.assertError("generalise_leg.csv lacks columns perturbation, max_median_fitness")

    def test_bad_arguments(self):
        self.assertError("--alpha must be in (0, 1)", "--alpha", "3")
        r = subprocess.run([sys.executable, SCRIPT, "report", "--out", "x"],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 2)
        self.assertIn("mixme: error: ", r.stderr)


if __name__ == "__main__":
    unittest.main()
