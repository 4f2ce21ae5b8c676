"""The Gymnasium path: with a `gymnasium` package importable, Env subclasses gymnasium.Env and
its spaces are gymnasium.spaces'. Gymnasium is not installed on these machines, so a stand-in
package with Gymnasium's names and signatures (Env; spaces.Box(low, high, shape, dtype, seed);
spaces.Dict(spaces, seed)) checks that the code takes that path and calls it as Gymnasium
expects."""

import os
import subprocess
import sys
import textwrap

STAND_IN = textwrap.dedent('''
    import numpy as np

    class Box:
        def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
            assert shape is not None and isinstance(shape, tuple)
            self.low = np.broadcast_to(np.asarray(low, dtype=dtype), shape)
            self.high = np.broadcast_to(np.asarray(high, dtype=dtype), shape)
            self.shape, self.dtype = shape, np.dtype(dtype)

        def sample(self):
            return ((self.low + self.high) / 2).astype(self.dtype)

        def contains(self, x):
            x = np.asarray(x)
            return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    class Dict:
        def __init__(self, spaces=None, seed=None):
            self.spaces = dict(spaces)

        def contains(self, x):
            return x.keys() == self.spaces.keys() and all(
                s.contains(x[k]) for k, s in self.spaces.items())
''')


def test_env_takes_the_gymnasium_path(tmp_path, smallworld):
    package = tmp_path / "gymnasium"
    package.mkdir()
    (package / "__init__.py").write_text("from . import spaces\n\nclass Env:\n    pass\n")
    (package / "spaces.py").write_text(STAND_IN)
    code = textwrap.dedent(f'''
        import gymnasium, marblebot
        assert marblebot.using_gymnasium()
        env = marblebot.Env(map={smallworld!r}, seed=1)
        assert isinstance(env, gymnasium.Env)
        assert isinstance(env.action_space, gymnasium.spaces.Box)
        assert isinstance(env.observation_space, gymnasium.spaces.Dict)
        obs, info = env.reset(seed=2)
        assert env.observation_space.contains(obs)
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs)
        print("gymnasium path ok")
    ''')
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path), env.get("PYTHONPATH", "")])
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert result.returncode == 0, result.stderr
    assert "gymnasium path ok" in result.stdout


def test_without_gymnasium_the_fallback_spaces_are_used(smallworld):
    import marblebot
    from marblebot import spaces
    if marblebot.using_gymnasium():  # pragma: no cover - not on these machines
        return
    env = marblebot.Env(map=smallworld, seed=1)
    assert isinstance(env.action_space, spaces.Box)
    assert isinstance(env.observation_space, spaces.Dict)
    box = env.observation_space["lidar"]
    assert box.shape == (200,) and box.dtype == "float32" and box.high.max() == 10.0
    env.action_space.seed(3)
    a, b = env.action_space.sample(), env.action_space.sample()
    env.action_space.seed(3)
    assert (env.action_space.sample() == a).all() and not (a == b).all()
