"""Mix-ME from Python: quality-diversity over teams of cooperating agents.

    import mixme
    env = mixme.make_env("ant", partition="4x2")           # PettingZoo-style parallel env
    ev = mixme.Evaluator("hopper", hidden=(64, 64))         # batched engine evaluation
    algo = mixme.MapElites("configs/quick/hopper-mixme.yaml")   # ask / tell
    algo = mixme.MapElites.for_problem(agent_sizes=[10, 10], ranges=[(0, 1), (0, 1)])  # yours
    ev = mixme.TeamEvaluator(make_my_env, descriptor=f)     # teams in a PettingZoo-style env
    mixme.train(config, out="runs/x", progress=print)       # the CLI's `mixme train`
    run = mixme.load_run("runs/x")                          # config, metrics, archive
    mixme.view(run, "runs/x/view.html")                     # the archive explorer (HTML)

The API is documented in docs/PYTHON.md. `mixme.read` (the run-folder readers behind
`mixme plot`) needs only numpy, pandas, h5py and PyYAML; everything else needs the compiled
extension mixme._mixme (CMake option MIXME_BUILD_PYTHON).
"""

__version__ = "0.1.0"

_API = ("make_env", "Env", "Box", "TeamPolicy", "Evaluator", "Evaluation", "MapElites", "Archive",
        "train", "resume", "resolve_config", "config_keys", "load_run", "Run", "robot_names",
        "partitions", "integrator_names", "descriptor_names", "reward_names", "TeamEvaluator",
        "Trajectory", "view", "ParticleEnv")
__all__ = list(_API) + ["read"]


def __dir__():
    """Only the public API (not the helper modules the package is made of)."""
    return sorted(__all__ + ["__version__"])


try:
    from . import _core  # noqa: F401  (loads the extension, points it at the models)
except ImportError as _error:  # the readers still work without the extension
    _import_error = _error

    def __getattr__(name):
        if name in _API:
            raise ImportError(f"mixme.{name} needs the compiled extension mixme._mixme: "
                              f"{_import_error}") from _import_error
        if name == "read":
            import importlib
            return importlib.import_module(".read", __name__)
        raise AttributeError(f"module 'mixme' has no attribute '{name}'")
else:
    from .spaces import Box
    from .env import (Env, TeamPolicy, make_env, partitions, robot_names, integrator_names,
                      descriptor_names, reward_names)
    from .evaluation import Evaluation, Evaluator
    from .algorithm import Archive, MapElites, config_keys, resolve_config, resume, train
    from .runs import Run, load_run
    from .particles import ParticleEnv
    from .team import TeamEvaluator, Trajectory
    from .explorer import view
