#!/usr/bin/python3
"""Checks the gradient report of python/mixme_study/ (gradient.py; docs/PGA.md) on synthetic
gradient studies written here in the layout `mixme study run` records (make_study.write_pga_unit):
Mix-ME, Mix-PGA-ME, multi-agent and single-agent PGA-ME on two robots. Table numbers against
values computed by hand, a verdict of each kind (better, equal by TOST, inconclusive, depends
on the offset, pending), Holm within a question (pending comparisons at p = 1), a partial study,
the cost ratio lines, the core-seconds curves (metrics.csv cpu_seconds or the fallback), the
refusal to write RESULTS.md. Each test in its own pytest tmp_path:

    PYTHONPATH=python /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/study
"""

import json
import math
import os
import shutil

import numpy as np
import pytest

import make_study as ms
import mixme_study.gradient as gradient
from mixme_study.constants import POWER_EFFECT
from mixme_study.gradient import (
    DEPENDS, EQUAL, INCONCLUSIVE, PENDING, QUESTIONS, core_axis, question_results)
from mixme_study.groups import colour_of, group_label, group_sort_key
from mixme_study.stats import t_cdf, t_power, t_ppf, tost_p, welch
from mixme_study.units import is_gradient_study, is_scaling_study, read_study
from test_study import run_in_process, section, written_report

ROBOTS = ["hopper", "walker2d"]
D = [-2.0, -1.0, 0.0, 1.0, 2.0]     # seed k's offset from the mean: mean 0, var 2.5

# (robot, method) -> (QD, its spread, raw QD, spread, corrected max fitness, spread): seed k's
# values are mean + spread * D[k - 1], so every sample has the variance 2.5 spread^2.
VALUES = {
    ("hopper", "mixme"): (1000, 10, 400, 10, 50, 1),
    ("hopper", "pga-mixme"): (1200, 10, 600, 10, 60, 1),       # better on all three
    ("hopper", "pga-naive"): (1190, 50, 590, 50, 59, 5),       # vs pga-mixme: inconclusive
    ("hopper", "pga-single"): (900, 10, 300, 10, 40, 1),
    ("walker2d", "mixme"): (1000, 10, 500, 10, 50, 1),
    ("walker2d", "pga-mixme"): (1100, 10, 400, 10, 50.5, 5),   # more cells, lower fitness
    ("walker2d", "pga-naive"): (1100, 10, 400, 10, 50, 5),
    ("walker2d", "pga-single"): (1000, 10, 450, 10, 45, 1),
}
TRAIN = {"mixme": 100.0, "pga-mixme": 250.0, "pga-naive": 350.0, "pga-single": 200.0}
CORRECT = 10.0


def seed_values(robot, method, seed):
    q, sq, r, sr, m, sm = VALUES[(robot, method)]
    d = D[seed - 1]
    return q + sq * d, r + sr * d, m + sm * d


def cpu_column(seed):
    return [2.0 * i + seed for i in range(ms.ITERATIONS + 1)]


def write_pga_study(root, skip=(), cpu=None, name="toy-pga"):
    """The toy gradient study; skip: (robot, method, seed) not written; cpu: (robot, method,
    seed) whose metrics.csv gets a cpu_seconds column."""
    ms.write_pga_plan(root, ROBOTS, [1, 2, 3, 4, 5], name=name)
    for robot in ROBOTS:
        for method in ms.PGA_METHODS:
            for seed in range(1, 6):
                if (robot, method, seed) in skip:
                    continue
                qd, raw, mx = seed_values(robot, method, seed)
                extra = {"cpu_seconds": cpu_column(seed)} if (robot, method, seed) in (
                    cpu or ()) else None
                ms.write_pga_unit(root, robot, method, seed, qd, raw, mx + 5, mx,
                                  core=(TRAIN[method], 0.0, CORRECT), plan=name,
                                  extra_columns=extra)
    return root


def holm_by_hand(ps):
    """Holm's adjusted p-values, written out: sort, multiply by (m - rank), running max."""
    order = sorted(range(len(ps)), key=lambda k: ps[k])
    out, running = [0.0] * len(ps), 0.0
    for rank, k in enumerate(order):
        running = max(running, min(1.0, (len(ps) - rank) * ps[k]))
        out[k] = running
    return out


def welch_p(a_mean, a_spread, b_mean, b_spread, n=5):
    """The two-sided Welch p of two samples mean + spread * D (variance 2.5 spread^2)."""
    va, vb = 2.5 * a_spread ** 2, 2.5 * b_spread ** 2
    se = math.sqrt(va / n + vb / n)
    df = (va / n + vb / n) ** 2 / ((va / n) ** 2 / (n - 1) + (vb / n) ** 2 / (n - 1))
    return 2 * t_cdf(-abs(a_mean - b_mean) / se, df)


def row_of(text, *cells):
    """The table row whose cells start with `cells`."""
    for line in text.splitlines():
        parts = [p.strip() for p in line.strip().strip("|").split("|")]
        if parts[:len(cells)] == list(cells):
            return parts
    raise AssertionError(f"no row {cells}")


class TestGroups:
    def test_labels_order_and_colours(self):
        assert [group_label(g) for g in ("single", "naive", "mixme", "pga-mixme", "pga-naive",
                                         "pga-single")] == \
            ["SA-ME", "Naive MA-ME", "Mix-ME", "Mix-PGA-ME", "MA-PGA-ME", "SA-PGA-ME"]
        assert group_label("pga-mixme-h16") == "Mix-PGA-ME h16"
        assert group_label("mixme-h16") == "Mix-ME h16"
        groups = ["pga-single", "pga-naive", "mixme", "pga-mixme", "single"]
        assert sorted(groups, key=group_sort_key) == \
            ["single", "mixme", "pga-mixme", "pga-naive", "pga-single"]
        colours = {colour_of(g, groups) for g in groups}
        assert len(colours) == len(groups)
        assert colour_of("mixme", groups) == "#2ca02c"      # unchanged


class TestGradientStudy:
    @pytest.fixture(autouse=True, scope="class")
    def _set_up_class(self, request, tmp_path_factory):
        cls = request.cls
        cls.tmp = str(tmp_path_factory.mktemp("gradient"))
        cls.root = write_pga_study(
            os.path.join(cls.tmp, "results", "toy-pga"),
            cpu=[("walker2d", "pga-single", s) for s in range(1, 6)] +
                [("walker2d", "pga-naive", 1)])
        cls.out = os.path.join(cls.tmp, "docs", "PGA.md")
        cls.figures = os.path.join(cls.tmp, "docs", "figures", "pga")
        studies = os.path.join(cls.tmp, "studies")
        os.makedirs(studies)
        with open(os.path.join(studies, "toy-pga-notes.md"), "w") as f:
            f.write("A hand-written note on the gradient study.\n")
        saved = dict(gradient.GRADIENT_BUDGETS)
        gradient.GRADIENT_BUDGETS["toy-pga"] = (2.0, 3.0, "issue 21")
        try:
            code, err = run_in_process("--results", cls.root, "--out", cls.out, "--figures",
                                       cls.figures, "--studies", studies, figures=True)
        finally:
            gradient.GRADIENT_BUDGETS.clear()
            gradient.GRADIENT_BUDGETS.update(saved)
        assert code == 0, err
        with open(cls.out) as f:
            cls.text = f.read()

    def figure(self, name):
        with open(os.path.join(self.figures, f"{name}.json")) as f:
            return json.load(f)["axes"]

    def test_detected(self):
        study = read_study(self.root)
        assert is_gradient_study(study) and not is_scaling_study(study)
        toy = ms.make_toy(os.path.join(self.tmp, "other"))
        assert not is_gradient_study(read_study(toy))

    def test_results_table(self):
        table = section(self.text, "### hopper (3 agents)")
        # hopper Mix-ME QD: 980..1020, mean 1000, s = sqrt(250), half-width t(0.975, 4) s/sqrt 5
        # = 2.776445 x 7.0711 = 19.63
        row = row_of(table, "Mix-ME")
        assert row[1] == "5"
        assert row[2] == "1000 [980.4, 1020]"
        assert row[3] == "400 [380.4, 419.6]"                  # raw QD
        # mean elite fitness = raw / 64 elites: 6.25, half-width 19.63 / 64 = 0.3067
        assert row[4] == "6.25 [5.943, 6.557]"
        # offset share: (qd - raw) / qd per seed, mean of 600/980, ..., 600/1020
        shares = [600 / (1000 + 10 * d) for d in D]
        assert row[5].startswith(f"{np.mean(shares):.1%} [")
        assert row[7] == "55 [53.04, 56.96]"   # archived max = corrected + 5; half-width 1.963
        assert row[8] == "50 [48.04, 51.96]"                    # corrected max fitness
        assert row[9] == "-"
        assert [row_of(table, m)[0] for m in ("Mix-PGA-ME", "MA-PGA-ME", "SA-PGA-ME")]

    def test_questions_stated_up_front(self):
        head = section(self.text, "## The questions")
        assert head.index("1. **Does adding policy gradients help Mix-ME?** Mix-PGA-ME vs "
                          "Mix-ME") < head.index("2. **Does Mix-ME's crossover help PGA-ME?**")
        assert "MA-PGA-ME vs SA-PGA-ME and Mix-PGA-ME vs SA-PGA-ME" in head
        assert "fitness: 6 comparisons, Holm over m = 4 comparisons per QD definition" in head
        assert "fitness: 12 comparisons, Holm over m = 8 comparisons per QD definition" in head
        assert "paper.tex L453-454" in head
        assert "an **extension** of the paper, not a claim of it" in self.text
        assert "Another avenue to explore is multi-agent extensions" in self.text

    def test_verdict_better_and_depends_on_the_offset(self):
        glance = section(self.text, "### Verdicts")
        row = row_of(glance, "1", "hopper", "Mix-PGA-ME vs Mix-ME")
        # QD offset: +200 over 1000 = +20.0%
        assert row[3].startswith("**Mix-PGA-ME better**: +20.0% [")
        assert row[4].startswith("**Mix-PGA-ME better**: +50.0% [")     # raw: 600 vs 400
        assert row[5] == "**Mix-PGA-ME better** (on both QD scores)"
        assert row[6].startswith("**Mix-PGA-ME better**: +20.0% [")     # corrected max 60 vs 50
        row = row_of(glance, "1", "walker2d", "Mix-PGA-ME vs Mix-ME")
        assert row[3].startswith("**Mix-PGA-ME better**: +10.0% [")
        assert row[4].startswith("**Mix-ME better**: -20.0% [")
        assert row[5] == (f"**{DEPENDS}** (offset: Mix-PGA-ME better; raw sum: Mix-ME better)")
        assert row[6].startswith(f"**{INCONCLUSIVE}**: +1.0% [")

    def test_inconclusive(self):
        glance = section(self.text, "### Verdicts")
        for robot in ROBOTS:
            row = row_of(glance, "2", robot, "Mix-PGA-ME vs MA-PGA-ME")
            assert row[5] == f"**{INCONCLUSIVE}** (on both QD scores)", row
        row = row_of(glance, "3", "hopper", "MA-PGA-ME vs SA-PGA-ME")
        assert row[5] == "**MA-PGA-ME better** (on both QD scores)"

    def test_comparison_numbers_and_holm(self):
        q1 = section(self.text, "## Question 1:")
        row = row_of(q1, "hopper", "QD score (offset)", "Mix-PGA-ME vs Mix-ME")
        # A 1180..1220, B 980..1020: diff 200, se = sqrt(250/5 + 250/5) = 10, df = 8
        half = t_ppf(0.975, 8) * 10
        assert row[3:5] == ["1200 (5)", "1000 (5)"]
        assert row[5] == f"200 [{200 - half:.4g}, {200 + half:.4g}]" == "200 [176.9, 223.1]"
        assert row[7] == "+-15.8"                                  # one pooled SD = sqrt(250)
        # Holm over the question's 4 comparisons of the offset family: hopper QD, walker2d QD,
        # hopper max, walker2d max (the raw family: the same with the raw QD comparisons)
        off = [welch_p(1200, 10, 1000, 10), welch_p(1100, 10, 1000, 10),
               welch_p(60, 1, 50, 1), welch_p(50.5, 5, 50, 1)]
        raw = [welch_p(600, 10, 400, 10), welch_p(400, 10, 500, 10)] + off[2:]
        h_off, h_raw = holm_by_hand(off), holm_by_hand(raw)
        assert row[8] == f"{off[0]:.3g}" and row[9] == f"{h_off[0]:.3g}"
        row = row_of(q1, "walker2d", "raw QD (sum of f)", "Mix-PGA-ME vs Mix-ME")
        assert row[9] == f"{h_raw[1]:.3g}"
        # max fitness: the larger of its two Holm p-values
        row = row_of(q1, "walker2d", "max fitness (corrected)", "Mix-PGA-ME vs Mix-ME")
        assert row[9] == f"{max(h_off[3], h_raw[3]):.3g}"
        assert row[-1] == f"**{INCONCLUSIVE}**"
        # TOST p of that comparison: margin = pooled SD of spreads 5 and 1
        a = [50.5 + 5 * d for d in D]
        b = [50 + 1 * d for d in D]
        w = welch(a, b)
        assert row[10] == f"{tost_p(w, w.sd_pooled):.3g}"
        # power at Holm's first step (alpha / 4) and last (alpha) for d = 1.5, n = 5
        assert row[13] == (f"{t_power(POWER_EFFECT, 5, 0.05 / 4):.2f}, "
                           f"{t_power(POWER_EFFECT, 5, 0.05):.2f} (n = 5)")

    def test_rule_and_power(self):
        rule = section(self.text, "### Verdict rule")
        assert "question 1: m = 4, question 2: m = 4, question 3: m = 8" in rule
        assert "about 1.18 standard deviations, so equivalence cannot be established" in rule
        assert f"{t_power(POWER_EFFECT, 5, 0.05):.2f} at alpha = 0.05" in rule
        assert f"m = 8: {t_power(POWER_EFFECT, 5, 0.05 / 8):.2f}" in rule

    def test_cost_ratio_lines(self):
        cost = section(self.text, "## Cost")
        # per unit: training + 10 corrected; Mix-ME 110, Mix-PGA-ME 260, MA 360, SA 210
        assert row_of(cost, "hopper")[1:] == ["110.0 (5)", "260.0 (5)", "360.0 (5)", "210.0 (5)"]
        assert ("- hopper: Mix-PGA-ME / Mix-ME = 2.50x [2.50, 2.50] training; 2.36x "
                "[2.36, 2.36] whole unit core-seconds (5 vs 5 units): within the limit of 3x "
                "(issue 21).") in cost
        assert ("- walker2d: MA-PGA-ME / Mix-ME = 3.50x [3.50, 3.50] training; 3.27x "
                "[3.27, 3.27] whole unit core-seconds (5 vs 5 units): over the limit of 3x "
                "(issue 21).") in cost
        # 2 robots x 5 seeds x (110 + 260 + 360 + 210) = 9,400 core-s = 2.61 core-hours
        assert "**2.61 core-hours** = 9,400 core-seconds (9,000 training, 0 generalisation, " \
               "400 corrected metrics)" in cost
        assert "The whole study took **2.61 core-hours**, over the limit of 2 core-hours " \
               "(issue 21)." in cost
        assert "| `hopper/pga-naive/seed3` | 350.0 | 0.0 | 10.0 | 360.0 |" in cost

    def test_core_seconds_axis(self):
        study = read_study(self.root)
        # the fallback: core_seconds.train spread in proportion to wall_time (0.5 x iteration)
        units, source = core_axis(study.select("hopper", "mixme"))
        assert source == "spread"
        assert np.allclose(units[0].metrics[gradient.CORE_X],
                           100.0 * np.arange(ms.ITERATIONS + 1) / ms.ITERATIONS)
        units, source = core_axis(study.select("walker2d", "pga-single"))
        assert source == "cpu_seconds"
        assert np.allclose(units[2].metrics[gradient.CORE_X], cpu_column(3))
        # one unit of the curve without the column: the whole curve falls back
        assert core_axis(study.select("walker2d", "pga-naive"))[1] == "spread"

    def test_figures_and_captions(self):
        axes = self.figure("learning_curves")
        assert [a["title"] for a in axes][:3] == ["hopper (3 agents): QD score",
                                                  "hopper (3 agents): coverage",
                                                  "hopper (3 agents): max fitness"]
        assert all(a["xlabel"] == "environment steps" and a["bands"] == 4 for a in axes)
        assert [ln["label"] for ln in axes[0]["lines"]] == \
            ["Mix-ME (n=5)", "Mix-PGA-ME (n=5)", "MA-PGA-ME (n=5)", "SA-PGA-ME (n=5)"]
        axes = self.figure("learning_curves_core_seconds")
        assert len(axes) == 6 and all(a["xlabel"] == "core-seconds of training" for a in axes)
        curves = section(self.text, "## Learning curves")
        assert "![learning_curves](figures/pga/learning_curves.png)" in curves
        assert "![learning_curves_core_seconds](figures/pga/learning_curves_core_seconds.png)" \
            in curves
        assert ("Approximation for hopper Mix-ME, hopper Mix-PGA-ME, hopper MA-PGA-ME, hopper "
                "SA-PGA-ME, walker2d Mix-ME, walker2d Mix-PGA-ME, walker2d MA-PGA-ME:") in curves
        assert "spread over its rows in proportion to metrics.csv's wall_time" in curves
        assert "The other curves use `cpu_seconds`." in curves

    def test_notes_plan_and_commands(self):
        assert "A hand-written note on the gradient study." in self.text
        assert "# a synthetic gradient study" in self.text              # the plan verbatim
        rerun = section(self.text, "## How to rerun")
        assert "mixme study run --plan studies/toy-pga.yaml   # the whole study" in rerun
        assert "mixme study run --plan studies/toy-pga.yaml --only hopper/mixme/seed1" in rerun
        assert f"mixme study report --plan studies/toy-pga.yaml --out {self.out}" in rerun
        assert "## Pending units" not in self.text
        assert "Evaluations per unit (summary.json; the issue asks the same per robot): " \
               "hopper 1312 (every finished unit); walker2d 1312 (every finished unit)." \
               in self.text


class TestPartialGradientStudy:
    @pytest.fixture(autouse=True)
    def _set_up(self, tmp_path):
        self.tmp = str(tmp_path)
        self.root = write_pga_study(os.path.join(self.tmp, "results", "toy-pga"),
                                    skip={("hopper", "pga-mixme", 5), ("hopper", "pga-single", 5)})
        # a started unit: its folder without summary.json
        os.makedirs(os.path.join(self.root, "hopper", "pga-single", "seed5"))
        self.out = os.path.join(self.tmp, "PGA.md")
        code, err = run_in_process("--results", self.root, "--out", self.out)
        assert code == 0, err
        with open(self.out) as f:
            self.text = f.read()

    def test_pending_verdicts_and_units(self):
        glance = section(self.text, "### Verdicts")
        row = row_of(glance, "1", "hopper", "Mix-PGA-ME vs Mix-ME")
        assert row[3] == "pending (4 vs 5 seeds; 1 unit pending)"
        assert row[5].startswith(PENDING)
        row = row_of(glance, "3", "hopper", "MA-PGA-ME vs SA-PGA-ME")
        assert row[6] == "pending (5 vs 4 seeds; 1 unit pending)"
        # walker2d is complete and decided
        assert row_of(glance, "1", "walker2d", "Mix-PGA-ME vs Mix-ME")[5].startswith(
            f"**{DEPENDS}**")
        pending = section(self.text, "## Pending units")
        assert "2 units have no summary.json yet: `hopper/pga-mixme/seed5`, " \
               "`hopper/pga-single/seed5`." in pending
        assert "Started, unfinished: `hopper/pga-single/seed5`." in pending
        # the statistics of a pending comparison are shown, not decided
        row = row_of(section(self.text, "## Question 1:"), "hopper", "QD score (offset)",
                     "Mix-PGA-ME vs Mix-ME")
        assert row[3] == "1195 (4)" and row[-1] == "**pending** (1 unit pending)"

    def test_holm_counts_pending_comparisons_at_p_one(self):
        # the walker2d comparisons are decided in a family of 4 whose hopper members are 1
        off = [1.0, welch_p(1100, 10, 1000, 10), 1.0, welch_p(50.5, 5, 50, 1)]
        row = row_of(section(self.text, "## Question 1:"), "walker2d", "QD score (offset)",
                     "Mix-PGA-ME vs Mix-ME")
        assert row[9] == f"{holm_by_hand(off)[1]:.3g}"

    def test_cost_estimate(self):
        cost = section(self.text, "## Cost")
        # recorded: 9,400 - 260 - 210 = 8,930; the two pending units: the means of their
        # robot and method, 260 + 210 = 470 core-s = 0.13 core-hours
        assert "Cost of the 38 finished units" in cost
        assert "Estimated cost of 2 of the 2 pending units" in cost
        assert "0.13 core-hours, so the study comes to about **2.61 core-hours**." in cost
        assert "| hopper | 110.0 (5) | 260.0 (4) | 360.0 (5) | 210.0 (4) |" in cost


class TestEqualByTost:
    def test_equal(self, tmp_path):
        # 20 seeds of Mix-ME and Mix-PGA-ME on one robot, one standard deviation ~12 apart
        # by 1: TOST at one pooled SD passes at Holm's m = 2 (QD and max fitness)
        root = os.path.join(str(tmp_path), "results", "toy-pga")
        ms.write_pga_plan(root, ["hopper"], list(range(1, 21)))
        offsets = np.linspace(-2, 2, 20)
        for method, shift in (("mixme", 0.0), ("pga-mixme", 1.0)):
            for seed, d in enumerate(offsets, start=1):
                ms.write_pga_unit(root, "hopper", method, seed, 1000 + 10 * d + shift,
                                  400 + 10 * d + shift, 55 + d, 50 + d + shift / 10)
        study = read_study(root)
        (r,) = question_results(study, QUESTIONS[0])
        assert r.verdicts["qd"][0] == EQUAL
        assert r.verdicts["max"][0] == EQUAL
        out = os.path.join(str(tmp_path), "PGA.md")
        text = written_report(out, "--results", root)
        row = row_of(section(text, "### Verdicts"), "1", "hopper", "Mix-PGA-ME vs Mix-ME")
        a = [1001 + 10 * d for d in offsets]
        b = [1000 + 10 * d for d in offsets]
        w = welch(a, b)
        # Holm over the offset family: QD and max fitness TOST p (the max fitness pair has the
        # same standardised difference, so the same p), m = 2
        p = tost_p(w, w.sd_pooled)
        assert row[3] == (f"**{EQUAL}**: +0.1% [{w.rel_ci[0]:+.1%}, {w.rel_ci[1]:+.1%}], "
                          f"TOST Holm p = {min(1, 2 * p):.3g}")
        assert row[5] == f"**{EQUAL}** (on both QD scores)"
        assert "with n = 20 seeds per method t x se alone is about 0.53 standard deviations." \
            in text
        # the other methods' comparisons wait for their units
        assert row_of(section(text, "### Verdicts"), "2", "hopper",
                      "Mix-PGA-ME vs MA-PGA-ME")[5].startswith("pending (20 vs 0 seeds")


class TestGradientErrors:
    def test_refuses_results_md(self, tmp_path):
        root = write_pga_study(os.path.join(str(tmp_path), "results", "toy-pga"))
        out = os.path.join(str(tmp_path), "RESULTS.md")
        code, err = run_in_process("--results", root, "--out", out)
        assert code == 2
        assert "is a gradient study (methods pga-*): its report does not replace RESULTS.md; " \
               "give --out docs/PGA.md" in err
        assert not os.path.exists(out)

    def test_refuses_mixing_with_other_studies(self, tmp_path):
        root = write_pga_study(os.path.join(str(tmp_path), "results", "toy-pga"))
        toy = ms.make_toy(os.path.join(str(tmp_path), "results"))
        code, err = run_in_process("--results", root, "--results", toy, "--out",
                                   os.path.join(str(tmp_path), "PGA.md"))
        assert code == 2
        assert "a gradient study (methods pga-*) is reported with other gradient studies only" \
            in err

    def test_no_unit_yet(self, tmp_path):
        root = os.path.join(str(tmp_path), "results", "pga-empty")
        ms.write_pga_plan(root, ROBOTS, [1, 2], name="pga-empty")
        out = os.path.join(str(tmp_path), "docs", "PGA.md")
        text = written_report(out, "--results", root)
        assert "Finished units: 0 of 16 the plan lists; pending: 16." in text
        assert "**No unit has run yet**" in text
        assert "The plan's own estimate (its comments; the plan in full below):" in text
        assert "```\n# Estimated cost: about 1 core-hour\n```" in text[text.index("## Cost"):]
        assert "**learning_curves** — not drawn (no data yet)." in text
        assert row_of(section(text, "### Verdicts"), "1", "hopper",
                      "Mix-PGA-ME vs Mix-ME")[5] == "pending (0 vs 0 seeds; 4 units pending)"

    def test_several_gradient_plans(self, tmp_path):
        a = write_pga_study(os.path.join(str(tmp_path), "results", "toy-pga"))
        b = os.path.join(str(tmp_path), "results", "toy-pga-2")
        shutil.copytree(a, b)
        for unit in [os.path.join(r, "summary.json") for r, _, fs in os.walk(b)
                     if "summary.json" in fs]:
            with open(unit) as f:
                s = json.load(f)
            s["plan"] = "toy-pga-2"
            with open(unit, "w") as f:
                json.dump(s, f)
        ms.write_pga_plan(b, ROBOTS, [1, 2, 3, 4, 5], name="toy-pga-2")
        out = os.path.join(str(tmp_path), "PGA.md")
        text = written_report(out, "--results", a, "--results", b)
        assert text.startswith("# PGA-ME for teams: several studies")
        assert "## PGA-ME for teams: toy-pga\n" in text and \
            "## PGA-ME for teams: toy-pga-2\n" in text
