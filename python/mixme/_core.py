"""Loads the extension mixme._mixme and tells the engine where the robot models are, and
converts the engine's errors into the Python exceptions a caller expects."""

from __future__ import annotations

import os

from . import _mixme  # noqa: F401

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
