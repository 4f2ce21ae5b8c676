"""Type stubs of marblebot's compiled core (src/python/*.cpp). Users import marblebot; these
are the names its Python files call."""

from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

__version__: str
SOURCE_DIR: str

class EnvArgs:
    """What an Env or VectorEnv is made from (see marblebot.Env)."""
    map_path: str
    config_path: str
    overrides: List[str]
    start: Optional[List[float]]
    action: str
    localization: str
    camera: bool
    detections: bool
    truth_in_info: bool
    def __init__(self) -> None: ...

class EnvCore:
    """The C++ environment behind marblebot.Env."""
    beams: int
    range_max_m: float
    action_low: Tuple[float, float]
    action_high: Tuple[float, float]
    has_camera: bool
    has_detections: bool
    has_estimate: bool
    camera_shape: Tuple[int, int, int]
    max_detections: int
    ticks_per_step: int
    dt_s: float
    done: bool
    start: Tuple[float, float, float]
    map_image: np.ndarray
    map_resolution_m: float
    map_origin: Tuple[float, float]
    marble_radius_m: float
    def __init__(self, args: EnvArgs, seed: Optional[int] = None) -> None: ...
    def reset(self, seed: Optional[int] = None) -> Tuple[Dict[str, np.ndarray], dict]: ...
    def step(self, action: Any) -> Tuple[Dict[str, np.ndarray], float, bool, bool, dict]: ...
    def observation(self) -> Dict[str, np.ndarray]: ...
    def camera_frame(self) -> Optional[np.ndarray]: ...
    def truth(self) -> Optional[Dict[str, np.ndarray]]: ...
    def profile(self) -> Dict[str, float]: ...

class VectorCore:
    """The C++ environments behind marblebot.VectorEnv."""
    num_envs: int
    threads: int
    beams: int
    range_max_m: float
    action_low: Tuple[float, float]
    action_high: Tuple[float, float]
    has_camera: bool
    has_detections: bool
    has_estimate: bool
    camera_shape: Tuple[int, int, int]
    max_detections: int
    def __init__(self, n: int, args: EnvArgs, seed: Optional[int] = None,
                 threads: int = 0) -> None: ...
    def reset(self, seed: Any = None) -> Tuple[Dict[str, np.ndarray], dict]: ...
    def step(self, actions: Any) -> Tuple[Dict[str, np.ndarray], np.ndarray, np.ndarray,
                                          np.ndarray, dict]: ...

class RunArgs:
    """marblebot.run's options."""
    config_path: str
    map_path: str
    out_dir: str
    data_dir: str
    carmen_log: str
    overrides: List[str]
    start: Optional[List[float]]
    localization: str
    route: str
    planner: str
    avoidance: bool
    vision: bool
    collect: bool
    video: bool
    def __init__(self) -> None: ...

def run_mission_json(args: RunArgs) -> str: ...
def plan_rooms_json(map_path: str, config_path: str, overrides: List[str],
                    start: Optional[List[float]], route: str, planner: str) -> str: ...
def detect_marbles(image: np.ndarray, config_path: str, overrides: List[str],
                   bgr: bool = False) -> Dict[str, Any]: ...
def localize_log(map_path: str, log_path: str, config_path: str, overrides: List[str],
                 start: Optional[List[float]], seed: int) -> Dict[str, Any]: ...
def reference_rollout(args: EnvArgs, seed: int, commands: np.ndarray) -> Dict[str, Any]: ...

class QlearnOptions:
    """Options of marblebot.qlearn (eval/qlearn_experiment.h)."""
    seed: int
    eval_episodes: int
    k_moves: int
    episodes: int
    alpha: float
    alpha_schedule: str
    alpha_final: float
    gamma: float
    epsilon: float
    epsilon_schedule: str
    epsilon_final: float
    initial_q: float
    max_moves: int
    def __init__(self) -> None: ...

class QTable:
    """A learned Q table (dense, float)."""
    size: int
    def values(self, node: int, visited: int) -> np.ndarray: ...
    def greedy_action(self, node: int, visited: int) -> int: ...

class MarbleGame:
    """The seed's marble game on a road map (learning/marble_game.h)."""
    nodes: int
    start: int
    node: int
    visited: int
    rewards: List[float]
    def __init__(self, roadmap: str, seed: int = 1, max_moves: int = 200,
                 move_cost_per_m: float = 0.0) -> None: ...
    def reset(self) -> Tuple[int, int]: ...
    def step(self, action: int) -> Tuple[int, int, float, bool, bool]: ...
    def neighbours(self, node: int) -> List[int]: ...
    def optimal_return(self, gamma: float) -> float: ...
    def expected_return(self, policy: Callable[[int, int], int], gamma: float) -> float: ...

def qlearn(roadmap: str, options: QlearnOptions) -> Dict[str, Any]: ...
