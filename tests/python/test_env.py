"""mixme.make_env: the PettingZoo parallel API, and the engine's numbers through it."""

import numpy as np
import pytest

import mixme
from conftest import cli_error


def test_api_shapes_spaces_and_infos():
    env = mixme.make_env("ant", partition="4x2", episode_length=5, gravity=1.0, leg_strength=1.0)
    assert env.possible_agents == ["agent_0", "agent_1", "agent_2", "agent_3"]
    assert env.agents == []  # before reset
    obs, infos = env.reset(seed=1)
    assert env.agents == env.possible_agents and set(infos) == set(env.agents)
    for agent in env.agents:
        space = env.observation_space(agent)
        assert obs[agent].shape == space.shape and obs[agent].dtype == np.float64
        act = env.action_space(agent)
        assert act.shape == (2,) and np.all(act.low == -1.0) and np.all(act.high == 1.0)
    assert env.state().shape == env.state_space.shape == (27,)
    actions = {a: env.action_space(a).sample() for a in env.agents}
    obs, rewards, terms, truncs, infos = env.step(actions)
    assert set(rewards) == set(env.possible_agents)
    assert len(set(rewards.values())) == 1  # the shared team reward
    info = infos["agent_0"]
    assert info["feet_contact"].dtype == bool and info["feet_contact"].shape == (4,)
    assert set(info["reward_terms"]) == {"forward", "healthy", "control", "contact"}
    assert rewards["agent_0"] == pytest.approx(sum(info["reward_terms"].values()))
    while env.agents:
        obs, rewards, terms, truncs, infos = env.step({a: np.zeros(2) for a in env.agents})
    assert env.steps == 5 and truncs["agent_0"] and not terms["agent_0"]
    episode = infos["agent_0"]["episode"]
    assert episode["length"] == 5 and episode["descriptor"].shape == (4,)
    with pytest.raises(RuntimeError, match="after the episode ended"):
        env.step({a: np.zeros(2) for a in env.possible_agents})


def test_reset_streams():
    env = mixme.make_env("hopper", episode_length=10)
    a, _ = env.reset(seed=7)
    b, _ = env.reset(seed=7)
    c, _ = env.reset()  # continues the stream: another state
    assert all(np.array_equal(a[k], b[k]) for k in a)
    assert not np.array_equal(a["agent_0"], c["agent_0"])
    d, _ = env.reset(seed=7, options={"iteration": 0, "index": 0})
    assert np.array_equal(a["agent_0"], d["agent_0"])
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(seed=1, options={"team": 2})


@pytest.mark.parametrize("robot,partition", [("hopper", "3x1"), ("ant", "4x2"),
                                             ("walker2d", None), ("halfcheetah", "6x1")])
def test_step_loop_equals_engine_evaluation(robot, partition):
    """A team driven through env.step by its TeamPolicy: the engine's return and descriptor."""
    hidden = (16, 16)
    ev = mixme.Evaluator(robot, partition=partition, hidden=hidden, threads=2, episode_length=120)
    env = mixme.make_env(robot, partition=partition, episode_length=120)
    genes = ev.initial_teams(3, seed=11)
    result = ev.evaluate(genes, seed=5, iteration=4, first_index=10)
    for b in range(3):
        policy = env.policy(genes[b], hidden=hidden)
        obs, _ = env.reset(seed=5, options={"iteration": 4, "index": 10 + b})
        total, terms = 0.0, np.zeros(len(env.term_names))
        while env.agents:
            obs, rewards, _, _, infos = env.step(policy(obs))
            total += rewards["agent_0"]
            terms += np.array(list(infos["agent_0"]["reward_terms"].values()))
        assert total == result.fitness[b]
        assert env.episode_return == result.fitness[b]
        assert np.array_equal(env.descriptor(), result.descriptors[b])
        assert env.steps == result.lengths[b]
        assert np.allclose(terms, result.terms[b], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("contact_forces", [False, True])
def test_omni_final_xy_and_contact_forces_equal_engine(contact_forces):
    """Ant omni with the final x-y descriptor (and with observed contact forces, whose first
    observation reads the reset state's cfrc_ext): the engine's return and descriptor."""
    kw = dict(episode_length=60, single_agent=True, contact_forces=contact_forces,
              descriptor="final_xy", reward="omni")
    ev = mixme.Evaluator("ant", hidden=(8,), threads=1, **kw)
    env = mixme.make_env("ant", **kw)
    assert env.descriptor_names == ["x", "y"]
    assert env.descriptor_bounds == ([-30.0, -30.0], [30.0, 30.0])
    genes = ev.initial_teams(2, seed=3)
    result = ev.evaluate(genes, seed=4, iteration=1)
    for b in range(2):
        policy = env.policy(genes[b], hidden=(8,))
        obs, _ = env.reset(seed=4, options={"iteration": 1, "index": b})
        while env.agents:
            obs, _, _, _, infos = env.step(policy(obs))
            assert next(iter(infos.values()))["reward_terms"]["forward"] == 0.0
        assert env.episode_return == result.fitness[b]
        assert np.array_equal(env.descriptor(), result.descriptors[b])
    assert mixme.descriptor_names()[:2] == ["feet_contact", "final_xy"]
    assert mixme.reward_names() == ["forward", "omni"]
    with pytest.raises(ValueError, match=", ".join(mixme.descriptor_names())):
        mixme.make_env("ant", descriptor="xy")
    with pytest.raises(ValueError, match="x-y plane"):
        mixme.make_env("hopper", descriptor="final_xy")


def test_single_agent_and_perturbation():
    env = mixme.make_env("walker2d", single_agent=True, episode_length=30, gravity=2.0)
    assert len(env.possible_agents) == 1
    assert env.action_space(env.possible_agents[0]).shape == (6,)
    ev = mixme.Evaluator("walker2d", single_agent=True, hidden=(8,), threads=1,
                         episode_length=30, gravity=2.0)
    genes = ev.initial_teams(1, seed=2)
    result = ev.evaluate(genes, seed=9)
    episode = env.policy(genes[0], hidden=(8,)).episode(seed=9)
    assert episode["return"] == result.fitness[0]


def test_errors(tmp_path):
    # The robot registry's message (`mixme bench --robot nosuch` adds "all" to the choices;
    # a config's `env` key is checked by the config: tests/python/test_algorithm.py).
    msg = cli_error("bench", "--robot", "nosuch")
    with pytest.raises(ValueError) as e:
        mixme.make_env("nosuch")
    assert msg == str(e.value)[:-1] + ", all)"
    with pytest.raises(ValueError, match="unknown .*partition 'bad'"):
        mixme.make_env("ant", partition="bad")
    with pytest.raises(TypeError):
        mixme.make_env(3)
    env = mixme.make_env("hopper", episode_length=5)
    with pytest.raises(RuntimeError, match="before reset"):
        env.step({})
    env.reset(seed=0)
    with pytest.raises(ValueError, match="lack agent"):
        env.step({"agent_0": np.zeros(1)})
    with pytest.raises(ValueError, match="shape"):
        env.step({a: np.zeros(3) for a in env.agents})
    with pytest.raises(TypeError, match="numbers"):
        env.step({a: np.array(["x"]) for a in env.agents})
    with pytest.raises(ValueError, match="unknown agent"):
        env.observation_space("agent_9")
    with pytest.raises(TypeError, match="float32"):
        env.policy(np.zeros(sum(env.agent_sizes()), dtype=np.float64))
    with pytest.raises(ValueError, match="shape"):
        env.policy(np.zeros(5, dtype=np.float32))


def test_integrator_option():
    assert mixme.integrator_names() == ["default", "euler", "rk4", "implicit"]
    env = mixme.make_env("hopper", episode_length=30, integrator="euler")
    ev = mixme.Evaluator("hopper", hidden=(8,), threads=1, episode_length=30, integrator="euler")
    assert env.integrator == ev.integrator == "euler"
    genes = ev.initial_teams(2, seed=3)
    result = ev.evaluate(genes, seed=4)
    for b in range(2):
        episode = env.policy(genes[b], hidden=(8,)).episode(
            seed=4, options={"iteration": 0, "index": b})
        assert episode["return"] == result.fitness[b]
    rk4 = mixme.Evaluator("hopper", hidden=(8,), threads=1, episode_length=30)
    assert rk4.integrator == "default"
    assert not np.array_equal(rk4.evaluate(genes, seed=4).fitness, result.fitness)
    for make in (lambda: mixme.make_env("hopper", integrator="verlet"),
                 lambda: mixme.Evaluator("hopper", integrator="verlet")):
        with pytest.raises(ValueError, match=r"unknown integrator 'verlet' \(valid: default, "
                                             r"euler, rk4, implicit\)"):
            make()


def test_integer_arguments_name_the_parameter():
    """Negative, too large and non-integer values: a TypeError or ValueError that names the
    parameter, the value and the valid range (not pybind11's "incompatible function
    arguments" with the whole genes array), and a float is never truncated."""
    env = mixme.make_env("hopper", episode_length=5)
    ev = mixme.Evaluator("hopper", hidden=(8,), threads=1, episode_length=5)
    genes = ev.initial_teams(2, seed=1)
    cases = [
        (ValueError, r"seed must be an integer in \[0, 2\*\*64 - 1\], got -1",
         lambda: ev.evaluate(genes, seed=-1)),
        (ValueError, r"seed must be an integer in \[0, 2\*\*64 - 1\], got 18446744073709551616",
         lambda: ev.evaluate(genes, seed=2**64)),
        (TypeError, r"seed must be an integer .* got 1.5 \(float\)",
         lambda: ev.evaluate(genes, seed=1.5)),
        (TypeError, r"seed must be an integer .* got 2.0 \(float\)",
         lambda: ev.evaluate(genes, seed=2.0)),
        (ValueError, r"iteration must be an integer in \[0, .*got -2",
         lambda: ev.evaluate(genes, iteration=-2)),
        (ValueError, r"first_index .* got -1", lambda: ev.evaluate(genes, first_index=-1)),
        (ValueError, r"n must be an integer in \[0, 2\*\*31 - 1\], got -1",
         lambda: ev.initial_teams(-1)),
        (TypeError, r"n must be an integer .* got 2.5", lambda: ev.initial_teams(2.5)),
        (ValueError, r"seed .* got -1", lambda: ev.initial_teams(2, seed=-1)),
        (ValueError, r"hidden\[0\] must be an integer in \[1, 2\*\*31 - 1\], got -3",
         lambda: mixme.Evaluator("hopper", hidden=(-3,))),
        (TypeError, r"hidden must be a sequence", lambda: mixme.Evaluator("hopper", hidden=64)),
        (ValueError, r"hidden must list at least one", lambda: env.policy(genes[0], hidden=())),
        (ValueError, r"hidden\[1\] .* got 0", lambda: env.agent_sizes(hidden=(8, 0))),
        (ValueError, r"threads must be an integer in \[0, .*got -1",
         lambda: mixme.Evaluator("hopper", threads=-1)),
        (ValueError, r"episodes .* got 0", lambda: mixme.Evaluator("hopper", episodes=0)),
        (ValueError, r"episode_length must be an integer in \[1, .*got 0",
         lambda: mixme.make_env("hopper", episode_length=0)),
        (TypeError, r"episode_length .* got 10.0", lambda: mixme.make_env("hopper",
                                                                          episode_length=10.0)),
        (ValueError, r"seed must be an integer .* got -1", lambda: env.reset(seed=-1)),
        (TypeError, r"seed must be an integer .* got 1.0", lambda: env.reset(seed=1.0)),
        (ValueError, r"options\['index'\] .* got -4",
         lambda: env.reset(seed=1, options={"index": -4})),
        (ValueError, r"options\['cell'\] .* got -1",
         lambda: env.reset(seed=1, options={"cell": -1})),
        (ValueError, r"gravity must be a finite number >= 0, got -1.0",
         lambda: mixme.make_env("hopper", gravity=-1)),
        (TypeError, r"gravity must be a number", lambda: mixme.make_env("hopper", gravity="x")),
        (TypeError, r"robot must be a name \(str\)", lambda: mixme.partitions(3)),
    ]
    for kind, pattern, call in cases:
        with pytest.raises(kind, match=pattern) as e:
            call()
        assert "incompatible function arguments" not in str(e.value)
    # numpy integers are integers.
    assert ev.initial_teams(np.int64(2), seed=np.uint8(1)).shape == (2, ev.n_genes)
    env.reset(seed=np.int32(1))


def test_docstrings():
    for method in (mixme.Env.reset, mixme.Env.step, mixme.Env.observation_space,
                   mixme.Env.action_space, mixme.Env.descriptor, mixme.Env.state,
                   mixme.TeamPolicy.__call__, mixme.Evaluator.evaluate, mixme.MapElites.tell):
        assert method.__doc__ and len(method.__doc__) > 40, method
    for robot in mixme.robot_names():
        assert robot in mixme.robot_names.__doc__, robot
    doc = mixme.Env.descriptor.__doc__
    assert "final_xy" in doc and "feet_contact" in doc
    env = mixme.make_env("ant", descriptor="final_xy", reward="omni", single_agent=True,
                         episode_length=3)
    env.reset(seed=1)
    assert env.descriptor_names == ["x", "y"] and env.descriptor().shape == (2,)


def test_single_agent_partition_sizes_a_many_agent_body():
    """As in training, single_agent with a partition sizes a many-agent robot's body (and the
    partition is still checked)."""
    small = mixme.make_env("manyagent_swimmer", partition="2x2", single_agent=True)
    default = mixme.make_env("manyagent_swimmer", single_agent=True)
    assert len(small.possible_agents) == 1
    agent = small.possible_agents[0]
    assert small.action_space(agent).shape != default.action_space(agent).shape
    with pytest.raises(ValueError, match="partition"):
        mixme.make_env("hopper", partition="9x9", single_agent=True)
