"""The robot stack from Python: a whole mission (run), and the modules on their own (rooms and
route, localization along a CARMEN log, marble detection in an image, Q-learning on a road
map). Each calls the same C++ libraries as the ``marblebot`` command line."""

from __future__ import annotations

import json
import os
import tempfile
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _marblebot
from ._config import config_args, data_dir, resolve_data_path


def _on(value: Any, name: str) -> bool:
    if isinstance(value, bool):
        return value
    if value in ("on", "fuzzy"):
        return True
    if value == "off":
        return False
    raise ValueError(f"{name} {value!r}: expected True / False or 'on' / 'off'")


def run(map: str = "maps/bigworld.yaml", config: Any = None, *, seed: Optional[int] = None,
        duration: Optional[float] = None, marbles: Optional[int] = None,
        start: Optional[Sequence[float]] = None, out: Optional[str] = None,
        localization: str = "pf", route: str = "tsp", planner: str = "ompl",
        avoidance: Any = "fuzzy", vision: Any = "on", collect: Any = "on",
        video: bool = False, carmen_log: Optional[str] = None,
        overrides: Any = None) -> Dict[str, Any]:
    """Runs the mission as ``marblebot run`` does and returns summary.json as a dict.

    The keywords are run's options: ``--map``, ``--config`` (or a mapping of values),
    ``--seed``, ``--duration`` (sim s), ``--marbles``, ``--start (x, y[, theta])``,
    ``--out`` (the usual output files are written only when given), ``--localization
    pf|odom|truth``, ``--route tsp|greedy|qlearn|none``, ``--planner ompl|straight``,
    ``--avoidance fuzzy|off``, ``--vision on|off``, ``--collect on|off``, ``--video``,
    ``--carmen-log FILE`` (inside ``out``, or a path) and ``--set`` (``overrides``). Bad input:
    ValueError; the GIL is released while the mission runs.
    """
    extra: Dict[str, Any] = {}
    if seed is not None:
        extra["sim.seed"] = int(seed)
    if duration is not None:
        extra["sim.duration_s"] = float(duration)
    if marbles is not None:
        extra["marbles.count"] = int(marbles)
    args = _marblebot.RunArgs()
    args.config_path, args.overrides = config_args(config, overrides, extra)
    args.map_path = resolve_data_path(map)
    args.start = None if start is None else [float(v) for v in start]
    args.localization, args.route, args.planner = localization, route, planner
    args.avoidance = _on(avoidance, "avoidance")
    args.vision, args.collect = _on(vision, "vision"), _on(collect, "collect")
    args.video = bool(video)
    args.data_dir = data_dir()
    if carmen_log and out is None:
        raise ValueError("carmen_log needs out= (the log is written with the run's outputs)")
    if out is not None:
        args.out_dir = os.fspath(out)
        args.carmen_log = os.fspath(carmen_log) if carmen_log else ""
        return json.loads(_marblebot.run_mission_json(args))
    with tempfile.TemporaryDirectory(prefix="marblebot-run-") as folder:
        args.out_dir = os.path.join(folder, "out")
        return json.loads(_marblebot.run_mission_json(args))


def plan_rooms(map: str = "maps/bigworld.yaml", config: Any = None, *,
               start: Optional[Sequence[float]] = None, route: str = "tsp",
               planner: str = "ompl", overrides: Any = None) -> Dict[str, Any]:
    """Decomposes a map into rooms, places the viewpoint nodes, orders them into a route and
    plans each leg, as ``marblebot rooms`` does; returns rooms.json as a dict (cells, nodes,
    edges, route, legs, coverage)."""
    path, values = config_args(config, overrides)
    start_list = None if start is None else [float(v) for v in start]
    return json.loads(_marblebot.plan_rooms_json(resolve_data_path(map), path, values,
                                                 start_list, route, planner))


def detect_marbles(image: np.ndarray, config: Any = None, *, bgr: bool = False,
                   overrides: Any = None) -> Dict[str, Any]:
    """Marble detection (Hough circles, limb refinement, range and bearing) in one camera frame:
    an H x W x 3 uint8 array, RGB (``bgr=True`` for OpenCV's order), of the configured camera's
    size (``camera.width_px`` x ``camera.height_px``). Returns ``{"status", "marbles": [{range_m,
    bearing_rad, elevation_rad, centre_px, radius_px, position_robot_m, colour_fraction}],
    "hough_candidates", "edge_pixels"}``."""
    path, values = config_args(config, overrides)
    return _marblebot.detect_marbles(np.asarray(image), path, values, bgr)


def localize_log(log: str, map: str = "maps/bigworld.yaml", config: Any = None, *,
                 start: Optional[Sequence[float]] = None, seed: int = 1,
                 overrides: Any = None) -> Dict[str, Any]:
    """Runs the particle filter along a recorded CARMEN log (ROBOTLASER1 lines, as ``run
    --carmen-log`` writes them): each record's odometry, then its scan. ``start`` (x, y, theta):
    the known start in the map; None: global localization. Returns ``{"t_s" (N,), "estimate"
    (N, 3), "odometry" (N, 3), "status" [N], "scans", "updates"}``."""
    path, values = config_args(config, overrides)
    start_list = None if start is None else [float(v) for v in start]
    return _marblebot.localize_log(resolve_data_path(map), os.fspath(log), path, values,
                                   start_list, int(seed))


def qlearn(roadmap: str = "maps/bigworld.roadmap.yaml", *, seed: int = 1, **options: Any
           ) -> Dict[str, Any]:
    """Trains tabular Q-learning on a road map (seed section 6) and sets it against the exact
    optimum, as ``marblebot qlearn`` does. Options: episodes, alpha, alpha_schedule
    (constant|linear|visits), alpha_final, gamma, epsilon, epsilon_schedule, epsilon_final,
    initial_q, max_moves, eval_episodes, k_moves. Returns the learned and optimal returns and
    walks, the learning curve and ``q_table`` (a QTable: ``values(node, visited)``)."""
    o = _marblebot.QlearnOptions()
    o.seed = int(seed)
    for key, value in options.items():
        if not hasattr(o, key):
            raise ValueError(f"qlearn: unknown option {key!r}")
        setattr(o, key, value)
    return _marblebot.qlearn(resolve_data_path(roadmap), o)


def marble_game(roadmap: str = "maps/bigworld.roadmap.yaml", *, seed: int = 1,
                max_moves: int = 200, move_cost_per_m: float = 0.0) -> "_marblebot.MarbleGame":
    """The seed's marble game on a road map, for a Python agent: ``reset() -> (node,
    visited)``, ``step(a) -> (node, visited, reward, terminated, truncated)``,
    ``neighbours(node)``, ``optimal_return(gamma)``, ``expected_return(policy, gamma)``."""
    return _marblebot.MarbleGame(resolve_data_path(roadmap), int(seed), int(max_moves),
                                 float(move_cost_per_m))


def reference_rollout(commands: np.ndarray, map: str = "maps/bigworld.yaml", config: Any = None,
                      *, seed: int = 1, start: Optional[Sequence[float]] = None,
                      overrides: Any = None) -> Dict[str, Any]:
    """The determinism reference: (speed, turn rate) commands played through a plain C++
    Episode with Env's timing (runner/agent_env_reference.h). Returns ``{"lidar" (T+1, beams),
    "odometry" (T+1, 3), "marbles_collected"}``: what Env(...) observes for the same seed and
    actions."""
    args = _marblebot.EnvArgs()
    args.map_path = resolve_data_path(map)
    args.config_path, args.overrides = config_args(config, overrides)
    args.start = None if start is None else [float(v) for v in start]
    return _marblebot.reference_rollout(args, int(seed), np.asarray(commands, dtype=np.float64))


__all__: List[str] = ["run", "plan_rooms", "detect_marbles", "localize_log", "qlearn",
                      "marble_game", "reference_rollout"]
