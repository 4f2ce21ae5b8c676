"""marblebot.Env: the Gymnasium contract, determinism against a plain C++ Episode, reward and
episode end, and bad input as one clear Python exception."""

import math

import numpy as np
import pytest

import marblebot


def actions(steps):
    k = np.arange(steps)
    return np.stack([0.9 * np.sin(0.13 * k) + 0.2, 1.5 * np.cos(0.29 * k)], axis=1)


def rollout(env, seed, commands):
    obs, _ = env.reset(seed=seed)
    lidar, odometry = [obs["lidar"]], [obs["odometry"]]
    for a in commands:
        obs, *_ = env.step(a)
        lidar.append(obs["lidar"])
        odometry.append(obs["odometry"])
    return np.array(lidar), np.array(odometry)


def test_reset_and_step_follow_the_gymnasium_contract(smallworld):
    env = marblebot.Env(map=smallworld, seed=3, marbles=5)
    obs, info = env.reset()
    assert isinstance(info, dict) and info["seed"] == 3 and info["ticks"] == 1
    assert env.observation_space.contains(obs)
    assert obs["lidar"].dtype == np.float32 and obs["lidar"].shape == (200,)
    assert obs["odometry"].shape == (3,) and obs["velocity"].shape == (2,)
    assert "truth" not in info  # ground truth only when asked for
    action = env.action_space.sample()
    assert env.action_space.shape == (2,) and env.action_space.contains(action)
    out = env.step(action)
    assert len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert isinstance(reward, float) and isinstance(terminated, bool)
    assert isinstance(truncated, bool)
    assert info["ticks"] == 11 and math.isclose(info["t_s"], 0.11)
    assert env.observation_space.contains(obs)
    env.close()


def test_same_seed_and_actions_give_the_plain_episodes_observations(smallworld):
    commands = actions(80)
    env = marblebot.Env(map=smallworld, marbles=5)
    lidar, odometry = rollout(env, 11, commands)
    reference = marblebot.reference_rollout(commands, map=smallworld, seed=11,
                                            overrides={"marbles.count": 5})
    np.testing.assert_array_equal(lidar, reference["lidar"])
    np.testing.assert_array_equal(odometry, reference["odometry"])
    travelled = np.sum(np.hypot(*np.diff(odometry[:, :2], axis=0).T))
    assert travelled > 2.0  # the robot drove: the comparison covers a real trajectory
    again, _ = rollout(env, 11, commands)
    np.testing.assert_array_equal(lidar, again)
    other, _ = rollout(env, 12, commands)
    assert not np.array_equal(lidar, other)


def test_resets_without_a_seed_continue_a_deterministic_sequence(smallworld):
    a = marblebot.Env(map=smallworld, seed=5, truth_in_info=True)
    b = marblebot.Env(map=smallworld, seed=5, truth_in_info=True)
    marbles_a = [a.reset()[1]["truth"]["marbles"] for _ in range(3)]
    marbles_b = [b.reset()[1]["truth"]["marbles"] for _ in range(3)]
    for x, y in zip(marbles_a, marbles_b):
        np.testing.assert_array_equal(x, y)
    assert not np.array_equal(marbles_a[0], marbles_a[1])  # each episode draws anew
    np.testing.assert_array_equal(a.reset(seed=5)[1]["truth"]["marbles"], marbles_a[0])


def test_truth_only_with_the_flag_and_it_is_the_true_pose(smallworld):
    env = marblebot.Env(map=smallworld, seed=2, truth_in_info=True)
    obs, info = env.reset()
    truth = info["truth"]
    assert truth["pose"].shape == (3,) and truth["marbles"].shape == (20, 3)
    for _ in range(20):
        obs, _, _, _, info = env.step([0.6, 0.3])
    # odometry drifts from the truth, but only a little in 2 s
    assert np.hypot(*(obs["odometry"][:2] - info["truth"]["pose"][:2])) < 0.2


def test_reward_time_penalty_and_truncation(smallworld):
    env = marblebot.Env(map=smallworld, seed=1, time_limit=0.35,
                        config={"env": {"time_penalty_per_s": 2.0}})
    env.reset()
    rewards = []
    truncated = False
    while not truncated:
        _, reward, terminated, truncated, _ = env.step([0.0, 0.0])
        assert not terminated
        rewards.append(reward)
    np.testing.assert_allclose(rewards, [-0.2, -0.2, -0.2, -0.08])
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0, 0.0])
    env.reset()
    env.step([0.0, 0.0])


def test_collecting_every_marble_terminates_with_its_reward(smallworld):
    env = marblebot.Env(map=smallworld, seed=1, marbles=1, truth_in_info=True,
                        config={"env.time_penalty_per_s": 0.0, "env.collision_penalty": 0.0})
    _, info = env.reset()
    target = info["truth"]["marbles"][0][:2]
    total, terminated, steps = 0.0, False, 0
    while not terminated and steps < 3000:  # drive to the marble from the truth (a test oracle)
        x, y, theta = info["truth"]["pose"]
        bearing = math.atan2(target[1] - y, target[0] - x) - theta
        bearing = math.atan2(math.sin(bearing), math.cos(bearing))
        speed = 0.8 if abs(bearing) < 0.3 else 0.0
        _, reward, terminated, truncated, info = env.step([speed, 2.0 * bearing])
        total += reward
        steps += 1
        if truncated or info["collisions"] > 0:
            break
    # seed 1: the straight line from the start to the marble is clear of walls
    assert info["collisions"] == 0
    assert terminated and info["marbles_collected"] == 1
    assert total == pytest.approx(1.0)


def test_camera_frame_and_render(smallworld):
    env = marblebot.Env(map=smallworld, seed=1, camera=True, render_mode="rgb_array")
    obs, _ = env.reset()
    assert obs["camera"].shape == (240, 320, 3) and obs["camera"].dtype == np.uint8
    assert obs["camera"].std() > 5  # a picture, not a blank
    np.testing.assert_array_equal(env.render(), obs["camera"])
    top = marblebot.Env(map=smallworld, seed=1, render_mode="rgb_array")
    top.reset()
    view = top.render()
    assert view.ndim == 3 and view.shape[2] == 3 and view.dtype == np.uint8
    assert (view == np.array([40, 40, 220], np.uint8)).all(axis=2).any()  # the robot is drawn


def test_particle_filter_estimate_and_detections(smallworld):
    env = marblebot.Env(map=smallworld, seed=1, localization="pf", detections=True,
                        truth_in_info=True)
    obs, info = env.reset()
    for _ in range(10):
        obs, _, _, _, info = env.step([0.0, 1.0])  # look around
    assert obs["estimate"].shape == (3,)
    assert np.hypot(*(obs["estimate"][:2] - info["truth"]["pose"][:2])) < 0.5
    assert obs["detections"].shape == (8, 2) and obs["detection_count"].shape == ()
    assert env.observation_space.contains(obs)


def test_wheel_speed_actions(smallworld):
    wheels = marblebot.Env(map=smallworld, seed=2, action="wheels")
    velocity = marblebot.Env(map=smallworld, seed=2)
    wheels.reset()
    velocity.reset()
    a = wheels.step([0.3, 0.5])[0]
    b = velocity.step([0.4, 0.2 / 0.42])[0]
    np.testing.assert_array_equal(a["odometry"], b["odometry"])


@pytest.mark.parametrize("action, message", [
    ([1.0, 2.0, 3.0], "shape"),
    ([[1.0, 2.0]], "shape"),
    (np.array(["a", "b"]), "dtype"),
    (np.array([1 + 1j, 0j]), "dtype"),
    ([float("nan"), 0.0], "not finite"),
    ([0.0, float("inf")], "not finite"),
    ("fast", "dtype"),
    (None, "expected"),
])
def test_bad_actions_are_value_errors(smallworld, action, message):
    env = marblebot.Env(map=smallworld, seed=1)
    env.reset()
    with pytest.raises(ValueError, match=message):
        env.step(action)
    env.step([0.1, 0.0])  # the env is still usable


def test_step_before_reset_is_a_runtime_error(smallworld):
    env = marblebot.Env(map=smallworld)
    with pytest.raises(RuntimeError, match="reset"):
        env.step([0.0, 0.0])


@pytest.mark.parametrize("kwargs, message", [
    ({"config": {"env.no_such_key": 1}}, "no_such_key"),
    ({"config": {"nosection.key": 1}}, "nosection"),
    ({"config": {"env.decision_period_s": -1}}, "decision_period_s"),
    ({"decision_period": 0.001}, "shorter than one tick"),
    ({"localization": "truth"}, "ground truth"),
    ({"action": "thrust"}, "thrust"),
    ({"map": "no/such/map.yaml"}, "no/such/map.yaml"),
    ({"config": "no/such/config.yaml"}, "no/such/config.yaml"),
    ({"start": (1.0,)}, "start"),
    ({"render_mode": "human"}, "render_mode"),
])
def test_bad_construction_is_one_value_error(smallworld, kwargs, message):
    kwargs = {"map": smallworld, **kwargs}
    with pytest.raises(ValueError, match=message) as error:
        marblebot.Env(**kwargs)
    assert "\n" not in str(error.value)


def test_marbles_that_do_not_fit_are_a_value_error_at_reset(smallworld):
    env = marblebot.Env(map=smallworld, marbles=5000)
    with pytest.raises(ValueError):
        env.reset()
