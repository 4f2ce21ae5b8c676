"""marblebot.VectorEnv: stacked results, each env its own seed, two runs identical, the same
observations as single Envs, next-step autoreset, and bad input as a Python exception."""

import numpy as np
import pytest

import marblebot


def run(vec, steps, seed):
    rng = np.random.default_rng(seed)
    obs, _ = vec.reset(seed=seed)
    trace = [obs["lidar"].copy()]
    for _ in range(steps):
        a = rng.uniform(vec.action_space.low, vec.action_space.high).astype(np.float32)
        obs, reward, terminated, truncated, info = vec.step(a)
        trace += [obs["lidar"], obs["odometry"], reward, terminated, truncated]
    return trace


def test_results_are_stacked_arrays(smallworld):
    vec = marblebot.VectorEnv(4, map=smallworld, seed=1, camera=True, threads=2)
    obs, info = vec.reset()
    assert obs["lidar"].shape == (4, 200) and obs["odometry"].shape == (4, 3)
    assert obs["camera"].shape == (4, 240, 320, 3)
    assert list(info["seed"]) == [1, 2, 3, 4]
    obs, reward, terminated, truncated, info = vec.step(np.zeros((4, 2)))
    assert reward.shape == (4,) and terminated.dtype == np.bool_ and truncated.shape == (4,)
    assert vec.single_observation_space["lidar"].shape == (200,)


def test_two_runs_are_identical_and_envs_differ(smallworld):
    a = run(marblebot.VectorEnv(3, map=smallworld, threads=2), 30, 7)
    b = run(marblebot.VectorEnv(3, map=smallworld, threads=1), 30, 7)
    for x, y in zip(a, b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(a[0][0], a[0][1])  # env 0 and env 1: different seeds


def test_each_env_is_the_single_env_of_its_seed(smallworld):
    rng = np.random.default_rng(3)
    actions = rng.uniform(-1, 1, size=(25, 2, 2))
    vec = marblebot.VectorEnv(2, map=smallworld, seed=20, threads=2)
    obs, _ = vec.reset()
    stacked = [obs["odometry"]]
    for a in actions:
        stacked.append(vec.step(a)[0]["odometry"])
    for i in range(2):
        env = marblebot.Env(map=smallworld, seed=20 + i)
        single = [env.reset()[0]["odometry"]]
        for a in actions:
            single.append(env.step(a[i])[0]["odometry"])
        np.testing.assert_array_equal(np.array(stacked)[:, i], np.array(single))


def test_finished_envs_reset_on_their_next_step(smallworld):
    vec = marblebot.VectorEnv(2, map=smallworld, seed=1, time_limit=0.21)
    vec.reset()
    vec.step(np.zeros((2, 2)))
    _, _, _, truncated, info = vec.step(np.zeros((2, 2)))
    assert truncated.all() and not info["reset"].any()
    obs, reward, terminated, truncated, info = vec.step(np.zeros((2, 2)))
    assert info["reset"].all() and not truncated.any() and (reward == 0).all()
    assert (info["t_s"] == pytest.approx(0.01))  # the new episode's standing tick
    assert list(info["seed"]) != [1, 2]  # the next seeds of each env's sequence


@pytest.mark.parametrize("actions, message", [
    (np.zeros((3, 2)), "shape"),
    (np.zeros(2), "shape"),
    (np.array([["a", "b"], ["c", "d"]]), "dtype"),
    (np.array([[0.0, np.nan], [0.0, 0.0]]), "not finite"),
])
def test_bad_actions_are_value_errors(smallworld, actions, message):
    vec = marblebot.VectorEnv(2, map=smallworld, seed=1)
    vec.reset()
    with pytest.raises(ValueError, match=message):
        vec.step(actions)
    vec.step(np.zeros((2, 2)))


def test_bad_construction_and_order(smallworld):
    with pytest.raises(ValueError, match="at least 1"):
        marblebot.VectorEnv(0, map=smallworld)
    with pytest.raises(ValueError, match="no_such"):
        marblebot.VectorEnv(2, map=smallworld, config={"env.no_such": 1})
    vec = marblebot.VectorEnv(2, map=smallworld)
    with pytest.raises(RuntimeError, match="reset"):
        vec.step(np.zeros((2, 2)))
    with pytest.raises(ValueError, match="seeds"):
        vec.reset(seed=[1, 2, 3])


def test_envs_stepped_in_python_threads_match_sequential_runs(smallworld):
    """Env.step releases the GIL: two envs stepped from two Python threads at once give what
    each gives alone (the episode holds no process-wide state)."""
    import threading
    actions = np.random.default_rng(5).uniform(-1, 1, size=(60, 2))

    def trace(seed, out):
        env = marblebot.Env(map=smallworld, seed=seed, camera=True)
        obs, _ = env.reset()
        rows = [obs["lidar"], obs["camera"]]
        for a in actions:
            obs, *_ = env.step(a)
            rows += [obs["lidar"], obs["camera"]]
        out[seed] = rows

    alone, together = {}, {}
    for seed in (1, 2):
        trace(seed, alone)
    threads = [threading.Thread(target=trace, args=(seed, together)) for seed in (1, 2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for seed in (1, 2):
        for x, y in zip(alone[seed], together[seed]):
            np.testing.assert_array_equal(x, y)
