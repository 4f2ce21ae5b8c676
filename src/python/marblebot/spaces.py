"""Observation and action spaces: Gymnasium's own when it is importable, else these two small
classes with the same constructor, attributes (shape, dtype, low, high) and methods (sample,
contains, seed), so code written against ``gymnasium.spaces`` runs either way."""

from __future__ import annotations

from typing import Any, Dict as _DictType, Optional, Sequence

import numpy as np

try:  # pragma: no cover - Gymnasium is not installed on the project's machines
    from gymnasium import spaces as _gymnasium_spaces
except ImportError:  # the fallback below
    _gymnasium_spaces = None


class Space:
    """Base of the fallback spaces: a shape, a dtype and a seeded generator."""

    def __init__(self, shape: Optional[Sequence[int]], dtype: Any, seed: Optional[int] = None):
        self.shape = None if shape is None else tuple(int(s) for s in shape)
        self.dtype = None if dtype is None else np.dtype(dtype)
        self.np_random = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        """Reseeds sample()."""
        self.np_random = np.random.default_rng(seed)
        return [seed]

    def __contains__(self, x: Any) -> bool:
        return self.contains(x)


class Box(Space):
    """A box in R^n (or in the integers, for integer dtypes), like gymnasium.spaces.Box:
    ``Box(low, high, shape=None, dtype=np.float32, seed=None)``."""

    def __init__(self, low: Any, high: Any, shape: Optional[Sequence[int]] = None,
                 dtype: Any = np.float32, seed: Optional[int] = None):
        if shape is None:
            shape = np.shape(low) if np.ndim(low) else np.shape(high)
        super().__init__(shape, dtype, seed)
        self.low = np.full(self.shape, low, dtype=self.dtype) if np.ndim(low) == 0 else \
            np.asarray(low, dtype=self.dtype)
        self.high = np.full(self.shape, high, dtype=self.dtype) if np.ndim(high) == 0 else \
            np.asarray(high, dtype=self.dtype)
        if self.low.shape != self.shape or self.high.shape != self.shape:
            raise ValueError(f"Box: low {self.low.shape} and high {self.high.shape} must have "
                             f"shape {self.shape}")

    def sample(self) -> np.ndarray:
        """A uniform sample (bounded dimensions; unbounded ones from a normal distribution)."""
        if self.dtype.kind in "iu":
            return self.np_random.integers(self.low, self.high, endpoint=True,
                                           size=self.shape).astype(self.dtype)
        low = np.where(np.isfinite(self.low), self.low, -1.0)
        high = np.where(np.isfinite(self.high), self.high, 1.0)
        x = self.np_random.uniform(low, high, size=self.shape)
        unbounded = ~(np.isfinite(self.low) & np.isfinite(self.high))
        if unbounded.any():
            x = np.where(unbounded, self.np_random.normal(size=self.shape), x)
        return x.astype(self.dtype)

    def contains(self, x: Any) -> bool:
        x = np.asarray(x)
        if x.shape != self.shape:
            return False
        if self.dtype.kind in "iu" and x.dtype.kind not in "iu":
            return False
        return bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self) -> str:
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


class Dict(Space):
    """A dictionary of spaces, like gymnasium.spaces.Dict: ``Dict({"key": space, ...})``."""

    def __init__(self, spaces: _DictType[str, Space], seed: Optional[int] = None):
        super().__init__(None, None, seed)
        self.spaces = dict(spaces)
        if seed is not None:
            self.seed(seed)

    def seed(self, seed: Optional[int] = None) -> list:
        seeds = np.random.SeedSequence(seed).spawn(len(self.spaces))
        for space, s in zip(self.spaces.values(), seeds):
            space.seed(int(s.generate_state(1)[0]))
        return [seed]

    def sample(self) -> dict:
        return {key: space.sample() for key, space in self.spaces.items()}

    def contains(self, x: Any) -> bool:
        return isinstance(x, dict) and x.keys() == self.spaces.keys() and all(
            space.contains(x[key]) for key, space in self.spaces.items())

    def __getitem__(self, key: str) -> Space:
        return self.spaces[key]

    def keys(self):
        return self.spaces.keys()

    def __repr__(self) -> str:
        return "Dict(" + ", ".join(f"{k}: {v}" for k, v in self.spaces.items()) + ")"


def box(low: Any, high: Any, shape: Sequence[int], dtype: Any) -> Any:
    """A Box: Gymnasium's when importable, else the fallback above."""
    if _gymnasium_spaces is not None:  # pragma: no cover
        return _gymnasium_spaces.Box(low=low, high=high, shape=tuple(shape), dtype=dtype)
    return Box(low, high, shape, dtype)


def dict_space(spaces: _DictType[str, Any]) -> Any:
    """A Dict space: Gymnasium's when importable, else the fallback above."""
    if _gymnasium_spaces is not None:  # pragma: no cover
        return _gymnasium_spaces.Dict(spaces)
    return Dict(spaces)


def using_gymnasium() -> bool:
    """True when the spaces are Gymnasium's own."""
    return _gymnasium_spaces is not None
