"""A minimal Box space (shape, low, high, dtype), or Gymnasium's own when it is importable
(Gymnasium is not packaged in Debian 12)."""

from __future__ import annotations

import numpy as np

try:  # pragma: no cover - depends on the machine
    from gymnasium.spaces import Box as _GymBox
except ImportError:
    _GymBox = None


class _Box:
    """A box in R^n: every value in [low, high]; the subset of gymnasium.spaces.Box that the
    environments use."""

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.shape = shape
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        """Uniform in the bounded dimensions, normal where a bound is infinite."""
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        x = self._rng.uniform(low, high)
        unbounded = ~(np.isfinite(self.low) & np.isfinite(self.high))
        x[unbounded] = self._rng.normal(size=int(unbounded.sum()))
        return np.clip(x, self.low, self.high).astype(self.dtype)

    def contains(self, x) -> bool:
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    __contains__ = contains

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"

    def __eq__(self, other):
        return (isinstance(other, _Box) and self.shape == other.shape
                and self.dtype == other.dtype and np.array_equal(self.low, other.low)
                and np.array_equal(self.high, other.high))


# gymnasium.spaces.Box if Gymnasium is installed, else the minimal one above.
Box = _GymBox if _GymBox is not None else _Box

try:  # pragma: no cover - depends on the machine
    from gymnasium.spaces import Discrete as _GymDiscrete
except ImportError:
    _GymDiscrete = None


class _Discrete:
    """The integers 0 .. n-1; the subset of gymnasium.spaces.Discrete the environments use."""

    def __init__(self, n: int, seed=None):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        return int(self._rng.integers(self.n))

    def contains(self, x) -> bool:
        return isinstance(x, (int, np.integer)) and not isinstance(x, bool) and 0 <= x < self.n

    __contains__ = contains

    def __repr__(self):
        return f"Discrete({self.n})"

    def __eq__(self, other):
        return isinstance(other, _Discrete) and self.n == other.n


Discrete = _GymDiscrete if _GymDiscrete is not None else _Discrete
