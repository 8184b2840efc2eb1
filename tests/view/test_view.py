"""mixme.view(run, out) writes the same page as `mixme view --run RUN --out OUT`, byte for byte."""

import os
import subprocess
import tempfile

import pytest

import mixme

MIXME_BIN = os.environ["MIXME_BIN"]


@pytest.fixture(scope="module")
def run_dir():
    with tempfile.TemporaryDirectory(prefix="mixme_pyview_") as tmp:
        run = os.path.join(tmp, "run")
        subprocess.run([MIXME_BIN, "train", "--env", "hopper", "--method", "naive", "--seed", "2",
                        "--out", run, "--set", "iterations=2", "--set", "batch_size=32",
                        "--set", "episode_length=40", "--set", "archive.cells=32",
                        "--set", "archive.cvt_samples=2000", "--set", "policy.hidden=[8]",
                        "--set", "threads=2"], check=True, capture_output=True)
        yield run


def test_view_equals_the_cli_page(run_dir, tmp_path):
    cli_page = tmp_path / "cli.html"
    subprocess.run([MIXME_BIN, "view", "--run", run_dir, "--out", str(cli_page), "--replays", "3"],
                   check=True, capture_output=True)
    info = mixme.view(mixme.load_run(run_dir), tmp_path / "py.html", replays=3)
    assert info["path"] == str(tmp_path / "py.html")
    assert info["bytes"] == os.path.getsize(info["path"])
    assert len(info["replay_cells"]) == 3
    assert info["replay_cells"][0] == mixme.load_run(run_dir).best_cell()
    assert (tmp_path / "py.html").read_bytes() == cli_page.read_bytes()


def test_view_refuses_to_overwrite_and_bad_cells(run_dir, tmp_path):
    out = tmp_path / "page.html"
    out.write_text("keep")
    with pytest.raises(FileExistsError):
        mixme.view(run_dir, out)
    assert out.read_text() == "keep"
    with pytest.raises(ValueError, match="outside the archive"):
        mixme.view(run_dir, tmp_path / "other.html", cells=[10**6])
    assert not (tmp_path / "other.html").exists()
