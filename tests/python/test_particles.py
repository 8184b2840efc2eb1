"""mixme.make_env("simple_spread"): the particle world with PettingZoo's parallel API, checked
step by step against our numpy implementation of the reference (tests/particles/make_vectors.py)."""

import importlib.util
import os

import numpy as np
import pytest

import mixme

_VECTORS = os.path.join(os.path.dirname(__file__), "..", "particles", "make_vectors.py")
_spec = importlib.util.spec_from_file_location("make_vectors", _VECTORS)
ref = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ref)


def test_spaces_and_reset():
    env = mixme.make_env("simple_spread", agents=3)
    assert env.possible_agents == ["agent_0", "agent_1", "agent_2"]
    assert env.observation_space("agent_0").shape == (18,)
    assert env.action_space("agent_1").shape == (5,)
    assert env.episode_length == 25
    obs, infos = env.reset(seed=4)
    state = env.positions()
    assert np.all(np.abs(state["agents"]) <= 1) and np.all(np.abs(state["landmarks"]) <= 1)
    assert np.all(state["velocities"] == 0)
    again, _ = mixme.make_env("simple_spread", agents=3).reset(seed=4)
    for a in env.possible_agents:
        assert np.array_equal(obs[a], again[a])
    other, _ = env.reset(seed=4, options={"iteration": 1, "index": 2})
    assert not np.array_equal(other["agent_0"], obs["agent_0"])
    assert env.state().shape == (54,)
    discrete = mixme.make_env("simple_spread", agents=6, actions="discrete")
    assert discrete.action_space("agent_5").n == 5
    assert discrete.observation_space("agent_0").shape == (4 + 12 + 20,)


@pytest.mark.parametrize("n,kind", [(3, "continuous"), (6, "continuous"), (3, "discrete"),
                                    (6, "discrete")])
def test_steps_equal_the_reference(n, kind):
    env = mixme.make_env("simple_spread", agents=n, actions=kind, local_ratio=0.5)
    obs, _ = env.reset(seed=11)
    s = env.positions()
    pos, vel, lm = s["agents"].copy(), s["velocities"].copy(), s["landmarks"].copy()
    rng = np.random.default_rng(n)

    for step in range(25):
        if kind == "continuous":
            a = rng.uniform(-0.2, 1.2, size=(n, 5))  # outside [0, 1] too: the clip
            actions = {agent: a[i] for i, agent in enumerate(env.possible_agents)}
        else:
            k = rng.integers(0, 5, size=n)
            a = np.eye(5)[k]
            actions = {agent: int(k[i]) for i, agent in enumerate(env.possible_agents)}
        pos, vel = ref.world_step(pos, vel, ref.action_force(kind, a))
        obs, rewards, terms, truncs, infos = env.step(actions)
        got = env.positions()
        np.testing.assert_allclose(got["agents"], pos, atol=1e-9, rtol=0)
        np.testing.assert_allclose(got["velocities"], vel, atol=1e-9, rtol=0)
        expected_obs = ref.observations(pos, vel, lm).reshape(n, -1)
        for i, agent in enumerate(env.possible_agents):
            np.testing.assert_allclose(obs[agent], expected_obs[i], atol=1e-9, rtol=0)
        agent_r, team, pairs = ref.rewards(pos, lm, 0.5)
        np.testing.assert_allclose([rewards[x] for x in env.possible_agents], agent_r, atol=1e-9)
        assert abs(infos["agent_0"]["team_reward"] - team) <= 1e-9
        assert infos["agent_0"]["colliding_pairs"] == pairs

        assert not any(terms.values())
        assert all(truncs.values()) == (step == 24)
    assert env.agents == []
    with pytest.raises(RuntimeError, match="reset"):
        env.step(actions)


def test_bad_arguments_name_the_problem():
    with pytest.raises(ValueError, match=r"agents must be an integer in \[2, 48\]"):
        mixme.make_env("simple_spread", agents=1)
    with pytest.raises(ValueError, match="valid: continuous, discrete"):
        mixme.make_env("simple_spread", actions="analog")
    with pytest.raises(ValueError, match="local_ratio"):
        mixme.make_env("simple_spread", local_ratio=2.0)
    env = mixme.make_env("simple_spread", agents=2, actions="discrete")
    env.reset(seed=1)
    with pytest.raises(ValueError, match="action of agent_0"):
        env.step({"agent_0": 7, "agent_1": 0})
    with pytest.raises(KeyError, match="no action for agent_1"):
        env.step({"agent_0": 1})


def test_a_particle_run_loads_with_its_task(tmp_path):
    """load_run() of a simple_spread run: task_options by the training route, make_env() a
    ParticleEnv of the run's agents and actions, evaluate() re-scores an elite, and the
    robot-only calls name the problem."""
    config = {"env": "simple_spread", "method": "mixme", "agents": 4, "iterations": 2,
              "batch_size": 8, "policy": {"hidden": [8]},
              "archive": {"type": "cvt", "cells": 16, "cvt_samples": 1000},
              "particles": {"actions": "discrete", "local_ratio": 0.25}, "threads": 1}
    mixme.train(config, out=tmp_path / "run", overrides={"checkpoint_every": 0})
    run = mixme.load_run(tmp_path / "run")
    assert run.is_particles and not run.is_robot
    o = run.task_options
    assert o["task"] == "simple_spread" and o["agents"] == 4
    assert o["actions"] == "discrete" and o["local_ratio"] == 0.25
    assert o["hidden"] == [8] and o["episode_length"] == 25
    assert o["descriptor"] == "landmark_distance" and o["reset_states"] == "per_episode"
    env = run.make_env()
    assert isinstance(env, mixme.ParticleEnv)
    assert env.num_agents == 4 and env.actions == "discrete" and env.local_ratio == 0.25
    result = run.evaluate(run.best_cell(), episodes=2)
    assert result["archived_fitness"] == pytest.approx(float(run.archive.fitness[run.best_cell()]))
    assert len(result["mean_descriptor"]) == 4
    with pytest.raises(ValueError, match="particle world, not of a robot"):
        run.evaluator()
    with pytest.raises(ValueError, match="robot runs only"):
        run.make_env(gravity=0.5)
