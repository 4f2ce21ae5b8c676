#!/usr/bin/env python3
"""A scripted wall-follower: keeps the wall on its right at a set distance from the lidar
alone (a proportional law on the right-hand range, slowing and turning left when the way
ahead closes). Touching a marble collects it, so following walls picks some up.

    PYTHONPATH=build/python /usr/bin/python3 examples/wall_follower.py --steps 3000
"""

import argparse
import math

import numpy as np

import marblebot

WALL_DISTANCE_M = 0.9
CRUISE_M_S = 0.7
GAIN = 1.5


def sector_min(ranges: np.ndarray, angles: np.ndarray, centre: float, half_width: float) -> float:
    """Shortest range within +-half_width of `centre` (rad, robot frame, CCW)."""
    mask = np.abs(np.angle(np.exp(1j * (angles - centre)))) <= half_width
    return float(ranges[mask].min())


def decide(ranges: np.ndarray, angles: np.ndarray) -> np.ndarray:
    front = sector_min(ranges, angles, 0.0, math.radians(20))
    right = sector_min(ranges, angles, -math.pi / 2, math.radians(25))
    if front < WALL_DISTANCE_M * 1.2:  # a wall ahead: turn left on the spot
        return np.array([0.0, 1.2])
    turn = GAIN * (WALL_DISTANCE_M - right)  # too close: turn left (positive), too far: right
    return np.array([CRUISE_M_S, float(np.clip(turn, -1.2, 1.2))])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="maps/smallworld.yaml")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--steps", type=int, default=3000)
    args = parser.parse_args()

    env = marblebot.Env(map=args.map, seed=args.seed)
    obs, info = env.reset()
    beams = obs["lidar"].shape[0]
    fov = math.radians(270.0)  # lidar.fov_deg: beams evenly over it, centred ahead
    angles = -fov / 2 + fov * np.arange(beams) / (beams - 1)
    total, travelled, last = 0.0, 0.0, obs["odometry"][:2].copy()
    for _ in range(args.steps):
        obs, reward, terminated, truncated, info = env.step(decide(obs["lidar"], angles))
        total += reward
        travelled += float(np.hypot(*(obs["odometry"][:2] - last)))
        last = obs["odometry"][:2].copy()
        if terminated or truncated:
            break
    print(f"wall follower: {info['t_s']:.1f} sim s, {travelled:.1f} m driven, return "
          f"{total:.2f}, {info['marbles_collected']}/{info['marbles_total']} marbles, "
          f"{info['collisions']} collisions")


if __name__ == "__main__":
    main()
