#!/usr/bin/python3
"""Writes synthetic study folders (results/<plan>/...) in the layout `mixme study run` records,
units.json included, for the report tests:

    /usr/bin/python3 tests/study/make_study.py OUT_DIR     # OUT_DIR/results/{toy,toy-policy}

A unit's curves are  final * shape(t)  over the budget fraction t, so a test can choose who
wins, by how much, and whether the curves are still crossing at the end.
"""

import json
import math
import os
import sys

import numpy as np
import yaml

ITERATIONS = 40
BATCH = 32
EPISODE = 100
CELLS = 128
MULTIPLIERS = {"gravity": [0.5, 1.0, 1.5], "leg": [0.0, 0.5, 1.0]}
COLUMNS = ["iteration", "evaluations", "env_steps", "wall_time", "qd_score", "qd_score_raw",
           "coverage", "max_fitness", "mean_fitness", "num_elites", "emitted_mutation",
           "emitted_isoline", "emitted_crossover", "added_mutation", "added_isoline",
           "added_crossover", "added_total"]


def shape(kind, t):
    """Curve shapes on t in [0, 1], each 1 at t = 1."""
    t = np.asarray(t, dtype=float)
    if kind == "saturating":
        return (1 - np.exp(-6 * t)) / (1 - math.exp(-6))
    if kind == "late":  # still rising steeply at the end
        return t ** 4
    if kind == "linear":
        return t
    raise ValueError(kind)


def write_unit(root, robot, method, seed, *, variant=None, agents=1, qd=100.0, coverage=0.5,
               max_fitness=10.0, kind="saturating", generalisation=None, hidden=64,
               core=(60.0, 6.0), plan="toy", metrics_text=None, summary_extra=None,
               extra_columns=None):
    """One finished unit folder; generalisation: perturbation -> max-of-median values at
    MULTIPLIERS[perturbation] (None: no CSVs); extra_columns: name -> one value per metrics row
    (ITERATIONS + 1), appended after COLUMNS."""
    group = f"{method}-{variant}" if variant else method
    folder = os.path.join(root, robot, group, f"seed{seed}")
    os.makedirs(folder, exist_ok=True)
    config = {"env": robot, "method": method, "seed": seed, "iterations": ITERATIONS,
              "batch_size": BATCH, "episode_length": EPISODE, "policy": {"hidden": [hidden]},
              "archive": {"cells": CELLS}}
    with open(os.path.join(folder, "config.yaml"), "w") as f:
        yaml.safe_dump(config, f)
    it = np.arange(ITERATIONS + 1)
    t = it / ITERATIONS
    extra_columns = extra_columns or {}
    rows = [",".join(COLUMNS + list(extra_columns))]
    for i, ti in zip(it, t):
        s = float(shape(kind, ti))
        values = [i, (i + 1) * BATCH, (i + 1) * BATCH * EPISODE, 0.5 * i, qd * s, qd * s - 1,
                  coverage * s, max_fitness * s, max_fitness * s / 2, int(CELLS * coverage * s),
                  BATCH, 0, 0, 1, 0, 0, 1] + [v[i] for v in extra_columns.values()]
        rows.append(",".join(f"{v:.10g}" for v in values))
    with open(os.path.join(folder, "metrics.csv"), "w") as f:
        f.write(metrics_text if metrics_text is not None else "\n".join(rows) + "\n")
    for pert, values in (generalisation or {}).items():
        lines = ["perturbation,multiplier,max_median_fitness,best_cell,best_archived_fitness,"
                 "mean_median,median_median,num_elites,episodes,diverged"]
        for m, v in zip(MULTIPLIERS[pert], values):
            lines.append(f"{pert},{m:g},{v:.10g},3,{max_fitness:g},{v / 2:.10g},{v / 3:.10g},"
                         f"{int(CELLS * coverage)},5,0")
        with open(os.path.join(folder, f"generalise_{pert}.csv"), "w") as f:
            f.write("\n".join(lines) + "\n")
    summary = {"plan": plan, "robot": robot, "method": method, "variant": variant,
               "seed": seed, "agents": agents, "iterations": ITERATIONS,
               "evaluations": (ITERATIONS + 1) * BATCH,
               "env_steps": (ITERATIONS + 1) * BATCH * EPISODE, "qd_score": qd,
               "qd_score_raw": qd - 1, "coverage": coverage, "max_fitness": max_fitness,
               "num_elites": int(CELLS * coverage), "cells": CELLS,
               "core_seconds": {"train": core[0], "generalise": core[1]},
               "wall_seconds": {"train": core[0] / 2, "generalise": core[1] / 2},
               "commit": "0123456789abcdef0123", "finished_utc": f"2026-12-16T1{seed}:00:00Z",
               "hidden": [hidden, hidden], "unit": f"{robot}/{group}/seed{seed}",
               "batch_size": BATCH, "episode_length": EPISODE}
    summary.update(summary_extra or {})
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    return folder


def write_plan(root, name, robots, methods, seeds, variants=None, generalisation=True):
    os.makedirs(root, exist_ok=True)
    # the shape of studies/*.yaml: a budget per robot, variants as name -> settings
    plan = {"name": name, "description": f"synthetic study {name}", "robots": robots,
            "methods": methods, "seeds": seeds, "base": "../configs/paper/{robot}-{method}.yaml",
            "budget": {r: {"iterations": ITERATIONS, "batch_size": BATCH,
                           "episode_length": EPISODE} for r in robots}}
    if variants:
        plan["variants"] = {v: {"base": f"../configs/paper/policy-size/{{robot}}-{{method}}-{v}"
                                        ".yaml"} for v in variants}
    if generalisation:
        plan["generalisation"] = {"perturbations": list(MULTIPLIERS), "episodes": 5,
                                  "elites": 8, "multipliers": MULTIPLIERS}
    write_plan_files(root, plan)


def as_written(value):
    """A plan value as units.json holds it (study_units.cc): every scalar as its YAML text."""
    if isinstance(value, dict):
        return {str(k): as_written(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [as_written(v) for v in value]
    if value is None:
        return None
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def write_plan_files(root, plan, header=""):
    """plan.yaml, and units.json as `mixme study units` writes it: the units robots x methods x
    variants x seeds (seed-major), the settings as written, the plan's text."""
    text = header + yaml.safe_dump(plan, sort_keys=False)
    with open(os.path.join(root, "plan.yaml"), "w") as f:
        f.write(text)
    variants = plan.get("variants") or {}
    budget = plan.get("budget") or {}
    reset = (plan.get("set") or {}).get("reset_states", "per_episode")

    def settings(robot):  # what the C++ driver writes per unit (study_units.cc)
        b = budget.get(robot) or {}
        return {"iterations": int(b.get("iterations", ITERATIONS)),
                "batch_size": int(b.get("batch_size", BATCH)),
                "episode_length": int(b.get("episode_length", EPISODE)),
                "hidden": [64, 64], "reset_states": reset}
    units = [{"id": f"{r}/{m}-{v}/seed{s}" if v else f"{r}/{m}/seed{s}", "robot": r, "method": m,
              "variant": v, "seed": s, **settings(r)}
             for s in plan["seeds"] for r in plan["robots"] for m in plan["methods"]
             for v in (list(variants) or [""])]
    gen = plan.get("generalisation")
    doc = {"format": 1, "name": plan["name"], "description": plan.get("description", ""),
           "robots": plan["robots"], "methods": plan["methods"], "seeds": plan["seeds"],
           "variants": list(variants),
           "variant_settings": {v: as_written({k: x for k, x in settings.items() if k != "base"})
                                for v, settings in variants.items()},
           "set": as_written(plan.get("set") or {}), "budget": as_written(plan.get("budget")),
           "generalisation": as_written(gen),
           "perturbations": list(gen.get("perturbations", ["gravity", "leg"])) if gen else [],
           "units": units, "plan_text": text}
    with open(os.path.join(root, "units.json"), "w") as f:
        json.dump(doc, f, indent=2)


# The toy study: ant (4 agents) where mixme > naive > single in QD score and single has the
# highest max fitness; walker2d (2 agents) where naive beats mixme. Seeds 1-3 planned; ant
# mixme seed 3 and walker2d single seed 3 are pending, walker2d naive seed 3 is started only.
AGENTS = {"ant": 4, "walker2d": 2}
QD = {("ant", "single"): 100, ("ant", "naive"): 130, ("ant", "mixme"): 160,
      ("walker2d", "single"): 90, ("walker2d", "naive"): 120, ("walker2d", "mixme"): 110}
MAXFIT = {"single": 20, "naive": 12, "mixme": 14}
PENDING = {("ant", "mixme", 3), ("walker2d", "single", 3), ("walker2d", "naive", 3)}


def toy_values(robot, method, seed):
    jitter = 1 + 0.01 * (seed - 2)
    agents = 1 if method == "single" else AGENTS[robot]
    qd = QD[(robot, method)] * jitter
    maxfit = MAXFIT[method] * jitter
    cov = qd / 400
    # single degrades fastest under leg dysfunction (multiplier 0 is the strongest)
    leg_keep = {"single": (0.2, 0.5), "naive": (0.6, 0.8), "mixme": (0.7, 0.9)}[method]
    gen = {"gravity": [0.7 * maxfit, maxfit, 0.8 * maxfit],
           "leg": [leg_keep[0] * maxfit, leg_keep[1] * maxfit, maxfit]}
    return dict(agents=agents, qd=qd, coverage=cov, max_fitness=maxfit, generalisation=gen)


def make_toy(results):
    root = os.path.join(results, "toy")
    write_plan(root, "toy", list(AGENTS), ["single", "naive", "mixme"], [1, 2, 3])
    for robot in AGENTS:
        for method in ("single", "naive", "mixme"):
            for seed in (1, 2, 3):
                if (robot, method, seed) in PENDING:
                    continue
                write_unit(root, robot, method, seed, **toy_values(robot, method, seed))
    # a unit being recorded right now: the driver builds seed<k>.tmp-<pid>, then renames it
    recording = os.path.join(root, "ant", "mixme", "seed3.tmp-4242")
    os.makedirs(recording, exist_ok=True)
    with open(os.path.join(recording, "summary.json"), "w") as f:
        f.write("{half written")
    # started but unfinished: config and metrics, no summary.json
    started = os.path.join(root, "walker2d", "naive", "seed3")
    os.makedirs(started, exist_ok=True)
    with open(os.path.join(started, "metrics.csv"), "w") as f:
        f.write(",".join(COLUMNS) + "\n")
    return root


def make_toy_policy(results):
    root = os.path.join(results, "toy-policy")
    sizes = [16, 64]
    write_plan(root, "toy-policy", ["ant"], ["single", "mixme"], [1, 2],
               variants=[f"h{h}" for h in sizes], generalisation=False)
    for method in ("single", "mixme"):
        for h in sizes:
            for seed in (1, 2):
                qd = (150 if method == "mixme" else 100 + h / 4) * (1 + 0.01 * seed)
                write_unit(root, "ant", method, seed, variant=f"h{h}", hidden=h,
                           agents=4 if method == "mixme" else 1, qd=qd, plan="toy-policy")
    return root


# A gradient study (studies/pga-cpu-scale.yaml's shape): Mix-ME and the three PGA methods.
PGA_METHODS = ["mixme", "pga-mixme", "pga-naive", "pga-single"]


def write_pga_plan(root, robots, seeds, name="toy-pga"):
    """plan.yaml and units.json of a gradient plan: robots x PGA_METHODS x seeds, corrected
    metrics, no generalisation."""
    os.makedirs(root, exist_ok=True)
    plan = {"name": name, "description": f"synthetic gradient study {name}", "robots": robots,
            "methods": PGA_METHODS, "seeds": list(seeds),
            "base": "../configs/paper/{robot}-mixme.yaml", "set": {"checkpoint_every": 10},
            "budget": {r: {"iterations": ITERATIONS, "batch_size": BATCH,
                           "episode_length": EPISODE} for r in robots},
            "correction": {"episodes": 8, "max_step_share": 0.45}}
    write_plan_files(root, plan, header="# a synthetic gradient study\n# Estimated cost: about "
                                        "1 core-hour\n")


def write_pga_unit(root, robot, method, seed, qd, raw, max_fitness, corrected_max,
                   core=(100.0, 0.0, 10.0), agents=None, plan="toy-pga", extra_columns=None):
    """A finished unit of a gradient study with the given final values; core = core-seconds
    of (training, generalisation, corrected metrics)."""
    agents = agents if agents is not None else 1 if method == "pga-single" else 3
    cells = int(CELLS * 0.5)
    corrected = {"episodes": 8, "qd_score": 0.8 * qd, "qd_score_raw": 0.8 * raw,
                 "coverage": 0.4, "max_fitness": corrected_max, "num_elites": cells,
                 "core_seconds": core[2]}
    extra = {"qd_score_raw": raw, "num_elites": cells, "mean_fitness": raw / cells,
             "reset_states": "per_episode", "corrected": corrected,
             "core_seconds": {"train": core[0], "generalise": core[1], "correct": core[2]},
             "wall_seconds": {"train": core[0] / 2, "generalise": core[1] / 2,
                              "correct": core[2] / 2}}
    return write_unit(root, robot, method, seed, agents=agents, qd=qd, coverage=0.5,
                      max_fitness=max_fitness, plan=plan, summary_extra=extra,
                      extra_columns=extra_columns)


def main(out):
    results = os.path.join(out, "results")
    return make_toy(results), make_toy_policy(results)


if __name__ == "__main__":
    print("\n".join(main(sys.argv[1])))
