"""`cmake --install` puts a working package under the prefix: it imports from there, away
from the build tree, and finds its maps in share/marblebot."""

import os
import subprocess
import sys

import pytest


def test_installed_package_imports_and_runs(tmp_path):
    build = os.environ.get("MARBLEBOT_BINARY_DIR")
    if not build:
        pytest.skip("MARBLEBOT_BINARY_DIR not set (ctest sets it)")
    prefix = tmp_path / "prefix"
    cmake = os.environ.get("MARBLEBOT_CMAKE", "cmake")
    subprocess.run([cmake, "--install", build, "--prefix", str(prefix)], check=True,
                   capture_output=True)
    site = next(prefix.glob("lib/python3*/*-packages"))
    code = ("import marblebot, os; env = marblebot.Env(map='maps/smallworld.yaml', seed=1); "
            "obs, info = env.reset(); print(marblebot.__file__); print(marblebot.data_dir()); "
            "print(obs['lidar'].shape)")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "MARBLEBOT_DATA")}
    env["PYTHONPATH"] = str(site)
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True, env=env, cwd=str(tmp_path)).stdout.splitlines()
    assert out[0].startswith(str(site))
    assert out[1] == str(prefix / "share" / "marblebot")
    assert out[2] == "(200,)"
