"""Loads the extension mixme._mixme and tells the engine where the robot models are, and
converts the engine's errors into the Python exceptions a caller expects."""

import importlib.util as _util
import os

# The extension module's CMake target (cmake/MixmePython.cmake), named in the message below.
MODULE_TARGET = "mixme_python"

if _util.find_spec(__package__ + "._mixme") is None:
    # Without this check Python reports "cannot import name '_mixme' from partially
    # initialized module 'mixme' (most likely due to a circular import)".
    raise ImportError(
        "the compiled extension is not built: run ./scripts/build.sh (or cmake --build build "
        f"--target {MODULE_TARGET}), then import mixme from <build>/python (PYTHONPATH) or "
        f"an installed tree (no mixme/_mixme*.so next to {os.path.dirname(__file__)})",
        name=__package__ + "._mixme")

from . import _mixme  # noqa: E402,F401

try:
    from . import _paths
except ImportError:  # a source-tree copy of the package, without the generated paths
    _paths = None

if "MIXME_MODELS" not in os.environ and _paths is not None and os.path.isdir(_paths.MODELS_DIR):
    os.environ["MIXME_MODELS"] = _paths.MODELS_DIR

ext = _mixme


def not_found(path: str, call):
    """Runs call(); if path does not exist, the engine's ValueError (the CLI's message) is
    raised as FileNotFoundError with the same message."""
    missing = not os.path.exists(path)
    try:
        return call()
    except ValueError as e:
        if missing:
            raise FileNotFoundError(str(e)) from None
        raise
