"""marblebot from Python: the simulator as a Gymnasium-style environment (Env, VectorEnv) and
the robot stack as a library (run, plan_rooms, localize_log, detect_marbles, qlearn,
marble_game). The compiled core is marblebot._marblebot, built from the same C++ libraries as
the ``marblebot`` command line.

    import marblebot
    env = marblebot.Env(map="maps/smallworld.yaml", seed=1)
    obs, info = env.reset()
    obs, reward, terminated, truncated, info = env.step([0.5, 0.2])
"""

from . import _marblebot
from ._config import data_dir, resolve_data_path
from .env import Env, VectorEnv
from .spaces import using_gymnasium
from .stack import (detect_marbles, localize_log, marble_game, plan_rooms, qlearn,
                    reference_rollout, run)

__version__ = _marblebot.__version__

__all__ = ["Env", "VectorEnv", "run", "plan_rooms", "localize_log", "detect_marbles", "qlearn",
           "marble_game", "reference_rollout", "data_dir", "resolve_data_path",
           "using_gymnasium", "__version__"]
