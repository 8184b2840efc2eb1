"""mixme.MapElites (ask/tell) and mixme.train: the CLI's configuration, run folder and numbers."""

import os

import numpy as np
import pytest

import mixme
from conftest import SOURCE, cli_error, run_cli, write_yaml


def read_csv_rows(path):
    with open(path) as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    wall = header.index("wall_time")
    rows = [[v for i, v in enumerate(line.split(",")) if i != wall] for line in lines[1:]]
    return [h for h in header if h != "wall_time"], rows


def _without_wall_time(csv_bytes):
    """metrics.csv text (as the checkpoint records it) without its wall_time column."""
    rows = csv_bytes.decode().splitlines()
    return [",".join(f for i, f in enumerate(r.split(",")) if i != 3) for r in rows]


def checkpoint_content(path):
    """Every dataset and attribute of checkpoint.h5 but the run's identity and wall times
    (run_id, wall_time, the digest over the attributes, the wall_time column of the
    recorded metrics)."""
    import h5py
    out = {}
    with h5py.File(path, "r") as f:
        for k, v in f.attrs.items():
            if k not in ("wall_time", "run_id", "attributes_digest"):
                out["@" + k] = np.asarray(v).tolist()

        def visit(name, obj):
            if not hasattr(obj, "shape"):
                return
            data = obj[...].tobytes()
            out[name] = _without_wall_time(data) if name == "metrics_csv" else data
        f.visititems(visit)
    return out


def assert_same_run_folder(a, b):
    with open(os.path.join(a, "config.yaml")) as fa, open(os.path.join(b, "config.yaml")) as fb:
        assert fa.read() == fb.read()
    assert read_csv_rows(os.path.join(a, "metrics.csv")) == read_csv_rows(
        os.path.join(b, "metrics.csv"))
    assert checkpoint_content(os.path.join(a, "checkpoint.h5")) == checkpoint_content(
        os.path.join(b, "checkpoint.h5"))
    with open(os.path.join(a, "status")) as fa, open(os.path.join(b, "status")) as fb:
        assert fa.read() == fb.read() == "finished\n" or fa.read() == fb.read()
    assert sorted(os.listdir(a)) == sorted(os.listdir(b))


def test_train_equals_cli_bit_for_bit(tmp_path, small_config):
    cfg_path = write_yaml(tmp_path / "small.yaml", small_config)
    run_cli("train", "--config", cfg_path, "--out", tmp_path / "cli", "--quiet")
    rows = []
    result = mixme.train(small_config, out=tmp_path / "py", progress=rows.append)
    assert result["status"] == "finished" and result["iteration"] == 4
    assert [r["iteration"] for r in rows] == [0, 1, 2, 3, 4]
    assert_same_run_folder(str(tmp_path / "cli"), str(tmp_path / "py"))
    # A YAML path and overrides are the CLI's --config and --set.
    mixme.train(cfg_path, out=tmp_path / "py2", overrides={"iterations": 4})
    assert_same_run_folder(str(tmp_path / "cli"), str(tmp_path / "py2"))


def test_ask_tell_equals_train(tmp_path, small_config):
    mixme.train(small_config, out=tmp_path / "run")
    algo = mixme.MapElites(small_config)
    assert algo.iteration == -1 and algo.next_iteration == 0
    rows = []
    while not algo.done:
        genes = algo.ask()
        assert genes.dtype == np.float32 and genes.shape == (16, algo.n_genes)
        result = algo.evaluate(genes)
        rows.append(algo.tell(result.fitness, result.descriptors, result.lengths))
    assert algo.iteration == 4 and len(algo.metrics) == 5
    run = mixme.load_run(tmp_path / "run")
    frame = run.metrics.drop(columns=["wall_time"])
    assert list(frame.columns) == list(algo.metrics.columns)
    assert np.array_equal(frame.to_numpy(), algo.metrics.to_numpy())
    archive, stored = algo.archive, run.archive
    for name in ("fitness", "descriptors", "genes", "centroids", "filled"):
        assert np.array_equal(getattr(archive, name), getattr(stored, name), equal_nan=True), name
    assert archive.best_cell() == run.best_cell()
    assert np.array_equal(archive.team(run.best_cell()), run.best_team())
    assert algo.config == mixme.resolve_config(run.config)


def test_own_python_evaluation_replaces_builtin(tmp_path):
    """A numpy objective on the sphere benchmark's layout: the archive holds what was told."""
    algo = mixme.MapElites({"task": "sphere", "iterations": 3, "batch_size": 32, "seed": 1,
                            "dimension": 8, "agents": 2,
                            "archive": {"type": "grid", "grid_shape": [5, 5],
                                        "low": [-1, -1], "high": [1, 1]}})
    told = []
    while not algo.done:
        genes = algo.ask().astype(np.float64)
        fitness = -np.sum((genes - 0.25) ** 2, axis=1)
        descriptors = np.clip(genes[:, :2], -1, 1)
        algo.tell(fitness, descriptors)
        told.append(fitness)
    archive = algo.archive
    assert archive.num_elites > 0
    assert set(archive.fitness[archive.filled]) <= set(np.concatenate(told))
    assert algo.metrics["max_fitness"].iloc[-1] == archive.fitness[archive.filled].max()
    # The same loop told the built-in sphere evaluation equals `mixme train` on it.
    same = mixme.MapElites({"task": "sphere", "iterations": 3, "seed": 1})
    same.run()
    ref = mixme.MapElites({"task": "sphere", "iterations": 3, "seed": 1})
    while not ref.done:
        ref.tell(ref.evaluate(ref.ask()))
    assert np.array_equal(same.archive.fitness, ref.archive.fitness, equal_nan=True)


def test_progress_exception_interrupts_cleanly_and_resume_matches(tmp_path, small_config):
    mixme.train(small_config, out=tmp_path / "full")

    def stop_at_2(row):
        if row["iteration"] == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        mixme.train(small_config, out=tmp_path / "cut", progress=stop_at_2)
    with open(tmp_path / "cut" / "status") as f:
        assert f.read().strip() == "interrupted"
    result = mixme.resume(tmp_path / "cut")
    assert result["status"] == "finished" and result["iteration"] == 4
    assert read_csv_rows(tmp_path / "full" / "metrics.csv") == read_csv_rows(
        tmp_path / "cut" / "metrics.csv")
    assert checkpoint_content(tmp_path / "full" / "checkpoint.h5") == checkpoint_content(
        tmp_path / "cut" / "checkpoint.h5")


def test_config_errors_match_cli(tmp_path, small_config):
    msg = cli_error("train", "--env", "hopper", "--set", "nosuch=1", "--out", tmp_path / "a")
    with pytest.raises(ValueError) as e:
        mixme.MapElites({"env": "hopper"}, overrides=["nosuch=1"])
    assert str(e.value) == msg
    with pytest.raises(ValueError) as e:
        mixme.train({"env": "hopper"}, out=tmp_path / "b", overrides={"nosuch": 1})
    assert str(e.value) == msg
    msg = cli_error("train", "--set", "env=cat", "--out", tmp_path / "c")
    with pytest.raises(ValueError) as e:
        mixme.MapElites({"env": "cat"})
    assert str(e.value) == msg
    msg = cli_error("train", "--env", "hopper", "--set", "method=best", "--out", tmp_path / "d")
    with pytest.raises(ValueError) as e:
        mixme.MapElites({"env": "hopper", "method": "best"})
    assert str(e.value) == msg
    missing = str(tmp_path / "missing.yaml")
    msg = cli_error("train", "--config", missing, "--out", tmp_path / "e")
    with pytest.raises(FileNotFoundError) as e:
        mixme.MapElites(missing)
    assert str(e.value) == msg
    with pytest.raises(TypeError):
        mixme.MapElites(42)
    # An existing run folder is never overwritten, as with the CLI.
    mixme.train(small_config, out=tmp_path / "run")
    msg = cli_error("train", "--config", write_yaml(tmp_path / "s.yaml", small_config), "--out",
                    tmp_path / "run")
    with pytest.raises(ValueError) as e:
        mixme.train(small_config, out=tmp_path / "run")
    assert str(e.value) == msg


def test_tell_errors(small_config):
    algo = mixme.MapElites(small_config)
    with pytest.raises(ValueError, match="without a pending ask"):
        algo.tell(np.zeros(16), np.zeros((16, 1)))
    genes = algo.ask()
    with pytest.raises(ValueError, match=r"fitness has shape \(3,\)"):
        algo.tell(np.zeros(3), np.zeros((16, 1)))
    with pytest.raises(ValueError, match="descriptors has shape"):
        algo.tell(np.zeros(16), np.zeros((16, 2)))
    with pytest.raises(TypeError, match="numbers"):
        algo.tell(np.array(["a"] * 16), np.zeros((16, 1)))
    with pytest.raises(TypeError, match="float32"):
        algo.evaluate(genes.astype(np.float64))
    algo.tell(algo.evaluate(genes))
    assert algo.iteration == 0


def test_config_keys_documented():
    keys = mixme.config_keys()
    assert "archive.cells" in keys and keys["iterations"]
    cfg = mixme.resolve_config(os.path.join(SOURCE, "configs", "quick", "hopper-mixme.yaml"))
    assert cfg["env"] == "hopper" and cfg["iterations"] == 50


def test_ctrl_c_stops_train_cleanly(tmp_path, small_config):
    """SIGINT during mixme.train: checkpoint, status "interrupted", KeyboardInterrupt raised."""
    import signal
    import subprocess
    import sys
    import time
    small_config.update(iterations=100000, threads=1)
    script = tmp_path / "train.py"
    script.write_text(
        "import signal, sys, mixme\n"
        "signal.signal(signal.SIGINT, signal.default_int_handler)  # not ignored if inherited\n"
        f"cfg = {small_config!r}\n"
        "try:\n"
        f"    mixme.train(cfg, out={str(tmp_path / 'run')!r})\n"
        "except KeyboardInterrupt:\n"
        "    print('KeyboardInterrupt', flush=True)\n")
    proc = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, text=True)
    metrics = tmp_path / "run" / "metrics.csv"
    deadline = time.time() + 120
    while time.time() < deadline and (not metrics.exists() or
                                      len(metrics.read_text().splitlines()) < 4):
        time.sleep(0.2)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 0 and "KeyboardInterrupt" in out
    assert (tmp_path / "run" / "status").read_text().strip() == "interrupted"
    run = mixme.load_run(tmp_path / "run")
    assert run.iteration >= 2


def test_operator_columns_follow_the_mix(tmp_path):
    """An operator added through the operator table (mix.gaussian, mix.sbx) gets its
    metrics columns in ask/tell, in train()'s metrics.csv and in the reader."""
    from mixme import read as mr
    config = {"task": "sphere", "dimension": 8, "batch_size": 12, "iterations": 3, "seed": 4,
              "archive": {"grid_shape": [8, 8]},
              "mix": {"isoline": 1, "gaussian": 1, "sbx": 1}, "gaussian": {"sigma": 0.05}}
    assert mixme._core.ext.operator_names()[:3] == ["mutation", "isoline", "crossover"]
    mixme.train(config, out=tmp_path / "run")
    algo = mixme.MapElites(config)
    while not algo.done:
        result = algo.evaluate(algo.ask())
        algo.tell(result.fitness, result.descriptors, result.lengths)
    frame = mixme.load_run(tmp_path / "run").metrics
    assert mr.metrics_operators(frame) == ["mutation", "isoline", "crossover", "gaussian", "sbx"]
    assert list(frame.columns) == mr.metrics_columns(mr.metrics_operators(frame))
    assert list(frame.drop(columns=["wall_time"]).columns) == algo.metrics_columns
    assert np.array_equal(frame.drop(columns=["wall_time"]).to_numpy(), algo.metrics.to_numpy())
    assert frame["emitted_gaussian"].iloc[-1] == 4 and frame["emitted_sbx"].iloc[-1] == 4
    # The paper's mixes keep the historical columns.
    assert mixme.MapElites({"task": "sphere"}).metrics_columns == [
        c for c in mr.METRICS_COLUMNS if c != "wall_time"]


def _sphere(genes):
    g = genes.astype(np.float64)
    return -np.sum(g**2, axis=1), np.clip(g[:, :2], -5, 5)


def test_tell_validates_and_reports_add_status():
    algo = mixme.MapElites({"task": "sphere", "iterations": 2, "batch_size": 8, "seed": 1})
    genes = algo.ask()
    fitness, descriptors = _sphere(genes)
    n = len(fitness)
    # Lengths: whole, finite, non-negative numbers of control steps.
    for bad, shown in ((np.nan, "nan"), (-1.0, "-1.0"), (np.inf, "inf"), (2.5, "2.5"),
                       (2.0**40, "1099511627776.0")):
        lengths = np.full(n, 3.0)
        lengths[2] = bad
        with pytest.raises(ValueError, match=rf"lengths\[2\] must be a whole number of control "
                                             rf"steps in \[0, 2\*\*31 - 1\], got {shown}"):
            algo.tell(fitness, descriptors, lengths)
    with pytest.raises(ValueError, match=r"env_steps must be an integer in \[0, .*got -5"):
        algo.tell(fitness, descriptors, env_steps=-5)
    with pytest.raises(TypeError, match=r"env_steps .* got nan"):
        algo.tell(fitness, descriptors, env_steps=float("nan"))
    # Non-finite fitness and descriptors: rejected, reported per solution, never archived.
    fitness[0], fitness[1], fitness[2] = np.inf, -np.inf, np.nan
    descriptors[3, 1] = np.nan
    descriptors[4, 0] = np.inf
    row = algo.tell(fitness, descriptors, np.full(n, 3, dtype=np.int64))
    assert row["env_steps"] == 3 * n and row["evaluations"] == n
    status, cells = row["add_status"], row["add_cell"]
    assert status.dtype == np.int8 and status.shape == (n,) and cells.dtype == np.int32
    assert list(status[:5]) == [mixme.algorithm.ADD_REJECTED] * 5
    assert list(cells[:5]) == [-1] * 5
    assert set(status[5:]) <= {mixme.algorithm.ADD_NEW, mixme.algorithm.ADD_DISCARDED}
    archive = algo.archive
    assert archive.num_elites == int((status == mixme.algorithm.ADD_NEW).sum())
    for b in np.flatnonzero(status == mixme.algorithm.ADD_NEW):
        assert archive.filled[cells[b]] and archive.fitness[cells[b]] == fitness[b]
    # An elite told again with a better fitness improves its cell; a worse one is discarded.
    genes = algo.ask()
    fitness, descriptors = _sphere(genes)
    best = int(np.flatnonzero(status == mixme.algorithm.ADD_NEW)[0])
    descriptors[0] = archive.descriptors[cells[best]]
    fitness[0] = archive.fitness[cells[best]] + 1.0
    descriptors[1] = archive.descriptors[cells[best]]
    fitness[1] = archive.fitness[cells[best]] - 1.0
    row = algo.tell(fitness, descriptors)
    assert row["add_status"][0] == mixme.algorithm.ADD_IMPROVED
    assert row["add_status"][1] == mixme.algorithm.ADD_DISCARDED
    assert row["add_cell"][0] == row["add_cell"][1] == cells[best]
    # The metrics frame holds only metrics.csv's columns.
    assert list(algo.metrics.columns) == algo.metrics_columns
    # Tell (and ask) after done: a clear error, nothing changes.
    algo.tell(*_sphere(algo.ask()))
    assert algo.done
    with pytest.raises(RuntimeError, match="after the run is done: its 2 iterations"):
        algo.tell(fitness, descriptors)
    with pytest.raises(RuntimeError, match="after the run is done"):
        algo.ask()
    assert algo.iteration == 2 and len(algo.metrics) == 3


def test_evaluate_status_matches_archive(small_config):
    """The built-in evaluation's tell: each ADD_NEW / ADD_IMPROVED team is in its cell."""
    algo = mixme.MapElites(small_config)
    genes = algo.ask()
    row = algo.tell(algo.evaluate(genes))
    archive = algo.archive
    for b, (s, c) in enumerate(zip(row["add_status"], row["add_cell"])):
        if s > 0:
            assert np.array_equal(archive.genes[c], genes[b])
    assert int((row["add_status"] == mixme.algorithm.ADD_NEW).sum()) == archive.num_elites


FIELDS = ("fitness", "descriptors", "genes", "centroids", "filled")


def test_archive_is_read_only_fetched_once_and_a_snapshot(small_config):
    """MapElites.archive: the same read-only Archive until the next tell(), each array fetched
    on first read (reading fitness does not copy the genes), and an Archive taken before a
    tell() keeps its content."""
    algo = mixme.MapElites(small_config)
    algo.tell(algo.evaluate(algo.ask()))
    a = algo.archive
    assert algo.archive is a and a.fitness is a.fitness
    assert a.num_elites > 0 and "genes" not in a._arrays
    before = algo._core.archive()  # the engine's full copy of this content
    for name in FIELDS:
        array = getattr(a, name)
        assert not array.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            array[0] = 0
    assert a.centroids.base is not None  # a view of the tessellation's centroids
    algo.tell(algo.evaluate(algo.ask()))
    b = algo.archive
    assert b is not a
    after = algo._core.archive()
    for name in FIELDS:
        assert np.array_equal(getattr(a, name), before[name], equal_nan=True), name
        assert np.array_equal(getattr(b, name), after[name], equal_nan=True), name
    assert a.agent_sizes == b.agent_sizes == algo.agent_sizes and a.archive_type == "cvt"
    # An Archive read only partly before the next tell() still gives its own genes.
    c = algo.archive
    c.fitness
    algo.tell(algo.evaluate(algo.ask()))
    assert np.array_equal(c.genes, after["genes"])
