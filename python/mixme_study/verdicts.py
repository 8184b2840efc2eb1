"""Comparisons of two groups on one quantity, and the verdict rule (Welch, Holm within a
family, TOST for equality)."""

from __future__ import annotations

import dataclasses
import math
from typing import Optional

import numpy as np

from .constants import ALPHA, EQUIVALENCE_SD, MIN_SEEDS
from .curves import Trend
from .stats import UTest, Welch, holm, mann_whitney_u, one_sided_p, tost_p, welch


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
