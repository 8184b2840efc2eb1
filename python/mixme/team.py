"""Teams of MLP policies run in any PettingZoo-style parallel environment (reset/step with dicts
keyed by agent name), scored for MAP-Elites: the engine's MLP forward pass, batched over the
environments you create."""

from __future__ import annotations

import dataclasses as _dataclasses
import math as _math
from typing import Any as _Any, Callable as _Callable, Optional as _Optional

import numpy as _np

from . import _check
from ._core import ext as _ext
from .evaluation import Evaluation

__all__ = ["TeamEvaluator", "Trajectory"]


@_dataclasses.dataclass
class Trajectory:
    """One episode of one team, as the descriptor (and fitness) functions see it.

    observations: the observation dicts, the reset's first (length + 1 of them); actions,
    rewards (the per-agent reward dicts), infos: one per step; team_rewards: float64
    [length], the team reward of each step; env: the environment instance (still at the
    episode's end); team: the team's index in the evaluated batch; terminated: the episode
    ended by the environment (not by episode_length)."""
    observations: list
    actions: list
    rewards: list
    infos: list
    team_rewards: _np.ndarray
    env: _Any
    team: int
    terminated: bool

    @property
    def length(self) -> int:
        return len(self.actions)

    @property
    def total_reward(self) -> float:
        """The sum of the team rewards (summed in step order)."""
        total = 0.0
        for r in self.team_rewards.tolist():
            total += r
        return total


def _team_reward(kind, rewards: dict) -> float:
    if callable(kind):
        return float(kind(rewards))
    values = [float(v) for v in rewards.values()]
    if not values:
        return 0.0
    if kind == "sum":
        return _math.fsum(values)
    if kind == "first":
        return values[0]
    # "mean": exact when the agents share the reward (every value equal)
    first = values[0]
    if all(v == first for v in values):
        return first
    return _math.fsum(values) / len(values)


def _default_reset(env, seed: int, iteration: int, index: int):
    """env.reset(seed=s) with s drawn from (seed, iteration, index) by numpy's SeedSequence."""
    s = int(_np.random.SeedSequence([seed, iteration, index]).generate_state(1, _np.uint32)[0])
    return env.reset(seed=s)


class TeamEvaluator:
    """Scores teams of per-agent MLPs in PettingZoo-style parallel environments.

    ev = mixme.TeamEvaluator(make_env, num_envs=8, hidden=(64, 64),
                             descriptor=lambda trajectory: ...)   # -> D numbers
    algo = mixme.MapElites.for_problem(**ev.genome, ranges=[(0, 1), (0, 1)])
    algo.run(evaluator=ev)   # or: algo.tell(ev.evaluate(algo.ask(), seed=algo.seed,
                             #                              iteration=algo.next_iteration))

    envs: a list of environment instances, or a factory (called num_envs times). Every
    environment must have the same agents (env.possible_agents, in that order) with Box-like
    observation_space(agent) / action_space(agent) (shape; action low/high). Each team plays
    one episode in one environment; the environments run in lockstep, one call into the
    engine per agent and step for all of them. An agent's MLP maps its observation
    (flattened, converted to float32 as the engine does) to its action: tanh onto the action
    space's [low, high] (-1 / +1 where a bound is infinite), exactly the engine's forward pass.
    single_agent=True: one MLP from all observations (concatenated in agent order; zeros for
    an agent that has left) to all actions (split in agent order), the SA-ME baseline of
    method "single".

    fitness: the sum over the episode of the team reward, which team_reward makes of each
    step's reward dict: "mean" (default; exact for a shared reward), "sum", "first" or a
    function of the dict; or fitness=f(trajectory) instead. descriptor=f(trajectory) -> D
    numbers (required). An episode ends when every agent is terminated or truncated (or
    env.agents is empty) or after episode_length steps (None: the environment decides).
    reset(env, seed, iteration, index) starts an episode (default: env.reset(seed=s), s drawn
    from the three by numpy's SeedSequence), so results do not depend on which environment ran
    a team or on num_envs. With episodes K > 1 each team plays K episodes (episode e of team b
    has index b*K + e, as in the engine) and, as the engine does, its fitness and descriptor
    are the means (sums in episode order divided by K) and its length the total steps // K."""

    def __init__(self, envs, descriptor: _Callable[[Trajectory], _Any], hidden=(64, 64),
                 num_envs: int = 8, episode_length: _Optional[int] = None,
                 team_reward="mean", fitness: _Optional[_Callable[[Trajectory], float]] = None,
                 single_agent: bool = False, reset: _Optional[_Callable] = None,
                 episodes: int = 1):
        if callable(envs) and not isinstance(envs, (list, tuple)):
            num_envs = _check.integer("num_envs", num_envs, 1, _check.INT32_MAX)
            envs = [envs() for _ in range(num_envs)]
        else:
            envs = list(envs)
        if not envs:
            raise ValueError("envs must hold at least one environment (or be a factory)")
        if not callable(descriptor):
            raise TypeError("descriptor must be a function of a Trajectory returning the "
                            "descriptor (D numbers)")
        if fitness is not None and not callable(fitness):
            raise TypeError("fitness must be a function of a Trajectory, or None")
        if not callable(team_reward) and team_reward not in ("mean", "sum", "first"):
            raise ValueError(f"team_reward must be 'mean', 'sum', 'first' or a function of the "
                             f"rewards dict, got {team_reward!r}")
        self.envs = envs
        self.descriptor_fn = descriptor
        self.fitness_fn = fitness
        self.team_reward = team_reward
        self.hidden = tuple(_check.hidden_layers(hidden))
        self.episode_length = (None if episode_length is None else
                               _check.integer("episode_length", episode_length, 1,
                                              _check.INT32_MAX))
        self.single_agent = bool(single_agent)
        self.episodes = _check.integer("episodes", episodes, 1, _check.INT32_MAX)
        if reset is not None and not callable(reset):
            raise TypeError("reset must be a function (env, seed, iteration, index) -> "
                            "(observations, infos), or None")
        self.reset_fn = reset or _default_reset
        first = envs[0]
        self.agents = list(first.possible_agents)
        for i, env in enumerate(envs[1:], 1):
            if list(env.possible_agents) != self.agents:
                raise ValueError(f"envs[{i}] has agents {list(env.possible_agents)} but envs[0] "
                                 f"has {self.agents}")
        self.observation_sizes = [int(_np.prod(first.observation_space(a).shape))
                                  for a in self.agents]
        self.action_shapes = [tuple(first.action_space(a).shape) for a in self.agents]
        self.action_sizes = [int(_np.prod(s)) for s in self.action_shapes]
        lows, highs = [], []
        for a, n in zip(self.agents, self.action_sizes):
            space = first.action_space(a)
            lows.append(_np.broadcast_to(_np.asarray(space.low, dtype=float), (n,)).ravel()
                        if n else _np.zeros(0))
            highs.append(_np.broadcast_to(_np.asarray(space.high, dtype=float), (n,)).ravel()
                         if n else _np.zeros(0))
        if self.single_agent:
            obs, act = [sum(self.observation_sizes)], [sum(self.action_sizes)]
            low, high = [list(_np.concatenate(lows))], [list(_np.concatenate(highs))]
        else:
            obs, act = self.observation_sizes, self.action_sizes
            low, high = [list(x) for x in lows], [list(x) for x in highs]
        self._core = _ext.TeamMlpCore(obs, act, list(self.hidden), low, high, len(envs))
        self.agent_sizes = list(self._core.agent_sizes)
        self.n_genes = int(self._core.n_genes)

    def __repr__(self):
        return (f"mixme.TeamEvaluator(agents={self.agents}, envs={len(self.envs)}, "
                f"hidden={self.hidden}, n_genes={self.n_genes})")

    @property
    def genome(self) -> dict:
        """The genome's description for MapElites.for_problem: observation_sizes,
        action_sizes, hidden (per agent, in possible_agents order)."""
        return {"observation_sizes": list(self.observation_sizes),
                "action_sizes": list(self.action_sizes), "hidden": self.hidden}

    def _obs_matrix(self, rows: list, agent: str, size: int) -> _np.ndarray:
        out = _np.zeros((len(rows), size))
        for r, obs in enumerate(rows):
            if agent in obs:
                out[r] = _np.asarray(obs[agent], dtype=_np.float64).ravel()
        return out

    def evaluate(self, genes, seed: int = 0, iteration: int = 0,
                 first_index: int = 0) -> Evaluation:
        """Plays `episodes` episodes per team (genes float32 [n_teams, n_genes]; episode e of
        team b starts with reset(env, seed, iteration, (first_index + b) * episodes + e), as
        the engine keys them) and returns an Evaluation (fitness,
        descriptors [n, D], lengths, env_steps; no reward terms), which tell() accepts.
        A team whose fitness or descriptor is not finite is kept as it is (tell() rejects
        it)."""
        seed = _check.integer("seed", seed)
        iteration = _check.integer("iteration", iteration)
        first_index = _check.integer("first_index", first_index)
        if not isinstance(genes, _np.ndarray) or genes.dtype != _np.float32:
            raise TypeError(f"genes must be a numpy float32 array, got "
                            f"{getattr(genes, 'dtype', type(genes).__name__)}")
        if genes.ndim != 2 or genes.shape[1] != self.n_genes:
            raise ValueError(f"genes has shape {genes.shape} but must be (n_teams, "
                             f"{self.n_genes}): a team of these MLPs has {self.n_genes} genes")
        n = genes.shape[0]
        k_episodes = self.episodes
        jobs = n * k_episodes  # job j: episode j % K of team j // K
        job_fitness = _np.full(jobs, _np.nan)
        job_descriptors: list = [None] * jobs
        job_lengths = _np.zeros(jobs, dtype=_np.int64)
        slots: list = [None] * len(self.envs)  # per env: the running episode's state
        next_job = 0

        def start(slot: int):
            nonlocal next_job
            j = next_job
            next_job += 1
            b = j // k_episodes
            env = self.envs[slot]
            self._core.set_team(slot, genes[b])
            out = self.reset_fn(env, seed, iteration, (first_index + b) * k_episodes
                                + j % k_episodes)
            obs = out[0] if isinstance(out, tuple) else out
            slots[slot] = {"job": j, "obs": obs, "traj": Trajectory(
                observations=[obs], actions=[], rewards=[], infos=[], team_rewards=None,
                env=env, team=b, terminated=False), "team_rewards": []}

        for slot in range(len(self.envs)):
            if next_job < jobs:
                start(slot)
        while any(s is not None for s in slots):
            active = [i for i, s in enumerate(slots) if s is not None]
            observations = [slots[i]["obs"] for i in active]
            actions = [dict() for _ in active]
            if self.single_agent:
                x = _np.concatenate([self._obs_matrix(observations, a, size)
                                     for a, size in zip(self.agents, self.observation_sizes)],
                                    axis=1)
                y = self._core.act(0, active, x)
                offsets = _np.cumsum([0] + self.action_sizes)
                for r, obs in enumerate(observations):
                    for k, a in enumerate(self.agents):
                        if a in obs:
                            actions[r][a] = y[r, offsets[k]:offsets[k + 1]].reshape(
                                self.action_shapes[k])
            else:
                for k, a in enumerate(self.agents):
                    rows = [r for r, obs in enumerate(observations) if a in obs]
                    if not rows:
                        continue
                    x = self._obs_matrix([observations[r] for r in rows], a,
                                         self.observation_sizes[k])
                    y = self._core.act(k, [active[r] for r in rows], x)
                    for j, r in enumerate(rows):
                        actions[r][a] = y[j].reshape(self.action_shapes[k])
            for r, slot in enumerate(active):
                state = slots[slot]
                env = self.envs[slot]
                obs, rewards, terminations, truncations, infos = env.step(actions[r])
                traj = state["traj"]
                traj.actions.append(actions[r])
                traj.rewards.append(rewards)
                traj.infos.append(infos)
                traj.observations.append(obs)
                state["team_rewards"].append(_team_reward(self.team_reward, rewards))
                state["obs"] = obs
                agents_left = getattr(env, "agents", None)
                keys = set(terminations) | set(truncations)
                ended = all(terminations.get(a, False) or truncations.get(a, False)
                            for a in keys) if keys else True
                if agents_left is not None and len(agents_left) == 0:
                    ended = True
                capped = (self.episode_length is not None
                          and len(traj.actions) >= self.episode_length)
                if ended or capped:
                    traj.terminated = bool(ended and any(terminations.get(a, False)
                                                         for a in terminations))
                    traj.team_rewards = _np.asarray(state["team_rewards"], dtype=_np.float64)
                    j = state["job"]
                    job_fitness[j] = (traj.total_reward if self.fitness_fn is None
                                      else float(self.fitness_fn(traj)))
                    job_descriptors[j] = _np.asarray(self.descriptor_fn(traj),
                                                     dtype=_np.float64).ravel()
                    job_lengths[j] = traj.length
                    slots[slot] = None
                    if next_job < jobs:
                        start(slot)
        dims = {d.shape[0] for d in job_descriptors}
        if len(dims) > 1:
            raise ValueError(f"descriptor returned arrays of different lengths {sorted(dims)}")
        dim = dims.pop() if dims else 0
        fitness = _np.zeros(n)
        descriptor_array = _np.zeros((n, dim))
        lengths = _np.zeros(n, dtype=_np.int32)
        for b in range(n):  # the engine's aggregation: sums in episode order, then / K
            f, d = 0.0, _np.zeros(dim)
            for e in range(k_episodes):
                f += job_fitness[b * k_episodes + e]
                d += job_descriptors[b * k_episodes + e]
            if k_episodes > 1:
                f /= k_episodes
                d /= k_episodes
            fitness[b] = f
            descriptor_array[b] = d
            lengths[b] = job_lengths[b * k_episodes:(b + 1) * k_episodes].sum() // k_episodes
        return Evaluation(fitness=fitness, descriptors=descriptor_array, lengths=lengths,
                          terms=_np.zeros((n, 0)), term_names=[],
                          env_steps=int(job_lengths.sum()))
