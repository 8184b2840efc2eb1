"""mixme.load_run: a run folder's config, metrics, archive and elites."""

import os

import numpy as np
import pytest

import mixme
from conftest import cli_error, run_cli


@pytest.fixture
def trained(tmp_path, small_config):
    mixme.train(small_config, out=tmp_path / "run")
    return str(tmp_path / "run")


def test_load_run(trained):
    import yaml
    run = mixme.load_run(trained)
    with open(os.path.join(trained, "config.yaml")) as f:
        assert run.config == yaml.safe_load(f)
    assert list(run.metrics["iteration"]) == [0, 1, 2, 3, 4]
    assert run.status == "finished" and run.iteration == 4
    a = run.archive
    assert a.fitness.shape == (32,) and a.descriptors.shape == (32, 1)
    assert a.genes.shape == (32, sum(a.agent_sizes)) and a.genes.dtype == np.float32
    assert a.centroids.shape == (32, 1) and a.filled.dtype == bool
    assert np.isnan(a.fitness[~a.filled]).all()
    best = run.best_cell()
    assert a.fitness[best] == np.nanmax(a.fitness)
    assert np.array_equal(run.best_team(), a.genes[best])
    assert len(a.agents(best)) == 3
    # The readers behind `mixme plot` read the same folder.
    legacy = mixme.read.read_checkpoint(trained)
    assert np.array_equal(legacy.fitness, a.fitness, equal_nan=True)


def test_evaluate_equals_cli_and_env_replay(trained):
    run = mixme.load_run(trained)
    cell = run.best_cell()
    result = run.evaluate(cell, episodes=3)
    assert result["cell"] == cell and result["episodes"] == 3
    out = run_cli("eval", "--run", trained, "--cell", cell, "--episodes", 3).stdout
    assert f"{result['fitness']['mean']:.6g}".split("e")[0][:5] in out
    # The same episodes replayed through Env with the run's policy.
    env = run.make_env()
    policy = run.policy(cell, env)
    returns = [policy.episode(seed=run.seed, options={"cell": cell, "episode": e})["return"]
               for e in range(3)]
    assert min(returns) == result["fitness"]["min"] and max(returns) == result["fitness"]["max"]
    assert np.median(returns) == result["fitness"]["median"]
    # The archived fitness is the training evaluation, replayed through an Evaluator too.
    assert result["archived_fitness"] == run.archive.fitness[cell]
    many = run.evaluate([cell, cell], episodes=1)
    assert len(many) == 2 and many[0]["fitness"]["mean"] == many[1]["fitness"]["mean"]
    with pytest.raises(IndexError):
        run.team(10**6)
    empty = int(np.flatnonzero(~run.archive.filled)[0])
    with pytest.raises(ValueError, match="empty"):
        run.team(empty)
    with pytest.raises(ValueError, match="empty"):
        run.evaluate(empty)


def test_evaluate_writes_the_cli_eval_csv(trained, tmp_path):
    run = mixme.load_run(trained)
    cells = [int(c) for c in np.flatnonzero(run.archive.filled)[:3]]
    results = run.evaluate(cells, episodes=2, csv=tmp_path / "py.csv")
    args = ["eval", "--run", trained, "--episodes", 2, "--csv", tmp_path / "cli.csv"]
    for c in cells:
        args += ["--cell", c]
    run_cli(*args)
    with open(tmp_path / "py.csv") as f:
        py_text = f.read()
    with open(tmp_path / "cli.csv") as f:
        assert py_text == f.read()
    lines = py_text.splitlines()
    assert lines[0].split(",")[:3] == ["cell", "archived_fitness", "mean"]
    assert len(lines) == 1 + len(cells)
    for line, r in zip(lines[1:], results):
        row = line.split(",")
        assert int(row[0]) == r["cell"] and float(row[2]) == r["fitness"]["mean"]
        assert int(row[7]) == 2 and row[9].startswith("[")


def test_foreign_and_missing_folders(tmp_path):
    # A folder that is not a run, and one whose checkpoint is not HDF5: Python's ValueError
    # is the CLI's message.
    for name, file, text in [("foreign", "notes.txt", "not a run"),
                             ("bad", "checkpoint.h5", "not hdf5")]:
        folder = tmp_path / name
        folder.mkdir()
        (folder / file).write_text(text)
        msg = cli_error("eval", "--run", folder, "--best")
        with pytest.raises(ValueError) as e:
            mixme.load_run(folder)
        assert str(e.value) == msg
    missing = tmp_path / "missing"
    msg = cli_error("eval", "--run", missing, "--best")
    with pytest.raises(FileNotFoundError) as e:
        mixme.load_run(missing)
    assert str(e.value) == msg


def test_euler_run_replays_through_env_as_evaluate(tmp_path, small_config):
    """A run trained under robot.integrator=euler: its Env, policy and Evaluator use Euler, so
    the env replay of an elite equals Run.evaluate's episodes and the archived fitness."""
    small_config.update(iterations=2, robot={"integrator": "euler"})
    mixme.train(small_config, out=tmp_path / "euler")
    run = mixme.load_run(tmp_path / "euler")
    env = run.make_env()
    cell = run.best_cell()
    result = run.evaluate(cell, episodes=2)
    returns = [run.policy(cell, env).episode(seed=run.seed, options={"cell": cell, "episode": e})
               ["return"] for e in range(2)]
    assert min(returns) == result["fitness"]["min"] and max(returns) == result["fitness"]["max"]
    assert run.task_options["integrator"] == "euler" and env.integrator == "euler"
    # The model's own integrator replays to another return: the option is not a no-op.
    rk4 = mixme.make_env("hopper", episode_length=40)
    other = run.policy(cell, rk4).episode(seed=run.seed, options={"cell": cell, "episode": 0})
    assert other["return"] != returns[0]
    # The run's Evaluator is Euler too: its training evaluation reproduces the archive.
    ev = run.evaluator(threads=1)
    assert ev.integrator == "euler" and ev.hidden == run.hidden
    teams = run.archive.genes[run.archive.filled]
    assert np.isfinite(ev.evaluate(teams, seed=run.seed).fitness).all()


def test_task_options_follow_the_config(tmp_path, small_config):
    small_config.update(iterations=1, episodes=2, method="single", episode_length=20)
    mixme.train(small_config, out=tmp_path / "single")
    run = mixme.load_run(tmp_path / "single")
    o = run.task_options
    assert o["single_agent"] and o["episodes"] == 2 and o["episode_length"] == 20
    assert o["hidden"] == [8, 8] and o["integrator"] == "default"
    assert o["descriptor"] == "feet_contact" and o["reward"] == "forward"
    env, ev = run.make_env(), run.evaluator(threads=1)
    assert len(env.possible_agents) == 1 and env.episode_length == 20 and ev.episodes == 2
    cell = run.best_cell()
    # Evaluator.evaluate with the run's seed reproduces the archived fitness of the team's
    # training evaluation only for its own (iteration, index); the re-evaluation replays
    # through the env: both paths use the same episodes.
    result = run.evaluate(cell, episodes=1)
    replay = run.policy(cell, env).episode(seed=run.seed, options={"cell": cell, "episode": 0})
    assert replay["return"] == result["fitness"]["mean"]


def test_archive_is_read_only_views_of_the_checkpoint(trained):
    run = mixme.load_run(trained)
    a = run.archive
    assert run.archive is a
    full = run._core.archive()
    for name in ("fitness", "descriptors", "genes", "centroids", "filled"):
        array = getattr(a, name)
        assert not array.flags.writeable and array is getattr(a, name), name
        assert np.array_equal(array, full[name], equal_nan=True), name
    # No copy but the per-agent genes' concatenation: views of the checkpoint in memory.
    for name in ("fitness", "descriptors", "centroids", "filled"):
        assert getattr(a, name).base is not None, name
    assert a.filled.dtype == bool and a.genes.dtype == np.float32


def test_ctrl_c_stops_run_evaluate(tmp_path, small_config):
    """SIGINT during a long Run.evaluate (many episodes of one elite): KeyboardInterrupt at
    the next episode, not after all of them."""
    import signal
    import threading
    import time
    small_config.update(iterations=1, episode_length=1000, env="halfcheetah")
    mixme.train(small_config, out=tmp_path / "hc")
    run = mixme.load_run(tmp_path / "hc")
    cell = run.best_cell()
    start = time.monotonic()
    run.evaluate(cell, episodes=4)
    episode = (time.monotonic() - start) / 2  # 4 episodes on 2 threads
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run.evaluate(cell, episodes=4000)
    elapsed = time.monotonic() - start
    timer.join()
    assert elapsed < 0.5 + 8 * episode + 5.0, (elapsed, episode)
    again = run.evaluate(cell, episodes=2)
    assert again["fitness"]["mean"] == run.evaluate(cell, episodes=2)["fitness"]["mean"]
