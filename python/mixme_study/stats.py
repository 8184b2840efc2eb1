"""Statistics on numpy alone: the exact Mann-Whitney U, Spearman's rho, the Student t
distribution, Welch's t interval and test, TOST, Holm's correction and the t test's power."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from .constants import ALPHA, BOOTSTRAP_SEED, CONFIDENCE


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


def _permutation_rhos(x, y) -> np.ndarray:
    """Spearman's rho of x against every permutation of y (the exact null distribution)."""
    return np.array([spearman_rho(x, p) for p in itertools.permutations(y)])


def spearman_permutation_p(x, y) -> float:
    """Two-sided exact permutation p-value of Spearman's rho (every permutation of y)."""
    rho = spearman_rho(x, y)
    if math.isnan(rho):
        return math.nan
    return float(np.mean(np.abs(_permutation_rhos(x, y)) >= abs(rho) - 1e-12))


def best_tost_p(n: int) -> float:
    """The smallest TOST p two groups of n seeds can give at the margin of one pooled SD:
    an observed difference of 0 with equal spreads (t = 1 / sqrt(2 / n), 2n - 2 df)."""
    if n < 2:
        return 1.0
    return 1.0 - t_cdf(1.0 / math.sqrt(2.0 / n), 2 * n - 2)


def spearman_one_sided_p(x, y, greater: bool = True) -> float:
    """Exact one-sided permutation p-value of Spearman's rho: the share of the permutations of
    y whose rho is at least (greater) or at most (not greater) the observed one."""
    rho = spearman_rho(x, y)
    if math.isnan(rho):
        return math.nan
    perms = _permutation_rhos(x, y)
    return float(np.mean(perms >= rho - 1e-12) if greater else np.mean(perms <= rho + 1e-12))


def spearman_min_one_sided_p(x) -> float:
    """The smallest one-sided permutation p-value any y can reach against x (y in x's order,
    distinct): 1 / n! without ties in x, larger with them (tied x make permutations equal)."""
    y = np.empty(len(x))
    y[np.argsort(np.asarray(x, dtype=float), kind="stable")] = np.arange(len(x))
    return spearman_one_sided_p(x, y, greater=True)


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
    va, vb = zero_noise(va, scale * scale), zero_noise(vb, scale * scale)
    diff = zero_noise(ma - mb, scale)
    ca, cb = va / na, vb / nb
    se = math.sqrt(ca + cb)
    df = _welch_df(ca, cb, na, nb)
    q = 0.5 + level / 2
    if se > 0:
        t = diff / se
        p = 2.0 * t_cdf(-abs(t), df)
        half = t_ppf(q, df) * se
        diff_ci = (zero_noise(diff - half, scale), zero_noise(diff + half, scale))
    else:
        t = math.inf if diff > 0 else -math.inf if diff < 0 else 0.0
        p = 0.0 if diff != 0 else 1.0
        diff_ci = (diff, diff)
    if mb != 0:
        rel = diff / abs(mb)
        ra, rb = va / (na * mb * mb), ma * ma * vb / (nb * mb ** 4)
        rse = math.sqrt(ra + rb)
        rhalf = t_ppf(q, _welch_df(ra, rb, na, nb)) * rse if rse > 0 else 0.0
        rel_ci = (zero_noise(rel - rhalf, 1.0), zero_noise(rel + rhalf, 1.0))
        rel = zero_noise(rel, 1.0)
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


def zero_noise(v: float, scale: float) -> float:
    """v with floating-point noise (below 1e-9 of scale) set to 0."""
    return 0.0 if abs(v) <= 1e-9 * abs(scale) else float(v)
