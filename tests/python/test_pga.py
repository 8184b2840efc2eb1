"""mixme.MapElites with a PGA-ME method (mix.pg > 0), on a robot and on the particle world:
step()/run() learn from the task's own rollouts and equal `mixme train` bit for bit; a tell()
of outside evaluations is refused."""

import pytest

import mixme
from conftest import run_cli, write_yaml
from test_algorithm import assert_same_run_folder

TINY_PGA = {
    "env": "hopper", "method": "pga-mixme", "iterations": 2, "batch_size": 8,
    "episode_length": 20, "policy": {"hidden": [8]}, "archive": {"cells": 16, "cvt_samples": 400},
    "threads": 2, "seed": 3,
    "td3": {"critic_steps": 4, "hidden": 16, "batch": 16, "buffer": 500},
    "pg": {"steps": 2, "batch": 16},
}
# The same on simple_spread (continuous actions), 4 agents.
TINY_SPREAD_PGA = dict(TINY_PGA, env="simple_spread", agents=4, episode_length=25)


@pytest.mark.parametrize("config", [TINY_PGA, TINY_SPREAD_PGA], ids=["hopper", "simple_spread"])
def test_map_elites_pga_run_equals_cli_and_saves_its_learned_state(tmp_path, config):
    cfg_path = write_yaml(tmp_path / "pga.yaml", config)
    run_cli("train", "--config", cfg_path, "--out", tmp_path / "cli", "--quiet")
    algo = mixme.MapElites(config)
    rows = []
    algo.run(progress=rows.append)
    assert [r["iteration"] for r in rows] == [0, 1, 2]
    assert rows[-1]["emitted_pg"] == 4  # half of 8 (one of them the greedy actor team)
    algo.save(tmp_path / "py")
    assert_same_run_folder(str(tmp_path / "cli"), str(tmp_path / "py"))
    import h5py
    with h5py.File(tmp_path / "py" / "checkpoint.h5", "r") as f:
        assert f["gradient_state"].shape[0] > 500 * 4  # the replay buffer is in it


def test_pga_refuses_outside_evaluations(tmp_path):
    algo = mixme.MapElites(TINY_PGA)
    genes = algo.ask()
    result = algo.evaluate(genes)
    with pytest.raises(ValueError, match="transitions"):
        algo.tell(result)
    with pytest.raises(ValueError, match="transitions"):
        algo.step(evaluator=object())
