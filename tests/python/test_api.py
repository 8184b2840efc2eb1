"""The package's surface: dir() shows only the public API, type stubs ship with it, and a
missing extension says how to build it."""

import ast
import os
import shutil
import subprocess
import sys

import mixme

PUBLIC = {"make_env", "Env", "Box", "TeamPolicy", "Evaluator", "Evaluation", "MapElites",
          "Archive", "train", "resume", "resolve_config", "config_keys", "load_run", "Run",
          "robot_names", "partitions", "integrator_names", "descriptor_names", "reward_names",
          "read", "TeamEvaluator",
          "Trajectory", "view", "ParticleEnv"}


def test_dir_shows_only_the_public_api():
    names = {n for n in dir(mixme) if not n.startswith("__")}
    assert names == PUBLIC
    for name in PUBLIC:
        assert getattr(mixme, name) is not None
    read_names = set(dir(mixme.read))
    for private in ("np", "os", "dataclasses", "Run", "annotations", "Any", "Optional"):
        assert private not in read_names, private
    assert {"read_run", "read_metrics", "read_checkpoint", "RunRecord", "RunError"} <= read_names
    for name in mixme.read.__all__:  # __all__ lists only names the module defines
        assert hasattr(mixme.read, name), name


def test_type_stubs_ship_with_the_package():
    package = os.path.dirname(mixme.__file__)
    assert os.path.isfile(os.path.join(package, "py.typed"))
    stub = os.path.join(package, "_mixme.pyi")
    tree = ast.parse(open(stub).read())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    ext = mixme._core.ext
    public = {n for n in dir(ext) if not n.startswith("_")}
    assert stubbed == public
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef)):
        members = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)}
        actual = {n for n in dir(getattr(ext, cls.name)) if not n.startswith("_")}
        assert members - {"__init__"} == actual, cls.name


def test_missing_extension_says_how_to_build_it(tmp_path):
    """A package copy without the compiled module (the build tree after cmake configure, or a
    source checkout): import works, the readers work, the API says what to build."""
    package = os.path.dirname(mixme.__file__)
    copy = tmp_path / "mixme"
    shutil.copytree(package, copy, ignore=shutil.ignore_patterns("_mixme*.so", "__pycache__"))
    code = ("import mixme\n"
            "assert callable(mixme.read.read_run)\n"
            "try:\n"
            "    mixme.robot_names()\n"
            "except ImportError as e:\n"
            "    print(e)\n")
    env = dict(os.environ, PYTHONPATH=str(tmp_path))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env,
                          cwd=str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    message = proc.stdout
    assert "the compiled extension is not built: run ./scripts/build.sh (or cmake --build build " \
           "--target mixme_python)" in message, message
    assert "circular import" not in message
    proc = subprocess.run([sys.executable, "-c", "from mixme import Env"], capture_output=True,
                          text=True, env=env, cwd=str(tmp_path))
    assert proc.returncode != 0 and "the compiled extension is not built" in proc.stderr
