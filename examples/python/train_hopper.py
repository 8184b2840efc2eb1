#!/usr/bin/python3
"""Mix-ME on Hopper from Python: ask/tell MAP-Elites with a progress bar, the archive plotted
with matplotlib, and the best team replayed through the PettingZoo-style environment.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/train_hopper.py [--out DIR]

Writes archive.png into --out and prints the best team's return from the step loop next to
the engine's (they are equal).
"""

import argparse
import os
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import mixme  # noqa: E402


def progress_bar(total):
    """tqdm when installed (Debian: python3-tqdm), else a plain one-line bar."""
    try:
        from tqdm import tqdm
        return tqdm(total=total, unit="iter")
    except ImportError:
        class Bar:
            def __init__(self):
                self.n = 0

            def update(self, k=1):
                self.n += k
                done = int(30 * self.n / total)
                print(f"\r[{'#' * done}{'.' * (30 - done)}] {self.n}/{total}", end="", flush=True)

            def set_postfix(self, **kw):
                pass

            def close(self):
                print()
        return Bar()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", help="folder for archive.png (default: a new temporary one)")
    parser.add_argument("--iterations", type=int, default=30)
    parser.add_argument("--batch-size", type=int, default=64)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    if args.out is None:
        args.out = tempfile.mkdtemp(prefix="mixme-example-")
    os.makedirs(args.out, exist_ok=True)

    config = {
        "env": "hopper", "method": "mixme", "seed": args.seed, "iterations": args.iterations,
        "batch_size": args.batch_size, "episode_length": 100, "policy": {"hidden": [16, 16]},
        "iso_sigma": 0.001, "line_sigma": 0.1, "eta": 16,
        "archive": {"type": "cvt", "cells": 64, "cvt_samples": 5000},
    }
    algo = mixme.MapElites(config)
    bar = progress_bar(algo.iterations + 1)
    while not algo.done:
        genes = algo.ask()                 # float32 [batch, n_genes]
        result = algo.evaluate(genes)      # the engine; any Python evaluation works here too
        row = algo.tell(result.fitness, result.descriptors, result.lengths)
        bar.set_postfix(qd=f"{row['qd_score']:.4g}", cov=f"{row['coverage']:.2f}")
        bar.update()
    bar.close()

    archive = algo.archive
    fig, ax = plt.subplots(figsize=(6, 3.5))
    filled = archive.filled
    ax.scatter(archive.descriptors[filled, 0], archive.fitness[filled], s=12)
    ax.set_xlabel("foot contact fraction")
    ax.set_ylabel("fitness (return)")
    ax.set_title(f"Hopper archive: {archive.num_elites}/{archive.num_cells} cells")
    fig.tight_layout()
    figure = os.path.join(args.out, "archive.png")
    fig.savefig(figure, dpi=100)
    print(f"archive: {archive.num_elites} elites, max fitness "
          f"{np.nanmax(archive.fitness):.3f}; figure {figure}")

    # Replay the best team through the step loop and compare with the engine's evaluation of
    # it from the same initial state (seed, iteration 0, team 0).
    best = archive.team(archive.best_cell())
    hidden = tuple(config["policy"]["hidden"])
    env = mixme.make_env("hopper", episode_length=config["episode_length"])
    policy = env.policy(best, hidden=hidden)
    obs, _ = env.reset(seed=args.seed)
    total = 0.0
    while env.agents:
        obs, rewards, terminations, truncations, infos = env.step(policy(obs))
        total += rewards[env.possible_agents[0]]
    engine = mixme.Evaluator("hopper", hidden=hidden, episode_length=config["episode_length"])
    reference = engine.evaluate(best[None, :], seed=args.seed).fitness[0]
    print(f"best team: step-loop return {total!r}, engine return {reference!r}, "
          f"equal: {total == reference}")
    if total != reference:
        raise SystemExit("the step loop and the engine disagree")


if __name__ == "__main__":
    main()
