#!/usr/bin/env python3
"""A random agent in marblebot's Env: uniformly random (speed, turn rate) actions until the
episode ends; prints the return, the marbles collected and the collisions.

    PYTHONPATH=build/python /usr/bin/python3 examples/random_agent.py --steps 500
"""

import argparse

import marblebot


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="maps/smallworld.yaml")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--steps", type=int, default=1000, help="at most this many steps")
    args = parser.parse_args()

    env = marblebot.Env(map=args.map, seed=args.seed)
    env.action_space.seed(args.seed)
    obs, info = env.reset()
    total = 0.0
    for _ in range(args.steps):
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        if terminated or truncated:
            break
    print(f"random agent: {info['t_s']:.1f} sim s, return {total:.2f}, "
          f"{info['marbles_collected']}/{info['marbles_total']} marbles, "
          f"{info['collisions']} collisions")
    env.close()


if __name__ == "__main__":
    main()
