"""Learning curves of units and the end-of-budget trend of two methods' curves."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .constants import CONFIDENCE, CURVE_POINTS, END_WINDOW
from .errors import StudyError
from .stats import t_ppf, zero_noise


@dataclasses.dataclass
class Trend:
    """How two mean curves (a - b) behave over the last END_WINDOW of the budget."""
    status: str          # stable, converging, crossing, or n/a
    gap_end: float       # a - b at the end
    slope_a: float       # change of a's mean per 10% of the budget, over the window
    slope_b: float
    detail: str


def _slope_per_tenth(t: np.ndarray, y: np.ndarray) -> float:
    if len(t) < 2 or np.ptp(t) == 0:
        return 0.0
    return zero_noise(np.polyfit(t, y, 1)[0] * 0.1, np.max(np.abs(y)))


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
