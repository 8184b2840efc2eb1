"""The paper's nine claims, each quoted from paper.tex with its line numbers, limited to
the robots it names, and built from comparisons."""

from __future__ import annotations

import itertools
import math
from typing import Optional

import numpy as np

from .constants import ALPHA, MIN_SEEDS, PERTURBATIONS
from .curves import pair_trend
from .groups import group_label, group_sort_key
from .stats import best_tost_p, holm, spearman_min_one_sided_p, spearman_one_sided_p, spearman_rho
from .units import Study, plan_perturbations
from .verdicts import (
    A_HIGHER, B_HIGHER, Claim, Comparison, EQUAL, INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED,
    VERSION_LABELS, decide_family, family_members, finals, finish_claim, join_versions, measure,
    unit_value)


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
                   # the corrected value has no curve: its trend is the archived curve's
                   pair_trend(ua, ub, "max_fitness" if key.startswith("corrected.") else metric),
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

    perts = [p for p in PERTURBATIONS if p in plan_perturbations(study.plan)] or \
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
              "with exact one-sided permutation p-values (every permutation of the robots' "
              "relative scores) for each direction: the claimed one (rho > 0, the gap grows) "
              "and the opposite (rho < 0). One-sided, because the paper states a direction; "
              "each direction is Holm-corrected over the two methods within each QD "
              "definition. Reproduced: rho > 0 and Holm p (grows) < alpha for both methods; "
              "not reproduced: rho < 0 and Holm p (shrinks) < alpha for one; inconclusive "
              "otherwise. No bootstrap interval of rho: with 5 points it takes a handful of "
              "values.")
    rows = ["| QD definition | method | robots (agents: relative QD) | rho | exact p, grows "
            "(rho > 0) | Holm p | exact p, shrinks (rho < 0) | Holm p | end of budget (MA vs "
            "SA-ME QD) | verdict |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    counts = set()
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
                results.append((method, points, trends, math.nan, math.nan, math.nan))
            else:
                counts.add(tuple(agents))
                rel = [p[2] for p in points]
                results.append((method, points, trends, spearman_rho(agents, rel),
                                spearman_one_sided_p(agents, rel, greater=True),
                                spearman_one_sided_p(agents, rel, greater=False)))
        up = holm([r[4] for r in results])
        down = holm([r[5] for r in results])
        verdicts = []
        for (method, points, trends, rho, p_up, p_down), h_up, h_down in zip(results, up, down):
            desc = ", ".join(f"{r} ({n}: {v:+.1%})" for n, r, v in points) or "-"
            if math.isnan(p_up):
                v = INCONCLUSIVE
                why = (f"pending: {len({q[0] for q in points})} distinct agent counts with >= "
                       f"{MIN_SEEDS} seeds, need 3")
            elif rho > 0 and h_up < alpha:
                v, why = REPRODUCED, "rho > 0, Holm p (grows) < alpha"
            elif rho < 0 and h_down < alpha:
                v, why = NOT_REPRODUCED, "rho < 0, Holm p (shrinks) < alpha"
            else:
                v, why = INCONCLUSIVE, (f"Holm p = {h_up:.3g} (grows), {h_down:.3g} (shrinks)")
            verdicts.append(v)
            changing = [r for r, t in trends if t.status in ("crossing", "converging")]
            trend_text = ("stable on every robot" if not changing else
                          "still changing on " + ", ".join(changing))
            rows.append(f"| {VERSION_LABELS[version]} | {group_label(method)} | {desc} | "
                        + (f"{rho:+.2f} | {p_up:.3g} | {h_up:.3g} | {p_down:.3g} | "
                           f"{h_down:.3g}" if math.isfinite(p_up) else "- | - | - | - | -")
                        + f" | {trend_text} | **{v}**: {why} |")
        if all(v == REPRODUCED for v in verdicts):
            c.by_version[version] = REPRODUCED
        elif NOT_REPRODUCED in verdicts:
            c.by_version[version] = NOT_REPRODUCED
        else:
            c.by_version[version] = INCONCLUSIVE
    c.verdict = join_versions(c.by_version)
    floors = []
    for agents in sorted(counts, key=len):
        low = spearman_min_one_sided_p(agents)
        floors.append(f"agent counts {', '.join(map(str, agents))}: {low:.3g}, so Holm over "
                      f"the two methods reaches {2 * low:.3g} at best")
    c.extra = rows + ["", "The smallest one-sided permutation p-value is the share of the "
                          "permutations that give the largest rho: 1 / k! for k robots of "
                          "distinct agent counts, more when counts tie (robots with the same "
                          "number of agents are tied in rank, and swapping them changes "
                          "nothing). Here: " + ("; ".join(floors) or "no test yet") + "."]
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
    if "gravity" not in plan_perturbations(study.plan) and \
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
    seeds = [len(x.values_a) for x in c.comparisons] + [len(x.values_b) for x in c.comparisons]
    m = len(family_members(c.comparisons, "offset"))
    if seeds and min(seeds) >= 2 and m:
        n, best = min(seeds), best_tost_p(min(seeds))
        c.extra += ["", f"Reach: a comparison is supported by a significant drop or by "
                        f"non-superiority within one pooled SD. At n = {n} seeds a flat "
                        f"comparison (observed difference exactly zero) gives a one-sided p of "
                        f"{best:.3g}, " + (
                            f"below Holm's first threshold alpha / m = {alpha / m:.3g}: "
                            f"\"stays the same\" can be established."
                            if best < alpha / m else
                            f"above Holm's first threshold alpha / m = {alpha / m:.3g} "
                            f"(m = {m} per QD definition): \"stays the same\" cannot be "
                            f"established at this seed count, so only significant drops can "
                            f"support the sentence.")]
    if not c.comparisons:
        c.note = " The policy-size study has no SA-ME unit at two hidden sizes."
    return c
