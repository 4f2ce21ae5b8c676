"""marblebot.Env and marblebot.VectorEnv: the simulator behind the Gymnasium API.

The C++ side (runner/agent_env.h) is one Episode per env with an external-commands behaviour:
the action becomes the robot's command for one decision period (``env.decision_period_s``,
0.1 s = 10 ticks by default). Observations are what the robot perceives; ground truth is in
``info["truth"]`` only when the env is made with ``truth_in_info=True`` (for evaluation).
"""

from __future__ import annotations

import math
from typing import Any, Dict, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _marblebot
from . import spaces as _spaces
from ._config import config_args, resolve_data_path

try:  # pragma: no cover - Gymnasium is not installed on the project's machines
    import gymnasium as _gymnasium
    _EnvBase: Any = _gymnasium.Env
except ImportError:
    _gymnasium = None
    _EnvBase = object

ConfigLike = Union[None, str, Mapping[str, Any]]


def _env_args(map: str, config: ConfigLike, overrides: Any, camera: bool, detections: bool,
              localization: str, action: str, decision_period: Optional[float],
              time_limit: Optional[float], marbles: Optional[int],
              start: Optional[Sequence[float]], truth_in_info: bool) -> "_marblebot.EnvArgs":
    args = _marblebot.EnvArgs()
    args.map_path = resolve_data_path(map)
    extra = {}
    if decision_period is not None:
        extra["env.decision_period_s"] = decision_period
    if time_limit is not None:
        extra["env.time_limit_s"] = time_limit
    if marbles is not None:
        extra["marbles.count"] = marbles
    args.config_path, args.overrides = config_args(config, overrides, extra)
    args.start = None if start is None else [float(v) for v in start]
    args.action = action
    args.localization = localization
    args.camera = bool(camera)
    args.detections = bool(detections)
    args.truth_in_info = bool(truth_in_info)
    return args


def _observation_space(core: Any) -> Any:
    inf = math.inf
    keys = {
        "lidar": _spaces.box(0.0, core.range_max_m, (core.beams,), np.float32),
        "odometry": _spaces.box(-inf, inf, (3,), np.float64),
        "velocity": _spaces.box(-inf, inf, (2,), np.float64),
    }
    if core.has_estimate:
        keys["estimate"] = _spaces.box(-inf, inf, (3,), np.float64)
    if core.has_camera:
        keys["camera"] = _spaces.box(0, 255, tuple(core.camera_shape), np.uint8)
    if core.has_detections:
        keys["detections"] = _spaces.box(-inf, inf, (core.max_detections, 2), np.float32)
        keys["detection_count"] = _spaces.box(0, core.max_detections, (), np.int32)
    return _spaces.dict_space(keys)


def _action_space(core: Any) -> Any:
    return _spaces.box(np.array(core.action_low), np.array(core.action_high), (2,), np.float32)


class Env(_EnvBase):
    """The marble world as a Gymnasium environment (``gymnasium.Env`` when Gymnasium is
    installed).

    Args:
        map: ROS map YAML or image; relative paths are tried in the current folder, then in
            marblebot's data folder (``maps/bigworld.yaml`` is the default mission map).
        config: None (defaults), a YAML path, or a mapping ``{"section.key": value}`` or
            ``{"section": {"key": value}}`` over the defaults (unknown keys: ValueError).
        seed: the first reset's seed (default ``sim.seed``); later resets without a seed
            continue a deterministic sequence from it.
        camera: add the camera frame (H x W x 3 uint8, RGB) rendered at each step's end.
        detections: run the marble detector and marble map on every frame (implies camera) and
            add ``detections`` (range m, bearing rad; nearest first, zero rows past
            ``detection_count``).
        localization: ``"odom"`` or ``"pf"`` (adds ``estimate``, the particle filter's pose).
        action: ``"velocity"`` (speed m/s, turn rate rad/s CCW) or ``"wheels"`` (left and
            right wheel surface speeds, m/s). Actions beyond the space are clipped.
        decision_period, time_limit, marbles: shortcuts for ``env.decision_period_s``,
            ``env.time_limit_s`` and ``marbles.count``.
        start: (x, y[, theta]) in m, m, rad; default the map's start, else the most open place.
        truth_in_info: add ``info["truth"]`` (true pose, marbles x, y, collected) each step.
        render_mode: None or ``"rgb_array"`` (render() returns an H x W x 3 uint8 array).
        overrides: more config values, ``["section.key=value", ...]`` or a mapping.

    Observation (a dict): ``lidar`` (beams,) float32 in [0, range_max] (no return reads
    range_max), ``odometry`` (x, y, theta) wheel odometry composed onto the known start,
    ``velocity`` (measured speed, turn rate), and ``estimate`` / ``camera`` / ``detections``
    when asked. Reward: ``env.marble_reward`` per marble collected, minus
    ``env.collision_penalty`` per new collision and ``env.time_penalty_per_s`` per sim second.
    Terminated: every marble collected (or a collision with ``env.terminate_on_collision``);
    truncated: sim time reached ``env.time_limit_s``.
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, map: str = "maps/bigworld.yaml", config: ConfigLike = None,
                 seed: Optional[int] = None, camera: bool = False, *, detections: bool = False,
                 localization: str = "odom", action: str = "velocity",
                 decision_period: Optional[float] = None, time_limit: Optional[float] = None,
                 marbles: Optional[int] = None, start: Optional[Sequence[float]] = None,
                 truth_in_info: bool = False, render_mode: Optional[str] = None,
                 overrides: Any = None):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r}: expected None or 'rgb_array'")
        args = _env_args(map, config, overrides, camera, detections, localization, action,
                         decision_period, time_limit, marbles, start, truth_in_info)
        self._core = _marblebot.EnvCore(args, seed)
        self.render_mode = render_mode
        self.observation_space = _observation_space(self._core)
        self.action_space = _action_space(self._core)
        self.ticks_per_step: int = self._core.ticks_per_step
        self.decision_period_s: float = self._core.ticks_per_step * self._core.dt_s
        self._map_rgb: Optional[np.ndarray] = None

    def reset(self, *, seed: Optional[int] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Dict[str, np.ndarray], dict]:
        """Starts a new episode (new marbles, noise and odometry errors from the seed) and
        returns ``(observation, info)``. ``options`` is accepted for the Gymnasium contract and
        must be None or empty."""
        if options:
            raise ValueError(f"reset options {sorted(options)}: Env.reset takes none")
        if seed is not None and (not isinstance(seed, (int, np.integer)) or seed < 0):
            raise ValueError(f"seed {seed!r}: expected a non-negative integer")
        return self._core.reset(None if seed is None else int(seed))

    def step(self, action: Any) -> Tuple[Dict[str, np.ndarray], float, bool, bool, dict]:
        """Holds ``action`` for one decision period and returns ``(observation, reward,
        terminated, truncated, info)``. A wrong shape or dtype, or a NaN: ValueError; a step
        after the episode ended without reset(): RuntimeError."""
        return self._core.step(action)

    def render(self) -> Optional[np.ndarray]:
        """``render_mode="rgb_array"``: the camera frame when the env has a camera, else a top
        view of the map with the true robot (blue) and marbles (red), H x W x 3 uint8."""
        if self.render_mode is None:
            return None
        frame = self._core.camera_frame()
        if frame is not None:
            return frame
        return self._top_view()

    def _top_view(self) -> np.ndarray:
        if self._map_rgb is None:
            self._map_rgb = np.repeat(self._core.map_image[:, :, None], 3, axis=2)
        image = self._map_rgb.copy()
        truth = self._core.truth()
        if truth is None:
            return image
        resolution = self._core.map_resolution_m
        ox, oy = self._core.map_origin
        rows = image.shape[0]

        def disk(x: float, y: float, radius_m: float, colour: Tuple[int, int, int]) -> None:
            col, row = (x - ox) / resolution, rows - (y - oy) / resolution
            r = max(radius_m / resolution, 1.5)
            r0, r1 = int(max(row - r, 0)), int(min(row + r + 1, rows))
            c0, c1 = int(max(col - r, 0)), int(min(col + r + 1, image.shape[1]))
            rr, cc = np.mgrid[r0:r1, c0:c1]
            inside = (rr + 0.5 - row) ** 2 + (cc + 0.5 - col) ** 2 <= r * r
            image[r0:r1, c0:c1][inside] = colour

        for x, y, collected in truth["marbles"]:
            if not collected:
                disk(x, y, self._core.marble_radius_m, (220, 40, 40))
        x, y, theta = truth["pose"]
        disk(x, y, 0.25, (40, 40, 220))
        disk(x + 0.3 * math.cos(theta), y + 0.3 * math.sin(theta), 0.08, (255, 255, 255))
        return image

    def close(self) -> None:
        """Nothing to release early: the episode's memory goes with the env (Gymnasium's
        contract asks for the method)."""

    @property
    def unwrapped(self) -> "Env":
        return self

    def __enter__(self) -> "Env":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class VectorEnv:
    """``n`` Envs stepped together in C++ on worker threads with the GIL released; results
    are stacked numpy arrays (axis 0: the env). Env i's first seed is ``seed + i``. A finished
    env resets on its next step (Gymnasium's next-step autoreset): that step ignores its action,
    returns the new episode's first observation with reward 0, and ``infos["reset"][i]`` is
    True.

    Args: ``n``, ``threads`` (worker threads, the caller included; 0: one per core, at most
    n), and Env's keyword arguments (map, config, seed, camera, detections, localization,
    action, decision_period, time_limit, marbles, start, truth_in_info, overrides).
    """

    def __init__(self, n: int, map: str = "maps/bigworld.yaml", config: ConfigLike = None,
                 seed: Optional[int] = None, camera: bool = False, *, threads: int = 0,
                 detections: bool = False, localization: str = "odom", action: str = "velocity",
                 decision_period: Optional[float] = None, time_limit: Optional[float] = None,
                 marbles: Optional[int] = None, start: Optional[Sequence[float]] = None,
                 truth_in_info: bool = False, overrides: Any = None):
        args = _env_args(map, config, overrides, camera, detections, localization, action,
                         decision_period, time_limit, marbles, start, truth_in_info)
        self._core = _marblebot.VectorCore(int(n), args, seed, int(threads))
        self.num_envs: int = self._core.num_envs
        self.threads: int = self._core.threads
        self.single_observation_space = _observation_space(self._core)
        self.single_action_space = _action_space(self._core)
        low = np.tile(np.array(self._core.action_low), (self.num_envs, 1))
        high = np.tile(np.array(self._core.action_high), (self.num_envs, 1))
        self.action_space = _spaces.box(low, high, (self.num_envs, 2), np.float32)

    def reset(self, *, seed: Union[None, int, Sequence[int]] = None,
              options: Optional[Dict[str, Any]] = None) -> Tuple[Dict[str, np.ndarray], dict]:
        """New episodes for every env (seed: None, an int (env i: seed + i) or n ints)
        -> ``(observations, infos)``."""
        if options:
            raise ValueError(f"reset options {sorted(options)}: VectorEnv.reset takes none")
        return self._core.reset(seed)

    def step(self, actions: Any) -> Tuple[Dict[str, np.ndarray], np.ndarray, np.ndarray,
                                          np.ndarray, dict]:
        """Steps every env with its row of ``actions`` (n x 2) -> ``(observations, rewards,
        terminated, truncated, infos)``."""
        return self._core.step(actions)

    def close(self) -> None:
        """Nothing to release (the worker threads end with the object)."""

    def __enter__(self) -> "VectorEnv":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
