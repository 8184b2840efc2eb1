"""Mix-ME on a problem of your own: a pure-Python PettingZoo-style environment (two point
masses that must meet at a target), evaluated by mixme.TeamEvaluator with the engine's MLPs,
saved as a run folder, loaded and continued.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/own_problem.py --out /tmp/points
"""

import argparse
import os
import tempfile

import numpy as np

import mixme


class Box:
    """The part of a Gymnasium Box that TeamEvaluator reads: shape, low, high."""

    def __init__(self, low, high, shape):
        self.shape = shape
        self.low = np.full(shape, low, dtype=np.float64)
        self.high = np.full(shape, high, dtype=np.float64)


class PointMeeting:
    """Two agents, each a point in [-1, 1]^2 moving by its action (a velocity in [-1, 1]^2,
    times 0.1 per step). Each observes its own position, the other's and the target; both get
    the shared reward -(distance of each point to the target, summed). PettingZoo's parallel
    API: reset(seed) -> (observations, infos); step(actions) -> (observations, rewards,
    terminations, truncations, infos), dicts keyed by agent."""

    possible_agents = ["agent_0", "agent_1"]

    def __init__(self, episode_length: int = 25):
        self.episode_length = episode_length
        self.agents = []

    def observation_space(self, agent):
        return Box(-1.0, 1.0, (6,))

    def action_space(self, agent):
        return Box(-1.0, 1.0, (2,))

    def _observations(self):
        return {a: np.concatenate([self.pos[i], self.pos[1 - i], self.target])
                for i, a in enumerate(self.possible_agents)}

    def reset(self, seed=None, options=None):
        rng = np.random.default_rng(seed)
        self.pos = rng.uniform(-1.0, 1.0, size=(2, 2))
        self.target = rng.uniform(-0.5, 0.5, size=2)
        self.steps = 0
        self.agents = list(self.possible_agents)
        return self._observations(), {a: {} for a in self.agents}

    def step(self, actions):
        for i, a in enumerate(self.possible_agents):
            self.pos[i] = np.clip(self.pos[i] + 0.1 * np.asarray(actions[a]), -1.0, 1.0)
        self.steps += 1
        reward = -float(np.linalg.norm(self.pos - self.target, axis=1).sum())
        done = self.steps >= self.episode_length
        agents = self.agents
        if done:
            self.agents = []
        return (self._observations(), {a: reward for a in agents},
                {a: False for a in agents}, {a: done for a in agents}, {a: {} for a in agents})


def final_position_of_agent_0(trajectory):
    """The descriptor: where agent 0 ended, in [-1, 1]^2."""
    return trajectory.observations[-1]["agent_0"][:2]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=None,
                        help="run folder to create (default: one in a temporary folder, removed "
                             "at the end)")
    parser.add_argument("--iterations", type=int, default=10)
    parser.add_argument("--batch-size", type=int, default=32)
    parser.add_argument("--envs", type=int, default=8, help="environments run at once")
    args = parser.parse_args()
    if args.out is not None:
        run(args, args.out)
    else:
        with tempfile.TemporaryDirectory(prefix="mixme-own-") as tmp:
            run(args, os.path.join(tmp, "run"))


def run(args, out: str):
    evaluator = mixme.TeamEvaluator(PointMeeting, num_envs=args.envs, hidden=(16, 16),
                                    descriptor=final_position_of_agent_0)
    algo = mixme.MapElites.for_problem(
        **evaluator.genome, ranges=[(-1, 1), (-1, 1)], archive="grid", grid_shape=[10, 10],
        qd_offset=150.0,                     # returns are >= -25 steps x 2 x 2.83 > -150
        method="mixme", seed=1, iterations=args.iterations, batch_size=args.batch_size,
        overrides={"iso_sigma": 0.01, "line_sigma": 0.1})
    half = args.iterations // 2
    while algo.iteration < half:
        row = algo.step(evaluator)           # ask, TeamEvaluator.evaluate, tell
    print(f"iteration {row['iteration']}: qd_score {row['qd_score']:.2f} coverage "
          f"{row['coverage']:.2f} max_fitness {row['max_fitness']:.3f}")
    algo.save(out)
    print(f"saved to {out}")

    again = mixme.MapElites.load(out)        # a new process could do the same
    again.run(evaluator=evaluator)
    algo.run(evaluator=evaluator)            # the uninterrupted run, for comparison
    again.save(out)
    same = (np.array_equal(again.archive.fitness, algo.archive.fitness, equal_nan=True)
            and np.array_equal(again.archive.genes, algo.archive.genes)
            and again.metrics.equals(algo.metrics))
    best = again.archive.to_dataframe().sort_values("fitness").iloc[-1]
    print(f"iteration {again.iteration}: {again.archive.num_elites} elites, best fitness "
          f"{best.fitness:.3f} in cell {int(best.cell)}")
    print(f"loaded and resumed run equals the uninterrupted one: {same}")


if __name__ == "__main__":
    main()
