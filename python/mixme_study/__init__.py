"""The study report: RESULTS.md with statistics, verdicts and figures, rebuilt from the files a
study records alone: units.json (the plan's units, written by the C++ study driver) and, per
finished unit, summary.json, metrics.csv and generalise_<p>.csv.

    PYTHONPATH=python /usr/bin/python3 -m mixme_study report --results results/cpu-scale \\
        [--results results/policy-size] --out RESULTS.md --figures results/figures

A scaling study (one robot, variants whose `partition: AxS` change the number of agents, as
studies/scaling-swimmer.yaml) gets its own report instead (docs/SCALING.md). Works on a partial
study: units listed in units.json without a summary.json are reported as pending, and every
statistic says how many seeds it rests on. docs/STUDY.md describes the inputs, the statistics
and the verdict rule; `mixme study report` is the usual way to run it.

Modules, by concern: constants, errors, stats (tests and intervals), coverage (their checked
coverage), curves, units (loading), groups, verdicts, claims (the paper's nine), figures,
report (RESULTS.md), scaling (docs/SCALING.md), write (which report, and writing it), cli.
"""
