"""The robots as multi-agent environments with PettingZoo's parallel API (the API MaMuJoCo
uses), stepped by the engine's own step rules: a team driven through Env.step with
TeamPolicy gets the same return and descriptor as the engine's evaluation of that team
from the same initial state."""

from __future__ import annotations

import secrets as _secrets
from typing import Optional as _Optional

import numpy as _np

from . import _check
from ._core import ext as _ext
from .spaces import Box

__all__ = ["Env", "TeamPolicy", "make_env", "robot_names", "partitions", "integrator_names",
           "descriptor_names", "reward_names"]


def robot_names() -> list:
    """The robots make_env, Evaluator and the `env` config key accept: the five MaMuJoCo
    robots (ant, halfcheetah, hopper, walker2d, humanoid) and the many-agent robots sized by
    their partition (manyagent_swimmer, manyagent_ant); `mixme envs` lists the same."""
    return list(_ext.robot_names())


def partitions(robot: str) -> tuple:
    """(partition names, default partition) of a robot."""
    names, default = _ext.partitions(_check.string("robot", robot))
    return list(names), default


def integrator_names() -> list:
    """The physics integrators the `integrator=` options and the config key robot.integrator
    accept: default (the model file's), euler (semi-implicit, as Brax), rk4, implicit."""
    return list(_ext.integrator_names())


def descriptor_names() -> list:
    """The descriptors the `descriptor=` options and the config key descriptor accept, from
    the engine's descriptor table: feet_contact (the default), final_xy, ..."""
    return list(_ext.descriptor_names())


def reward_names() -> list:
    """The rewards the `reward=` options and the config key reward accept, from the engine's
    reward table: forward (the default), omni."""
    return list(_ext.reward_names())


def _particle_env(**options):
    from .particles import ParticleEnv
    return ParticleEnv(**options)


def robot_task(robot_argument: str, robot, partition, episode_length, gravity, leg_strength,
               contact_forces, single_agent, descriptor, reward, integrator) -> dict:
    """The robot task arguments of Env and Evaluator, checked, as the dict the engine reads
    (robot_task_from_python in the bindings); robot_argument names the robot's argument."""
    _check.string(robot_argument, robot)
    if partition is not None:
        _check.string("partition", partition)
    return {
        "robot": robot, "partition": partition or "", "single_agent": bool(single_agent),
        "episode_length": _check.integer("episode_length", episode_length, 1, _check.INT32_MAX),
        "gravity": _check.real("gravity", gravity, low=0.0),
        "leg_strength": _check.real("leg_strength", leg_strength, low=0.0),
        "contact_forces": bool(contact_forces),
        "descriptor": _check.string("descriptor", descriptor),
        "reward": _check.string("reward", reward),
        "integrator": _check.string("integrator", integrator),
    }


class Env:
    """One robot, split into agents by a partition (MaMuJoCo's obsk factorisation).

    PettingZoo parallel API: possible_agents, agents, observation_space(agent),
    action_space(agent), reset(seed, options) -> (observations, infos), step(actions) ->
    (observations, rewards, terminations, truncations, infos), state(), state_space.
    Observations and actions are float64 numpy arrays; the reward is the team's shared reward.
    Options (make_env's): partition, episode_length, gravity, leg_strength, contact_forces,
    single_agent, descriptor, reward, integrator; Run.make_env() passes a run's own.

    reset(seed=s) starts from the state the engine's evaluation seeded s gives team 0 of
    iteration 0; options={"iteration": i, "index": k} picks team k of iteration i (with
    `episodes` K per evaluation, episode e of team b is index b*K+e), and
    options={"cell": c, "episode": e} the re-evaluation episode `mixme eval` / Run.evaluate
    runs for archive cell c. reset() without a seed continues the current stream.
    """

    metadata = {"name": "mixme_v0", "render_modes": [], "is_parallelizable": True}
    render_mode = None

    def __init__(self, robot: str, partition: _Optional[str] = None, episode_length: int = 300,
                 gravity: float = 1.0, leg_strength: float = 1.0, contact_forces: bool = False,
                 single_agent: bool = False, descriptor: str = "feet_contact",
                 reward: str = "forward", integrator: str = "default"):
        task = robot_task("robot", robot, partition, episode_length, gravity, leg_strength,
                          contact_forces, single_agent, descriptor, reward, integrator)
        gravity, leg_strength = task["gravity"], task["leg_strength"]
        self._core = _ext.EnvCore(task)
        self.robot = self._core.robot
        self.partition = self._core.partition
        self.episode_length = self._core.episode_length
        self.gravity = gravity
        self.leg_strength = leg_strength
        self.contact_forces = bool(contact_forces)
        self.single_agent = bool(single_agent)
        self.possible_agents = list(self._core.agents)
        self.agents: list = []
        self.term_names = list(self._core.term_names)
        self.num_feet = int(self._core.num_feet)
        self.descriptor_kind = str(descriptor)
        self.reward_kind = str(reward)
        self.integrator = str(integrator)
        self.descriptor_names = list(self._core.descriptor_names)
        self.descriptor_bounds = tuple(list(b) for b in self._core.descriptor_bounds)
        self.dt = float(self._core.dt)
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self.observation_spaces = {}
        self.action_spaces = {}
        for i, agent in enumerate(self.possible_agents):
            clip = _np.asarray(self._core.observation_clip(i), dtype=_np.float64)
            self.observation_spaces[agent] = Box(-clip, clip, shape=clip.shape, dtype=_np.float64)
            low, high = self._core.action_bounds(i)
            self.action_spaces[agent] = Box(_np.asarray(low), _np.asarray(high),
                                            shape=(len(low),), dtype=_np.float64)
        n = self._core.state_size
        self.state_space = Box(-_np.inf, _np.inf, shape=(n,), dtype=_np.float64)

    def __repr__(self):
        return (f"mixme.Env({self.robot!r}, partition={self.partition!r}, "
                f"agents={len(self.possible_agents)}, episode_length={self.episode_length})")

    @property
    def num_agents(self) -> int:
        return len(self.agents)

    @property
    def max_num_agents(self) -> int:
        return len(self.possible_agents)

    def _agent_index(self, agent) -> int:
        if agent not in self._index:
            raise ValueError(f"unknown agent {agent!r} (valid: {', '.join(self.possible_agents)})")
        return self._index[agent]

    def observation_space(self, agent) -> Box:
        """The Box of an agent's observations: float64, its length the agent's observation
        size, bounded by the engine's clip of each source (infinite where none); ValueError
        for an unknown agent."""
        self._agent_index(agent)
        return self.observation_spaces[agent]

    def action_space(self, agent) -> Box:
        """The Box of an agent's actions: float64, one entry per actuator it drives, bounded
        by the actuators' ctrlrange ([-1, 1] for an unlimited one); ValueError for an unknown
        agent."""
        self._agent_index(agent)
        return self.action_spaces[agent]

    def _observations(self) -> dict:
        return {a: self._core.observe(i) for i, a in enumerate(self.possible_agents)}

    def reset(self, seed: _Optional[int] = None, options: _Optional[dict] = None):
        """Starts an episode; returns (observations, infos), dicts keyed by agent (infos are
        empty dicts).

        seed (an integer in [0, 2**64 - 1]) picks the engine's initial state: the state the
        evaluation of a run seeded `seed` gives team 0 of iteration 0. options={"iteration":
        i, "index": k} picks team k of iteration i instead (with K episodes per evaluation,
        episode e of team b is index b*K + e), options={"cell": c, "episode": e} the
        re-evaluation episode `mixme eval` and Run.evaluate run for archive cell c (options
        without a seed use seed 0). reset() with neither continues the current stream (a
        fresh random stream before the first seeded reset)."""
        options = dict(options or {})
        if seed is not None or options:
            seed = 0 if seed is None else _check.integer("seed", seed)
            if "cell" in options:
                unknown = set(options) - {"cell", "episode"}
                keys = ("cell", "episode")
                evaluation = True
            else:
                unknown = set(options) - {"iteration", "index"}
                keys = ("iteration", "index")
                evaluation = False
            if unknown:
                raise ValueError(f"unknown reset option(s) {', '.join(sorted(map(str, unknown)))} "
                                 f"(valid: iteration, index; or cell, episode)")
            first, second = (_check.integer(f"options[{k!r}]", options.get(k, 0)) for k in keys)
            self._core.reset(seed, first, second, evaluation)
        elif not self._core.started:
            self._core.reset(_secrets.randbits(63), 0, 0, False)
        else:
            self._core.reset_continue()
        self.agents = list(self.possible_agents)
        infos = {a: {} for a in self.agents}
        return self._observations(), infos

    def step(self, actions: dict):
        """Applies one action per agent (a dict agent -> array of the agent's action_space
        shape; values are clipped to the ctrlrange by the engine) for one control step.

        Returns (observations, rewards, terminations, truncations, infos), dicts keyed by
        agent. Every agent gets the shared team reward. terminations: the robot became
        unhealthy (or the simulation diverged, infos[a]["diverged"]); truncations: the
        episode reached episode_length steps. infos[a] holds "feet_contact" (bool per foot,
        this step), "reward_terms" (this step's reward terms by name), "diverged" and "step";
        on the episode's last step also "episode": {"return", "length", "descriptor",
        "reward_terms"}, and env.agents becomes []. RuntimeError before reset() or after the
        episode ended; ValueError / TypeError for missing, unknown or malformed actions."""
        if not self._core.started:
            raise RuntimeError("step() before reset(): call env.reset(seed=...) first")
        if self._core.done:
            raise RuntimeError("step() after the episode ended (terminated or truncated); "
                               "call env.reset() first")
        if not isinstance(actions, dict):
            raise TypeError(f"actions must be a dict agent -> action array, got "
                            f"{type(actions).__name__}")
        missing = [a for a in self.possible_agents if a not in actions]
        if missing:
            raise ValueError(f"actions lack agent(s) {', '.join(missing)} "
                             f"(agents: {', '.join(self.possible_agents)})")
        unknown = [str(a) for a in actions if a not in self._index]
        if unknown:
            raise ValueError(f"unknown agent(s) {', '.join(unknown)} in actions "
                             f"(valid: {', '.join(self.possible_agents)})")
        arrays = []
        for agent in self.possible_agents:
            a = _np.asarray(actions[agent])
            if a.dtype.kind not in "fiu":
                raise TypeError(f"action of {agent} must hold numbers, got dtype {a.dtype}")
            shape = self.action_spaces[agent].shape
            if a.shape != shape:
                raise ValueError(f"action of {agent} has shape {a.shape} but must be {shape}")
            arrays.append(_np.ascontiguousarray(a, dtype=_np.float64))
        reward, terminated, truncated, diverged, feet, terms = self._core.step(arrays)
        observations = self._observations()
        terms_dict = dict(zip(self.term_names, terms.tolist()))
        info = {"feet_contact": feet, "reward_terms": terms_dict, "diverged": bool(diverged),
                "step": self._core.steps}
        if terminated or truncated:
            info["episode"] = {"return": self.episode_return, "length": self._core.steps,
                               "descriptor": self.descriptor(),
                               "reward_terms": dict(zip(self.term_names,
                                                        self._core.episode_terms().tolist()))}
        agents = self.agents
        rewards = {a: float(reward) for a in agents}
        terminations = {a: bool(terminated) for a in agents}
        truncations = {a: bool(truncated) for a in agents}
        infos = {a: dict(info) for a in agents}
        if terminated or truncated:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def state(self) -> _np.ndarray:
        """The full (single-agent, Gymnasium v5) observation of the current state."""
        return self._core.state()

    @property
    def steps(self) -> int:
        """Control steps taken in this episode."""
        return self._core.steps

    @property
    def episode_return(self) -> float:
        """The engine's fitness of this episode so far: the summed reward (NaN once the
        simulation diverged)."""
        return self._core.episode_return

    def descriptor(self) -> _np.ndarray:
        """The episode's descriptor so far, as the engine computes it for the configured
        descriptor (descriptor_kind; entries named by descriptor_names, within
        descriptor_bounds): feet_contact = the fraction of the steps taken in which each foot
        touched the floor; final_xy = the torso's current x-y position (clipped to
        [-30, 30]), which at the episode's end is its final position."""
        return self._core.descriptor()

    def agent_sizes(self, hidden=(64, 64)) -> list:
        """Genes of each agent's MLP with these hidden layers (a team is their concatenation)."""
        return list(self._core.layout(_check.hidden_layers(hidden)))

    def policy(self, genes, hidden=(64, 64)) -> "TeamPolicy":
        """The team policy of genes (float32 [n_genes]), as the engine runs it."""
        return TeamPolicy(self, genes, hidden)

    def render(self):
        raise NotImplementedError("use `mixme render --run DIR` for videos of an elite")

    def close(self):
        pass


class TeamPolicy:
    """A team's per-agent MLPs (genes: float32 [n_genes], the layout of docs/FORMATS.md):
    policy(observations) -> actions, dicts keyed by agent, equal bit for bit to the actions
    the engine computes from the same observations."""

    def __init__(self, env: Env, genes, hidden=(64, 64)):
        if not isinstance(env, Env):
            raise TypeError(f"env must be a mixme.Env, got {type(env).__name__}")
        self.env = env
        self.hidden = tuple(_check.hidden_layers(hidden))
        self._core = _ext.PolicyCore(env._core, genes, list(self.hidden))

    def __call__(self, observations: dict) -> dict:
        """actions = policy(observations): each agent's MLP on its observation (converted to
        float32 as the engine does); a dict agent -> float64 action array."""
        agents = self.env.possible_agents
        missing = [a for a in agents if a not in observations]
        if missing:
            raise ValueError(f"observations lack agent(s) {', '.join(missing)}")
        actions = self._core.act([observations[a] for a in agents])
        return dict(zip(agents, actions))

    def episode(self, seed: int = 0, options: _Optional[dict] = None) -> dict:
        """Runs one episode of env with this policy: {"return", "length", "descriptor"}."""
        obs, _ = self.env.reset(seed=seed, options=options)
        while self.env.agents:
            obs, _, _, _, infos = self.env.step(self(obs))
        return next(iter(infos.values()))["episode"]


def make_env(robot: str, partition: _Optional[str] = None,
             episode_length: _Optional[int] = None, gravity: float = 1.0,
             leg_strength: float = 1.0, contact_forces: bool = False, single_agent: bool = False,
             descriptor: str = "feet_contact", reward: str = "forward",
             integrator: str = "default", *, agents: int = 3, actions: str = "continuous",
             local_ratio: float = 0.5):
    """A robot as a PettingZoo-style parallel environment (see Env). gravity and leg_strength
    multiply gravity and the dysfunction leg's gears (the generalisation study); descriptor
    (descriptor_names(): feet_contact | final_xy), reward (reward_names(): forward | omni) and
    integrator (integrator_names(): default | euler | rk4 | implicit) are the config keys
    descriptor, reward and robot.integrator. With single_agent, partition only sizes a many-agent
    robot's body.
    episode_length defaults to 300 (robots) or 25 (simple_spread).

    make_env("simple_spread", agents=N, actions="continuous" | "discrete", local_ratio=0.5)
    gives the particle world instead (mixme.particles.ParticleEnv, docs/TASKS.md)."""
    if robot == "simple_spread":
        return _particle_env(agents=agents, actions=actions, local_ratio=local_ratio,
                             episode_length=25 if episode_length is None else episode_length)
    if episode_length is None:
        episode_length = 300
    return Env(robot, partition=partition, episode_length=episode_length, gravity=gravity,
               leg_strength=leg_strength, contact_forces=contact_forces,
               single_agent=single_agent, descriptor=descriptor, reward=reward,
               integrator=integrator)
