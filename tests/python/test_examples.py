"""The examples in examples/ run, briefly, and print what they promise."""

import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR


def run_example(name, *args):
    env = dict(os.environ)
    result = subprocess.run([sys.executable, os.path.join(SOURCE_DIR, "examples", name), *args],
                            capture_output=True, text=True, env=env, cwd=SOURCE_DIR, timeout=600)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_random_agent():
    assert "random agent:" in run_example("random_agent.py", "--steps", "200")


def test_wall_follower_drives_without_crashing_much():
    out = run_example("wall_follower.py", "--steps", "600")
    assert "wall follower:" in out
    driven = float(out.split(" m driven")[0].split(", ")[-1])
    assert driven > 20.0


@pytest.mark.parametrize("episodes", ["3000"])
def test_qlearning_roadmap(episodes):
    out = run_example("qlearning_roadmap.py", "--episodes", episodes)
    assert "of the optimum" in out and "the C++ trainer" in out


def test_the_readme_example_runs():
    with open(os.path.join(SOURCE_DIR, "README.md")) as f:
        text = f.read()
    block = text.split("```python\n", 1)[1].split("```", 1)[0]
    assert "marblebot.Env(" in block and len(block.strip().splitlines()) <= 12
    assert "camera=True)" in block
    block = block.replace("camera=True)", "camera=True, time_limit=60)")  # 600 sim s -> 60
    result = subprocess.run([sys.executable, "-c", block], capture_output=True, text=True,
                            cwd=SOURCE_DIR, timeout=600)
    assert result.returncode == 0, result.stderr
    total, marbles, collisions = result.stdout.split()
    assert float(total) < 0.0 or int(marbles) > 0
