#!/usr/bin/python3
"""mixme.Evaluator throughput against the engine's rate from `mixme bench` on the same batch.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_evaluator_bench.py \
        --mixme build/bin/mixme --robot hopper --rounds 5 --seconds 4

`mixme bench` column (c) evaluates 64 x threads random teams (seed 1, default partition) per
call on all threads, a new iteration each call; this script evaluates the same teams the same
way through mixme.Evaluator.evaluate (numpy in, numpy out, GIL released). The two alternate
in `rounds` rounds and each rate is the best of its rounds, so a burst of load from other
processes hurts one round, not the ratio. Rates are physics steps (mj_step) per second.
"""

import argparse
import os
import re
import subprocess
import time

import mixme

TEAMS_PER_THREAD = 64  # kTeamsPerThreadAllThreads in src/mixme/rollout/throughput.cc


def engine_rate(args) -> tuple:
    """(c) all/s and the frame skip from one `mixme bench` round."""
    cmd = [args.mixme, "bench", "--robot", args.robot, "--threads", str(args.threads),
           "--seconds", str(args.seconds), "--rounds", "1", "--episode-length",
           str(args.episode_length), "--hidden", *map(str, args.hidden)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()
    header, row = out[0].replace("b/a cpu", "b/a_cpu").replace("b/a0 cpu", "b/a0_cpu"), out[1]
    # Merge the two-word labels ("(c) all/s") so that header and row split alike.
    labels = re.sub(r"\((a0|a|b|c)\) ", r"(\1)_", header).split()
    values = dict(zip(labels, row.split()))
    return float(values["(c)_all/s"]), int(values["skip"])


def python_rate(ev, genes, frame_skip, seconds) -> float:
    """The engine's loop (rollout_rate in throughput.cc): a warm-up call, then iterations
    0, 1, 2, ... until `seconds` have passed; the same teams and initial states."""
    ev.evaluate(genes, seed=1, iteration=0)
    steps, iteration = 0, 0
    start = time.perf_counter()
    while True:
        steps += ev.evaluate(genes, seed=1, iteration=iteration).env_steps
        iteration += 1
        elapsed = time.perf_counter() - start
        if elapsed >= seconds:
            return steps * frame_skip / elapsed


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--mixme", default="build/bin/mixme", help="the mixme executable")
    parser.add_argument("--robot", default="hopper")
    parser.add_argument("--threads", type=int, default=0, help="0 = all cores")
    parser.add_argument("--seconds", type=float, default=4.0, help="per measurement and round")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--episode-length", type=int, default=300)
    parser.add_argument("--hidden", type=int, nargs="+", default=[64, 64])
    args = parser.parse_args()

    ev = mixme.Evaluator(args.robot, hidden=tuple(args.hidden), threads=args.threads,
                         episode_length=args.episode_length)
    genes = ev.initial_teams(TEAMS_PER_THREAD * ev.threads, seed=1)
    best_engine = best_python = 0.0
    for r in range(args.rounds):
        engine, skip = engine_rate(args)
        python = python_rate(ev, genes, skip, args.seconds)
        best_engine, best_python = max(best_engine, engine), max(best_python, python)
        print(f"round {r + 1}: engine (mixme bench (c)) {engine:.0f}/s, "
              f"mixme.Evaluator {python:.0f}/s", flush=True)
    load = os.getloadavg()
    print(f"{args.robot} ({ev.task_name}), {genes.shape[0]} teams x {ev.n_genes} genes, "
          f"{ev.threads} threads, episode_length {args.episode_length}, hidden {args.hidden}")
    print(f"best of {args.rounds} rounds: engine {best_engine:.0f} physics steps/s, "
          f"mixme.Evaluator {best_python:.0f}/s, ratio {best_python / best_engine:.3f}")
    print(f"load average {load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")


if __name__ == "__main__":
    main()
