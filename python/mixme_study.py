#!/usr/bin/python3
"""The study report: RESULTS.md with statistics, verdicts and figures, rebuilt from the files a
study records (plan.yaml, and per unit summary.json, metrics.csv, generalise_*.csv) alone.

    /usr/bin/python3 python/mixme_study.py report --results results/cpu-scale \\
        [--results results/policy-size] --out RESULTS.md --figures results/figures

A scaling study (one robot, variants whose `partition: AxS` change the number of agents, as
studies/scaling-swimmer.yaml) gets its own report instead (docs/SCALING.md):

    /usr/bin/python3 python/mixme_study.py report --results results/scaling-swimmer \\
        --out docs/SCALING.md --figures docs/figures/scaling

Works on a partial study: units the plan lists but that have no summary.json yet are reported
as pending, and every statistic says how many seeds it rests on. docs/STUDY.md describes the
inputs, the statistics and the verdict rule.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math
import os
import re
import sys
from collections import OrderedDict
from typing import Any, Iterable, Optional

import matplotlib

matplotlib.use("Agg")
# byte-identical figures from the same data: SVG ids from a fixed salt, the SVG date from
# SOURCE_DATE_EPOCH (matplotlib writes the current time otherwise)
matplotlib.rcParams["svg.hashsalt"] = "mixme-study"
os.environ.setdefault("SOURCE_DATE_EPOCH", "0")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mixme_plot as mp  # noqa: E402

# ---------------------------------------------------------------------------------------------
# Command templates (the study driver's flags; {plan_file} is studies/<plan>.yaml, {unit} is
# <robot>/<method>[-<variant>]/seed<k>).

PLAN_FILE = "studies/{plan}.yaml"
RUN_STUDY = "mixme study run --plan {plan_file}"
RUN_UNIT = "mixme study run --plan {plan_file} --only {unit}"
REPORT = "mixme study report {plans} --out {out} --figures {figures}"  # {plans}: --plan FILE...

# ---------------------------------------------------------------------------------------------
# Statistics settings

BOOTSTRAP_SEED = 20231101   # the generator seed of every resampling (Monte Carlo permutations)
CONFIDENCE = 0.95
ALPHA = 0.05
END_WINDOW = 0.2         # the last 20% of the budget decides whether an ordering is stable
EQUIVALENCE_SD = 1.0     # TOST margin: one pooled seed standard deviation (docs/STUDY.md)
POWER_EFFECT = 1.5       # the standardised effect d at which the report states the power
CURVE_POINTS = 200
MIN_SEEDS = 2            # fewer seeds on either side: no test, the comparison is pending

METHOD_ORDER = ("single", "naive", "mixme")
METHOD_LABELS = {"single": "SA-ME", "naive": "Naive MA-ME", "mixme": "Mix-ME"}
METHOD_COLOURS = {"single": "#1f77b4", "naive": "#ff7f0e", "mixme": "#2ca02c"}
EXTRA_COLOURS = ("#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")
METRICS = (("qd_score", "QD score"), ("coverage", "coverage"), ("max_fitness", "max fitness"))
PERTURBATIONS = ("gravity", "leg")
PERTURBATION_LABELS = {"gravity": "gravity multiplier", "leg": "leg strength multiplier"}
SUMMARY_KEYS = ("robot", "method", "seed", "qd_score", "coverage", "max_fitness")
METRICS_NEEDED = ("iteration", "evaluations", "env_steps", "qd_score", "coverage",
                  "max_fitness")
GENERALISATION_NEEDED = ("perturbation", "multiplier", "max_median_fitness")


class StudyError(Exception):
    """Bad input: the message names the file and what is wrong with it."""


# ---------------------------------------------------------------------------------------------
# Statistics


def _rng() -> np.random.Generator:
    # every statistic draws from a fresh generator: results do not depend on call order
    return np.random.default_rng(BOOTSTRAP_SEED)


def _exact_u_counts(n1: int, n2: int) -> np.ndarray:
    """counts[u] = number of orderings of n1 + n2 distinct values whose U statistic (pairs with
    the first sample above the second) is u; sums to C(n1 + n2, n1)."""
    # f(i, j) over u via the recursion f(i, j)[u] = f(i - 1, j)[u - j] + f(i, j - 1)[u]
    table = [[None] * (n2 + 1) for _ in range(n1 + 1)]
    for i in range(n1 + 1):
        for j in range(n2 + 1):
            if i == 0 or j == 0:
                table[i][j] = np.ones(1, dtype=object)
                continue
            out = np.zeros(i * j + 1, dtype=object)
            up = table[i - 1][j]
            out[j:j + len(up)] += up
            left = table[i][j - 1]
            out[:len(left)] += left
            table[i][j] = out
    return table[n1][n2]


@dataclasses.dataclass
class UTest:
    u: float        # U of the first sample: pairs a > b, ties counting 1/2
    p: float        # two-sided p-value
    method: str     # "exact" (no ties) or "normal" (tie-corrected, continuity-corrected)


def mann_whitney_u(a, b) -> UTest:
    """Two-sided Mann-Whitney U test. Exact null distribution without ties; with ties the
    normal approximation with tie correction and continuity correction (as scipy's
    mannwhitneyu with method='asymptotic', use_continuity=True)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    n1, n2 = len(a), len(b)
    if n1 == 0 or n2 == 0:
        return UTest(math.nan, math.nan, "none")
    u = float((a[:, None] > b[None, :]).sum() + 0.5 * (a[:, None] == b[None, :]).sum())
    _, counts = np.unique(np.concatenate([a, b]), return_counts=True)
    if np.all(counts == 1):
        dist = _exact_u_counts(n1, n2)
        total = sum(dist)
        k = int(round(u))
        low = sum(dist[:k + 1]) / total
        high = sum(dist[k:]) / total
        return UTest(u, float(min(1.0, 2 * min(low, high))), "exact")
    n = n1 + n2
    mu = n1 * n2 / 2
    var = n1 * n2 / 12 * ((n + 1) - float((counts ** 3 - counts).sum()) / (n * (n - 1)))
    if var <= 0:
        return UTest(u, 1.0, "normal")
    z = max(abs(u - mu) - 0.5, 0.0) / math.sqrt(var)
    return UTest(u, float(min(1.0, math.erfc(z / math.sqrt(2)))), "normal")


def min_exact_p(n1: int, n2: int) -> float:
    """Smallest two-sided p-value the exact U test can give for these sample sizes."""
    return 2.0 / math.comb(n1 + n2, n1) if n1 and n2 else math.nan


def spearman_rho(x, y) -> float:
    """Spearman rank correlation (average ranks for ties)."""
    def ranks(v):
        v = np.asarray(v, dtype=float)
        order = np.argsort(v, kind="stable")
        r = np.empty(len(v))
        r[order] = np.arange(1, len(v) + 1)
        for value in np.unique(v):
            r[v == value] = r[v == value].mean()
        return r
    rx, ry = ranks(x), ranks(y)
    if rx.std() == 0 or ry.std() == 0:
        return math.nan
    return float(np.corrcoef(rx, ry)[0, 1])


def spearman_permutation_p(x, y) -> float:
    """Two-sided exact permutation p-value of Spearman's rho (every permutation of y)."""
    rho = spearman_rho(x, y)
    if math.isnan(rho):
        return math.nan
    perms = [spearman_rho(x, p) for p in itertools.permutations(y)]
    return float(np.mean([abs(r) >= abs(rho) - 1e-12 for r in perms]))


# ---------------------------------------------------------------------------------------------
# Student t distribution (no scipy: the report depends on numpy alone), Welch's t, TOST, Holm,
# power. docs/STUDY.md "Statistics" describes them and the coverage check (`coverage-check`).


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the regularized incomplete beta function (modified Lentz)."""
    tiny, eps = 1e-300, 1e-15
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < eps:
            break
    return h


def betainc(a: float, b: float, x: float) -> float:
    """Regularized incomplete beta function I_x(a, b)."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) +
                     a * math.log(x) + b * math.log1p(-x))
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def t_cdf(t: float, df: float) -> float:
    """P(T <= t) for Student's t with df degrees of freedom (df may be fractional)."""
    if math.isnan(t) or not df > 0:
        return math.nan
    if math.isinf(t):
        return 1.0 if t > 0 else 0.0
    tail = 0.5 * betainc(df / 2.0, 0.5, df / (df + t * t))
    return 1.0 - tail if t > 0 else tail


def t_ppf(q: float, df: float) -> float:
    """The q-quantile of Student's t (bisection on t_cdf to 1e-12)."""
    if not 0.0 < q < 1.0 or not df > 0:
        return math.nan
    if q == 0.5:
        return 0.0
    lo, hi = -1.0, 1.0
    while t_cdf(lo, df) > q:
        lo *= 2.0
    while t_cdf(hi, df) < q:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < q:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * max(1.0, abs(mid)):
            break
    return 0.5 * (lo + hi)


def t_interval(values, level: float = CONFIDENCE) -> tuple[float, float]:
    """Student-t confidence interval of the mean: mean +- t_{n-1} s / sqrt(n) (NaN for no
    values; the mean itself for one value or no spread)."""
    v = np.asarray(values, dtype=float)
    if len(v) == 0:
        return math.nan, math.nan
    m = float(v.mean())
    if len(v) < 2:
        return m, m
    half = t_ppf(0.5 + level / 2, len(v) - 1) * float(v.std(ddof=1)) / math.sqrt(len(v))
    return m - half, m + half


@dataclasses.dataclass
class Welch:
    """Welch's two-sample t statistics of a - b, and the relative difference (a - b) / |b| with
    a delta-method t interval."""
    mean_a: float
    mean_b: float
    diff: float
    se: float
    df: float
    t: float
    p: float                 # two-sided
    diff_ci: tuple
    rel: float
    rel_ci: tuple
    sd_pooled: float         # pooled seed standard deviation (the TOST margin's unit)


def _welch_df(ca: float, cb: float, na: int, nb: int) -> float:
    denom = (ca * ca / (na - 1) if na > 1 else 0.0) + (cb * cb / (nb - 1) if nb > 1 else 0.0)
    return (ca + cb) ** 2 / denom if denom > 0 else float(na + nb - 2)


def welch(a, b, level: float = CONFIDENCE) -> Welch:
    """Welch's t test and interval of mean(a) - mean(b); needs >= 2 values on each side.
    The relative difference r = (mean a - mean b) / |mean b| gets the delta-method standard
    error sqrt(s_a^2 / (n_a mb^2) + ma^2 s_b^2 / (n_b mb^4)) with Welch-Satterthwaite degrees
    of freedom from its two terms."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    na, nb = len(a), len(b)
    ma, mb = float(a.mean()), float(b.mean())
    va, vb = float(a.var(ddof=1)), float(b.var(ddof=1))
    scale = max(abs(ma), abs(mb))
    va, vb = _clean(va, scale * scale), _clean(vb, scale * scale)
    diff = _clean(ma - mb, scale)
    ca, cb = va / na, vb / nb
    se = math.sqrt(ca + cb)
    df = _welch_df(ca, cb, na, nb)
    q = 0.5 + level / 2
    if se > 0:
        t = diff / se
        p = 2.0 * t_cdf(-abs(t), df)
        half = t_ppf(q, df) * se
        diff_ci = (_clean(diff - half, scale), _clean(diff + half, scale))
    else:
        t = math.inf if diff > 0 else -math.inf if diff < 0 else 0.0
        p = 0.0 if diff != 0 else 1.0
        diff_ci = (diff, diff)
    if mb != 0:
        rel = diff / abs(mb)
        ra, rb = va / (na * mb * mb), ma * ma * vb / (nb * mb ** 4)
        rse = math.sqrt(ra + rb)
        rhalf = t_ppf(q, _welch_df(ra, rb, na, nb)) * rse if rse > 0 else 0.0
        rel_ci = (_clean(rel - rhalf, 1.0), _clean(rel + rhalf, 1.0))
        rel = _clean(rel, 1.0)
    else:
        rel, rel_ci = math.nan, (math.nan, math.nan)
    sd = math.sqrt(((na - 1) * va + (nb - 1) * vb) / (na + nb - 2)) if na + nb > 2 else 0.0
    return Welch(ma, mb, diff, se, df, t, float(min(1.0, p)), diff_ci, rel, rel_ci, sd)


def one_sided_p(w: Welch, shift: float, upper: bool) -> float:
    """p of a one-sided Welch test of H0: diff <= shift (upper=False: H1 diff > shift) or
    H0: diff >= shift (upper=True: H1 diff < shift)."""
    if w.se > 0:
        t = (w.diff - shift) / w.se
        return t_cdf(t, w.df) if upper else 1.0 - t_cdf(t, w.df)
    if upper:
        return 0.0 if w.diff < shift else 1.0
    return 0.0 if w.diff > shift else 1.0


def tost_p(w: Welch, margin: float) -> float:
    """Two one-sided Welch t-tests of equivalence within +-margin: p = max of the two one-sided
    p-values (H0: |diff| >= margin)."""
    if not margin > 0:
        return 1.0
    return max(one_sided_p(w, -margin, upper=False), one_sided_p(w, margin, upper=True))


def holm(pvalues: list) -> list:
    """Holm's step-down adjusted p-values (NaN entries stay NaN and do not count in m)."""
    idx = [i for i, p in enumerate(pvalues) if p is not None and math.isfinite(p)]
    out = [math.nan] * len(pvalues)
    m = len(idx)
    running = 0.0
    for rank, i in enumerate(sorted(idx, key=lambda k: (pvalues[k], k))):
        running = max(running, min(1.0, (m - rank) * pvalues[i]))
        out[i] = running
    return out


def _normal_sf(x: np.ndarray) -> np.ndarray:
    return np.array([0.5 * math.erfc(v / math.sqrt(2.0)) for v in np.ravel(x)]).reshape(
        np.shape(x))


def t_power(d: float, n: int, alpha: float = ALPHA) -> float:
    """Power of the two-sided two-sample t test with n seeds per side at standardised effect
    d (normal data, equal variances; Welch's test is within a few points at equal n):
    E over V ~ chi2(2n - 2) of P(|Z + delta| > c sqrt(V / df)), delta = d sqrt(n / 2),
    by quadrature on 4,000 points."""
    df = 2 * n - 2
    delta = d * math.sqrt(n / 2.0)
    c = t_ppf(1.0 - alpha / 2.0, df)
    top = df + 60.0 * math.sqrt(2.0 * df)
    v = np.linspace(top / 8000, top, 4000)
    logpdf = ((df / 2 - 1) * np.log(v) - v / 2 - math.lgamma(df / 2) - (df / 2) * math.log(2))
    w = np.exp(logpdf)
    s = c * np.sqrt(v / df)
    reject = _normal_sf(s - delta) + _normal_sf(s + delta)
    return float(np.sum(w * reject) / np.sum(w))


# ---------------------------------------------------------------------------------------------
# Coverage check by simulation (`mixme_study.py coverage-check`; docs/STUDY.md quotes its
# output): how often the report's 95% intervals contain the true value at the seed counts the
# studies use, against the percentile bootstrap the report used before.

COVERAGE_SEED = 20260101


def _coverage_draw(rng, dist: str, mean: float, sd: float, n: int, reps: int) -> np.ndarray:
    if dist == "normal":
        return rng.normal(mean, sd, size=(reps, n))
    # skewed: a lognormal(0, 1) variable (skewness 6.2) shifted and scaled to mean and sd
    ln_mean, ln_sd = math.exp(0.5), math.sqrt((math.e - 1) * math.e)
    return mean + sd * (rng.lognormal(0.0, 1.0, size=(reps, n)) - ln_mean) / ln_sd


def coverage_check(reps: int = 2000, boot: int = 1000) -> list:
    """Rows (distribution, n, interval, coverage) for A ~ (mean 105, sd 10) against
    B ~ (mean 100, sd 5) (unequal spreads), n seeds each; also how often TOST at a margin of
    one pooled seed SD declares equivalence when the true difference is one SD (its size)."""
    rows = []
    for dist in ("normal", "skewed"):
        for n in (5, 10):
            rng = np.random.default_rng(COVERAGE_SEED)
            a = _coverage_draw(rng, dist, 105.0, 10.0, n, reps)
            b = _coverage_draw(rng, dist, 100.0, 5.0, n, reps)
            true_diff, true_rel = 5.0, 0.05
            hit_d = hit_r = 0
            for x, y in zip(a, b):
                w = welch(x, y)
                hit_d += abs(w.diff - true_diff) <= t_ppf(0.975, w.df) * w.se
                hit_r += w.rel_ci[0] <= true_rel <= w.rel_ci[1]
            ia = rng.integers(0, n, size=(boot, n))
            hit_b = hit_br = 0
            for x, y in zip(a, b):
                ma, mb = x[ia].mean(axis=1), y[ia].mean(axis=1)
                lo, hi = np.percentile(ma - mb, [2.5, 97.5])
                rlo, rhi = np.percentile((ma - mb) / np.abs(mb), [2.5, 97.5])
                hit_b += lo <= true_diff <= hi
                hit_br += rlo <= true_rel <= rhi
            rows += [(dist, n, "Welch t, A - B", hit_d / reps),
                     (dist, n, "delta-method t, (A - B) / abs(B)", hit_r / reps),
                     (dist, n, f"percentile bootstrap ({boot:,}), A - B", hit_b / reps),
                     (dist, n, f"percentile bootstrap ({boot:,}), (A - B) / abs(B)",
                      hit_br / reps)]
            # TOST size: true difference exactly one sd (sd 7.5 on both sides)
            rng = np.random.default_rng(COVERAGE_SEED + 1)
            a = _coverage_draw(rng, dist, 107.5, 7.5, n, reps)
            b = _coverage_draw(rng, dist, 100.0, 7.5, n, reps)
            eq = 0
            for x, y in zip(a, b):
                w = welch(x, y)
                eq += tost_p(w, w.sd_pooled * EQUIVALENCE_SD) < ALPHA
            rows.append((dist, n, "TOST declares equal at true abs(A - B) = 1 SD (size; "
                                  "nominal <= 5%)", eq / reps))
            # power: true difference 0 (b is a fresh draw of the same distribution as a)
            a = _coverage_draw(rng, dist, 100.0, 7.5, n, reps)
            eq = sum(tost_p(w, w.sd_pooled * EQUIVALENCE_SD) < ALPHA
                     for w in (welch(x, y) for x, y in zip(a, b)))
            rows.append((dist, n, "TOST declares equal at true A - B = 0 (its power)",
                         eq / reps))
    return rows


def coverage_lines(reps: int = 2000, boot: int = 1000) -> list:
    rows = coverage_check(reps, boot)
    lines = [f"Coverage of nominal 95% intervals ({reps:,} simulated studies per row, seed "
             f"{COVERAGE_SEED}; A: mean 105, sd 10; B: mean 100, sd 5; skewed = a lognormal(0, "
             f"1) variable, skewness 6.2, shifted and scaled to the same mean and sd; TOST rows: "
             f"sd 7.5 on both sides):", "",
             "| data | n per method | interval | coverage |", "|---|---|---|---|"]
    lines += [f"| {d} | {n} | {what} | {c:.1%} |" for d, n, what, c in rows]
    lines += ["", "Power of the two-sided t test at alpha = 0.05 (d = standardised effect): "
              + "; ".join(f"d = {d:g}, n = {n}: {t_power(d, n):.2f}"
                          for d in (1.0, 1.5, 2.0) for n in (5, 10)) + "."]
    return lines


# ---------------------------------------------------------------------------------------------
# End-of-budget trend


@dataclasses.dataclass
class Trend:
    """How two mean curves (a - b) behave over the last END_WINDOW of the budget."""
    status: str          # stable, converging, crossing, or n/a
    gap_end: float       # a - b at the end
    slope_a: float       # change of a's mean per 10% of the budget, over the window
    slope_b: float
    detail: str


def _clean(v: float, scale: float) -> float:
    """v with floating-point noise (below 1e-9 of scale) set to 0."""
    return 0.0 if abs(v) <= 1e-9 * abs(scale) else float(v)


def _slope_per_tenth(t: np.ndarray, y: np.ndarray) -> float:
    if len(t) < 2 or np.ptp(t) == 0:
        return 0.0
    return _clean(np.polyfit(t, y, 1)[0] * 0.1, np.max(np.abs(y)))


def curve_trend(t: np.ndarray, a: np.ndarray, b: np.ndarray) -> Trend:
    """t is the budget fraction in [0, 1], a and b the mean curves on it. crossing: the sign
    of a - b changes inside the window; converging: the gap shrinks fast enough to close
    within another window at the window's linear rate; stable otherwise."""
    window = t >= t[-1] - END_WINDOW * (t[-1] - t[0])
    tw, d = t[window], a[window] - b[window]
    slope_a, slope_b = _slope_per_tenth(tw, a[window]), _slope_per_tenth(tw, b[window])
    gap = float(d[-1])
    signs = np.sign(d)
    if gap == 0 or np.any(signs != signs[-1]):
        return Trend("crossing", gap, slope_a, slope_b,
                     "the sign of the difference changes in the last "
                     f"{END_WINDOW:.0%} of the budget")
    gap_slope = slope_a - slope_b  # per tenth
    closing = -gap_slope * np.sign(gap)
    horizon = END_WINDOW / 0.1  # tenths in one window
    if closing > 0 and closing * horizon >= abs(gap):
        return Trend("converging", gap, slope_a, slope_b,
                     f"the gap closes by {closing:.3g} per 10% of the budget and would vanish "
                     f"within another {END_WINDOW:.0%}")
    return Trend("stable", gap, slope_a, slope_b,
                 f"same sign over the last {END_WINDOW:.0%} of the budget")


# ---------------------------------------------------------------------------------------------
# Reading a study


@dataclasses.dataclass
class Unit:
    """One finished unit: robot x method x seed [x variant]."""
    path: str
    summary: dict
    metrics: Any                 # pandas.DataFrame
    generalisation: dict         # perturbation -> DataFrame(multiplier, value)

    @property
    def robot(self) -> str:
        return str(self.summary["robot"])

    @property
    def method(self) -> str:
        return str(self.summary["method"])

    @property
    def variant(self) -> Optional[str]:
        v = self.summary.get("variant")
        return None if v in (None, "") else str(v)

    @property
    def group(self) -> str:
        return unit_group(self.method, self.variant)

    @property
    def seed(self) -> int:
        return int(self.summary["seed"])

    @property
    def agents(self) -> Optional[int]:
        v = self.summary.get("agents")
        return int(v) if v is not None else None

    @property
    def hidden(self) -> Optional[int]:
        v = self.summary.get("hidden")
        if isinstance(v, (list, tuple)):
            v = v[0] if v else None
        return int(v) if v is not None else None

    def core_seconds(self, part: str) -> float:
        v = (self.summary.get("core_seconds") or {}).get(part)
        return float(v) if v is not None else 0.0

    @property
    def unit_id(self) -> str:
        return f"{self.robot}/{self.group}/seed{self.seed}"


def unit_group(method: str, variant: Optional[str]) -> str:
    return f"{method}-{variant}" if variant else method


@dataclasses.dataclass
class Study:
    name: str
    folder: str
    plan: dict
    plan_text: str
    units: list
    expected: list            # unit ids the plan lists
    unfinished: list          # unit folders without summary.json
    generalisation_missing: list  # (unit id, perturbation) the plan asks for but are absent

    @property
    def pending(self) -> list:
        have = {u.unit_id for u in self.units}
        return [e for e in self.expected if e not in have]

    def robots(self) -> list:
        listed = [r for r in plan_robots(self.plan)]
        seen = listed + sorted({u.robot for u in self.units} - set(listed))
        return seen

    def groups(self) -> list:
        found = {u.group for u in self.units}
        listed = [unit_group(m, v) for m in plan_methods(self.plan)
                  for v in (plan_variants(self.plan) or [None])]
        return sorted(set(listed) | found, key=group_sort_key)

    def select(self, robot: Optional[str] = None, group: Optional[str] = None) -> list:
        return sorted([u for u in self.units if (robot is None or u.robot == robot)
                       and (group is None or u.group == group)], key=lambda u: u.seed)

    def agents(self, robot: str) -> Optional[int]:
        # The robot's number of agents is that of its multi-agent units (an SA-ME unit is a
        # team of one); unknown until one of them is finished.
        counts = [u.agents for u in self.units
                  if u.robot == robot and u.agents is not None and u.method != "single"]
        return max(counts) if counts else None

    @property
    def is_policy_size(self) -> bool:
        # the policy-size plan's variants are hidden sizes
        return (bool(plan_variants(self.plan)) or
                len({u.hidden for u in self.units if u.hidden is not None}) >= 2) and \
            not is_scaling_study(self)


def group_sort_key(group: str):
    method, _, variant = group.partition("-")
    m = METHOD_ORDER.index(method) if method in METHOD_ORDER else len(METHOD_ORDER)
    num = re.findall(r"\d+", variant)
    return (m, method, int(num[0]) if num else -1, variant)


def group_label(group: str) -> str:
    method, _, variant = group.partition("-")
    label = METHOD_LABELS.get(method, method)
    return f"{label} {variant}" if variant else label


def colour_of(group: str, groups: Iterable[str]) -> str:
    method = group.partition("-")[0]
    if method in METHOD_COLOURS and "-" not in group:
        return METHOD_COLOURS[method]
    others = sorted({g for g in groups if g not in METHOD_COLOURS}, key=group_sort_key)
    return EXTRA_COLOURS[others.index(group) % len(EXTRA_COLOURS)] if group in others else \
        METHOD_COLOURS.get(method, EXTRA_COLOURS[0])


def _names(value, what: str, plan_path: str) -> list:
    """A plan list of names: a list of strings, a list of mappings with a name, or a mapping
    name -> settings."""
    if value is None:
        return []
    if isinstance(value, dict):
        return [str(k) for k in value]
    if isinstance(value, (list, tuple)):
        out = []
        for item in value:
            if isinstance(item, dict):
                name = next((item[k] for k in ("name", "robot", "method", "variant", "id")
                             if k in item), None)
                if name is None:
                    raise StudyError(f"{plan_path}: an entry of '{what}' has no name: {item}")
                out.append(str(name))
            else:
                out.append(str(item))
        return out
    if isinstance(value, str):
        return [s.strip() for s in value.split(",") if s.strip()]
    raise StudyError(f"{plan_path}: '{what}' must be a list or mapping, not {value!r}")


def plan_robots(plan: dict) -> list:
    return _names(plan.get("robots"), "robots", plan.get("_path", "plan.yaml"))


def plan_methods(plan: dict) -> list:
    return _names(plan.get("methods"), "methods", plan.get("_path", "plan.yaml"))


def plan_variants(plan: dict) -> list:
    return _names(plan.get("variants"), "variants", plan.get("_path", "plan.yaml"))


def plan_seeds(plan: dict) -> list:
    value = plan.get("seeds")
    path = plan.get("_path", "plan.yaml")
    if value is None:
        return []
    if isinstance(value, bool):
        raise StudyError(f"{path}: 'seeds' must be a count, a list or a range 'a-b'")
    if isinstance(value, int):
        return list(range(1, value + 1))
    if isinstance(value, (list, tuple)):
        try:
            return [int(s) for s in value]
        except (TypeError, ValueError):
            raise StudyError(f"{path}: 'seeds' must list integers, not {value!r}") from None
    if isinstance(value, str):
        out = []
        for part in value.split(","):
            part = part.strip()
            m = re.fullmatch(r"(\d+)\s*-\s*(\d+)", part)
            if m:
                out.extend(range(int(m.group(1)), int(m.group(2)) + 1))
            elif part.isdigit():
                out.append(int(part))
            else:
                raise StudyError(f"{path}: bad seed '{part}' in 'seeds' (valid: a count, a "
                                 f"list, or ranges like 1-10)")
        return out
    raise StudyError(f"{path}: 'seeds' must be a count, a list or a range 'a-b'")


def plan_generalisation(plan: dict) -> dict:
    """perturbation -> multipliers (empty when the plan has no generalisation)."""
    g = plan.get("generalisation") or plan.get("generalization") or {}
    if not isinstance(g, dict) or not g:
        return {}
    mult = g.get("multipliers")
    if isinstance(mult, dict):
        return {str(k): list(v) if isinstance(v, (list, tuple)) else v for k, v in mult.items()}
    perts = g.get("perturbations") or list(PERTURBATIONS)
    return {str(p): mult for p in _names(perts, "generalisation.perturbations", "plan.yaml")}


def _read_yaml(path: str) -> tuple[Any, str]:
    import yaml
    try:
        with open(path) as f:
            text = f.read()
        return yaml.safe_load(text), text
    except OSError as e:
        raise StudyError(f"cannot read {path}: {e.strerror}") from None
    except UnicodeDecodeError:
        raise StudyError(f"{path} is not a text file (a plan is YAML)") from None
    except yaml.YAMLError as e:
        raise StudyError(f"{path} is not valid YAML: {str(e).splitlines()[0]}") from None


def _read_csv(path: str, needed: Iterable[str]):
    import pandas as pd
    try:
        frame = pd.read_csv(path)
    except pd.errors.EmptyDataError:
        raise StudyError(f"{path} is empty") from None
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as e:
        raise StudyError(f"{path} is not a readable CSV: {str(e).splitlines()[0]}") from None
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise StudyError(f"{path} lacks columns {', '.join(missing)} "
                         f"(has: {', '.join(map(str, frame.columns))})")
    if frame.empty:
        raise StudyError(f"{path} has no rows")
    numeric = [c for c in needed if c != "perturbation"]
    for c in numeric:
        values = pd.to_numeric(frame[c], errors="coerce")
        bad = values.isna() & frame[c].notna()
        if bad.any() or values.isna().all():
            row = int(np.flatnonzero(bad.to_numpy())[0]) + 2 if bad.any() else 2
            raise StudyError(f"{path}: column '{c}' is not numeric (line {row}: "
                             f"{frame[c].iloc[row - 2]!r})")
        frame[c] = values.astype(float)
    return frame


def read_unit(folder: str, perturbations: Iterable[str]) -> tuple[Unit, list]:
    """A finished unit folder (with summary.json); returns it and the perturbations whose
    generalise_<p>.csv is absent."""
    path = os.path.join(folder, "summary.json")
    try:
        with open(path) as f:
            summary = json.load(f)
    except json.JSONDecodeError as e:
        raise StudyError(f"{path} is not valid JSON: {e.msg} (line {e.lineno})") from None
    except OSError as e:
        raise StudyError(f"cannot read {path}: {e.strerror}") from None
    if not isinstance(summary, dict):
        raise StudyError(f"{path} is not a JSON object")
    missing = [k for k in SUMMARY_KEYS if summary.get(k) is None]
    if missing:
        raise StudyError(f"{path} lacks {', '.join(missing)}")
    for k in ("seed", "qd_score", "coverage", "max_fitness"):
        if not isinstance(summary[k], (int, float)) or isinstance(summary[k], bool):
            raise StudyError(f"{path}: '{k}' must be a number, not {summary[k]!r}")
    metrics_path = os.path.join(folder, "metrics.csv")
    if not os.path.isfile(metrics_path):
        raise StudyError(f"finished unit lacks metrics.csv: {metrics_path}")
    metrics = _read_csv(metrics_path, METRICS_NEEDED)
    generalisation, absent = {}, []
    found = sorted(f for f in os.listdir(folder) if re.fullmatch(r"generalise_\w+\.csv", f))
    for name in found:
        frame = _read_csv(os.path.join(folder, name), GENERALISATION_NEEDED)
        for pert, sub in frame.groupby(frame["perturbation"].astype(str)):
            values = sub["max_median_fitness"].to_numpy(dtype=float)
            generalisation[pert] = {"multiplier": sub["multiplier"].to_numpy(dtype=float),
                                    "value": np.where(np.isfinite(values), values, np.nan)}
    for pert in perturbations:
        if pert not in generalisation:
            absent.append(pert)
    return Unit(folder, summary, metrics, generalisation), absent


def read_study(folder: str) -> Study:
    folder = os.path.normpath(folder)
    if not os.path.isdir(folder):
        raise StudyError(f"results folder not found: {folder}")
    plan_path = os.path.join(folder, "plan.yaml")
    if not os.path.isfile(plan_path):
        raise StudyError(f"results folder lacks plan.yaml (expected "
                         f"results/<plan>/plan.yaml): {plan_path}")
    plan, plan_text = _read_yaml(plan_path)
    if plan is None:
        plan = {}
    if not isinstance(plan, dict):
        raise StudyError(f"{plan_path} is not a mapping")
    plan["_path"] = plan_path
    name = str(plan.get("name") or os.path.basename(folder))
    perturbations = list(plan_generalisation(plan))
    units, unfinished, gen_missing = [], [], []
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        if not re.fullmatch(r"seed\d+", os.path.basename(root)):
            continue
        dirs[:] = []
        if "summary.json" not in files:
            unfinished.append(os.path.relpath(root, folder))
            continue
        unit, absent = read_unit(root, perturbations)
        rel = os.path.relpath(root, folder).replace(os.sep, "/")
        if rel != unit.unit_id or unit.summary.get("unit", rel) != rel:
            raise StudyError(f"{root}/summary.json describes unit {unit.unit_id}, but the "
                             f"folder is {rel}")
        units.append(unit)
        gen_missing.extend((unit.unit_id, p) for p in absent)
    robots, methods, seeds = plan_robots(plan), plan_methods(plan), plan_seeds(plan)
    variants = plan_variants(plan) or [None]
    expected = [f"{r}/{unit_group(m, v)}/seed{s}" for r in robots for m in methods
                for v in variants for s in seeds]
    if not units and not expected:
        raise StudyError(f"{folder}: no finished units (seed<k>/summary.json) and the plan "
                         f"lists no robots x methods x seeds")
    return Study(name, folder, plan, plan_text, units, expected, unfinished, gen_missing)


# ---------------------------------------------------------------------------------------------
# Curves


def seed_curves(units: list, x: str, metric: str) -> tuple[np.ndarray, np.ndarray]:
    """(grid, table[seed, point]): each unit's metric interpolated onto CURVE_POINTS points
    over the x range every unit covers. x = 'budget' uses iteration / final iteration."""
    xs, ys = [], []
    for u in units:
        m = u.metrics
        if x == "budget":
            it = m["iteration"].to_numpy(dtype=float)
            xs.append(it / it[-1] if it[-1] > 0 else it)
        else:
            xs.append(m[x].to_numpy(dtype=float))
        ys.append(m[metric].to_numpy(dtype=float))
        keep = np.isfinite(xs[-1]) & np.isfinite(ys[-1])
        if not keep.any():
            raise StudyError(f"{u.path}/metrics.csv: no finite values of {x} and {metric}")
        xs[-1], ys[-1] = xs[-1][keep], ys[-1][keep]
    lo, hi = max(a[0] for a in xs), min(a[-1] for a in xs)
    if hi <= lo:
        lo, hi = min(a[0] for a in xs), max(a[-1] for a in xs)
    grid = np.linspace(lo, hi, CURVE_POINTS)
    return grid, np.vstack([np.interp(grid, a, b) for a, b in zip(xs, ys)])


def mean_band(table: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over seeds and its 95% Student-t band (mean +- t_{n-1} s / sqrt(n)), point by
    point."""
    mean = table.mean(axis=0)
    if len(table) < 2:
        return mean, mean, mean
    half = t_ppf(0.5 + CONFIDENCE / 2, len(table) - 1) * table.std(axis=0, ddof=1) / \
        math.sqrt(len(table))
    return mean, mean - half, mean + half


def pair_trend(a_units: list, b_units: list, metric: str) -> Trend:
    if not a_units or not b_units or any(metric not in u.metrics.columns
                                         for u in a_units + b_units):
        return Trend("n/a", math.nan, math.nan, math.nan, "no curves")
    ga, ta = seed_curves(a_units, "budget", metric)
    gb, tb = seed_curves(b_units, "budget", metric)
    grid = np.linspace(max(ga[0], gb[0]), min(ga[-1], gb[-1]), CURVE_POINTS)
    a = np.interp(grid, ga, ta.mean(axis=0))
    b = np.interp(grid, gb, tb.mean(axis=0))
    return curve_trend(grid, a, b)


# ---------------------------------------------------------------------------------------------
# Comparisons and verdicts

REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"
DEPENDS = "depends on the offset"
A_HIGHER, B_HIGHER, EQUAL = "A higher", "B higher", "equal"  # outcomes of "direction"
VERSION_LABELS = {"offset": "QD score with offset", "raw": "raw sum of fitnesses",
                  "all": "all comparisons"}

# What a unit records, by the name the report uses (summary.json keys; "corrected.<key>" are
# the corrected metrics; offset_share is derived)
QUANTITY_LABELS = {"qd_score": "QD score (offset)", "qd_score_raw": "raw QD (sum of f)",
                   "mean_fitness": "mean elite fitness", "offset_share": "offset share",
                   "coverage": "coverage", "max_fitness": "max fitness (archived)",
                   "corrected.max_fitness": "max fitness (corrected)",
                   "corrected.qd_score": "corrected QD score",
                   "corrected.coverage": "corrected coverage"}


def unit_value(u, key: str) -> float:
    """A final value of a unit (NaN when the unit does not record it)."""
    s = u.summary
    if key.startswith("corrected."):
        v = (s.get("corrected") or {}).get(key.split(".", 1)[1])
    elif key == "offset_share":
        qd, raw = s.get("qd_score"), s.get("qd_score_raw")
        v = (qd - raw) / qd if isinstance(qd, (int, float)) and isinstance(raw, (int, float)) \
            and qd else None
    elif key == "mean_fitness" and s.get("mean_fitness") is None:
        raw, n = s.get("qd_score_raw"), s.get("num_elites")
        v = raw / n if isinstance(raw, (int, float)) and n else None
    else:
        v = s.get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan


def finals(units: list, key: str) -> np.ndarray:
    """The final values of the units that record `key` (seed order)."""
    v = np.array([unit_value(u, key) for u in units], dtype=float)
    return v[np.isfinite(v)]


@dataclasses.dataclass
class Comparison:
    """One test of a claim: on `robot`, `a` is `relation` than `b` in `quantity`."""
    robot: str
    quantity: str
    a: str
    b: str
    relation: str                 # "greater" (a > b), "at least" (a >= b: beats or
                                  # non-inferior), "at most" (a <= b) or "direction"
    values_a: np.ndarray
    values_b: np.ndarray
    trend: Trend
    relative: bool = True         # False: values are fractions already (drops)
    version: Optional[str] = None  # "offset" / "raw" for the two QD scores, None: both
    label: str = ""               # how the quantity is shown (default: QUANTITY_LABELS)
    welch: Optional[Welch] = None
    test: Optional[UTest] = None  # Mann-Whitney U, shown beside the decision test
    margin: float = math.nan      # the equivalence margin (EQUIVALENCE_SD pooled seed SDs)
    p_diff: float = math.nan      # two-sided Welch p
    p_eq: float = math.nan        # TOST p ("greater", "direction") or one-sided
                                  # non-inferiority p ("at least", "at most")
    outcomes: dict = dataclasses.field(default_factory=dict)  # family -> (verdict, reason,
                                                              # Holm p_diff, Holm p_eq)
    pending: str = ""

    @property
    def verdict(self) -> str:
        vs = {o[0] for o in self.outcomes.values()}
        return vs.pop() if len(vs) == 1 else (INCONCLUSIVE if not vs else DEPENDS)

    @property
    def reason(self) -> str:
        return "; ".join(dict.fromkeys(o[1] for o in self.outcomes.values()))


def measure(c: Comparison) -> Comparison:
    """The statistics of one comparison (the verdict needs its claim's family: decide_family)."""
    na, nb = len(c.values_a), len(c.values_b)
    if na < MIN_SEEDS or nb < MIN_SEEDS:
        c.pending = f"pending: {na} vs {nb} seeds (need {MIN_SEEDS})"
        return c
    w = c.welch = welch(c.values_a, c.values_b)
    c.test = mann_whitney_u(c.values_a, c.values_b)
    c.margin = EQUIVALENCE_SD * w.sd_pooled
    c.p_diff = w.p
    if c.relation == "at least":      # H1: a - b > -margin
        c.p_eq = one_sided_p(w, -c.margin, upper=False) if c.margin > 0 else 1.0
    elif c.relation == "at most":     # H1: a - b < margin
        c.p_eq = one_sided_p(w, c.margin, upper=True) if c.margin > 0 else 1.0
    else:
        c.p_eq = tost_p(w, c.margin)
    return c


def _outcome(c: Comparison, pd: float, pe: float, alpha: float) -> tuple:
    if c.pending:
        return INCONCLUSIVE, c.pending
    up, down = c.welch.diff > 0 and pd < alpha, c.welch.diff < 0 and pd < alpha
    eq = pe < alpha
    if c.relation == "greater":
        if up:
            return REPRODUCED, "claimed direction, Holm p < alpha"
        if down:
            return NOT_REPRODUCED, "opposite direction, Holm p < alpha"
        if eq:
            return NOT_REPRODUCED, "equal: TOST within the margin, Holm p < alpha"
    elif c.relation == "at least":
        if up:
            return REPRODUCED, "beats: Holm p < alpha"
        if eq:
            return REPRODUCED, "matches: non-inferior within the margin, Holm p < alpha"
        if down:
            return NOT_REPRODUCED, "worse: Holm p < alpha"
    elif c.relation == "at most":
        if down:
            return REPRODUCED, "lower: Holm p < alpha"
        if eq:
            return REPRODUCED, "not higher by the margin (non-superior), Holm p < alpha"
        if up:
            return NOT_REPRODUCED, "higher: Holm p < alpha"
    else:
        if up:
            return A_HIGHER, "Holm p < alpha"
        if down:
            return B_HIGHER, "Holm p < alpha"
        if eq:
            return EQUAL, "TOST within the margin, Holm p < alpha"
    return INCONCLUSIVE, (f"Holm p = {pd:.3g}" + (f", equivalence Holm p = {pe:.3g}"
                                                   if math.isfinite(pe) else ""))


def decide_family(comps: list, alpha: float = ALPHA, family: str = "all") -> None:
    """Holm's correction over a family of comparisons (separately for the difference tests and
    the equivalence / non-inferiority tests), then each comparison's outcome in the family."""
    pd = holm([c.p_diff for c in comps])
    pe = holm([c.p_eq for c in comps])
    for c, d, e in zip(comps, pd, pe):
        v, why = _outcome(c, d, e, alpha)
        c.outcomes[family] = (v, why, d, e)


def decide(c: Comparison, alpha: float = ALPHA) -> Comparison:
    """One comparison as a family of one (no correction)."""
    measure(c)
    decide_family([c], alpha)
    return c


def combine(verdicts: list) -> str:
    """A claim holding on every comparison: not reproduced if any comparison is, reproduced if
    all are, inconclusive otherwise (also when it has no comparison)."""
    if not verdicts:
        return INCONCLUSIVE
    if NOT_REPRODUCED in verdicts:
        return NOT_REPRODUCED
    if all(v == REPRODUCED for v in verdicts):
        return REPRODUCED
    return INCONCLUSIVE


def join_versions(by_version: dict) -> str:
    """One verdict from the verdicts under the QD score with offset and the raw sum."""
    vs = set(by_version.values())
    return vs.pop() if len(vs) == 1 else (DEPENDS if vs else INCONCLUSIVE)


@dataclasses.dataclass
class Claim:
    number: int
    text: str                     # short statement
    quote: str                    # the paper's sentence(s)
    lines: str                    # "L350-352"
    scope: list                   # the robots the paper states (counted in the verdict)
    scope_note: str
    figure: str                   # figure file stem and panel description
    comparisons: list = dataclasses.field(default_factory=list)
    extensions: list = dataclasses.field(default_factory=list)   # other robots: not counted
    verdict: str = INCONCLUSIVE
    by_version: dict = dataclasses.field(default_factory=dict)   # family -> verdict
    extension_verdict: str = ""
    rule: str = ""                # how the comparisons combine, when not "all must hold"
    extra: list = dataclasses.field(default_factory=list)   # further Markdown lines
    note: str = ""                # why no comparison could be made

    def families(self, comps: list) -> list:
        versions = {c.version for c in comps}
        return ["offset", "raw"] if versions & {"offset", "raw"} else ["all"]


def family_members(comps: list, family: str) -> list:
    return [c for c in comps if family == "all" or c.version in (None, family)]


def finish_claim(c: Claim, alpha: float) -> None:
    """Holm within the claim's comparisons (per QD definition), the verdict of each family, and
    the claim's verdict; the extensions are decided the same way but do not count."""
    for comps, target in ((c.comparisons, "main"), (c.extensions, "ext")):
        verdicts = {}
        for fam in c.families(comps):
            members = family_members(comps, fam)
            decide_family(members, alpha, fam)
            verdicts[fam] = combine([x.outcomes[fam][0] for x in members])
        if target == "main":
            c.by_version = verdicts
            c.verdict = join_versions(verdicts)
        else:
            c.extension_verdict = join_versions(verdicts) if comps else ""


PAPER = "paper.tex"
SCOPE_MANY = ["ant", "halfcheetah", "hopper"]        # "more than 2 agents" (paper L350-351)
SCOPE_GENERALISATION = ["walker2d", "ant", "halfcheetah"]  # the paper's generalisation robots


def max_fitness_key(ua: list, ub: list) -> str:
    """Corrected max fitness when every unit of both groups records it, else archived."""
    both = ua + ub
    if both and all(math.isfinite(unit_value(u, "corrected.max_fitness")) for u in both):
        return "corrected.max_fitness"
    return "max_fitness"


def metric_comparison(study: Study, robot: str, metric: str, a: str, b: str,
                      relation: str = "greater") -> Comparison:
    ua, ub = study.select(robot, a), study.select(robot, b)
    key = max_fitness_key(ua, ub) if metric == "max_fitness" else metric
    version = {"qd_score": "offset", "qd_score_raw": "raw"}.get(metric)
    c = Comparison(robot, key, a, b, relation, finals(ua, key), finals(ub, key),
                   pair_trend(ua, ub, "max_fitness" if key.startswith("corrected.") else
                              metric if metric in METRICS_NEEDED else "qd_score"),
                   version=version)
    return measure(c)


def f1_index(mult: np.ndarray) -> tuple[int, bool]:
    """The unperturbed multiplier 1.0 if recorded (True), else the nearest one (False)."""
    exact = np.flatnonzero(np.isclose(mult, 1.0, rtol=0, atol=1e-9))
    if len(exact):
        return int(exact[0]), True
    return int(np.argmin(np.abs(mult - 1.0))), False


def generalisation_values(units: list, perturbation: str, how: str) -> tuple:
    """(values, nearest multipliers used for f(1) when 1.0 is not recorded). Per unit:
    'mean' = mean over multipliers of the max-of-median fitness; 'drop' = (f(1) - mean of f
    at the other multipliers) / |f(1)|. Units without the perturbation are left out."""
    out, nearest = [], set()
    for u in units:
        g = u.generalisation.get(perturbation)
        if g is None:
            continue
        mult, value = g["multiplier"], g["value"]
        if how == "mean":
            v = np.nanmean(value) if np.isfinite(value).any() else math.nan
        else:
            at_one, exact = f1_index(mult)
            if not exact:
                nearest.add(float(mult[at_one]))
            f1, rest = value[at_one], np.delete(value, at_one)
            v = (f1 - np.nanmean(rest)) / abs(f1) if f1 and np.isfinite(f1) and \
                np.isfinite(rest).any() else math.nan
        if math.isfinite(v):
            out.append(v)
    return np.array(out, dtype=float), sorted(nearest)


def generalisation_comparison(study: Study, robot: str, perturbation: str, how: str, a: str,
                              b: str, relation: str = "greater") -> Comparison:
    ua, ub = study.select(robot, a), study.select(robot, b)
    va, na = generalisation_values(ua, perturbation, how)
    vb, nb = generalisation_values(ub, perturbation, how)
    nearest = sorted(set(na) | set(nb))
    if how == "mean":
        label = f"{perturbation}: mean max-of-median fitness"
    elif nearest:
        label = (f"{perturbation}: relative drop from f({', '.join(f'{m:g}' for m in nearest)})"
                 f" (no f(1) recorded)")
    else:
        label = f"{perturbation}: relative drop from f(1)"
    # the trend of the archives' best fitness stands in for the generalisation ordering
    c = Comparison(robot, f"{perturbation}:{how}", a, b, relation, va, vb,
                   pair_trend(ua, ub, "max_fitness"), relative=how != "drop", label=label)
    return measure(c)


def split_scope(study: Study, scope: list, extra_test=None) -> tuple[list, list]:
    """(the scoped robots the study lists or has units of, the study's other robots that the
    extension test admits)."""
    robots = study.robots()
    inside = [r for r in scope if r in robots]
    outside = [r for r in robots if r not in scope and
               (extra_test is None or (study.agents(r) is not None and
                                       extra_test(study.agents(r))))]
    return inside, outside


def build_claims(study: Study, policy: Optional[Study], alpha: float = ALPHA) -> list:
    claims = []
    qd_metrics = ("qd_score", "qd_score_raw", "coverage", "max_fitness")

    def scope_text(scope, inside):
        missing = [r for r in scope if r not in inside]
        return (f"Scope (counted in the verdict): {', '.join(inside) or 'none'}"
                + (f"; not in this study: {', '.join(missing)}" if missing else "") + ".")

    many_in, many_ext = split_scope(study, SCOPE_MANY, lambda n: n > 2)
    c = Claim(1, "Mix-ME beats naive MA-ME on every metric on robots with more than 2 agents.",
              "First, we see that across environments with more than 2 agents (Ant, "
              "HalfCheetah, Hopper), Mix-ME consistently outperforms the naive multi-agent "
              "baseline on every metric.", "L350-352", many_in, scope_text(SCOPE_MANY, many_in),
              "learning_curves (rows of those robots, all three columns)")
    c.comparisons = [metric_comparison(study, r, m, "mixme", "naive")
                     for r in many_in for m in qd_metrics]
    c.extensions = [metric_comparison(study, r, m, "mixme", "naive")
                    for r in many_ext for m in qd_metrics]
    claims.append(c)

    two_in, two_ext = split_scope(study, ["walker2d"], lambda n: n == 2)
    c = Claim(2, "On Walker2d naive MA-ME beats Mix-ME: slightly on QD score, clearly on "
                 "coverage and max fitness.",
              "On the other hand, in the Walker2d environment, we see the opposite trend, where "
              "the naive baseline outperforms Mix-ME, only slightly in terms of QD score, but "
              "significantly in terms of coverage and maximum fitness.", "L352-354", two_in,
              scope_text(["walker2d"], two_in), "learning_curves (Walker2d row)")

    def claim2(robots):
        return [metric_comparison(study, r, m, "naive", "mixme", "at least")
                for r in robots for m in ("qd_score", "qd_score_raw")] + \
               [metric_comparison(study, r, m, "naive", "mixme")
                for r in robots for m in ("coverage", "max_fitness")]
    c.comparisons, c.extensions = claim2(two_in), claim2(two_ext)
    c.rule = ("'Only slightly' on QD score is tested as 'matches or beats' (at least): "
              "reproduced if naive MA-ME is significantly higher or non-inferior within the "
              "margin (one-sided Welch test); coverage and max fitness as 'beats'. All "
              "comparisons must hold.")
    claims.append(c)

    c = Claim(3, "Both multi-agent methods beat SA-ME on QD score on robots with more than 2 "
                 "agents.",
              "Another interesting observation is that in terms of QD score, both multi-agent "
              "methods outperform the single-agent baseline in environments with more than 2 "
              "agents.", "L365-366", many_in, scope_text(SCOPE_MANY, many_in),
              "learning_curves (QD score column); relative_qd")
    c.comparisons = [metric_comparison(study, r, q, m, "single")
                     for r in many_in for m in ("naive", "mixme")
                     for q in ("qd_score", "qd_score_raw")]
    c.extensions = [metric_comparison(study, r, q, m, "single")
                    for r in many_ext for m in ("naive", "mixme")
                    for q in ("qd_score", "qd_score_raw")]
    claims.append(c)

    claims.append(claim_agents_trend(study, alpha))

    ant_in, ant_ext = split_scope(study, ["ant"])
    c = Claim(5, "On Ant, SA-ME reaches a higher max fitness than the multi-agent methods.",
              "We do not see any obvious differences between the grids of different methods, "
              "except for the Ant environment, where the solution grid for the multi-agent "
              "methods seems to be more uniform than the single-agent baseline. This is "
              "consistent with Figure~\\ref{fig:mamapelites}, which shows higher QD-scores but "
              "lower maximum fitness for the multi-agent methods than the single-agent "
              "baseline.", "L377-381", ant_in,
              scope_text(["ant"], ant_in) + " The sentence is a remark about Ant's grid; the "
              "other robots are extensions.", "learning_curves (max fitness column)")
    c.comparisons = [metric_comparison(study, r, "max_fitness", "single", m)
                     for r in ant_in for m in ("naive", "mixme")]
    c.extensions = [metric_comparison(study, r, "max_fitness", "single", m)
                    for r in ant_ext for m in ("naive", "mixme")]
    c.rule = ("Max fitness is the corrected max fitness (every elite re-evaluated, median "
              "fitness) where every unit of the pair records it, else the archived one (the "
              "best single noisy episode). All comparisons must hold.")
    claims.append(c)

    perts = [p for p in PERTURBATIONS if p in plan_generalisation(study.plan)] or \
        sorted({p for u in study.units for p in u.generalisation})
    gen_many = [r for r in SCOPE_GENERALISATION if r in SCOPE_MANY]
    g_in, _ = split_scope(study, SCOPE_GENERALISATION)
    c = Claim(6, "Mix-ME generalises better than naive MA-ME on robots with more than 2 agents, "
                 "worse on Walker2d.",
              "We see that Mix-ME generalises better than the naive multi-agent baseline in "
              "environments with more than 2 agents, but worse in the Walker2d environment.",
              "L389-391", g_in, scope_text(SCOPE_GENERALISATION, g_in) + " The paper's "
              "generalisation study covers the robots its public code defines (Walker2d, Ant, "
              "HalfCheetah); Hopper and Humanoid are extensions.",
              "generalisation (every panel)")

    def claim6(robots):
        return [generalisation_comparison(study, r, p, "mean", *(
            ("naive", "mixme") if r == "walker2d" or (study.agents(r) == 2 and
                                                      r not in SCOPE_MANY)
            else ("mixme", "naive"))) for r in robots for p in perts]
    c.comparisons = claim6([r for r in g_in if r in gen_many or r == "walker2d"])
    c.extensions = claim6([r for r in study.robots() if r not in SCOPE_GENERALISATION])
    if not perts:
        c.note = " The plan has no generalisation protocol."
    claims.append(c)

    c = Claim(7, "Under leg dysfunction, SA-ME's performance drops faster than the multi-agent "
                 "methods'.",
              "We also see that in the leg dysfunction scenario, the performance of the "
              "single-agent baseline drops significantly faster than the multi-agent methods as "
              "the test environment diverges from the training environment.", "L393-394", g_in,
              scope_text(SCOPE_GENERALISATION, g_in) + " Hopper and Humanoid are extensions.",
              "generalisation (leg column)")
    if "leg" in perts:
        c.comparisons = [generalisation_comparison(study, r, "leg", "drop", "single", m)
                         for r in g_in for m in ("naive", "mixme")]
        c.extensions = [generalisation_comparison(study, r, "leg", "drop", "single", m)
                        for r in study.robots() if r not in SCOPE_GENERALISATION
                        for m in ("naive", "mixme")]
    else:
        c.note = " No leg-dysfunction generalisation in this study."
    claims.append(c)

    claims.append(claim_gravity_mixed(study, g_in, alpha))
    claims.append(claim_policy_size(policy, alpha))
    for c in claims:
        if c.number not in (4, 8, 9):
            finish_claim(c, alpha)
    return claims


def claim_agents_trend(study: Study, alpha: float) -> Claim:
    """Claim 4: the relative QD advantage over SA-ME grows with the number of agents."""
    robots = [r for r in study.robots()]
    c = Claim(4, "The multi-agent advantage in QD score over SA-ME grows with the number of "
                 "agents.",
              "In fact, if we look at the score as a function of the number of agents, we see "
              "that the performance gap roughly increases with the number of agents, as shown "
              "in Figure~\\ref{fig:performance_difference}.", "L366-368", robots,
              "Scope: every robot of the study (the paper's figure orders all its robots by "
              "number of agents).", "relative_qd (bars ordered by agents)")
    c.rule = ("Per multi-agent method and QD definition: Spearman's rho between the number of "
              "agents and the relative final QD score (mean / |SA-ME mean| - 1) across robots, "
              "with the two-sided exact permutation p-value (every permutation of the robots' "
              "relative scores). Holm over the two methods within each QD definition. "
              "Reproduced: rho > 0 and Holm p < alpha for both methods; not reproduced: rho < 0 "
              "and Holm p < alpha for one; inconclusive otherwise. With 5 robots the smallest "
              "p is 2 / 5! = 0.0167, so 5 robots are the least that can decide it after Holm. "
              "No bootstrap interval of rho: with 5 points it takes a handful of values.")
    rows = ["| QD definition | method | robots (agents: relative QD) | rho | exact p | Holm p "
            "| end of budget (MA vs SA-ME QD) | verdict |",
            "|---|---|---|---|---|---|---|---|"]
    for version, key in (("offset", "qd_score"), ("raw", "qd_score_raw")):
        results = []
        for method in ("naive", "mixme"):
            points, trends = [], []
            for r in robots:
                sa, ma = study.select(r, "single"), study.select(r, method)
                vs, vm = finals(sa, key), finals(ma, key)
                if len(vs) >= MIN_SEEDS and len(vm) >= MIN_SEEDS and study.agents(r) and \
                        vs.mean() != 0:
                    points.append((study.agents(r), r, vm.mean() / abs(vs.mean()) -
                                   np.sign(vs.mean())))
                    trends.append((r, pair_trend(ma, sa, key)))
            points.sort()
            agents = [p[0] for p in points]
            if len(set(agents)) < 3:
                results.append((method, points, trends, math.nan, math.nan))
            else:
                rel = [p[2] for p in points]
                results.append((method, points, trends, spearman_rho(agents, rel),
                                spearman_permutation_p(agents, rel)))
        adj = holm([r[4] for r in results])
        verdicts = []
        for (method, points, trends, rho, p), padj in zip(results, adj):
            desc = ", ".join(f"{r} ({n}: {v:+.1%})" for n, r, v in points) or "-"
            if math.isnan(p):
                v = INCONCLUSIVE
                why = (f"pending: {len({q[0] for q in points})} distinct agent counts with >= "
                       f"{MIN_SEEDS} seeds, need 3")
            elif rho > 0 and padj < alpha:
                v, why = REPRODUCED, "rho > 0, Holm p < alpha"
            elif rho < 0 and padj < alpha:
                v, why = NOT_REPRODUCED, "rho < 0, Holm p < alpha"
            else:
                v, why = INCONCLUSIVE, f"Holm p = {padj:.3g}" if math.isfinite(padj) else "-"
            verdicts.append(v)
            changing = [r for r, t in trends if t.status in ("crossing", "converging")]
            trend_text = ("stable on every robot" if not changing else
                          "still changing on " + ", ".join(changing))
            rows.append(f"| {VERSION_LABELS[version]} | {group_label(method)} | {desc} | "
                        + (f"{rho:+.2f} | {p:.3g} | {padj:.3g}" if math.isfinite(p) else
                           "- | - | -") + f" | {trend_text} | **{v}**: {why} |")
        if all(v == REPRODUCED for v in verdicts):
            c.by_version[version] = REPRODUCED
        elif NOT_REPRODUCED in verdicts:
            c.by_version[version] = NOT_REPRODUCED
        else:
            c.by_version[version] = INCONCLUSIVE
    c.verdict = join_versions(c.by_version)
    floors = ", ".join(f"k = {k}: {2 / math.factorial(k):.3g}" for k in (3, 4, 5))
    c.extra = rows + ["", f"With k robots the smallest two-sided permutation p-value is "
                          f"2 / k!: {floors}. Robots with the same number of agents are tied "
                          f"in rank."]
    return c


def claim_gravity_mixed(study: Study, scope: list, alpha: float) -> Claim:
    """Claim 8: under changed gravity the ordering of SA-ME and the multi-agent methods
    depends on the robot."""
    c = Claim(8, "Under changed gravity the picture is mixed and depends on the robot.",
              "In the gravity update scenario, the results are mixed and highly dependent on "
              "the environment.", "L394-395", scope,
              f"Scope (counted in the verdict): {', '.join(scope) or 'none'} (the paper's "
              f"generalisation robots); Hopper and Humanoid are extensions.",
              "generalisation (gravity column)")
    c.rule = ("Per robot and multi-agent method, SA-ME's relative drop from f(1) is compared "
              "with the multi-agent method's (two-sided Welch test, Holm over the claim's "
              "comparisons; equal: TOST within the margin). Reproduced: on one robot SA-ME "
              "drops significantly more and on another significantly less; not reproduced: "
              "every robot decided and none disagree in direction (one direction everywhere, or "
              "equal; needs two robots); inconclusive otherwise.")
    if "gravity" not in plan_generalisation(study.plan) and \
            not any("gravity" in u.generalisation for u in study.units):
        c.note = " No gravity generalisation in this study."
        return c
    c.comparisons = [generalisation_comparison(study, r, "gravity", "drop", "single", m,
                                               relation="direction")
                     for r in scope for m in ("naive", "mixme")]
    c.extensions = [generalisation_comparison(study, r, "gravity", "drop", "single", m,
                                              relation="direction")
                    for r in study.robots() if r not in SCOPE_GENERALISATION
                    for m in ("naive", "mixme")]
    decide_family(c.comparisons, alpha)
    decide_family(c.extensions, alpha)
    directions = {}
    for comp in c.comparisons:
        if comp.verdict in (A_HIGHER, B_HIGHER):
            directions.setdefault(comp.robot, set()).add(
                "SA-ME drops more" if comp.verdict == A_HIGHER else "SA-ME drops less")
    seen = set().union(*directions.values()) if directions else set()
    decided = all(comp.verdict != INCONCLUSIVE for comp in c.comparisons)
    more = {r for r, d in directions.items() if "SA-ME drops more" in d}
    less = {r for r, d in directions.items() if "SA-ME drops less" in d}
    if any(r1 != r2 for r1 in more for r2 in less):
        c.verdict = REPRODUCED
    elif decided and len({x.robot for x in c.comparisons}) >= 2 and len(seen) <= 1 and \
            set(directions) | {x.robot for x in c.comparisons if x.verdict == EQUAL} == \
            set(scope) and not any(len(d) > 1 for d in directions.values()):
        c.verdict = NOT_REPRODUCED
    else:
        c.verdict = INCONCLUSIVE
    c.by_version = {"all": c.verdict}
    c.extra = ["Significant directions per robot (scope): " + (
        "; ".join(f"{r}: {', '.join(sorted(d))}" for r, d in sorted(directions.items()))
        or "none") + ". Here A = SA-ME, B = the multi-agent method; 'A higher' means SA-ME's "
        "relative drop is larger."]
    return c


def claim_policy_size(policy: Optional[Study], alpha: float) -> Claim:
    """Claim 9: performance drops or stays the same with increasing policy size."""
    c = Claim(9, "In most robots, performance drops or stays the same with increasing policy "
                 "size.",
              "In fact, in most environments, the performance either drops or stays the same "
              "with increasing policy network size.", "L438", [],
              "Scope: SA-ME on every robot of the policy-size study (the sentence follows \"we "
              "do not gain much by increasing the policy network size of the single-agent "
              "baseline\", L437); the multi-agent methods are extensions.",
              "policy_size (every panel)")
    c.rule = ("Per robot, method and pair of hidden sizes (larger vs smaller), QD score at the "
              "larger size 'at most' that at the smaller: supported if significantly lower or "
              "non-superior within the margin (one-sided Welch test), contradicted if "
              "significantly higher (two-sided Welch test); Holm over the claim's comparisons "
              "per QD definition. A robot supports the sentence when all its SA-ME comparisons "
              "are supported and contradicts it when one is contradicted. Reproduced: more than "
              "half of the robots support it; not reproduced: at least half contradict it; "
              "inconclusive otherwise.")
    if policy is None:
        c.note = (" No policy-size study under this protocol (a --results folder whose units "
                  "differ in 'hidden').")
        return c
    c.scope = [r for r in policy.robots() if policy.select(r)]
    for robot in c.scope:
        by_group = {}
        for u in policy.select(robot):
            if u.hidden is not None:
                by_group.setdefault((u.method, u.hidden), []).append(u)
        for method in sorted({m for m, _ in by_group}, key=group_sort_key):
            sizes = sorted({h for m, h in by_group if m == method})
            for small, large in itertools.combinations(sizes, 2):
                ua, ub = by_group[(method, large)], by_group[(method, small)]
                for key, version in (("qd_score", "offset"), ("qd_score_raw", "raw")):
                    comp = measure(Comparison(robot, key, f"{method}-h{large}",
                                              f"{method}-h{small}", "at most", finals(ua, key),
                                              finals(ub, key), pair_trend(ua, ub, key),
                                              version=version))
                    (c.comparisons if method == "single" else c.extensions).append(comp)
    for comps in (c.comparisons, c.extensions):
        for fam in ("offset", "raw"):
            decide_family(family_members(comps, fam), alpha, fam)
    counts = []
    for fam in ("offset", "raw"):
        support = contradict = 0
        for robot in c.scope:
            vs = [x.outcomes[fam][0] for x in c.comparisons if x.robot == robot and
                  fam in x.outcomes]
            if NOT_REPRODUCED in vs:
                contradict += 1
            elif vs and all(v == REPRODUCED for v in vs):
                support += 1
        n = len(c.scope)
        c.by_version[fam] = (REPRODUCED if n and support > n / 2 else
                             NOT_REPRODUCED if n and contradict >= n / 2 else INCONCLUSIVE)
        counts.append(f"{VERSION_LABELS[fam]}: {support} of {n} robots support, {contradict} "
                      f"contradict")
    c.verdict = join_versions(c.by_version)
    c.extra = ["Robots (SA-ME): " + "; ".join(counts) + "."]
    if not c.comparisons:
        c.note = " The policy-size study has no SA-ME unit at two hidden sizes."
    return c


# ---------------------------------------------------------------------------------------------
# Figures


FIGURE_FORMATS = ["png", "svg"]


def _save(fig, out_dir: str, name: str, kind: str) -> list:
    return mp.save_figure(fig, out_dir, name, kind, formats=FIGURE_FORMATS)


def figure_learning_curves(study: Study, out_dir: str, x: str = "env_steps") -> list:
    robots = [r for r in study.robots() if study.select(r)]
    if not robots:
        return []
    if x == "env_steps" and any(u.metrics["env_steps"].iloc[-1] <= 0 for u in study.units):
        x = "evaluations"  # benchmark tasks simulate no environment steps
    groups = study.groups()
    fig, axes = plt.subplots(len(robots), len(METRICS), squeeze=False,
                             figsize=(4.2 * len(METRICS), 3.1 * len(robots)))
    x_label = {"env_steps": "environment steps", "evaluations": "evaluations"}[x]
    for row, robot in enumerate(robots):
        for col, (metric, label) in enumerate(METRICS):
            ax = axes[row][col]
            for g in groups:
                units = study.select(robot, g)
                if not units:
                    continue
                grid, table = seed_curves(units, x, metric)
                mean, lo, hi = mean_band(table)
                colour = colour_of(g, groups)
                ax.plot(grid, mean, color=colour, lw=1.5, label=f"{group_label(g)} "
                                                                 f"(n={len(units)})")
                if len(units) > 1:
                    ax.fill_between(grid, lo, hi, color=colour, alpha=0.2, lw=0)
            agents = study.agents(robot)
            ax.set_title(f"{robot} ({agents} agents): {label}" if agents else
                         f"{robot}: {label}")
            ax.set_xlabel(x_label)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "learning_curves", "study-curves")


def relative_rows(study: Study, baseline: str = "single", key: str = "qd_score") -> list:
    """(agents, robot, method, relative mean %, CI low %, CI high %, n) per robot and
    multi-agent method with a baseline (Welch / delta-method t interval)."""
    rows = []
    for robot in study.robots():
        base = study.select(robot, baseline)
        agents = study.agents(robot)
        if not base or agents is None:
            continue
        for g in study.groups():
            if g == baseline or g.partition("-")[0] == baseline:
                continue
            units = study.select(robot, g)
            if not units:
                continue
            va, vb = finals(units, key), finals(base, key)
            if len(va) < 2 or len(vb) < 2 or vb.mean() == 0:
                if len(va) and len(vb) and vb.mean() != 0:
                    rel = (va.mean() - vb.mean()) / abs(vb.mean())
                    rows.append((agents, robot, g, 100 * rel, 100 * rel, 100 * rel, len(va)))
                continue
            d = welch(va, vb)
            rows.append((agents, robot, g, 100 * d.rel, 100 * d.rel_ci[0], 100 * d.rel_ci[1],
                         len(va)))
    rows.sort(key=lambda r: (r[0], r[1], group_sort_key(r[2])))
    return rows


def figure_relative(study: Study, out_dir: str) -> list:
    panels = [(key, title, relative_rows(study, key=key)) for key, title in (
        ("qd_score", "QD score (with offset)"), ("qd_score_raw", "raw sum of fitnesses"))]
    panels = [p for p in panels if p[2]]
    if not panels:
        return []
    width_keys = max(len({(r[0], r[1]) for r in p[2]}) for p in panels)
    fig, axes = plt.subplots(1, len(panels), squeeze=False,
                             figsize=(max(4.5, 1.6 * width_keys + 2) * len(panels), 3.6))
    for ax, (key, title, rows) in zip(axes[0], panels):
        _relative_panel(ax, rows, title)
    fig.tight_layout()
    return _save(fig, out_dir, "relative_qd", "study-relative")


def _relative_panel(ax, rows: list, title: str) -> None:
    keys = list(OrderedDict.fromkeys((r[0], r[1]) for r in rows))
    groups = sorted({r[2] for r in rows}, key=group_sort_key)
    width = 0.8 / len(groups)
    for j, g in enumerate(groups):
        xs, hs, errs = [], [], [[], []]
        for i, key in enumerate(keys):
            for agents, robot, gg, value, lo, hi, _ in rows:
                if (agents, robot) == key and gg == g:
                    xs.append(i + (j - (len(groups) - 1) / 2) * width)
                    hs.append(value)
                    errs[0].append(max(value - lo, 0))
                    errs[1].append(max(hi - value, 0))
        ax.bar(xs, hs, width, yerr=errs, capsize=3, color=colour_of(g, groups),
               label=group_label(g))
    ax.axhline(0.0, color="black", lw=0.8)
    ax.set_xticks(range(len(keys)), [f"{robot}\n({agents} agents)" for agents, robot in keys])
    ax.set_ylabel("final value vs SA-ME (%)")
    ax.set_title(f"Final {title} relative to SA-ME (95% t CI)")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)


def generalisation_table(units: list, perturbation: str) -> tuple[np.ndarray, np.ndarray]:
    """(multipliers, table[unit, multiplier]) over the multipliers every unit has."""
    gs = [u.generalisation[perturbation] for u in units if perturbation in u.generalisation]
    if not gs:
        return np.array([]), np.zeros((0, 0))
    common = sorted(set.intersection(*[set(np.round(g["multiplier"], 9)) for g in gs]))
    table = []
    for g in gs:
        lookup = dict(zip(np.round(g["multiplier"], 9), g["value"]))
        table.append([lookup[m] for m in common])
    return np.array(common, dtype=float), np.array(table, dtype=float)


def figure_generalisation(study: Study, out_dir: str) -> list:
    perts = [p for p in PERTURBATIONS if any(p in u.generalisation for u in study.units)]
    perts += sorted({p for u in study.units for p in u.generalisation} - set(perts))
    robots = [r for r in study.robots()
              if any(u.generalisation for u in study.select(r))]
    if not perts or not robots:
        return []
    groups = study.groups()
    fig, axes = plt.subplots(len(robots), len(perts), squeeze=False,
                             figsize=(4.4 * len(perts), 3.2 * len(robots)))
    for row, robot in enumerate(robots):
        for col, pert in enumerate(perts):
            ax = axes[row][col]
            for g in groups:
                mult, table = generalisation_table(study.select(robot, g), pert)
                if not len(mult):
                    continue
                finite = np.isfinite(table).all(axis=1)
                table = table[finite] if finite.any() else table
                mean, lo, hi = mean_band(table)
                colour = colour_of(g, groups)
                ax.plot(mult, mean, marker="o", ms=3, color=colour,
                        label=f"{group_label(g)} (n={len(table)})")
                if len(table) > 1:
                    ax.fill_between(mult, lo, hi, color=colour, alpha=0.2, lw=0)
            ax.axvline(1.0, color="0.5", ls=":", lw=1)
            ax.set_title(f"{robot}: {pert}")
            ax.set_xlabel(PERTURBATION_LABELS.get(pert, f"{pert} multiplier"))
            ax.set_ylabel("max of median fitness")
            ax.grid(alpha=0.3)
            ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "generalisation", "study-generalisation")


def figure_policy_size(policy: Study, out_dir: str) -> list:
    robots = [r for r in policy.robots() if any(u.hidden for u in policy.select(r))]
    if not robots:
        return []
    methods = sorted({u.method for u in policy.units}, key=group_sort_key)
    fig, axes = plt.subplots(1, len(robots), squeeze=False, figsize=(4.4 * len(robots), 3.4))
    for k, robot in enumerate(robots):
        ax = axes[0][k]
        for method in methods:
            units = [u for u in policy.select(robot) if u.method == method and u.hidden]
            sizes = sorted({u.hidden for u in units})
            if not sizes:
                continue
            means, errs = [], [[], []]
            for h in sizes:
                v = finals([u for u in units if u.hidden == h], "qd_score")
                lo, hi = t_interval(v)
                means.append(v.mean())
                errs[0].append(v.mean() - lo)
                errs[1].append(hi - v.mean())
            ax.errorbar(sizes, means, yerr=errs, marker="o", ms=4, capsize=3,
                        color=colour_of(method, methods), label=group_label(method))
        ax.set_xscale("log", base=2)
        sizes = sorted({u.hidden for u in policy.select(robot) if u.hidden})
        ax.set_xticks(sizes, [str(s) for s in sizes])
        ax.set_title(f"{robot}: final QD score")
        ax.set_xlabel("hidden units per layer")
        ax.set_ylabel("final QD score")
        ax.grid(alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "policy_size", "study-policy-size")


# ---------------------------------------------------------------------------------------------
# Markdown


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
                parts.append(f"{k}: " + "; ".join(f"{kk} = {vv}" for kk, vv in v.items()))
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
        # physics dominates the cost: a unit of the same robot stands in for a method or
        # variant with no finished unit yet, and the same method on another robot comes last
        est, unknown = 0.0, 0
        for pid in pending:
            robot, group, _ = pid.split("/")
            same = study.select(robot, group) or study.select(robot) or study.select(group=group)
            if same:
                est += unit_core_seconds(same) / len(same)
            else:
                unknown += 1
        recorded = total_train + total_gen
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
            f"{t.status} (slopes per 10% budget: A {fmt(t.slope_a, 3)}, B {fmt(t.slope_b, 3)})")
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


def unit_list(ids: list, limit: int = 12) -> str:
    shown = ", ".join(f"`{p}`" for p in ids[:limit])
    return shown + (f" and {len(ids) - limit} more" if len(ids) > limit else "")


def seed_count(study: Study) -> int:
    ns = [len(study.select(r, g)) for r in study.robots() for g in study.groups()
          if study.select(r, g)]
    return max(ns) if ns else len(plan_seeds(study.plan))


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
        "for a Holm correction).",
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
    return (f"Power per comparison with n = {n} seeds per method (two-sided t test, normal "
            f"data, true standardised effect d = {POWER_EFFECT:g}): "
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
    ks = sorted({str((u.summary.get("corrected") or {}).get("episodes")) for u in study.units
                 if u.summary.get("corrected")})
    have = sum(1 for u in study.units if u.summary.get("corrected"))
    if not have:
        return ("- Corrected metrics: none recorded (max fitness is the archived value, the "
                "best single noisy episode; claims about max fitness use it).")
    return (f"- Corrected metrics (every elite re-evaluated K times, re-inserted with its "
            f"median fitness and mean descriptor into an empty archive of the same cells): "
            f"{have} of {len(study.units)} units, K = {', '.join(ks)}.")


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
                    f"{x.robot} {x.label or QUANTITY_LABELS.get(x.quantity, x.quantity)} "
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
                  variant_deviations: Optional[str] = None) -> str:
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
    everything = [study] + ([variant] if variant else []) + policies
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
          "```", f"{RUN_STUDY.format(plan_file=plan_file)}            # the whole study "
                 f"(finished units are kept)",
          f"{RUN_UNIT.format(plan_file=plan_file, unit=example_unit)}   # one unit: "
          f"<robot>/<method>[-<variant>]/seed<k>",
          *([f"{RUN_STUDY.format(plan_file=PLAN_FILE.format(plan=variant.name))}   # the "
             f"variant study"] if variant else []),
          *[f"{RUN_STUDY.format(plan_file=PLAN_FILE.format(plan=p.name))}   # the "
            f"policy-size study" for p in policies],
          f"{command}   # this report", "```", "",
          "## Protocol and cost", ""]
    L += study_header_lines(study)
    L += ["", *cost_lines(study), ""]
    for p in policies:
        L += [f"Policy-size study `{p.name}`:", "", *study_header_lines(p), "",
              *cost_lines(p), ""]
    if variant:
        L += [f"Variant study `{variant.name}`:", "", *study_header_lines(variant), "",
              *cost_lines(variant), ""]
    total = sum(unit_core_seconds(s.units) for s in everything)
    if len(everything) > 1:
        L += [f"All {len(everything)} studies together: {hours(total)} core-hours "
              f"(training, generalisation and corrected metrics, summary.json core_seconds).",
              ""]
    L += ["<details><summary>plan.yaml</summary>", "", "```yaml", study.plan_text.rstrip(),
          "```", "", "</details>", ""]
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
              f"{seed_count(study)} seeds) | `{variant.name}` "
              f"({protocol_of(variant).replace('_', ' ')}, {seed_count(variant)} seeds) |",
              "|---|---|---|"]
        for c, v in zip(claims, vclaims):
            L.append(f"| {c.number}. {c.text} | {c.verdict} | {v.verdict} |")
        L.append("")
    L += claim_sections(claims, study, policy, notes)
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


# ---------------------------------------------------------------------------------------------
# Scaling studies: one robot whose variants change the number of agents (e.g.
# studies/scaling-swimmer.yaml, variants a2..a16 = partition 2x2..16x2). The report
# (docs/SCALING.md) compares the methods at each agent count and tests whether Mix-ME's gap
# over naive MA-ME grows with the number of agents.

SCALING_CORE_HOURS = 2.0   # the CPU-scale budget of a scaling study (issue 13), in core-hours
PERMUTATION_EXACT_MAX = 8  # up to 8! permutations exactly, more by Monte Carlo
PERMUTATION_RESAMPLES = 100_000


def partition_agents(value) -> Optional[int]:
    """The number of agents of a `partition` setting AxS (A agents of S segments), else
    None."""
    m = re.fullmatch(r"\s*(\d+)\s*x\s*\d+\s*", str(value)) if value is not None else None
    return int(m.group(1)) if m else None


def plan_variant_agents(plan: dict) -> dict:
    """variant -> number of agents, for the plan's variants that set `partition: AxS`."""
    variants = plan.get("variants")
    out = {}
    if isinstance(variants, dict):
        for name, settings in variants.items():
            if isinstance(settings, dict):
                agents = partition_agents(settings.get("partition"))
                if agents is not None:
                    out[str(name)] = agents
    return out


def variant_agents(study: Study) -> dict:
    """variant -> number of agents: from the plan's partition, else from the finished
    multi-agent units of the variant (an SA-ME unit is a team of one)."""
    out = plan_variant_agents(study.plan)
    for u in study.units:
        if u.variant is not None and u.variant not in out and u.method != "single" and \
                u.agents is not None:
            out[u.variant] = u.agents
    return out


def is_scaling_study(study: Study) -> bool:
    """One robot whose variants have at least two different numbers of agents."""
    counts = set(variant_agents(study).values())
    return len(counts) >= 2 and len(set(study.robots())) == 1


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
    finals: dict            # (method, metric) -> np.ndarray over seeds (seed order)
    seeds: dict             # method -> [seed]
    pending: dict           # method -> [seed] the plan lists without summary.json
    units: dict             # method -> [Unit]


def scaling_points(study: Study) -> list:
    """The agent counts of a scaling study in increasing order (variants with the same count
    are kept apart, ordered by name)."""
    agents = variant_agents(study)
    variants = plan_variants(study.plan) + sorted({u.variant for u in study.units
                                                   if u.variant} - set(plan_variants(
                                                       study.plan)))
    robot = study.robots()[0]
    points = []
    for v in variants:
        if v not in agents:
            continue
        units = {m: study.select(robot, unit_group(m, v)) for m in METHOD_ORDER}
        finals_ = {(m, k): finals(us, k) for m, us in units.items() for k, _ in METRICS}
        pending = {m: [int(p.split("/")[2][4:]) for p in study.pending
                       if p.startswith(f"{robot}/{unit_group(m, v)}/")] for m in METHOD_ORDER}
        points.append(ScalingPoint(agents[v], v, finals_, {m: [u.seed for u in us]
                                                          for m, us in units.items()},
                                   pending, units))
    points.sort(key=lambda p: (p.agents, p.variant))
    return points


def scaling_methods(study: Study) -> list:
    listed = plan_methods(study.plan)
    found = {u.method for u in study.units}
    return [m for m in METHOD_ORDER if m in listed or m in found]


@dataclasses.dataclass
class GapTrend:
    """Whether the relative gap (a - b) / |mean b| grows with log2(agents)."""
    a: str
    b: str
    x: list                 # log2 agents, one per seed of a
    y: list                 # a's seed / mean of b's seeds at the same count - 1
    counts: list            # the agent counts that entered (>= MIN_SEEDS seeds on each side)
    rho: float = math.nan
    p: float = math.nan
    mean_rho: float = math.nan      # over the counts' relative gaps of means
    mean_p: float = math.nan
    verdict: str = INCONCLUSIVE


def gap_trend(points: list, a: str, b: str, alpha: float = ALPHA) -> GapTrend:
    """Spearman's rho of the per-seed relative gap of a over b against log2(agents), with its
    permutation p-value; also rho of the relative gap of means per count (exact p). grows:
    rho > 0, p < alpha; shrinks: rho < 0, p < alpha; inconclusive otherwise or with fewer
    than 3 agent counts."""
    xs, ys, counts, groups = [], [], [], []
    for pt in points:
        va, vb = pt.finals[(a, "qd_score")], pt.finals[(b, "qd_score")]
        if len(va) < MIN_SEEDS or len(vb) < MIN_SEEDS or vb.mean() == 0:
            continue
        counts.append(pt.agents)
        groups.append((va, vb))
        for v in va:
            xs.append(math.log2(pt.agents))
            ys.append(float(v / abs(vb.mean()) - np.sign(vb.mean())))
    t = GapTrend(a, b, xs, ys, counts)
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
    panels = [("qd_score", "final QD score", "QD score"),
              ("relative", "final QD score vs naive MA-ME (%)", "QD score relative to naive"),
              ("coverage", "final coverage", "coverage"),
              ("max_fitness", "final max fitness", "max fitness")]
    fig, axes = plt.subplots(2, 2, figsize=(9.6, 7.0))
    for ax, (key, label, title) in zip(axes.flat, panels):
        for j, m in enumerate(methods):
            xs, ys, errs = [], [], [[], []]
            for pt in points:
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
                # methods side by side around each count (log2 offsets of +-0.06)
                xs.append(pt.agents * 2 ** (0.06 * (j - (len(methods) - 1) / 2)))
                ys.append(value)
                errs[0].append(max(value - lo, 0))
                errs[1].append(max(hi - value, 0))
            if xs:
                ax.errorbar(xs, ys, yerr=errs, marker="o", ms=4, capsize=3,
                            color=METHOD_COLOURS.get(m, EXTRA_COLOURS[0]),
                            label=group_label(m))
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
                grid, table = seed_curves(units, x, metric)
                mean, lo, hi = mean_band(table)
                colour = METHOD_COLOURS.get(m, EXTRA_COLOURS[0])
                ax.plot(grid, mean, color=colour, lw=1.5,
                        label=f"{group_label(m)} (n={len(units)})")
                if len(units) > 1:
                    ax.fill_between(grid, lo, hi, color=colour, alpha=0.2, lw=0)
            ax.set_title(f"{pt.agents} agents ({pt.variant}): {label}")
            ax.set_xlabel({"env_steps": "environment steps", "evaluations": "evaluations"}[x])
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
            ax.ticklabel_format(axis="both", style="sci", scilimits=(-3, 4))
        axes[row][0].legend(fontsize="small")
    fig.tight_layout()
    return _save(fig, out_dir, "scaling_curves", "study-curves")


def scaling_results_table(study: Study, points: list) -> list:
    methods = scaling_methods(study)
    lines = ["| agents | method | n | QD score mean [95% CI] | coverage mean [95% CI] | "
             "max fitness mean [95% CI] | pending seeds |", "|---|---|---|---|---|---|---|"]
    for pt in points:
        for m in methods:
            cells = []
            for metric, _ in METRICS:
                v = pt.finals[(m, metric)]
                if len(v) == 0:
                    cells.append("missing")
                elif len(v) == 1:
                    cells.append(f"{fmt(v[0])} (one seed)")
                else:
                    cells.append(f"{fmt(v.mean())} {fmt_ci(t_interval(v))}")
            lines.append(f"| {pt.agents} ({pt.variant}) | {group_label(m)} | "
                         f"{len(pt.units[m])} | " + " | ".join(cells) +
                         f" | {', '.join(map(str, pt.pending[m])) or '-'} |")
    return lines


SCALING_PAIRS = (("mixme", "naive"), ("mixme", "single"), ("naive", "single"))


def scaling_difference_rows(points: list, metric: str = "qd_score") -> list:
    """Per agent count and pair (A, B): A - B and (A - B) / |B| with Welch / delta-method t
    CIs, the Welch p, the Mann-Whitney U test, and the end-of-budget trend of the mean
    curves."""
    lines = ["| agents | A - B | mean A (n) | mean B (n) | A - B [95% CI] | relative [95% CI] | "
             "Welch p | U | U p | end of budget |", "|---|---|---|---|---|---|---|---|---|---|"]
    for pt in points:
        for a, b in SCALING_PAIRS:
            va, vb = pt.finals[(a, metric)], pt.finals[(b, metric)]
            pair = f"{group_label(a)} - {group_label(b)}"
            ma = f"{fmt(va.mean())} ({len(va)})" if len(va) else "- (0)"
            mb = f"{fmt(vb.mean())} ({len(vb)})" if len(vb) else "- (0)"
            if len(va) < MIN_SEEDS or len(vb) < MIN_SEEDS:
                lines.append(f"| {pt.agents} | {pair} | {ma} | {mb} | pending: {len(va)} vs "
                             f"{len(vb)} seeds (need {MIN_SEEDS}) | - | - | - | - | - |")
                continue
            d, t = welch(va, vb), mann_whitney_u(va, vb)
            trend = pair_trend(pt.units[a], pt.units[b], metric)
            p = f"{t.p:.3g}" + (" (normal)" if t.method == "normal" else "")
            lines.append(f"| {pt.agents} | {pair} | {ma} | {mb} | {fmt(d.diff)} "
                         f"{fmt_ci(d.diff_ci)} | {fmt_pct(d.rel)} [{fmt_pct(d.rel_ci[0])}, "
                         f"{fmt_pct(d.rel_ci[1])}] | {d.p:.3g} | {t.u:g} | {p} | "
                         f"{trend.status} |")
    return lines


def scaling_cost_lines(study: Study, points: list) -> list:
    methods = scaling_methods(study)
    units = study.units
    total_train = sum(u.core_seconds("train") for u in units)
    total_gen = sum(u.core_seconds("generalise") for u in units)
    wall = sum((u.summary.get("wall_seconds") or {}).get(k) or 0.0 for u in units
               for k in ("train", "generalise"))
    recorded = total_train + total_gen
    lines = [f"Cost of the {len(units)} finished units (summary.json core_seconds): "
             f"**{hours(recorded)} core-hours** = {recorded:,.0f} core-seconds "
             f"({total_train:,.0f} training, {total_gen:,.0f} generalisation); wall-clock "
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
    lines += ["", "Cells: core-seconds of the finished units (their number)."]
    budget = f"the budget of {SCALING_CORE_HOURS:g} core-hours in total (issue 13)"
    if study.pending:
        known = len(study.pending) - unknown
        lines[-1] += (f" Estimated cost of {known} of the {len(study.pending)} pending units "
                      f"(the mean of the finished units of the same agent count and method, "
                      f"else of the same agent count): "
                      f"{hours(estimate)} core-hours, so the study comes to about "
                      f"{hours(recorded + estimate)} core-hours"
                      + (f" plus {unknown} units of agent counts and methods without a "
                         f"finished unit" if unknown else "")
                      + f", against {budget}.")
    elif units:
        lines[-1] += (f" The whole study took {hours(recorded)} core-hours, "
                      + ("within" if recorded <= SCALING_CORE_HOURS * 3600 else "over")
                      + f" {budget}.")
    return lines


def scaling_verdict_lines(study: Study, points: list, trends: dict, alpha: float) -> list:
    """The verdict paragraph on 'mixing elites pays more as agents grow'."""
    t = trends[("mixme", "naive")]
    n_seeds = sorted({len(p.units[m]) for p in points for m in ("mixme", "naive")
                      if p.units[m]})
    waiting = [p for p in study.pending if p.split("/")[1].split("-")[0] in ("mixme", "naive")]
    rows = []
    for pt in points:
        va, vb = pt.finals[("mixme", "qd_score")], pt.finals[("naive", "qd_score")]
        if len(va) >= MIN_SEEDS and len(vb) >= MIN_SEEDS:
            d = welch(va, vb)
            rows.append(f"{pt.agents} agents {fmt_pct(d.rel)} [{fmt_pct(d.rel_ci[0])}, "
                        f"{fmt_pct(d.rel_ci[1])}]")
    L = []
    if len(set(t.counts)) < 3:
        # the gaps of means so far, without CIs or tests (too few seeds for them)
        early = [f"{pt.agents} agents {fmt_pct(va.mean() / abs(vb.mean()) - np.sign(vb.mean()))} "
                 f"({len(va)} vs {len(vb)} seeds)"
                 for pt in points
                 for va, vb in [(pt.finals[("mixme", "qd_score")],
                                 pt.finals[("naive", "qd_score")])]
                 if len(va) and len(vb) and vb.mean() != 0]
        L.append(f"**Verdict: pending.** The trend test needs at least 3 agent counts with "
                 f">= {MIN_SEEDS} seeds of both Mix-ME and naive MA-ME; "
                 f"{len(set(t.counts))} have them so far"
                 + (f" ({'; '.join(rows)})" if rows else "") + "."
                 + (f" Mix-ME's relative gap over naive MA-ME in mean final QD score so far, "
                    f"without CIs or tests: {'; '.join(early)}." if early and not rows else ""))
    else:
        word = {"grows": "supported", "shrinks": "contradicted"}.get(t.verdict, "not shown")
        direction = {"grows": "grows", "shrinks": "shrinks"}.get(
            t.verdict, "shows no significant trend")
        L.append(
            f"**Verdict: {word}** at this budget. Mix-ME's relative QD-score gap over naive "
            f"MA-ME ({'; '.join(rows)}) {direction} with the number of agents: Spearman's rho "
            f"of the {len(t.y)} per-seed relative gaps against log2(agents) is {t.rho:+.2f} "
            f"(two-sided permutation p = {t.p:.3g}); over the {len(t.counts)} agent counts' "
            f"gaps of means rho = {t.mean_rho:+.2f}, exact p = {t.mean_p:.3g}.")
    L += ["", f"Rule: the hypothesis is *supported* if rho of the per-seed relative gaps "
              f"(Mix-ME seed / mean of naive MA-ME at the same agent count - 1) against "
              f"log2(agents) is > 0 with permutation p < {alpha:g}, *contradicted* if "
              f"rho < 0 with p < {alpha:g}, *not shown* otherwise; it needs >= 3 agent counts "
              f"with >= {MIN_SEEDS} seeds of both methods. The permutation p is exact up to "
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
               "the budget is CPU scale (a few thousand episodes per unit), far below the "
               "paper's, and the descriptor (one entry per agent) grows with the agents while "
               "the archive keeps its cells, so raw QD scores of different agent counts are "
               "not comparable (hence the relative gaps).")
    if waiting:
        caveat += (f" Provisional: {len(waiting)} Mix-ME or naive MA-ME units are pending "
                   f"({unit_list(waiting)}).")
    L.append(caveat)
    return L


def trend_rows(trends: dict) -> list:
    lines = ["| gap | agent counts | per-seed rho vs log2(agents) | permutation p | rho of means "
             "| exact p | trend |", "|---|---|---|---|---|---|---|"]
    for (a, b), t in trends.items():
        if len(set(t.counts)) < 3:
            lines.append(f"| {group_label(a)} vs {group_label(b)} | "
                         f"{', '.join(map(str, t.counts)) or '-'} | - | - | - | - | pending "
                         f"(need 3 agent counts) |")
            continue
        lines.append(f"| {group_label(a)} vs {group_label(b)} | "
                     f"{', '.join(map(str, t.counts))} | {t.rho:+.2f} | {t.p:.3g} | "
                     f"{t.mean_rho:+.2f} | "
                     f"{t.mean_p:.3g} | "
                     f"{'no significant trend' if t.verdict == INCONCLUSIVE else t.verdict} |")
    return lines


def render_scaling_report(study: Study, figures: dict, out_path: str, command: str,
                          alpha: float = ALPHA, notes: Optional[str] = None) -> str:
    out_dir = os.path.dirname(os.path.abspath(out_path))

    def link(name: str) -> str:
        rel = os.path.relpath(figures[name], out_dir).replace(os.sep, "/")
        return f"![{name}]({rel})"

    points = scaling_points(study)
    trends = {(a, b): gap_trend(points, a, b, alpha) for a, b in SCALING_PAIRS}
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
          "(n - 1 degrees of freedom); n = seeds finished.",
          "", *scaling_results_table(study, points), "",
          "### Differences in final QD score", "",
          "A - B: difference of means with a 95% Welch t interval and relative difference "
          "(A - B) / |B| with a delta-method t interval; the two-sided Welch p; U and the "
          "two-sided Mann-Whitney p over seeds (exact without ties); no multiplicity "
          "correction (these rows are descriptive: the verdict rests on the trend test "
          "alone); end of budget: whether the mean "
          "curves' ordering is stable, converging or crossing over the last "
          f"{END_WINDOW:.0%} of the budget (docs/STUDY.md).", "",
          *scaling_difference_rows(points), "",
          "### Trend of the relative gaps with the number of agents", "",
          "Per pair: Spearman's rho of the per-seed relative gap (A seed / mean of B at the "
          "same count - 1) against log2(agents) with its permutation p; and rho of the "
          "relative gaps of means across agent counts with its exact permutation p (with k "
          "counts p >= 2 / k!: 0.083 for 4; no bootstrap interval of rho, which with 4 points "
          "takes a handful of values).", "", *trend_rows(trends), ""]
    if study.pending or study.unfinished:
        L += ["## Pending units", ""]
        if study.pending:
            L.append(f"{len(study.pending)} units have no summary.json yet: "
                     + ", ".join(f"`{p}`" for p in study.pending) + ".")
        if study.unfinished:
            L.append("Started, unfinished: " + ", ".join(f"`{p}`" for p in study.unfinished)
                     + ".")
        L.append("")
    L += ["## Protocol and cost", "", *plan_summary_lines(study), "",
          *scaling_cost_lines(study, points), "",
          "## How to rerun", "",
          "```", f"{RUN_STUDY.format(plan_file=plan_file)}            # the whole study "
                 f"(finished units are kept)",
          f"{RUN_UNIT.format(plan_file=plan_file, unit=example_unit)}   # one unit: "
          f"<robot>/<method>-<variant>/seed<k>",
          f"{command}   # this report", "```", "",
          "<details><summary>plan.yaml (its comments give the budget estimate)</summary>", "",
          "```yaml", study.plan_text.rstrip(), "```", "", "</details>", ""]
    return "\n".join(L)


def report_scaling(study: Study, out: str, figures_dir: str, x: str = "env_steps",
                   alpha: float = ALPHA, notes: Optional[str] = None) -> dict:
    figures = {}
    for name, make in (("scaling", lambda: figure_scaling(study, figures_dir)),
                       ("scaling_curves", lambda: figure_scaling_curves(study, figures_dir, x))):
        written = make()
        shown = next((p for p in written if p.endswith(".png")), None)
        if shown:
            figures[name] = shown
    command = REPORT.format(plans=f"--plan {PLAN_FILE.format(plan=study.name)}", out=out,
                            figures=figures_dir)
    text = render_scaling_report(study, figures, out, command, alpha, notes)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        f.write(text)
    return {"report": out, **figures}


# ---------------------------------------------------------------------------------------------
# Command line


def _studies_dir(results: str, override: Optional[str]) -> Optional[str]:
    if override:
        return override
    # results/<plan> lives in the repository beside studies/
    for candidate in (os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(results))),
                                   "studies"),
                      os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                                   "studies")):
        if os.path.isdir(candidate):
            return candidate
    return None


def report(results: list, out: str, figures_dir: str, x: str = "env_steps",
           studies_dir: Optional[str] = None, alpha: float = ALPHA) -> dict:
    """Reads the study folders, writes figures and the Markdown report; returns the paths."""
    studies = [read_study(r) for r in results]
    scaling = [s for s in studies if is_scaling_study(s)]
    if scaling:
        if len(studies) > 1:
            raise StudyError(f"{scaling[0].folder}: a scaling study (variants that change the "
                             f"number of agents) is reported on its own; give only its "
                             f"--results (or --plan)")
        if os.path.basename(out) == "RESULTS.md":
            # `mixme study report` defaults to --out RESULTS.md, the main study's report
            raise StudyError(f"{scaling[0].folder} is a scaling study: its report does not "
                             f"replace RESULTS.md; give --out docs/SCALING.md (and --figures "
                             f"docs/figures/scaling)")
        sdir = _studies_dir(scaling[0].folder, studies_dir)
        notes_path = os.path.join(sdir, f"{scaling[0].name}-notes.md") if sdir else None
        notes = None
        if notes_path and os.path.isfile(notes_path):
            with open(notes_path) as f:
                notes = f.read()
        return report_scaling(scaling[0], out, figures_dir, x, alpha, notes)
    mains = [s for s in studies if not s.is_policy_size]
    policies = [s for s in studies if s.is_policy_size]
    # the main study: the one recorded under the paper's evaluation protocol (per-slot reset
    # states), else the first; a second non-policy-size study is the variant
    main_study = next((s for s in mains if protocol_of(s) == "per_slot"),
                      mains[0] if mains else studies[0])
    variant = next((s for s in mains if s is not main_study), None)

    def policy_for(s):
        same = [p for p in policies if protocol_of(p) == protocol_of(s)]
        return same[0] if same else None
    policy = policy_for(main_study) if variant else (policies[0] if policies else None)
    if main_study.is_policy_size and policy is None:
        policy = main_study
    variant_policy = policy_for(variant) if variant else None
    figures = {}
    for name, make in (("learning_curves", lambda: figure_learning_curves(main_study,
                                                                          figures_dir, x)),
                       ("relative_qd", lambda: figure_relative(main_study, figures_dir)),
                       ("generalisation", lambda: figure_generalisation(main_study,
                                                                        figures_dir)),
                       ("policy_size", lambda: figure_policy_size(policy or variant_policy,
                                                                  figures_dir)
                        if (policy or variant_policy) else [])):
        written = make()
        png = next((p for p in written if p.endswith(".png")), None)
        if png:
            figures[name] = png

    def notes_of(s):
        sdir = _studies_dir(s.folder, studies_dir)
        notes = read_notes(os.path.join(sdir, f"{s.name}-notes.md")) if sdir else {}
        deviations = None
        if sdir and os.path.isfile(os.path.join(sdir, f"{s.name}-deviations.md")):
            with open(os.path.join(sdir, f"{s.name}-deviations.md")) as f:
                deviations = f.read()
        return notes, deviations
    notes, deviations = notes_of(main_study)
    vnotes, vdeviations = notes_of(variant) if variant else ({}, None)
    plans = " ".join(f"--plan {PLAN_FILE.format(plan=x.name)}" for x in studies)
    command = REPORT.format(plans=plans, out=out, figures=figures_dir)
    text = render_report(main_study, policy, figures, out, command, notes, deviations, alpha,
                         variant, variant_policy, vnotes, vdeviations)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    with open(out, "w") as f:
        f.write(text)
    return {"report": out, **figures}


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        print(f"mixme: error: {message}", file=sys.stderr)
        sys.exit(2)


def main(argv: Optional[list] = None) -> int:
    parser = _Parser(prog="mixme_study.py", description=__doc__.split("\n\n")[0])
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    rep = sub.add_parser("report", help="rebuild RESULTS.md and its figures")
    rep.add_argument("--results", action="append", required=True,
                     help="a study folder results/<plan> (repeat: e.g. the policy-size plan)")
    rep.add_argument("--out", required=True, help="the Markdown report to write")
    rep.add_argument("--figures", help="folder for the figures (PNG + SVG; default: "
                                        "figures/ beside --out)")
    rep.add_argument("--x", default="env_steps", choices=("env_steps", "evaluations"),
                     help="x axis of the learning curves")
    rep.add_argument("--studies", help="folder with <plan>-notes.md and <plan>-deviations.md "
                                       "(default: studies/ beside results/)")
    rep.add_argument("--alpha", type=float, default=ALPHA, help="significance level")
    cov = sub.add_parser("coverage-check", help="simulate the coverage of the report's "
                                                "intervals at 5 and 10 seeds (docs/STUDY.md)")
    cov.add_argument("--reps", type=int, default=2000, help="simulated studies per row")
    args = parser.parse_args(argv)
    if args.command == "coverage-check":
        print("\n".join(coverage_lines(args.reps)))
        return 0
    if not 0 < args.alpha < 1:
        parser.error(f"--alpha must be in (0, 1), not {args.alpha}")
    figures = args.figures or os.path.join(os.path.dirname(args.out), "figures")
    try:
        written = report(args.results, args.out, figures, args.x, args.studies, args.alpha)
    except StudyError as e:
        print(f"mixme: error: {e}", file=sys.stderr)
        return 2
    for path in written.values():
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
