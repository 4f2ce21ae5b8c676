#!/usr/bin/env python3
"""The seed's Q-learning road-map experiment (seed sections 6.2-6.5) driven from Python: an
agent written here learns the room visiting order on maps/bigworld.roadmap.yaml by tabular
Q-learning with the seed's settings (alpha 0.25, gamma 0.85, epsilon 0.1, Q starting at 0),
stepping the C++ marble game; its greedy policy's exact expected return is then set against
the optimum (dynamic programming) and against the C++ trainer's (marblebot.qlearn).

    PYTHONPATH=build/python /usr/bin/python3 examples/qlearning_roadmap.py --episodes 20000
"""

import argparse
from collections import defaultdict

import numpy as np

import marblebot

ALPHA, GAMMA, EPSILON = 0.25, 0.85, 0.1  # the seed's 6.5 settings


def train(game, episodes: int, rng: np.random.Generator) -> dict:
    q = defaultdict(lambda: None)

    def values(node: int, visited: int) -> np.ndarray:
        v = q[(node, visited)]
        if v is None:
            v = q[(node, visited)] = np.zeros(len(game.neighbours(node)))
        return v

    for _ in range(episodes):
        node, visited = game.reset()
        done = False
        while not done:
            v = values(node, visited)
            if rng.random() < EPSILON:
                action = int(rng.integers(len(v)))
            else:  # greedy, ties broken at random
                action = int(rng.choice(np.flatnonzero(v == v.max())))
            nxt, nxt_visited, reward, terminated, truncated = game.step(action)
            target = reward if terminated else reward + GAMMA * values(nxt, nxt_visited).max()
            v[action] += ALPHA * (target - v[action])
            node, visited, done = nxt, nxt_visited, terminated or truncated
    return q


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--roadmap", default="maps/bigworld.roadmap.yaml")
    parser.add_argument("--episodes", type=int, default=20000)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    game = marblebot.marble_game(args.roadmap, seed=args.seed)
    q = train(game, args.episodes, np.random.default_rng(args.seed))

    def greedy(node: int, visited: int) -> int:
        v = q[(node, visited)]
        return 0 if v is None else int(np.argmax(v))

    learned = game.expected_return(greedy, GAMMA)
    optimal = game.optimal_return(GAMMA)
    cpp = marblebot.qlearn(args.roadmap, seed=args.seed, episodes=args.episodes, alpha=ALPHA,
                           alpha_schedule="constant", gamma=GAMMA, epsilon=EPSILON,
                           epsilon_schedule="constant", eval_episodes=1000)
    print(f"Q-learning from Python, {args.episodes} episodes (seed settings): expected return "
          f"{learned:.2f} of the optimum {optimal:.2f} ({learned / optimal:.1%}); "
          f"{len(q)} states seen")
    print(f"the C++ trainer, same settings: {cpp['learned_return']:.2f} "
          f"({cpp['ratio']:.1%}), walk {cpp['learned_walk']}")


if __name__ == "__main__":
    main()
