"""The robot stack from Python: a mission's summary, rooms and route, detection in a numpy
image, localization along a CARMEN log, Q-learning on the road map."""

import json
import os

import numpy as np
import pytest

import marblebot


def test_run_returns_the_summary_and_writes_outputs_when_asked(smallworld, tmp_path):
    out = tmp_path / "run"
    summary = marblebot.run(map=smallworld, seed=3, duration=60, marbles=3, out=str(out),
                            carmen_log=str(tmp_path / "run.carmen"))
    assert summary["seed"] == 3 and summary["sim_time_s"] == pytest.approx(60.0)
    assert summary["modules"]["localization"] == "pf"
    assert summary["distance_m"] > 1.0
    with open(out / "summary.json") as f:
        assert json.load(f)["ticks"] == summary["ticks"]
    assert (out / "trajectory.csv").exists() and (tmp_path / "run.carmen").exists()
    quick = marblebot.run(map=smallworld, seed=3, duration=5, marbles=3, route="none",
                          localization="odom", vision="off", avoidance="off")
    assert quick["modules"]["route"] == "none" and quick["ticks"] == 500


def test_run_bad_input_is_a_value_error(smallworld):
    with pytest.raises(ValueError, match="route"):
        marblebot.run(map=smallworld, duration=1, route="zigzag")
    with pytest.raises(ValueError, match="no_such"):
        marblebot.run(map=smallworld, duration=1, overrides=["sim.no_such=1"])


def test_plan_rooms_gives_cells_nodes_and_a_route(smallworld):
    plan = marblebot.plan_rooms(map=smallworld, planner="straight")
    assert len(plan["cells"]) >= 5 and len(plan["nodes"]) >= 5
    assert sorted(plan["route"]) == sorted(n["id"] for n in plan["nodes"])


def test_detect_marbles_in_a_rendered_frame(smallworld):
    env = marblebot.Env(map=smallworld, seed=1, camera=True, truth_in_info=True)
    obs, info = env.reset()
    # turn until a marble is in view, then detect it in the frame from numpy
    for _ in range(80):
        result = marblebot.detect_marbles(obs["camera"])
        if result["marbles"]:
            break
        obs, _, _, _, info = env.step([0.0, 1.0])
    assert result["status"] == "ok" and result["marbles"], "no marble seen in a full turn"
    nearest = min(result["marbles"], key=lambda m: m["range_m"])
    x, y, theta = info["truth"]["pose"]
    true_ranges = np.hypot(*(info["truth"]["marbles"][:, :2] - [x, y]).T)
    assert np.min(np.abs(true_ranges - nearest["range_m"])) < 0.5
    bgr = marblebot.detect_marbles(obs["camera"][:, :, ::-1], bgr=True)
    assert len(bgr["marbles"]) == len(result["marbles"])
    blank = marblebot.detect_marbles(np.full((240, 320, 3), 128, np.uint8))
    assert blank["marbles"] == []
    with pytest.raises(ValueError, match="uint8"):
        marblebot.detect_marbles(np.zeros((240, 320), np.float32))


def test_localize_along_a_recorded_carmen_log(smallworld, tmp_path):
    out = tmp_path / "run"
    log = tmp_path / "run.carmen"
    marblebot.run(map=smallworld, seed=2, duration=60, marbles=3, out=str(out),
                  localization="odom", route="none", vision="off", carmen_log=str(log))
    truth = np.genfromtxt(out / "trajectory.csv", delimiter=",", names=True)
    start = (truth["x"][0], truth["y"][0], truth["theta"][0])
    result = marblebot.localize_log(str(log), map=smallworld, start=start)
    assert result["scans"] >= 600 and result["estimate"].shape == (result["scans"], 3)
    # the estimate against the truth at the same times (trajectory rows at 10 Hz)
    t = np.round(truth["t"], 6)
    index = {v: i for i, v in enumerate(t)}
    rows = [index[v] for v in np.round(result["t_s"], 6) if v in index]
    assert len(rows) > 500
    errors = np.hypot(result["estimate"][:len(rows), 0] - truth["x"][rows],
                      result["estimate"][:len(rows), 1] - truth["y"][rows])
    assert np.sqrt(np.mean(errors ** 2)) < 0.15
    with pytest.raises(ValueError, match="cannot open"):
        marblebot.localize_log(str(tmp_path / "missing.carmen"), map=smallworld)


def test_qlearn_reaches_the_optimum_on_the_road_map(source_dir):
    roadmap = os.path.join(source_dir, "maps", "bigworld.roadmap.yaml")
    result = marblebot.qlearn(roadmap, seed=1, episodes=20000, eval_episodes=200)
    assert 0.0 < result["learned_return"] <= result["optimal_return"] + 1e-9
    assert result["ratio"] > 0.8
    q = result["q_table"]
    start = result["start"]
    values = q.values(start, 1 << start)
    assert values.shape == (len(result["neighbours"][start]),)
    assert q.greedy_action(start, 1 << start) == int(np.argmax(values))
    with pytest.raises(ValueError, match="unknown option"):
        marblebot.qlearn(roadmap, alpha_decay=1)
    with pytest.raises(ValueError, match="gamma"):
        marblebot.qlearn(roadmap, gamma=2.0)


def test_marble_game_from_python(source_dir):
    game = marblebot.marble_game(os.path.join(source_dir, "maps", "bigworld.roadmap.yaml"))
    node, visited = game.reset()
    assert node == game.start and visited == 1 << node
    node, visited, reward, terminated, truncated = game.step(0)
    assert node == game.neighbours(game.start)[0] and reward >= 0
    with pytest.raises(ValueError, match="neighbours"):
        game.step(99)
    assert game.optimal_return(0.85) > 0
