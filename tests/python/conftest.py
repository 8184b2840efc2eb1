"""Shared fixtures of the `import mixme` tests (run by ctest as python.pytest, or by hand:
PYTHONPATH=build/python MIXME_BIN=build/bin/mixme /usr/bin/python3 -m pytest tests/python).
Every test writes only into its own pytest tmp_path."""

import os
import subprocess

import pytest

import mixme  # noqa: F401  (fails at collection when the package is not on PYTHONPATH)

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# A small Hopper run: seconds on 2 cores, but every part of the loop (CVT, three operators).
SMALL_HOPPER = {
    "env": "hopper", "method": "mixme", "seed": 3, "iterations": 4, "batch_size": 16,
    "episode_length": 40, "policy": {"hidden": [8, 8]}, "checkpoint_every": 2,
    "archive": {"type": "cvt", "cells": 32, "cvt_samples": 2000}, "threads": 2,
}


@pytest.fixture
def small_config():
    return {k: (dict(v) if isinstance(v, dict) else v) for k, v in SMALL_HOPPER.items()}


def mixme_bin() -> str:
    path = os.environ.get("MIXME_BIN")
    if not path:
        pytest.skip("MIXME_BIN (the mixme executable) not set")
    return path


def run_cli(*args, check=True):
    """Runs the mixme CLI; returns the CompletedProcess."""
    proc = subprocess.run([mixme_bin(), *map(str, args)], capture_output=True, text=True)
    if check and proc.returncode != 0:
        raise AssertionError(f"mixme {' '.join(map(str, args))} failed: {proc.stderr}")
    return proc


def cli_error(*args) -> str:
    """The message of a CLI call that must fail with exit 2 ("mixme: error: <message>")."""
    proc = run_cli(*args, check=False)
    assert proc.returncode == 2, proc.stderr
    line = proc.stderr.strip().splitlines()[-1]
    assert line.startswith("mixme: error: "), proc.stderr
    return line[len("mixme: error: "):]


def write_yaml(path, config: dict) -> str:
    import yaml
    with open(path, "w") as f:
        yaml.safe_dump(config, f)
    return str(path)
