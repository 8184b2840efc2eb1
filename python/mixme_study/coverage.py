"""The coverage check by simulation (`coverage-check`): how often the report's intervals
cover the true value at 5 and 10 seeds (docs/STUDY.md quotes its output)."""

from __future__ import annotations

import math

import numpy as np

from .constants import ALPHA, EQUIVALENCE_SD
from .stats import t_power, t_ppf, tost_p, welch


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
