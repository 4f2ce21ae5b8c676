#!/usr/bin/env python3
"""Steps per second of marblebot.Env and VectorEnv (issue #16's speed figures), beside a
pure-Python loop of the same work as the baseline. Not a test: it prints figures.

    PYTHONPATH=build/python /usr/bin/python3 benchmarks/python_bench.py [--seconds 5]

Cases (bigworld, 0.1 s decision period = 10 ticks, lidar 200 beams at 10 Hz, odometry
localization): one env, camera off; one env, camera 320 x 240; VectorEnv(8) on the worker
threads; the same actions played in C++ alone (reference_rollout: the floor the binding adds
to); a pure-Python diff-drive + ray-cast lidar on the same grid. Rates are per wall second and
per CPU second of the process (the machine is shared: CPU time is the steadier figure).
"""

import argparse
import math
import os
import time

import numpy as np

import marblebot


def actions(n: int, seed: int = 1) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.stack([rng.uniform(0.0, 1.0, n), rng.uniform(-1.5, 1.5, n)], axis=1)


def timed(fn):
    wall, cpu = time.perf_counter(), time.process_time()
    count = fn()
    return count, time.perf_counter() - wall, time.process_time() - cpu


def env_rate(seconds: float, **kwargs):
    env = marblebot.Env(map="maps/bigworld.yaml", seed=1, time_limit=1e6, **kwargs)
    env.reset()
    a = actions(200000)

    def loop():
        steps, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            for k in range(100):
                env.step(a[steps + k])
            steps += 100
        return steps

    return timed(loop)


def vector_rate(seconds: float, n: int, threads: int, **kwargs):
    vec = marblebot.VectorEnv(n, map="maps/bigworld.yaml", seed=1, time_limit=1e6,
                              threads=threads, **kwargs)
    vec.reset()
    a = actions(200000 * n).reshape(-1, n, 2)

    def loop():
        steps, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            for k in range(20):
                vec.step(a[steps + k])
            steps += 20
        return steps * n

    return timed(loop)


def cpp_rate(steps: int):
    a = actions(steps)
    return timed(lambda: len(marblebot.reference_rollout(
        a, map="maps/bigworld.yaml", seed=1,
        overrides={"env.time_limit_s": 1e6})["lidar"]) - 1)


class PurePythonRobot:
    """The same work in plain Python: an exact-arc diff drive at 10 ms ticks, a grid
    collision check of the body's circle, and a 200-beam, 270-degree, 10 m lidar at 10 Hz
    ray-marched on the grid at half-cell steps."""

    def __init__(self, grid: np.ndarray, resolution: float, origin, start):
        self.free = (grid == 254).tolist()
        self.rows, self.cols = grid.shape
        self.res, self.ox, self.oy = resolution, origin[0], origin[1]
        self.x, self.y, self.theta = start
        self.t = 0

    def occupied(self, x: float, y: float) -> bool:
        col = int((x - self.ox) / self.res)
        row = self.rows - 1 - int((y - self.oy) / self.res)
        return not (0 <= row < self.rows and 0 <= col < self.cols and self.free[row][col])

    def tick(self, v: float, w: float, dt: float = 0.01) -> None:
        if abs(w) > 1e-9:
            nx = self.x + v / w * (math.sin(self.theta + w * dt) - math.sin(self.theta))
            ny = self.y - v / w * (math.cos(self.theta + w * dt) - math.cos(self.theta))
        else:
            nx, ny = self.x + v * dt * math.cos(self.theta), self.y + v * dt * math.sin(self.theta)
        ok = all(not self.occupied(nx + 0.25 * math.cos(a), ny + 0.25 * math.sin(a))
                 for a in (0, math.pi / 2, math.pi, 3 * math.pi / 2))
        if ok:
            self.x, self.y = nx, ny
        self.theta = math.atan2(math.sin(self.theta + w * dt), math.cos(self.theta + w * dt))
        self.t += 1

    def scan(self) -> list:
        ranges, fov, step = [], math.radians(270), self.res / 2
        for i in range(200):
            a = self.theta - fov / 2 + fov * i / 199
            ca, sa, r = math.cos(a), math.sin(a), 0.08
            while r < 10.0 and not self.occupied(self.x + r * ca, self.y + r * sa):
                r += step
            ranges.append(r)
        return ranges

    def step(self, v: float, w: float) -> list:
        ranges = None
        for _ in range(10):
            self.tick(v, w)
            if self.t % 10 == 1:
                ranges = self.scan()
        return ranges


def pure_python_rate(seconds: float):
    env = marblebot.Env(map="maps/bigworld.yaml", seed=1)
    core = env._core
    robot = PurePythonRobot(core.map_image, core.map_resolution_m, core.map_origin, core.start)
    a = actions(100000)

    def loop():
        steps, end = 0, time.perf_counter() + seconds
        while time.perf_counter() < end:
            robot.step(*a[steps])
            steps += 1
        return steps

    return timed(loop)


def report(name: str, result) -> float:
    steps, wall, cpu = result
    print(f"{name:58s} {steps / wall:9.0f} steps/s  ({steps / cpu:9.0f} per CPU s)")
    return steps / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=5.0, help="per case")
    args = parser.parse_args()
    os.chdir(marblebot.data_dir())
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    report("C++ alone: the actions played by a plain Episode", cpp_rate(20000))
    one = report("Env, lidar, camera off", env_rate(args.seconds))
    report("Env, lidar, localization pf", env_rate(args.seconds, localization="pf"))
    report("Env, lidar + camera 320 x 240", env_rate(args.seconds, camera=True))
    report("Env, lidar + camera + detections", env_rate(args.seconds, detections=True))
    vec1 = report("VectorEnv(8), 1 thread (total over the 8 envs)",
                  vector_rate(args.seconds, 8, 1))
    vec2 = report("VectorEnv(8), 2 threads (total over the 8 envs)",
                  vector_rate(args.seconds, 8, 2))
    print(f"{'VectorEnv(8) on 2 threads / one Env':58s} {vec2 / one:9.2f} x  "
          f"(/ VectorEnv(8) on 1 thread: {vec2 / vec1:.2f} x)")
    report("pure Python: diff drive + ray-cast lidar, same grid", pure_python_rate(args.seconds))
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
