"""A problem of your own: MapElites.for_problem (genome from agent sizes or MLP shapes, the
descriptor space, archive, QD offset, every method and operator), add(), save / load / resume
in the run-folder format, Archive.to_dataframe(), and TeamEvaluator over PettingZoo-style
environments (the project's own Env and a pure-Python one written here)."""

import h5py
import numpy as np
import pytest
import yaml

import mixme
from mixme.algorithm import ADD_DISCARDED, ADD_IMPROVED, ADD_NEW, ADD_REJECTED

from conftest import run_cli


@pytest.fixture(autouse=True)
def own_centroid_cache(tmp_path, monkeypatch):
    """CVT centroids are cached on disk: here in the test's own folder, not ~/.cache."""
    monkeypatch.setenv("MIXME_CACHE_DIR", str(tmp_path / "centroid-cache"))


def objective(genes, agent_sizes=None):
    """A user's own objective: fitness -sum(x^2) (<= 0), descriptor = the means of the first
    and second half of the genes, squashed into [0, 1]."""
    x = genes.astype(np.float64)
    fitness = -np.sum(x * x, axis=1)
    half = x.shape[1] // 2
    descriptors = np.stack([x[:, :half].mean(axis=1), x[:, half:].mean(axis=1)], axis=1)
    return fitness, 1.0 / (1.0 + np.exp(-4.0 * descriptors))


def run_own(algo, until=None):
    while not algo.done and (until is None or algo.iteration < until):
        genes = algo.ask()
        algo.tell(*objective(genes))
    return algo


def archive_arrays(archive):
    return {name: getattr(archive, name) for name in ("fitness", "descriptors", "genes",
                                                      "centroids", "filled")}


def assert_same_archive(a, b):
    for name, value in archive_arrays(a).items():
        other = getattr(b, name)
        assert value.dtype == other.dtype, name
        assert np.array_equal(value, other, equal_nan=True), name


ALL_OPERATORS = {"mix.mutation": 0.2, "mix.isoline": 0.2, "mix.crossover": 0.2,
                 "mix.gaussian": 0.2, "mix.sbx": 0.2, "iso_sigma": 0.02, "line_sigma": 0.1,
                 "eta": 20, "mutation_rate": 0.3, "gene_low": -2, "gene_high": 2,
                 "gaussian.sigma": 0.05, "sbx.eta": 10, "sbx.rate": 0.4}


@pytest.mark.parametrize("method", ["single", "naive", "mixme"])
def test_agent_sizes_every_method(method):
    algo = mixme.MapElites.for_problem(agent_sizes=[4, 3, 5], ranges=[(0, 1), (0, 1)],
                                       archive="grid", grid_shape=[8, 8], qd_offset=30.0,
                                       method=method, seed=2, iterations=5, batch_size=24)
    assert algo.agent_sizes == ([12] if method == "single" else [4, 3, 5])
    assert algo.n_genes == 12 and algo.descriptor_dim == 2 and algo.qd_offset == 30.0
    assert algo.task_name == "external"
    assert algo.config["task"] == "external" and algo.config["method"] == method
    assert algo.problem["agent_sizes"] == [4, 3, 5]
    genes = algo.ask()
    assert genes.shape == (24, 12) and genes.dtype == np.float32
    # init "auto" for agent sizes: uniform in [-1, 1)
    assert genes.min() >= -1.0 and genes.max() < 1.0 and genes.std() > 0.4
    row = algo.tell(*objective(genes))
    assert set(np.unique(row["add_status"])) <= {ADD_NEW, ADD_DISCARDED}
    run_own(algo)
    m = algo.metrics
    assert list(m["iteration"]) == list(range(6))
    last = m.iloc[-1]
    # the QD offset is the one given: every elite adds fitness + 30
    assert last["qd_score"] == pytest.approx(last["qd_score_raw"] + 30.0 * last["num_elites"])
    assert last["qd_score"] > 0 > last["qd_score_raw"]
    assert algo.archive.num_cells == 64 and algo.archive.archive_type == "grid"
    with pytest.raises(ValueError, match="problem of your own"):
        algo.evaluate(genes)


def test_every_operator_with_its_parameters():
    algo = mixme.MapElites.for_problem(agent_sizes=[6, 6], ranges=[(0, 1), (0, 1)],
                                       archive="cvt", cells=50, seed=4, iterations=4,
                                       batch_size=50,
                                       overrides=dict(ALL_OPERATORS,
                                                      **{"archive.cvt_samples": 3000}))
    c = algo.config
    # pg (policy gradients) needs a robot's transitions: 0 on a problem of your own.
    assert c["mix"] == {"mutation": 0.2, "isoline": 0.2, "crossover": 0.2, "gaussian": 0.2,
                        "sbx": 0.2, "pg": 0.0}
    assert (c["iso_sigma"], c["line_sigma"], c["eta"], c["gaussian"]["sigma"],
            c["sbx"]["eta"], c["sbx"]["rate"]) == (0.02, 0.1, 20, 0.05, 10, 0.4)
    assert c["archive"]["type"] == "cvt" and c["archive"]["cells"] == 50
    run_own(algo)
    m = algo.metrics
    for op in ("mutation", "isoline", "crossover", "gaussian", "sbx"):
        assert m[f"emitted_{op}"].iloc[1:].sum() > 0, op
    assert algo.archive.centroids.shape == (50, 2)


def test_archive_from_the_config_or_the_arguments(tmp_path):
    grid = mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (0, 1)],
                                       config={"archive": {"type": "grid",
                                                           "grid_shape": [3, 4]}})
    assert grid.archive.archive_type == "grid" and grid.archive.num_cells == 12
    path = tmp_path / "c.yaml"
    path.write_text("archive.type: grid\narchive.grid_shape: [2, 5]\nseed: 4\n")
    from_file = mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (0, 1)],
                                            config=str(path))
    assert from_file.archive.num_cells == 10 and from_file.seed == 4
    cvt = mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (0, 1)], cells=20,
                                      overrides=["archive.cvt_samples=500"])
    assert cvt.archive.archive_type == "cvt" and cvt.archive.num_cells == 20
    auto = mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (0, 1)],
                                       overrides={"archive.type": "auto"})
    assert auto.archive.archive_type == "grid" and auto.archive.num_cells == 100 * 100


def test_single_refuses_crossover_and_one_agent_teams_refuse_it_too():
    with pytest.raises(ValueError, match="mix.crossover"):
        mixme.MapElites.for_problem(agent_sizes=[3, 3], ranges=[(0, 1)], method="single",
                                    overrides={"mix.crossover": 0.5, "mix.mutation": 0.5})
    with pytest.raises(ValueError, match="crossover"):
        mixme.MapElites.for_problem(agent_sizes=[6], ranges=[(0, 1)], method="mixme")


def test_mlp_genome_and_its_initialisation_match_the_engine():
    """observation/action sizes of hopper's agents give the robot task's layout, and the
    initial batch is the engine's lecun-uniform draw, bit for bit."""
    env = mixme.make_env("hopper")
    obs = [env.observation_space(a).shape[0] for a in env.possible_agents]
    act = [env.action_space(a).shape[0] for a in env.possible_agents]
    ev = mixme.Evaluator("hopper", hidden=(8, 8), threads=1)
    algo = mixme.MapElites.for_problem(observation_sizes=obs, action_sizes=act, hidden=(8, 8),
                                       ranges=[(0, 1)], seed=7, batch_size=16, cells=16,
                                       overrides={"archive.cvt_samples": 500})
    assert algo.agent_sizes == ev.agent_sizes
    assert np.array_equal(algo.ask(), ev.initial_teams(16, seed=7))
    single = mixme.MapElites.for_problem(observation_sizes=obs, action_sizes=act,
                                         hidden=(8, 8), ranges=[(0, 1)], method="single",
                                         cells=16, overrides={"archive.cvt_samples": 500})
    assert single.agent_sizes == [(sum(obs) + 1) * 8 + (8 + 1) * 8 + (8 + 1) * sum(act)]


def test_other_initialisations():
    normal = mixme.MapElites.for_problem(agent_sizes=[500], ranges=[(0, 1)], method="single",
                                         init="normal", init_sigma=0.25, batch_size=8,
                                         archive="grid", grid_shape=4)
    g = normal.ask()
    assert abs(g.std() - 0.25) < 0.02 and abs(g.mean()) < 0.02
    uniform = mixme.MapElites.for_problem(agent_sizes=[500], ranges=[(0, 1)], method="single",
                                          init_low=2, init_high=3, batch_size=8,
                                          archive="grid", grid_shape=4)
    g = uniform.ask()
    assert g.min() >= 2 and g.max() < 3
    with pytest.raises(ValueError, match="lecun_uniform needs an MLP genome"):
        mixme.MapElites.for_problem(agent_sizes=[5], ranges=[(0, 1)], method="single",
                                    init="lecun_uniform")
    with pytest.raises(ValueError, match="problem.init"):
        mixme.MapElites.for_problem(agent_sizes=[5], ranges=[(0, 1)], method="single",
                                    init="zeros")


def test_problem_errors_name_the_argument():
    with pytest.raises(ValueError, match="needs a genome"):
        mixme.MapElites.for_problem(ranges=[(0, 1)])
    with pytest.raises(ValueError, match="not both"):
        mixme.MapElites.for_problem(agent_sizes=[2], observation_sizes=[2], action_sizes=[1],
                                    ranges=[(0, 1)])
    with pytest.raises(ValueError, match="descriptor space"):
        mixme.MapElites.for_problem(agent_sizes=[2, 2])
    with pytest.raises(ValueError, match=r"descriptor_low\[1\]"):
        mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (1, 1)])
    with pytest.raises(ValueError, match=r"agent_sizes\[1\] must be an integer in \[1, "):
        mixme.MapElites.for_problem(agent_sizes=[2, 0], ranges=[(0, 1)])
    with pytest.raises(TypeError, match=r"agent_sizes\[0\]"):
        mixme.MapElites.for_problem(agent_sizes=[2.0], ranges=[(0, 1)])
    with pytest.raises(ValueError, match="action_sizes must have one entry per agent"):
        mixme.MapElites.for_problem(observation_sizes=[3, 4], action_sizes=[1], ranges=[(0, 1)])
    with pytest.raises(ValueError, match="qd_offset must be a finite number"):
        mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1)], qd_offset=np.inf)
    with pytest.raises(ValueError, match="env 'hopper' is set, but a problem of your own"):
        mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1)],
                                    overrides={"env": "hopper"})
    with pytest.raises(ValueError, match="unknown config key"):
        mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1)],
                                    overrides={"no_such_key": 1})
    with pytest.raises(ValueError, match="needs about .* of memory but the limit is 1.0 GiB"):
        mixme.MapElites.for_problem(agent_sizes=[50, 50], ranges=[(0, 1)] * 4, archive="grid",
                                    grid_shape=100, overrides={"memory_limit": "1G"})
    with pytest.raises(ValueError, match="task 'external'"):  # not the stand-in's name
        mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1)],
                                    overrides={"reward": "omni"})


def test_add_reports_status_and_leaves_the_loop_alone():
    algo = mixme.MapElites.for_problem(agent_sizes=[2, 2], ranges=[(0, 1), (0, 1)],
                                       archive="grid", grid_shape=[4, 4], seed=1,
                                       iterations=3, batch_size=8)
    genes = np.zeros((5, 4), dtype=np.float32)
    genes[:, 0] = np.arange(5)
    fitness = np.array([1.0, 2.0, 0.5, np.nan, 3.0])
    descriptors = np.array([[0.1, 0.1], [0.9, 0.9], [0.12, 0.1], [0.5, 0.5], [0.6, 0.1]])
    out = algo.add(genes, fitness, descriptors)
    assert out["add_status"].tolist() == [ADD_NEW, ADD_NEW, ADD_DISCARDED, ADD_REJECTED, ADD_NEW]
    assert out["add_cell"][3] == -1 and out["add_cell"][0] == out["add_cell"][2]
    archive = algo.archive
    assert archive.num_elites == 3
    better = algo.add(genes[2:3], [5.0], descriptors[2:3])
    assert better["add_status"].tolist() == [ADD_IMPROVED]
    assert archive.fitness[out["add_cell"][0]] == 1.0  # the Archive taken before stays as it was
    assert algo.archive.fitness[out["add_cell"][0]] == 5.0
    assert algo.archive.team(out["add_cell"][0])[0] == 2.0
    assert algo.iteration == -1 and algo.metrics.empty  # no iteration, no metrics row
    with pytest.raises(ValueError, match="descriptors"):
        algo.add(genes[:1], [1.0], [[0.1, 0.2, 0.3]])
    with pytest.raises(TypeError, match="float32"):
        algo.add(genes.astype(np.float64), fitness, descriptors)
    row = algo.tell(*objective(algo.ask()))  # the initial batch still comes first
    assert row["iteration"] == 0 and row["num_elites"] >= 3


def test_to_dataframe():
    algo = run_own(mixme.MapElites.for_problem(agent_sizes=[3, 3], ranges=[(0, 1), (0, 1)],
                                               archive="grid", grid_shape=[5, 5], seed=3,
                                               iterations=2, batch_size=20))
    a = algo.archive
    frame = a.to_dataframe()
    assert list(frame.columns) == ["cell", "fitness", "descriptor_0", "descriptor_1"]
    assert len(frame) == a.num_elites
    cells = np.flatnonzero(a.filled)
    assert frame["cell"].tolist() == cells.tolist()
    assert np.array_equal(frame["fitness"].to_numpy(), a.fitness[cells])
    assert np.array_equal(frame[["descriptor_0", "descriptor_1"]].to_numpy(), a.descriptors[cells])
    with_genes = a.to_dataframe(genes=True)
    assert list(with_genes.columns[4:]) == [f"gene_{g}" for g in range(6)]
    assert np.array_equal(with_genes.iloc[:, 4:].to_numpy(), a.genes[cells])
    assert with_genes["gene_0"].dtype == np.float32


def own_problem(**kw):
    args = dict(agent_sizes=[4, 4], ranges=[(0, 1), (0, 1)], archive="cvt", cells=40, seed=5,
                iterations=6, batch_size=16, qd_offset=20.0,
                overrides={"archive.cvt_samples": 2000, "mix.gaussian": 0.2, "mix.isoline": 0.4,
                           "mix.crossover": 0.4})
    args.update(kw)
    return mixme.MapElites.for_problem(**args)


def test_save_load_resume_equals_an_uninterrupted_run(tmp_path):
    straight = run_own(own_problem())
    part = run_own(own_problem(), until=3)
    out = tmp_path / "runs" / "mine"
    assert part.save(out) == str(out)
    for name in ("run_id", "config.yaml", "metrics.csv", "checkpoint.h5", "status", "log.txt"):
        assert (out / name).exists(), name
    assert (out / "status").read_text().strip() == "interrupted"
    config = yaml.safe_load((out / "config.yaml").read_text())
    assert config["task"] == "external" and config["env"] == ""
    assert config["problem"]["agent_sizes"] == [4, 4]
    assert config["problem"]["descriptor_low"] == [0, 0]
    assert config["problem"]["qd_offset"] == 20
    with h5py.File(out / "checkpoint.h5") as f:
        assert f.attrs["iteration"] == 3 and f.attrs["qd_offset"] == 20.0
        assert f.attrs["config"] == (out / "config.yaml").read_text()
    # mixme.read (the plot readers) reads the folder as any run's
    record = mixme.read.read_run(str(out))
    assert list(record.metrics["iteration"]) == [0, 1, 2, 3]

    stored = mixme.load_run(str(out))  # the Run reader: config, metrics, archive
    assert stored.config["problem"] == part.problem and stored.iteration == 3
    assert_same_archive(stored.archive, part.archive)
    with pytest.raises(ValueError, match="problem of your own"):
        stored.evaluate(stored.best_cell())
    text = (out / "config.yaml").read_text()  # an edited config.yaml is refused, as for any run
    (out / "config.yaml").write_text(text.replace("qd_offset: 20", "qd_offset: 21"))
    with pytest.raises(ValueError, match="config.yaml no longer matches"):
        mixme.load_run(str(out))
    (out / "config.yaml").write_text(text)
    for args in (["train", "--resume", out], ["eval", "--run", out, "--best"]):
        cli = run_cli(*args, check=False)
        assert cli.returncode == 2, cli.stderr
        assert "is a run of a problem of your own (task external, problem 'external')" \
            in cli.stderr and f"mixme.MapElites.load('{out}')" in cli.stderr, cli.stderr

    loaded = mixme.MapElites.load(out)
    assert loaded.iteration == 3 and loaded.problem == part.problem
    assert_same_archive(loaded.archive, part.archive)
    assert np.array_equal(loaded.ask(), part.ask())  # the next ask is the same
    run_own(loaded)
    assert loaded.done and loaded.iteration == 6
    assert_same_archive(loaded.archive, straight.archive)
    assert loaded.metrics.equals(straight.metrics)
    # saving again updates the same folder
    loaded.save(out)
    assert (out / "status").read_text().strip() == "finished"
    again = mixme.MapElites.load(out, iterations=8)
    assert again.iteration == 6 and not again.done and again.iterations == 8
    assert again.metrics.equals(straight.metrics)
    metrics_csv = mixme.read.read_metrics(str(out)).drop(columns=["wall_time"])
    assert metrics_csv.equals(straight.metrics)


def test_save_refuses_another_runs_folder_and_early_saves(tmp_path):
    algo = own_problem()
    with pytest.raises(ValueError, match="before the initial batch is told"):
        algo.save(tmp_path / "early")
    run_own(algo, until=1)
    other = run_own(own_problem(seed=9), until=1)
    other.save(tmp_path / "other")
    with pytest.raises(ValueError, match="holds another run"):
        algo.save(tmp_path / "other")
    with pytest.raises(FileNotFoundError):
        mixme.MapElites.load(tmp_path / "missing")
    with pytest.raises(ValueError, match="iterations must be an integer"):
        mixme.MapElites.load(tmp_path / "other", iterations=-1)


def test_load_of_a_builtin_task_continues_train_and_cli_resumes_a_saved_run(tmp_path,
                                                                            small_config):
    """save() writes `mixme train`'s folder: the CLI resumes it, and load() continues a
    `mixme train` folder, each equal to the uninterrupted run."""
    config = dict(small_config, iterations=4)
    full = tmp_path / "full"
    mixme.train(config, out=str(full))
    reference = mixme.load_run(str(full))

    algo = mixme.MapElites(dict(config, iterations=2))
    algo.run()
    algo.save(tmp_path / "asktell")
    run_cli("train", "--resume", tmp_path / "asktell", "--set", "iterations=4")
    resumed = mixme.load_run(str(tmp_path / "asktell"))
    assert_same_archive(resumed.archive, reference.archive)
    cols = [c for c in reference.metrics.columns if c != "wall_time"]
    assert resumed.metrics[cols].equals(reference.metrics[cols])

    half = tmp_path / "half"
    mixme.train(dict(config, iterations=2), out=str(half))
    continued = mixme.MapElites.load(half, iterations=4).run()
    assert_same_archive(continued.archive, reference.archive)
    assert continued.metrics.equals(reference.metrics[cols])


# --- TeamEvaluator -------------------------------------------------------------------------


class Box:
    def __init__(self, low, high, shape):
        self.shape = shape
        self.low = np.full(shape, low, dtype=np.float64)
        self.high = np.full(shape, high, dtype=np.float64)


class PointMass:
    """Two point masses in [-1, 1]^2 driven by velocity actions; shared reward: minus the
    distance between them; agent 1 sees only its own position (observation sizes differ);
    agent_1 terminates early once they are close."""

    possible_agents = ["agent_0", "agent_1"]

    def __init__(self, episode_length=12):
        self.episode_length = episode_length
        self.agents = []
        self.resets = 0

    def observation_space(self, agent):
        return Box(-np.inf, np.inf, (4,) if agent == "agent_0" else (2,))

    def action_space(self, agent):
        return Box(-1.0, 1.0, (2,))

    def _obs(self):
        return {"agent_0": np.concatenate([self.pos[0], self.pos[1]]),
                "agent_1": self.pos[1].copy()}

    def reset(self, seed=None, options=None):
        self.resets += 1
        self.pos = np.random.default_rng(seed).uniform(-1, 1, size=(2, 2))
        self.t = 0
        self.agents = list(self.possible_agents)
        return self._obs(), {a: {} for a in self.agents}

    def step(self, actions):
        assert set(actions) == set(self.agents)
        for i, a in enumerate(self.possible_agents):
            self.pos[i] = np.clip(self.pos[i] + 0.2 * np.asarray(actions[a]), -1, 1)
        self.t += 1
        reward = -float(np.linalg.norm(self.pos[0] - self.pos[1]))
        done = self.t >= self.episode_length or reward > -0.05
        agents = self.agents
        self.agents = [] if done else agents
        return (self._obs(), {a: reward for a in agents}, {a: reward > -0.05 for a in agents},
                {a: self.t >= self.episode_length for a in agents}, {a: {} for a in agents})


def final_xy(trajectory):
    return np.clip(trajectory.observations[-1]["agent_0"][:2] * 0.5 + 0.5, 0, 1)


def test_team_evaluator_on_a_python_environment():
    ev = mixme.TeamEvaluator(PointMass, num_envs=3, hidden=(8,), descriptor=final_xy)
    assert ev.agents == ["agent_0", "agent_1"]
    assert ev.genome == {"observation_sizes": [4, 2], "action_sizes": [2, 2], "hidden": (8,)}
    assert ev.agent_sizes == [(4 + 1) * 8 + (8 + 1) * 2, (2 + 1) * 8 + (8 + 1) * 2]
    algo = mixme.MapElites.for_problem(**ev.genome, ranges=[(0, 1), (0, 1)], archive="grid",
                                       grid_shape=[5, 5], qd_offset=40.0, seed=3, iterations=3,
                                       batch_size=10)
    genes = algo.ask()
    r = ev.evaluate(genes, seed=algo.seed, iteration=algo.next_iteration)
    assert r.fitness.shape == (10,) and r.descriptors.shape == (10, 2)
    assert r.lengths.dtype == np.int32 and 1 <= r.lengths.min() and r.lengths.max() <= 12
    assert r.env_steps == int(r.lengths.sum())
    # the same with one environment, and with a list of instances: independent of batching
    one = mixme.TeamEvaluator([PointMass()], hidden=(8,), descriptor=final_xy)
    r1 = one.evaluate(genes, seed=algo.seed, iteration=algo.next_iteration)
    assert np.array_equal(r1.fitness, r.fitness) and np.array_equal(r1.descriptors, r.descriptors)
    assert np.array_equal(r1.lengths, r.lengths)
    # the actions are the engine's MLP forward pass: replay team 4 by hand with Env-free numpy
    env = PointMass()
    obs, _ = mixme.team._default_reset(env, algo.seed, algo.next_iteration, 4)
    total = 0.0
    sizes = ev.agent_sizes
    blocks = np.split(genes[4], [sizes[0]])
    while env.agents:
        actions = {}
        for a, block, n_in in zip(ev.agents, blocks, [4, 2]):
            w1 = block[:n_in * 8].reshape(n_in, 8)
            b1 = block[n_in * 8:n_in * 8 + 8]
            w2 = block[n_in * 8 + 8:n_in * 8 + 8 + 16].reshape(8, 2)
            b2 = block[n_in * 8 + 24:]
            h = np.maximum(obs[a].astype(np.float32) @ w1 + b1, 0)
            actions[a] = np.tanh((h @ w2 + b2).astype(np.float64))
        obs, rewards, _, _, _ = env.step(actions)
        total += rewards["agent_0"]
    assert r.fitness[4] == pytest.approx(total, abs=1e-4)
    row = algo.tell(r)
    assert row["num_elites"] > 0
    algo.run(evaluator=ev)
    assert algo.done and algo.archive.num_elites >= row["num_elites"]
    # single_agent: one MLP over both observations
    single = mixme.TeamEvaluator(PointMass, num_envs=2, hidden=(8,), descriptor=final_xy,
                                 single_agent=True)
    assert single.agent_sizes == [(6 + 1) * 8 + (8 + 1) * 4]
    sa = mixme.MapElites.for_problem(**single.genome, ranges=[(0, 1), (0, 1)], method="single",
                                     archive="grid", grid_shape=[5, 5], iterations=2,
                                     batch_size=6)
    assert sa.agent_sizes == single.agent_sizes
    sa.run(evaluator=single)
    assert sa.archive.num_elites > 0


def test_team_evaluator_options_and_errors():
    ev = mixme.TeamEvaluator(PointMass, num_envs=2, hidden=(4,), descriptor=final_xy,
                             episode_length=3, team_reward="sum",
                             fitness=lambda t: float(len(t.actions)))
    genes = np.zeros((3, ev.n_genes), dtype=np.float32)
    r = ev.evaluate(genes)
    assert r.lengths.tolist() == [3, 3, 3] and r.fitness.tolist() == [3.0, 3.0, 3.0]
    with pytest.raises(TypeError, match="float32"):
        ev.evaluate(genes.astype(np.float64))
    with pytest.raises(ValueError, match="n_teams"):
        ev.evaluate(genes[:, :-1])
    with pytest.raises(ValueError, match="team_reward"):
        mixme.TeamEvaluator(PointMass, descriptor=final_xy, team_reward="max")
    with pytest.raises(TypeError, match="descriptor"):
        mixme.TeamEvaluator(PointMass, descriptor=None)


def test_team_evaluator_on_the_projects_env_equals_the_engine():
    """Teams run through TeamEvaluator in mixme.make_env environments, reset to the states the
    engine's evaluation gives them, score as mixme.Evaluator does, bit for bit."""
    hidden = (8, 8)
    engine = mixme.Evaluator("hopper", hidden=hidden, episode_length=40, threads=1)
    genes = engine.initial_teams(6, seed=2)
    expected = engine.evaluate(genes, seed=2, iteration=0)
    ev = mixme.TeamEvaluator(lambda: mixme.make_env("hopper", episode_length=40), num_envs=4,
                             hidden=hidden, descriptor=lambda t: t.env.descriptor(),
                             reset=lambda env, seed, iteration, index: env.reset(
                                 seed=seed, options={"iteration": iteration, "index": index}))
    assert ev.agent_sizes == engine.agent_sizes
    r = ev.evaluate(genes, seed=2, iteration=0)
    assert np.array_equal(r.lengths, expected.lengths)
    assert np.array_equal(r.descriptors, expected.descriptors)
    assert np.array_equal(r.fitness, expected.fitness)
    assert r.env_steps == expected.env_steps
    # K episodes per team: the engine's keys and means
    engine2 = mixme.Evaluator("hopper", hidden=hidden, episode_length=40, threads=1, episodes=2)
    expected2 = engine2.evaluate(genes[:3], seed=2, iteration=5, first_index=1)
    ev2 = mixme.TeamEvaluator([mixme.make_env("hopper", episode_length=40) for _ in range(2)],
                              hidden=hidden, descriptor=lambda t: t.env.descriptor(),
                              episodes=2, reset=ev.reset_fn)
    r2 = ev2.evaluate(genes[:3], seed=2, iteration=5, first_index=1)
    assert np.array_equal(r2.fitness, expected2.fitness)
    assert np.array_equal(r2.descriptors, expected2.descriptors)
    assert np.array_equal(r2.lengths, expected2.lengths)
    assert r2.env_steps == expected2.env_steps
