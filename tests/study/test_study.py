#!/usr/bin/python3
"""Checks the study report (python/mixme_study/) on synthetic results folders written by
make_study.py: the statistics against hand-computed values, the verdict rule on constructed
cases, the tables of a partial study, the figures (through their JSON descriptions), notes and
deviations, and the errors on bad input. Every test writes only into its own pytest tmp_path
(a class's shared study: its own tmp_path_factory folder). Run with Debian's python (ctest -L
study runs one test per class):

    PYTHONPATH=python /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/study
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

import numpy as np
import pytest

import make_study as ms
from mixme_study.claims import generalisation_values
from mixme_study.cli import main
from mixme_study.constants import CURVE_POINTS
from mixme_study.coverage import coverage_check
from mixme_study.curves import Trend, curve_trend
from mixme_study.figures import FIGURE_FORMATS
from mixme_study.report import cost_lines, hours
from mixme_study.stats import (
    _exact_u_counts, holm, mann_whitney_u, min_exact_p, one_sided_p, spearman_min_one_sided_p,
    spearman_one_sided_p, spearman_permutation_p, spearman_rho, t_cdf, t_interval, t_power,
    t_ppf, tost_p, welch)
from mixme_study.units import Unit, read_study
from mixme_study.verdicts import (
    A_HIGHER, B_HIGHER, DEPENDS, EQUAL, INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED, Comparison,
    combine, decide, decide_family, join_versions, measure)

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(SOURCE, "python", "mixme_study.py")


def run_report(*args):
    return subprocess.run([sys.executable, SCRIPT, "report", *args], capture_output=True,
                          text=True)


def run_in_process(*args, figures=False):
    """main in this process (faster than a subprocess); figures=False writes only the
    JSON descriptions. Returns (exit code, stderr)."""
    saved = list(FIGURE_FORMATS)
    if not figures:
        FIGURE_FORMATS[:] = []
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                code = main(["report", *args])
            except SystemExit as e:
                code = e.code
    finally:
        FIGURE_FORMATS[:] = saved
    return code, err.getvalue()


def written_report(out, *args):
    """The report run_in_process(*args, "--out", out) writes, asserting that it succeeds."""
    code, err = run_in_process(*args, "--out", out)
    assert code == 0, err
    with open(out) as f:
        return f.read()


def section(text, heading):
    """The Markdown from `heading` to the next heading of the same or a higher level."""
    level = len(heading) - len(heading.lstrip("#"))
    start = text.index(heading)
    rest = text[start + len(heading):]
    m = re.search(r"^#{1,%d} " % level, rest, flags=re.M)
    return heading + (rest[:m.start()] if m else rest)


class TestStatistics:
    def test_exact_u_without_ties(self):
        # all 20 orderings of 3 vs 3 equally likely; U = 0 is the single most extreme one
        t = mann_whitney_u([1, 2, 3], [4, 5, 6])
        assert (t.u, t.method) == (0.0, "exact")
        assert round(t.p - (2 / 20), 7) == 0
        t = mann_whitney_u([6, 5, 4], [1, 2, 3])
        assert t.u == 9.0
        assert round(t.p - 0.1, 7) == 0
        # 5 vs 5 fully separated: 2 / C(10, 5)
        assert round(mann_whitney_u(range(5), range(5, 10)).p - (2 / 252), 7) == 0
        # a = [1, 4], b = [2, 3]: U = 2 = the mean, p = 1
        t = mann_whitney_u([1, 4], [2, 3])
        assert t.u == 2.0
        assert round(t.p - 1.0, 7) == 0
        # a = [1, 2, 5], b = [3, 4, 6]: U = 2; P(U <= 2) = (1 + 1 + 2) / 20
        t = mann_whitney_u([1, 2, 5], [3, 4, 6])
        assert t.u == 2.0
        assert round(t.p - (2 * 4 / 20), 7) == 0

    def test_exact_null_distribution(self):
        assert list(_exact_u_counts(2, 2)) == [1, 1, 2, 1, 1]
        counts = _exact_u_counts(4, 6)
        assert sum(counts) == math.comb(10, 4)
        assert list(counts) == list(counts[::-1])
        assert round(min_exact_p(3, 3) - 0.1, 7) == 0
        assert round(min_exact_p(4, 4) - (2 / 70), 7) == 0

    def test_normal_u_with_ties(self):
        # a = [1, 2, 2], b = [2, 3, 3]: U = 0 + 0.5 + 0.5 = 1; ties: 2 (x3), 3 (x2)
        # var = 9/12 * (7 - (24 + 6) / 30) = 4.5, mu = 4.5, z = (3.5 - 0.5) / sqrt(4.5) = sqrt 2
        # p = 2 * (1 - Phi(sqrt 2)) = erfc(1)
        t = mann_whitney_u([1, 2, 2], [2, 3, 3])
        assert (t.u, t.method) == (1.0, "normal")
        assert round(t.p - math.erfc(1.0), 12) == 0
        t = mann_whitney_u([5, 5], [5, 5])
        assert (t.u, t.p) == (2.0, 1.0)

    def test_t_distribution(self):
        # hand-checkable: df = 1 is Cauchy, df = 2 has a closed form
        assert round(t_cdf(0.0, 5) - 0.5, 12) == 0
        assert round(t_cdf(1.0, 1) - 0.75, 12) == 0
        assert round(t_cdf(2.0, 2) - (0.5 + 2 / (2 * math.sqrt(6))), 12) == 0
        assert round(t_cdf(-2.0, 2) - (0.5 - 2 / (2 * math.sqrt(6))), 12) == 0
        # table quantiles
        assert round(t_ppf(0.975, 2) - 4.302652729911275, 9) == 0
        assert round(t_ppf(0.975, 8) - 2.3060041350333704, 9) == 0
        assert round(t_ppf(0.025, 8) - (-2.3060041350333704), 9) == 0
        assert round(t_cdf(t_ppf(0.9, 3.7), 3.7) - 0.9, 10) == 0

    def test_t_interval(self):
        lo, hi = t_interval([1.0, 2.0, 3.0])   # mean 2, s = 1, n = 3
        half = 4.302652729911275 / math.sqrt(3)
        assert round(lo - (2 - half), 9) == 0
        assert round(hi - (2 + half), 9) == 0
        assert t_interval([3.0, 3.0, 3.0]) == (3.0, 3.0)
        assert t_interval([5.0]) == (5.0, 5.0)
        assert all(math.isnan(v) for v in t_interval([]))

    def test_welch(self):
        # a = 1, 2, 3 (s^2 = 1); b = 4, 6, 8 (s^2 = 4): se^2 = 1/3 + 4/3, df = 50 / 17
        w = welch([1, 2, 3], [4, 6, 8])
        assert w.diff == -4.0
        assert round(w.se - math.sqrt(5 / 3), 12) == 0
        assert round(w.df - (50 / 17), 12) == 0
        assert round(w.t - (-3.0983866769659336), 10) == 0
        assert round(w.p - 0.05478676604107639, 9) == 0
        half = t_ppf(0.975, 50 / 17) * math.sqrt(5 / 3)
        assert round(w.diff_ci[0] - (-4 - half), 9) == 0
        # relative: -4 / 6 with delta-method se sqrt(1 / (3 * 36) + 4 * 4 / (3 * 6 ** 4))
        assert round(w.rel - (-2 / 3), 12) == 0
        rse = math.sqrt(1 / 108 + 16 / 3888)
        rdf = (1 / 108 + 16 / 3888) ** 2 / ((1 / 108) ** 2 / 2 + (16 / 3888) ** 2 / 2)
        assert round(w.rel_ci[1] - (-2 / 3 + t_ppf(0.975, rdf) * rse), 9) == 0
        assert round(w.sd_pooled - math.sqrt(2.5), 12) == 0
        # no spread: the difference is exact
        w = welch([12.0, 12.0], [10.0, 10.0])
        assert (w.diff, w.diff_ci, w.p) == (2.0, (2.0, 2.0), 0.0)
        assert math.isnan(welch([1.0, 3.0], [0.0, 0.0]).rel)

    def test_tost_and_one_sided(self):
        # 9, 10, 11 against itself: diff 0, se = sqrt(2 / 3), df = 4; margin 2:
        # TOST p = P(T4 > 2 / se) = 0.0352...
        w = welch([9, 10, 11], [9, 10, 11])
        assert round(w.df - 4.0, 7) == 0
        assert round(tost_p(w, 2.0) - 0.03524199845510997, 9) == 0
        assert tost_p(w, 0.0) == 1.0
        # one-sided: H1 diff > -2 has the same p here; H1 diff < 2 too
        assert round(one_sided_p(w, -2.0, upper=False) - 0.03524199845510997, 9) == 0
        assert round(one_sided_p(w, 2.0, upper=True) - 0.03524199845510997, 9) == 0

    def test_holm(self):
        # sorted 0.01, 0.03, 0.04: 3 x 0.01, max(0.03, 2 x 0.03), max(0.06, 1 x 0.04)
        assert holm([0.01, 0.04, 0.03]) == [0.03, 0.06, 0.06]
        adj = holm([0.02, math.nan, 0.5])
        assert adj[0] == 0.04
        assert math.isnan(adj[1])
        assert adj[2] == 0.5
        assert holm([0.6, 0.9]) == [1.0, 1.0]

    def test_coverage_check_runs(self):
        # a tiny run of the simulation docs/STUDY.md quotes (2,000 studies per row there)
        rows = coverage_check(reps=30, boot=40)
        assert len(rows) == 24
        assert all(0.0 <= r[3] <= 1.0 for r in rows)
        assert {(r[0], r[1]) for r in rows} \
            == {(d, n) for d in ("normal", "skewed") for n in (5, 10)}

    def test_power(self):
        # against the noncentral t (scipy.stats.nct): 0.549385597..., 0.886970202...
        assert round(t_power(1.5, 5) - 0.5493855978, 6) == 0
        assert round(t_power(1.5, 10) - 0.8869702023, 6) == 0
        assert round(t_power(0.0, 5) - 0.05, 6) == 0

    def test_spearman(self):
        assert round(spearman_rho([2, 3, 4, 6], [0.1, 0.2, 0.5, 0.9]) - 1.0, 7) == 0
        assert round(spearman_rho([1, 2, 3], [3, 2, 1]) - (-1.0), 7) == 0
        assert round(spearman_permutation_p([2, 3, 4, 6], [1, 2, 3, 4]) - (2 / 24), 7) == 0
        assert round(spearman_permutation_p(range(5), range(5)) - (2 / 120), 7) == 0
        # tied agent counts (2, 2, 3, 4, 6): rho of a perfect order is below 1, and the
        # exact p counts every permutation of y
        rho = spearman_rho([2, 2, 3, 4, 6], [1, 2, 3, 4, 5])
        assert round(rho - 0.9746794344808963, 9) == 0
        assert round(spearman_permutation_p([2, 2, 3, 4, 6], [1, 2, 3, 4, 5]) - (4 / 120), 7) == 0
        # one-sided: the claimed direction alone; the tie doubles the floor of 1 / 5!
        assert round(spearman_one_sided_p([2, 2, 3, 4, 6], [1, 2, 3, 4, 5]) - 2 / 120, 9) == 0
        assert round(spearman_one_sided_p([2, 2, 3, 4, 6], [1, 2, 3, 4, 5], greater=False)
                     - 1.0, 9) == 0
        assert round(spearman_one_sided_p([2, 3, 4, 6], [4, 3, 2, 1], greater=False)
                     - 1 / 24, 9) == 0
        assert round(spearman_min_one_sided_p([2, 2, 3, 4, 6]) - 2 / 120, 9) == 0
        assert round(spearman_min_one_sided_p([2, 3, 4, 5, 6]) - 1 / 120, 9) == 0


class TestTrend:
    t = np.linspace(0, 1, 101)

    def test_stable(self):
        tr = curve_trend(self.t, 2 * (1 - np.exp(-5 * self.t)), 1 - np.exp(-5 * self.t))
        assert tr.status == "stable"
        assert tr.gap_end > 0
        assert tr.slope_a > tr.slope_b

    def test_crossing(self):
        tr = curve_trend(self.t, 10 * self.t ** 4, 9 * (1 - np.exp(-8 * self.t)))
        assert tr.status == "crossing"

    def test_converging(self):
        # a leads by 0.1 at the end, b gains 0.1 per 10% of the budget: closes in one window
        tr = curve_trend(self.t, np.full_like(self.t, 5.0), 4.9 - (1 - self.t) * 1.0)
        assert tr.status == "converging"
        assert round(tr.slope_b - 0.1, 7) == 0
        assert round(tr.slope_a - 0.0, 7) == 0
        # the same gap closing ten times slower stays stable
        tr = curve_trend(self.t, np.full_like(self.t, 5.0), 4.9 - (1 - self.t) * 0.1)
        assert tr.status == "stable"


def comparison(a, b, relation="greater", trend="stable"):
    tr = Trend(trend, 0.0, 0.0, 0.0, "")
    return decide(Comparison("ant", "qd_score", "mixme", "naive", relation,
                             np.asarray(a, float), np.asarray(b, float), tr))


class TestVerdict:
    win = [110, 111, 112, 113, 114]
    base = [100, 101, 102, 103, 104]
    # ten seeds whose means are equal: TOST at one pooled SD can establish equivalence
    ten = [100.0, 101.0, 99.0, 100.5, 99.5, 100.2, 99.8, 100.9, 99.1, 100.0]
    ten_b = ten[::-1]

    def test_clear_win(self):
        c = comparison(self.win, self.base)
        assert c.verdict == REPRODUCED
        assert round(c.test.p - 2 / 252, 7) == 0   # U is shown beside the Welch test
        assert round(c.welch.diff - 10.0, 7) == 0
        assert c.p_diff < 1e-5
        assert c.welch.diff_ci[0] > 0
        assert round(c.margin - math.sqrt(2.5), 7) == 0   # one pooled seed SD

    def test_clear_loss(self):
        c = comparison(self.base, self.win)
        assert c.verdict == NOT_REPRODUCED
        assert "opposite direction" in c.reason

    def test_end_of_budget_never_changes_a_verdict(self):
        for trend in ("crossing", "converging"):
            assert comparison(self.win, self.base, trend=trend).verdict == REPRODUCED
            assert comparison(self.base, self.win, trend=trend).verdict == NOT_REPRODUCED

    def test_missing_units(self):
        c = comparison([110], self.base)
        assert c.verdict == INCONCLUSIVE
        assert "pending" in c.reason
        assert c.test is None
        assert comparison([], []).verdict == INCONCLUSIVE

    def test_three_seeds_decide_with_the_t_test(self):
        # fully separated 3 vs 3: U's p cannot go below 0.1, Welch's t = 12.2 on 4 df can
        c = comparison([110, 111, 112], [100, 101, 102])
        assert round(c.test.p - 0.1, 7) == 0
        assert c.verdict == REPRODUCED

    def test_equal_needs_tost(self):
        # five seeds: t x se alone exceeds one SD, so equivalence cannot be shown
        a, b = [100.0, 100.5, 101.0, 99.5, 100.2], [100.1, 100.4, 99.8, 100.9, 99.9]
        c = comparison(a, b)
        assert c.verdict == INCONCLUSIVE
        assert c.p_eq > 0.05
        assert comparison(a, b, "direction").verdict == INCONCLUSIVE
        # ten seeds, equal means: TOST p = P(T18 > 1 / sqrt(2 / 10)) < 0.05 -> equal
        c = comparison(self.ten, self.ten_b)
        assert c.welch.diff == 0.0
        assert round(c.p_eq - (1 - t_cdf(1 / math.sqrt(0.2), 18)), 9) == 0
        assert c.verdict == NOT_REPRODUCED
        assert "equal: TOST" in c.reason
        assert comparison(self.ten, self.ten_b, "direction").verdict == EQUAL

    def test_noisy_overlap_is_inconclusive(self):
        c = comparison([80, 130, 95, 120, 105], [90, 125, 100, 85, 110])
        assert c.verdict == INCONCLUSIVE

    def test_at_least_and_at_most(self):
        assert comparison(self.ten, self.ten_b, "at least").verdict == REPRODUCED
        assert "non-inferior" in comparison(self.ten, self.ten_b, "at least").reason
        assert comparison(self.base, self.win, "at least").verdict == NOT_REPRODUCED
        assert comparison(self.win, self.base, "at least").verdict == REPRODUCED
        assert comparison(self.ten, self.ten_b, "at most").verdict == REPRODUCED
        assert comparison(self.win, self.base, "at most").verdict == NOT_REPRODUCED
        assert comparison(self.base, self.win, "at most").verdict == REPRODUCED
        # four seeds, equal means: non-inferiority p = P(T6 > 1 / sqrt(1 / 2)) = 0.103
        four = [100.0, 100.5, 101.0, 100.3]
        c = comparison(four, four[::-1], "at least")
        assert round(c.p_eq - (1 - t_cdf(math.sqrt(2), 6)), 9) == 0
        assert c.verdict == INCONCLUSIVE

    def test_direction(self):
        assert comparison(self.win, self.base, "direction").verdict == A_HIGHER
        assert comparison(self.base, self.win, "direction").verdict == B_HIGHER

    def test_holm_within_a_family(self):
        # Welch p = 0.0369 alone (t = 2.5 on 8 df): reproduced; two such in one family:
        # Holm p = 2 x 0.0369 = 0.0739 for both, inconclusive
        a, b = [2.5, 3.5, 4.5, 5.5, 6.5], [0.0, 1.0, 2.0, 3.0, 4.0]
        assert round(comparison(a, b).p_diff - 0.03694203771362407, 9) == 0
        assert comparison(a, b).verdict == REPRODUCED
        tr = Trend("stable", 0.0, 0.0, 0.0, "")
        comps = [measure(Comparison("ant", "qd_score", "mixme", "naive", "greater",
                                    np.asarray(a, float), np.asarray(b, float), tr))
                 for _ in range(2)]
        decide_family(comps)
        for c in comps:
            assert c.verdict == INCONCLUSIVE
            assert round(c.outcomes["all"][2] - (2 * 0.03694203771362407), 9) == 0

    def test_combine(self):
        R, N, INC = REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE
        assert combine([R, R]) == R
        assert combine([R, INC]) == INC
        assert combine([R, INC, N]) == N
        assert combine([]) == INC
        assert join_versions({"offset": R, "raw": R}) == R
        assert join_versions({"offset": R, "raw": INC}) == DEPENDS


class TestToyStudy:
    """The partial toy study (3 seeds planned, 3 units pending) and its policy-size plan."""

    @pytest.fixture(autouse=True, scope="class")
    def _set_up_class(self, request, tmp_path_factory):
        cls = request.cls
        cls.tmp = str(tmp_path_factory.mktemp("study"))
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
            assert os.path.getsize(path) > 1000, path
        with open(os.path.join(self.figures, f"{name}.json")) as f:
            return json.load(f)["axes"]

    def test_runs(self):
        assert self.result.returncode == 0, self.result.stderr
        assert self.out in self.result.stdout

    def test_results_table(self):
        ant = section(self.text, "### ant (4 agents)")
        # seeds 1-3 scale by 0.99, 1.00, 1.01: mean 100, s = 1, 100 +- 4.3027 / sqrt(3)
        row = next(line for line in ant.splitlines() if line.startswith("| SA-ME |"))
        assert row.startswith("| SA-ME | 3 | 100 [97.52, 102.5] | 99 [96.52, 101.5] |"), row
        # offset share (qd - raw) / qd = 1 / qd; no corrected metrics: a dash
        assert "| 1.0% [1.0%, 1.0%] |" in row
        assert row.endswith("| — | - |"), row
        # two seeds 158.4, 160: 159.2 +- 12.706 x 1.1314 / sqrt(2)
        row = next(line for line in ant.splitlines() if line.startswith("| Mix-ME |"))
        assert row.startswith("| Mix-ME | 2 | 159.2 [149, 169.4] |"), row
        assert row.endswith("| 3 |"), row  # pending seed
        assert ("| method | n | QD score (offset) | raw QD (sum of f) | mean elite fitness | "
                "offset share | coverage | max fitness archived | max fitness corrected | "
                "pending seeds |") in ant
        walker = section(self.text, "### walker2d (2 agents)")
        row = next(line for line in walker.splitlines() if line.startswith("| Naive MA-ME |"))
        assert "| 2 |" in row
        # the policy-size plan gets its own table per robot, one row per method and size
        policy = section(self.text, "### Policy-size study `toy-policy`")
        rows = [line for line in section(policy, "#### ant (4 agents)").splitlines()
                if line.startswith("| SA-ME h") or line.startswith("| Mix-ME h")]
        assert [r.split(" | ")[0] for r in rows] \
            == ["| SA-ME h16", "| SA-ME h64", "| Mix-ME h16", "| Mix-ME h64"]
        assert all(r.split(" | ")[1] == "2" for r in rows), rows

    def test_pending_units(self):
        pending = section(self.text, "## Pending units")
        for unit in ("ant/mixme/seed3", "walker2d/single/seed3", "walker2d/naive/seed3"):
            assert f"`{unit}`" in pending
        assert "Started, unfinished: `walker2d/naive/seed3`" in pending
        assert "tmp-4242" not in self.text  # a unit folder still being recorded
        assert "Finished units: 15 of 18 the plan lists; pending: 3." in self.text

    def test_protocol_and_cost(self):
        cost = section(self.text, "## Protocol and cost")
        # 15 finished units of 60 + 6 core-seconds
        assert (hours(15 * 66), hours(15 * 6), hours(3 * 66)) == ("0.28", "0.025", "0.055")
        assert "**0.28** in total (0.25 training, 0.025 generalisation)" in cost
        assert "| ant | 0.055 (3) | 0.055 (3) | 0.037 (2) | 0.15 |" in cost
        assert "multipliers: gravity = [0.5, 1.0, 1.5]" in cost
        assert "mixme study run --plan studies/toy.yaml --only ant/mixme/seed3" in self.text
        assert "mixme study run --plan studies/toy-policy.yaml   # the policy-size study" \
            in section(self.text, "## How to rerun")
        assert "Policy-size study `toy-policy`" in cost
        # the 3 pending units stand in for their group's finished units (66 core-s each)
        assert ("Estimated cost of 3 of the 3 pending units (the mean of the finished "
                "units of the same robot and method, else of the same robot, else of the "
                f"same method): 0.055 core-hours, so the study comes to about "
                f"{hours(18 * 66)} core-hours.") in cost
        assert ("- Budget per robot: ant: iterations = 40, batch_size = 32, "
                "episode_length = 100; walker2d: ") in cost
        assert ("iterations 40, cells 128, hidden 16x16; iterations 40, cells 128, "
                "hidden 64x64") in cost
        assert ("mixme study report --plan studies/toy.yaml --plan "
                "studies/toy-policy.yaml --out") in self.text

    def test_cost_estimate_of_groups_without_a_finished_unit(self, tmp_path):
        # a policy-size plan whose Mix-ME sizes have not started: their units are estimated
        # from the same robot's finished units, not left out of the estimate
        tmp = str(tmp_path)
        folder = os.path.join(tmp, "toy-policy")
        shutil.copytree(self.policy, folder)
        for h in (16, 64):
            shutil.rmtree(os.path.join(folder, "ant", f"mixme-h{h}"))
        lines = "\n".join(cost_lines(read_study(folder)))
        assert "Core-hours of the 4 finished units" in lines
        assert "Estimated cost of 4 of the 4 pending units" in lines
        assert (f"{hours(4 * 66)} core-hours, so the study comes to about "
                f"{hours(8 * 66)} core-hours.") in lines

    def test_claims(self):
        for n in range(1, 10):
            assert f"### Claim {n}: " in self.text
        assert "Power per comparison with n = 3 seeds per method" in self.text
        # the Welch t test decides from 2-3 seeds when the spread is small (1%)
        claim1 = section(self.text, "### Claim 1: ")
        assert claim1.startswith("### Claim 1: reproduced"), claim1
        assert ("> First, we see that across environments with more than 2 agents (Ant, "
                "HalfCheetah, Hopper), Mix-ME consistently outperforms the naive "
                "multi-agent baseline on every metric. (paper.tex L350-352)") in claim1
        assert ("Scope (counted in the verdict): ant; not in this study: halfcheetah, "
                "hopper.") in claim1
        assert "Provisional: 1 units this claim needs are pending (`ant/mixme/seed3`)" in claim1
        assert claim1.count("| ant | ") == 4   # QD offset, raw QD, coverage, max
        # each QD definition's family: its QD score, coverage and max fitness
        assert "Holm family size: 3 (QD score with offset), 3 (raw sum of fitnesses)" in claim1
        # claim 2 is Walker2d's; claim 5 Ant's: walker2d's max fitness is an extension
        claim5 = section(self.text, "### Claim 5: ")
        assert "Extensions (robots outside the sentence's scope" in claim5
        assert "| walker2d | max fitness (archived) |" in claim5.split("Extensions")[1]
        assert "| walker2d |" not in claim5.split("Extensions")[0]
        # claim 9: SA-ME's QD at the larger size against the smaller one (L438)
        claim9 = section(self.text, "### Claim 9: ")
        assert "SA-ME h64 <= SA-ME h16" in claim9
        assert "(paper.tex L438)" in claim9
        # what its seed count can establish: a flat SA-ME cannot be shown flat at 1 SD
        assert re.search(r"Reach: .* At n = \d+ seeds a flat comparison .* \"stays the same\" "
                         r"cannot be established at this seed count", claim9), claim9

    def test_notes_and_deviations(self):
        claim3 = section(self.text, "### Claim 3: ")
        assert self.note3 in claim3
        assert "Five." not in claim3
        assert "Five." in section(self.text, "### Claim 5: ")
        assert "Intro." not in self.text
        assert "- 40 iterations instead of 1000." \
            in section(self.text, "## Deviations the results depend on")

    def test_figures_linked(self):
        for name in ("learning_curves", "relative_qd", "generalisation", "policy_size"):
            assert f"![{name}](results/figures/{name}.png)" in self.text

    def test_learning_curves_figure(self):
        axes = self.figure("learning_curves")
        titles = [a["title"] for a in axes]
        assert titles == ([f"{r}: {m}" for r in ("ant (4 agents)", "walker2d (2 agents)")
                           for m in ("QD score", "coverage", "max fitness")])
        for a in axes:
            assert a["xlabel"] == "environment steps"
            assert a["bands"] == 3
            assert [ln["points"] for ln in a["lines"]] == [CURVE_POINTS] * 3
        assert [ln["label"] for ln in axes[0]["lines"]] \
            == ["SA-ME (n=3)", "Naive MA-ME (n=3)", "Mix-ME (n=2)"]

    def test_relative_figure(self):
        ax, raw = self.figure("relative_qd")
        assert "QD score (with offset)" in ax["title"]
        assert "raw sum of fitnesses" in raw["title"]
        # ordered by agents: walker2d (2) before ant (4)
        assert ax["xticklabels"] == ["walker2d\n(2 agents)", "ant\n(4 agents)"]
        heights = {b["label"]: b["heights"] for b in ax["bars"]}
        assert round(heights["Naive MA-ME"][1] - 30.0, 6) == 0
        assert round(heights["Mix-ME"][0] - (100 * (110 / 89.55 - 1)), 6) == 0

    def test_generalisation_figure(self):
        axes = self.figure("generalisation")
        assert [a["title"] for a in axes] \
            == ["ant: gravity", "ant: leg", "walker2d: gravity", "walker2d: leg"]
        assert [ln["points"] for ln in axes[0]["lines"]] == [3, 3, 3]
        assert axes[1]["xlabel"] == "leg strength multiplier"

    def test_policy_size_figure(self):
        (ax,) = self.figure("policy_size")
        assert ax["title"] == "ant: final QD score"
        assert ax["errorbars"] == ["SA-ME", "Mix-ME"]
        assert ax["xticklabels"] == ["16", "64"]

    def test_deterministic(self):
        out = os.path.join(self.tmp, "again.md")
        r = run_report("--results", self.toy, "--results", self.policy, "--out", out,
                       "--figures", self.figures)
        assert r.returncode == 0, r.stderr
        with open(out) as f:
            again = f.read()
        strip = lambda t: re.sub(r"--out \S+", "", t)  # noqa: E731
        assert strip(again) == strip(self.text)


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


def report_text(tmp, root):
    """RESULTS.md of the results folder root, written in process into tmp (figures in
    tmp/figures); fails the test if the report fails."""
    return written_report(os.path.join(tmp, "RESULTS.md"), "--results", root, "--figures",
                          os.path.join(tmp, "figures"))


def claim_verdict(text, n):
    return re.search(rf"^### Claim {n}: (.+)$", text, flags=re.M).group(1)


class TestVerdictEndToEnd:
    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)

    def report(self, **kw):
        root = os.path.join(self.tmp, "results", "clear")
        clear_study(root, **kw)
        return report_text(self.tmp, root)

    def test_clear_win(self):
        text = self.report()
        for n in (1, 2, 3, 5):
            assert claim_verdict(text, n) == "reproduced", section(
                text, f"### Claim {n}: ")
        # 3 robots: the permutation test of rho cannot reach 0.05
        assert claim_verdict(text, 4) == "inconclusive"
        assert "No comparison could be made. The plan has no generalisation" \
            in section(text, "### Claim 6: ")
        assert "No policy-size study under this protocol" in section(text, "### Claim 9: ")

    def test_x_axis_evaluations(self):
        root = os.path.join(self.tmp, "results", "clear")
        clear_study(root, seeds=2)
        code, err = run_in_process("--results", root, "--out", os.path.join(self.tmp, "R.md"),
                                   "--figures", os.path.join(self.tmp, "figures"), "--x",
                                   "evaluations")
        assert code == 0, err
        with open(os.path.join(self.tmp, "figures", "learning_curves.json")) as f:
            axes = json.load(f)["axes"]
        assert len(axes) == 9
        assert {a["xlabel"] for a in axes} == {"evaluations"}

    def test_clear_loss(self):
        text = self.report(mixme_ant=110.0)
        assert claim_verdict(text, 1) == "not reproduced"
        claim1 = section(text, "### Claim 1: ")
        row = next(line for line in claim1.splitlines()
                   if line.startswith("| ant | QD score (offset)"))
        assert "**not reproduced**: opposite direction" in row

    def test_crossing_curves(self):
        # Mix-ME ends above naive MA-ME on ant, but only overtakes it in the last 10%: the
        # trend is reported and does not change the verdict
        text = self.report(mixme_kind="late")
        assert claim_verdict(text, 1) == "reproduced"
        claim1 = section(text, "### Claim 1: ")
        row = next(line for line in claim1.splitlines()
                   if line.startswith("| ant | QD score (offset)"))
        assert "crossing" in row
        assert "**reproduced**" in row
        assert ("End of budget (reported, not used in the verdict): still changing on ant "
                "QD score (offset), Mix-ME vs Naive MA-ME (crossing") in claim1

    def test_missing_units(self):
        skip = {("hopper", "mixme", s) for s in range(1, 6)} | {("ant", "naive", 5)}
        text = self.report(skip=skip)
        # hopper's Mix-ME has no seed: its comparisons are pending, so claim 1 cannot hold
        assert claim_verdict(text, 1) == "inconclusive"
        claim1 = section(text, "### Claim 1: ")
        assert "pending: 0 vs 5 seeds" in claim1
        assert "`hopper/mixme/seed1`" in claim1
        hopper = section(text, "### hopper (3 agents)")
        assert "| Mix-ME | 0 | " + "missing | " * 7 + "1, 2, 3, 4, 5 |" in hopper

    def test_robot_without_units_blocks_reproduced(self):
        skip = {("hopper", m, s) for m in ("single", "naive", "mixme") for s in range(1, 6)}
        text = self.report(skip=skip)
        assert claim_verdict(text, 1) == "inconclusive"
        assert "| hopper | QD score (offset) | Mix-ME > Naive MA-ME | - (0) | - (0) |" \
            in section(text, "### Claim 1: ")
        assert "pending: 0 vs 0 seeds" in section(text, "### Claim 1: ")


class TestClaimRulesEndToEnd:
    """Claims 4, 6, 7 and 8 on studies built to make them hold."""

    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)

    def report(self, root):
        return report_text(self.tmp, root)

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
        assert claim_verdict(text, 4) == "reproduced", section(text, "### Claim 4: ")
        claim4 = section(text, "### Claim 4: ")
        assert ("| +1.00 | 0.00833 | 0.0167 | 1 | 1 | stable on every robot | **reproduced**"
                in claim4)
        assert "r2 (2: +10.0%)" in claim4
        assert "agent counts 2, 3, 4, 5, 6: 0.00833" in claim4

    def test_advantage_grows_with_tied_agent_counts(self):
        # the study's robots: Walker2d and Humanoid tie at 2 agents. A perfect ordering still
        # decides the claim (one-sided p 2 / 5!, Holm 0.033); a two-sided test could not
        root = os.path.join(self.tmp, "results", "agents")
        robots = {"humanoid": 2, "walker2d": 2, "hopper": 3, "ant": 4, "halfcheetah": 6}
        ms.write_plan(root, "agents", list(robots), ["single", "naive", "mixme"],
                      [1, 2, 3, 4, 5], generalisation=False)
        for robot, n in robots.items():
            for method, gain in (("single", 0.0), ("naive", 0.05), ("mixme", 0.1)):
                for seed in range(1, 6):
                    bump = 0.01 if robot == "walker2d" else 0.0
                    ms.write_unit(root, robot, method, seed, plan="agents",
                                  agents=1 if method == "single" else n,
                                  qd=100 * (1 + gain * (n + bump)) * (1 + 0.002 * seed))
        claim4 = section(self.report(root), "### Claim 4: ")
        assert "| +0.97 | 0.0167 | 0.0333 | 1 | 1 | stable on every robot | **reproduced**" \
            in claim4, claim4
        assert "agent counts 2, 2, 3, 4, 6: 0.0167, so Holm over the two methods reaches " \
            "0.0333 at best" in claim4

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
            assert claim_verdict(text, n) == "reproduced", section(text, f"### Claim {n}: ")
        claim8 = section(text, "### Claim 8: ")
        assert "ant: SA-ME drops more; walker2d: SA-ME drops less" in claim8
        # drops: SA-ME (1 - (0.2 + 0.2) / 2) = 0.8, MA 0.3
        row = next(line for line in section(text, "### Claim 7: ").splitlines()
                   if line.startswith("| ant | leg") and "Naive" in line)
        assert "| ant | leg: relative drop from f(1) |" in row
        assert "| 0.8 (5) | 0.3 (5) | 0.5 [0.5, 0.5] |" in row
        assert "No f(1) recorded" not in text


class TestOffsetAndProtocol:
    """QD claims on both QD definitions, f(1) provenance, and a paper-protocol main study with
    the fresh-reset study as its variant."""

    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)

    def run_report(self, *roots):
        args = [x for r in roots for x in ("--results", r)]
        return written_report(os.path.join(self.tmp, "RESULTS.md"), *args, "--figures",
                              os.path.join(self.tmp, "figures"))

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
        assert claim_verdict(text, 1) == DEPENDS
        claim1 = section(text, "### Claim 1: ")
        assert ("Verdict per QD definition: QD score with offset: reproduced; raw sum of "
                "fitnesses: not reproduced.") in claim1
        row = next(line for line in claim1.splitlines()
                   if line.startswith("| ant | raw QD (sum of f)"))
        assert "**not reproduced**: opposite direction" in row
        # offset share (160 - 20) / 160 = 87.5%
        assert "| 87.5% [" in section(text, "### ant (4 agents)")

    def test_drop_from_the_nearest_multiplier_is_said(self):
        def unit(mult, values):
            return Unit("u", {}, None, {"gravity": {"multiplier": np.array(mult, float),
                                                    "value": np.array(values, float)}})
        # no 1.0 in the grid: f(1) taken at 0.75 and reported as such
        v, nearest = generalisation_values([unit([0.25, 0.75, 1.25], [5, 10, 6])],
                                           "gravity", "drop")
        assert nearest == [0.75]
        assert round(v[0] - ((10 - 5.5) / 10), 7) == 0
        # the unperturbed row present: used, nothing to report
        v, nearest = generalisation_values([unit([0.25, 0.75, 1.0, 1.25], [5, 9, 10, 6])],
                                           "gravity", "drop")
        assert nearest == []
        assert round(v[0] - ((10 - 20 / 3) / 10), 7) == 0

    def test_prefix_units_are_not_independent(self):
        toy, policy = ms.main(self.tmp)
        with open(os.path.join(toy, "ant", "single", "seed1", "metrics.csv")) as f:
            head = f.read().splitlines()[:11]   # header and 10 rows
        with open(os.path.join(policy, "ant", "single-h64", "seed1", "metrics.csv"), "w") as f:
            f.write("\n".join(head) + "\n")
        text = self.run_report(toy, policy)
        assert ("Not independent data: 1 units of this study repeat the first iterations "
                "of a main-study unit bit for bit") in text
        assert ("`ant/single-h64/seed1` = the first 10 rows of `ant/single/seed1`'s "
                "metrics.csv") in text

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
            if robot == "hopper" and seed == 1:
                e["corrected"]["episodes"] = 1   # the cap on its steps left one episode
            return e
        # partially recorded: hopper's Mix-ME seed 5 pending
        clear_study(new, extra=extra, plan="paper", skip={("hopper", "mixme", 5)})
        text = self.run_report(old, new)   # order does not matter: per_slot is the main study
        assert text.startswith("# Mix-ME study results: paper"), text[:80]
        assert "Variant: `clear`, fresh reset per episode" in text
        assert ("- Evaluation protocol: the paper's evaluation protocol (reset states "
                "drawn once per batch slot and reused every iteration)") in text
        both = section(text, "### Verdicts under both protocols")
        assert "| claim | `paper` (per slot, 4-5 seeds) | `clear` (per episode, 5 seeds) |" in both
        assert len([line for line in both.splitlines() if re.match(r"^\| \d\. ", line)]) == 9
        assert "## Variant: `clear` (per episode)" in text
        assert "`hopper/mixme/seed5`" in section(text, "## Pending units")
        # corrected max fitness: shown in the table and used by claim 5
        ant = section(text, "### ant (4 agents)")
        assert "| 10 [" in next(line for line in ant.splitlines() if line.startswith("| SA-ME |"))
        claim5 = section(text, "### Claim 5: ")
        assert "| ant | max fitness (corrected) |" in claim5
        variant5 = section(text.split("## Variant: ")[1], "#### Claim 5: ")
        assert "| ant | max fitness (archived) |" in variant5
        # one unit at another commit: the cell's commits are listed
        assert ("- Mix-ME: units differ in commit: seeds 1, 2, 3, 5 at `0123456789ab`; "
                "seed 4 at `fedcba987654`.") in ant
        assert "K per robot (summary.json corrected.episodes): ant 8, " in text
        assert ", hopper 1-8, " in text
        assert ("Their cost against the unit's training (core_seconds correct / train): 5% on "
                "average, at most 5% (`") in text
        assert "K = 1 (hopper) is one fresh re-evaluation per elite, not a median" in text
        # the old folders alone still make the old main report
        text = self.run_report(old)
        assert text.startswith("# Mix-ME study results: clear")
        assert "Verdicts under both protocols" not in text


class TestError:
    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)
        self.root = os.path.join(self.tmp, "results", "toy")
        ms.make_toy(os.path.join(self.tmp, "results"))

    def assertError(self, fragment, *args, root=None):
        code, err = run_in_process("--results", root or self.root, "--out",
                                   os.path.join(self.tmp, "R.md"), "--figures",
                                   os.path.join(self.tmp, "f"), *args)
        assert code == 2, err
        assert "mixme: error: " in err
        assert fragment in err
        assert "Traceback" not in err

    def test_error_from_the_command_line(self):
        with open(self.unit_file("metrics.csv"), "wb") as f:
            f.write(b"\x00\x01garbage\xff\n\x02,\x03\n")
        r = run_report("--results", self.root, "--out", os.path.join(self.tmp, "R.md"),
                       "--figures", os.path.join(self.tmp, "f"))
        assert r.returncode == 2, r.stdout + r.stderr
        assert r.stderr.startswith("mixme: error: "), r.stderr
        assert "metrics.csv" in r.stderr
        assert "Traceback" not in r.stderr
        assert not os.path.exists(os.path.join(self.tmp, "R.md"))

    def unit_file(self, name, unit=("ant", "single", "seed1")):
        return os.path.join(self.root, *unit, name)

    def test_missing_folder(self):
        self.assertError("results folder not found", root=os.path.join(self.tmp, "nope"))

    def test_missing_units_json(self):
        os.remove(os.path.join(self.root, "units.json"))
        self.assertError("lacks units.json")
        self.assertError("mixme study units --plan")

    def test_bad_units_json(self):
        path = os.path.join(self.root, "units.json")
        with open(path) as f:
            doc = json.load(f)
        with open(path, "w") as f:
            f.write("{not json")
        self.assertError("units.json is not valid JSON")
        for change, fragment in ((dict(format=2), "format 2, this report reads format 1"),
                                 (dict(units="all"), "'units' must be a list"),
                                 (dict(units=[{"id": "ant/single/seed1"}]), "a unit lacks one of")):
            with open(path, "w") as f:
                json.dump({**doc, **change}, f)
            self.assertError(fragment)
        del doc["plan_text"]
        with open(path, "w") as f:
            json.dump(doc, f)
        self.assertError("lacks plan_text")

    def test_plan_yaml_is_not_read(self):
        # the report reads the plan from units.json alone
        with open(os.path.join(self.root, "plan.yaml"), "w") as f:
            f.write("robots: [ant\n  - : :\n")
        code, err = run_in_process("--results", self.root, "--out", os.path.join(self.tmp, "R.md"),
                                   "--figures", os.path.join(self.tmp, "f"))
        assert code == 0, err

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
        assert r.returncode == 2
        assert "mixme: error: " in r.stderr
