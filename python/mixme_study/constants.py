"""Settings of the report: the command templates it prints, the statistics' levels and
seeds, the methods' names and colours, the files' required columns."""

from __future__ import annotations


PLAN_FILE = "studies/{plan}.yaml"


RUN_STUDY = "mixme study run --plan {plan_file}"


RUN_UNIT = "mixme study run --plan {plan_file} --only {unit}"


REPORT = "mixme study report {plans} --out {out} --figures {figures}"  # {plans}: --plan FILE...


BOOTSTRAP_SEED = 20231101   # the generator seed of every resampling (Monte Carlo permutations)


CONFIDENCE = 0.95


ALPHA = 0.05


END_WINDOW = 0.2         # the last 20% of the budget decides whether an ordering is stable


EQUIVALENCE_SD = 1.0     # TOST margin: one pooled seed standard deviation (docs/STUDY.md)


POWER_EFFECT = 1.5       # the standardised effect d at which the report states the power


RERUN_BUDGET_CORE_HOURS = 18.0   # the paper-protocol rerun and its follow-ups together (issue 20)


CURVE_POINTS = 200


MIN_SEEDS = 2            # fewer seeds on either side: no test, the comparison is pending


METHOD_ORDER = ("single", "naive", "mixme")


GRADIENT_METHODS = ("pga-mixme", "pga-naive", "pga-single")   # PGA-ME for teams (docs/PGA.md)


METHOD_LABELS = {"single": "SA-ME", "naive": "Naive MA-ME", "mixme": "Mix-ME",
                 "pga-mixme": "Mix-PGA-ME", "pga-naive": "MA-PGA-ME", "pga-single": "SA-PGA-ME"}


METHOD_COLOURS = {"single": "#1f77b4", "naive": "#ff7f0e", "mixme": "#2ca02c",
                  "pga-mixme": "#d62728", "pga-naive": "#9467bd", "pga-single": "#8c564b"}


EXTRA_COLOURS = ("#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf")


METRICS = (("qd_score", "QD score"), ("coverage", "coverage"), ("max_fitness", "max fitness"))


PERTURBATIONS = ("gravity", "leg")


PERTURBATION_LABELS = {"gravity": "gravity multiplier", "leg": "leg strength multiplier"}


SUMMARY_KEYS = ("robot", "method", "seed", "qd_score", "coverage", "max_fitness")


METRICS_NEEDED = ("iteration", "evaluations", "env_steps", "qd_score", "coverage",
                  "max_fitness")


GENERALISATION_NEEDED = ("perturbation", "multiplier", "max_median_fitness")
