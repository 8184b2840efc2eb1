"""The particle world's simple_spread (docs/TASKS.md) as a PettingZoo-style parallel
environment, stepped by the engine's own SpreadWorld (PettingZoo MPE's core.py order): the
observations, rewards and positions are the engine's, bit for bit.

    env = mixme.make_env("simple_spread", agents=6)             # continuous actions
    env = mixme.make_env("simple_spread", agents=3, actions="discrete")
    obs, infos = env.reset(seed=1)
    obs, rewards, terminations, truncations, infos = env.step(
        {a: env.action_space(a).sample() for a in env.agents})
"""

from __future__ import annotations

import secrets as _secrets
from typing import Optional as _Optional

import numpy as _np

from . import _check
from ._core import ext as _ext
from .spaces import Box, Discrete

__all__ = ["ParticleEnv"]

_MIN_AGENTS, _MAX_AGENTS = 2, 48


class ParticleEnv:
    """simple_spread: N agents cover N landmarks without colliding (N = agents, 2..48).

    PettingZoo parallel API: possible_agents, agents, observation_space(agent),
    action_space(agent), reset(seed, options) -> (observations, infos), step(actions) ->
    (observations, rewards, terminations, truncations, infos), state().
    actions "continuous": each agent's action is 5 values in [0, 1] (the reference's
    continuous actions: force = 5 * (a[1] - a[2], a[3] - a[4]), clipped to the box);
    "discrete": an integer 0..4 (none, -x, +x, -y, +y). Rewards are the reference's
    per-agent rewards (global * (1 - local_ratio) + local * local_ratio); infos carry the team
    reward (their sum, the engine's fitness per step) and the colliding pairs. Episodes are
    truncated after episode_length steps (25, max_cycles); nothing terminates.

    reset(seed=s) draws the state the engine's evaluation seeded s gives team 0 of
    iteration 0; options={"iteration": i, "index": k} team k of iteration i, and
    options={"cell": c, "episode": e} the re-evaluation episode of archive cell c.
    """

    metadata = {"name": "mixme_simple_spread_v0", "render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, agents: int = 3, actions: str = "continuous", local_ratio: float = 0.5,
                 episode_length: int = 25):
        agents = _check.integer("agents", agents, _MIN_AGENTS, _MAX_AGENTS)
        self.episode_length = _check.integer("episode_length", episode_length, 1, 1_000_000)
        actions = _check.string("actions", actions)
        if actions not in ("continuous", "discrete"):
            raise ValueError(f"unknown actions '{actions}' (valid: continuous, discrete)")
        if isinstance(local_ratio, bool) or not isinstance(local_ratio, (int, float)) \
                or not (0.0 <= float(local_ratio) <= 1.0):
            raise ValueError(f"local_ratio must be a number in [0, 1], got {local_ratio!r}")
        self.actions = actions
        self.local_ratio = float(local_ratio)
        self._world = _ext.SpreadWorld(agents, self.local_ratio)
        self.possible_agents = [f"agent_{i}" for i in range(agents)]
        self.agents = []
        n_obs = self._world.observation_size
        self._obs_space = Box(-_np.inf, _np.inf, shape=(n_obs,), dtype=_np.float64)
        self._act_space = (Discrete(5) if actions == "discrete"
                           else Box(0.0, 1.0, shape=(5,), dtype=_np.float64))
        self.state_space = Box(-_np.inf, _np.inf, shape=(n_obs * agents,), dtype=_np.float64)
        self._steps = 0
        self._seed = None
        self._next_index = 0

    @property
    def num_agents(self) -> int:
        return len(self.possible_agents)

    def observation_space(self, agent: str):
        """Box of the agent's 4 + 2N + 4(N - 1) observations (18 for N = 3)."""
        self._index(agent)
        return self._obs_space

    def action_space(self, agent: str):
        """Box(0, 1, (5,)) for continuous actions, Discrete(5) for discrete ones."""
        self._index(agent)
        return self._act_space

    def _index(self, agent: str) -> int:
        try:
            return self.possible_agents.index(agent)
        except ValueError:
            raise KeyError(f"unknown agent {agent!r} (valid: {', '.join(self.possible_agents)})") \
                from None

    def _observations(self) -> dict:
        return {a: self._world.observe(i) for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: _Optional[int] = None, options: _Optional[dict] = None):
        """Draws a new initial state (see the class docstring); returns (observations, infos)."""
        options = dict(options or {})
        if seed is None:
            seed = self._seed if self._seed is not None else _secrets.randbits(63)
            options.setdefault("index", self._next_index)
        seed = _check.integer("seed", seed, 0, 2**64 - 1)
        if "cell" in options:
            iteration = _check.integer("cell", options.pop("cell"), 0, 2**63 - 1)
            index = _check.integer("episode", options.pop("episode", 0), 0, 2**63 - 1)
            evaluation = True
        else:
            iteration = _check.integer("iteration", options.pop("iteration", 0), 0, 2**64 - 1)
            index = _check.integer("index", options.pop("index", 0), 0, 2**64 - 1)
            evaluation = False
        if options:
            raise ValueError(f"unknown reset options {sorted(options)} "
                             "(valid: iteration, index, cell, episode)")
        self._world.reset(seed, iteration, index, evaluation)
        self._seed, self._next_index = seed, index + 1
        self._steps = 0
        self.agents = list(self.possible_agents)
        return self._observations(), {a: {} for a in self.agents}

    def step(self, actions: dict):
        """One step of every agent; returns (observations, rewards, terminations, truncations,
        infos). After episode_length steps every agent is truncated and agents is empty."""
        if not self.agents:
            raise RuntimeError("step() after the episode ended: call reset() first")
        missing = [a for a in self.possible_agents if a not in actions]
        if missing:
            raise KeyError(f"no action for {', '.join(missing)}")
        raw = _np.zeros((self.num_agents, 5))
        for i, a in enumerate(self.possible_agents):
            if self.actions == "discrete":
                k = _check.integer(f"action of {a}", int(actions[a]) if isinstance(
                    actions[a], _np.integer) else actions[a], 0, 4)
                raw[i, k] = 1.0  # the argmax of a one-hot vector is k
            else:
                v = _np.asarray(actions[a], dtype=_np.float64)
                if v.shape != (5,):
                    raise ValueError(f"action of {a} must have shape (5,), got {v.shape}")
                raw[i] = v
        self._world.step_actions(self.actions == "discrete", raw)
        self._steps += 1
        rewards = dict(zip(self.possible_agents, self._world.agent_rewards()))
        done = self._steps >= self.episode_length
        info = {"team_reward": self._world.team_reward(),
                "colliding_pairs": self._world.colliding_pairs()}
        observations = self._observations()
        terminations = {a: False for a in self.possible_agents}
        truncations = {a: done for a in self.possible_agents}
        infos = {a: dict(info) for a in self.possible_agents}
        if done:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self):
        """Every agent's observation, concatenated in agent order (single-agent ME's input)."""
        return _np.concatenate([self._world.observe(i) for i in range(self.num_agents)])

    def positions(self) -> dict:
        """Agent positions and velocities and landmark positions, [N x 2] arrays."""
        return {"agents": self._world.agent_pos(), "velocities": self._world.agent_vel(),
                "landmarks": self._world.landmark_pos()}

    def close(self):
        pass

    def render(self):
        return None
