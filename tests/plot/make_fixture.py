#!/usr/bin/python3
"""Writes synthetic run folders that follow docs/FORMATS.md, for the plotting tests.

    /usr/bin/python3 tests/plot/make_fixture.py OUT_DIR

Makes OUT_DIR/<task>-<method>-h<hidden>-s<seed>/ for a small grid of tasks, methods, seeds and
hidden sizes, plus generalisation CSVs. The numbers are smooth synthetic curves chosen so the
tests can predict what the figures must show (e.g. mixme > naive > single in QD score).
"""

import os
import sys

import h5py
import numpy as np
import yaml

# task -> (descriptor dim, archive type, agents of the multi-agent methods)
TASKS = {"hopper": (1, "cvt", 3), "walker2d": (2, "grid", 2), "ant": (4, "cvt", 4)}
METHODS = {"single": 1.0, "naive": 1.2, "mixme": 1.5}  # QD score scale
SEEDS = (1, 2)
ITERATIONS = 12
BATCH = 16
EPISODE = 50
CELLS = 64
GRID_BINS = 8
GENERALISATION_MULTIPLIERS = (0.25, 0.75, 1.25, 1.75)
COLUMNS = ("iteration,evaluations,env_steps,wall_time,qd_score,qd_score_raw,coverage,"
           "max_fitness,mean_fitness,num_elites,emitted_mutation,emitted_isoline,"
           "emitted_crossover,added_mutation,added_isoline,added_crossover,added_total")


def write_run(folder, task, method, seed, hidden, rng):
    dim, archive_type, agents = TASKS[task]
    num_agents = 1 if method == "single" else agents
    os.makedirs(folder, exist_ok=True)
    # the shape of the resolved config `mixme train` writes (docs/FORMATS.md)
    config = {"env": task, "task": "", "method": method, "partition": "", "seed": seed,
              "iterations": ITERATIONS, "batch_size": BATCH,
              "archive": {"type": archive_type, "cells": CELLS, "low": [0.0], "high": [1.0]},
              "episode_length": EPISODE, "policy": {"hidden": [hidden, hidden]}}
    text = yaml.safe_dump(config, sort_keys=False)
    with open(os.path.join(folder, "config.yaml"), "w") as f:
        f.write(text)
    scale = METHODS[method] * (1.0 + 0.1 * np.log2(hidden / 16.0)) * (1 + 0.05 * seed)
    rows = [COLUMNS]
    env_steps = 0
    for it in range(ITERATIONS + 1):
        evaluations = BATCH * (it + 1)
        # episodes end early at random, so env steps differ between seeds
        env_steps += int(BATCH * EPISODE * rng.uniform(0.6, 1.0))
        progress = 1.0 - np.exp(-0.3 * (it + 1))
        coverage = 0.8 * progress * min(1.0, 0.6 + 0.2 * METHODS[method])
        elites = int(round(coverage * CELLS))
        max_fit = 100 * scale * progress
        qd = elites * max_fit * 0.6 + elites * 10
        rows.append(",".join(str(v) for v in (
            it, evaluations, env_steps, 0.1 * it, qd, qd - elites * 10, coverage, max_fit,
            max_fit * 0.6, elites, BATCH // 3, BATCH // 3, BATCH - 2 * (BATCH // 3), 1, 1, 1,
            3)))
    with open(os.path.join(folder, "metrics.csv"), "w") as f:
        f.write("\n".join(rows) + "\n")
    with open(os.path.join(folder, "status"), "w") as f:
        f.write("finished\n")

    if archive_type == "grid":
        axes = [(np.arange(GRID_BINS) + 0.5) / GRID_BINS] * dim
        centroids = np.array(np.meshgrid(*axes, indexing="ij")).reshape(dim, -1).T
    else:
        centroids = rng.uniform(0, 1, size=(CELLS, dim))
    cells = len(centroids)
    filled = rng.uniform(size=cells) < 0.7
    filled[0] = True
    fitness = np.where(filled, 50 * scale * (1 + centroids.sum(axis=1)), np.nan)
    descriptors = np.where(filled[:, None],
                           np.clip(centroids + rng.normal(0, 0.01, centroids.shape), 0, 1),
                           np.nan)
    sizes = [10 + 3 * i for i in range(num_agents)]
    with h5py.File(os.path.join(folder, "checkpoint.h5"), "w") as f:
        f.attrs["format"] = "mixme-checkpoint"
        f.attrs["version"] = 1
        f.attrs["config"] = text
        f.attrs["iteration"] = np.uint64(ITERATIONS)
        f.attrs["seed"] = np.uint64(seed)
        f.attrs["evaluations"] = np.uint64(BATCH * (ITERATIONS + 1))
        f.attrs["env_steps"] = np.uint64(env_steps)
        f.attrs["wall_time"] = 0.1 * ITERATIONS
        f.attrs["qd_offset"] = 10.0
        f.attrs["archive_type"] = archive_type
        f.attrs["agent_sizes"] = np.array(sizes, dtype=np.uint64)
        f["centroids"] = centroids
        f["filled"] = filled.astype(np.uint8)
        f["fitness"] = fitness
        f["descriptors"] = descriptors
        group = f.create_group("agents")
        for i, p in enumerate(sizes):
            group[str(i)] = np.where(filled[:, None], rng.normal(size=(cells, p)), 0) \
                .astype(np.float32)
    # as `mixme generalise` writes them: <run>/generalise_<perturbation>.csv
    for pert in ("gravity", "leg"):
        with open(os.path.join(folder, f"generalise_{pert}.csv"), "w") as f:
            f.write("perturbation,multiplier,max_median_fitness,best_cell,best_archived_fitness,"
                    "mean_median,median_median,num_elites,episodes,diverged\n")
            for m in GENERALISATION_MULTIPLIERS:
                value = 100 * scale * np.exp(-abs(m - 1.0) * (1.5 if pert == "leg" else 1.0))
                f.write(f"{pert},{m},{value},0,{value},{value / 2},{value / 2},{cells},10,0\n")


def main(out):
    rng = np.random.default_rng(7)
    for task in TASKS:
        for method in METHODS:
            for seed in SEEDS:
                for hidden in ((16, 64) if task == "hopper" else (64,)):
                    write_run(os.path.join(out, f"{task}-{method}-h{hidden}-s{seed}"), task,
                              method, seed, hidden, rng)


if __name__ == "__main__":
    main(sys.argv[1])
