"""Small worlds with known answers, shared by the planner's tests and benchmark.

- gridworld: a size x size grid, 4 moves, a goal cell that ends the episode with a reward;
  the optimal policy walks a shortest (Manhattan) path.
- corridor: positions 0..length, a small reward at the left end and a large one at the right;
  the discount decides which end is worth walking to.
- random_walks: continuous d-dimensional states, one random direction per action, a goal ball;
  a stand-in for dense motion data at benchmark scale. Reaching the ball ends the episode, or
  (goal_ends_episode=False) pays every step spent inside it, which makes a task without an
  end: values then settle only over ~1/(1 - gamma) steps.
Data come from uniformly random states and actions, as the DAC-MDP's offline setting allows.
"""
from __future__ import annotations

import numpy as np

from planning.dataset import TransitionDataset

GRID_MOVES = {"up": (0, 1), "down": (0, -1), "left": (-1, 0), "right": (1, 0)}


def grid_step(pos: np.ndarray, action: np.ndarray, size: int) -> np.ndarray:
    """The true gridworld dynamics: move one cell, walls stop the move. Batched over rows."""
    moves = np.array(list(GRID_MOVES.values()))
    return np.clip(np.asarray(pos) + moves[np.asarray(action)], 0, size - 1)


def gridworld(size: int = 8, n: int = 4000, goal: tuple[int, int] = (7, 7),
              goal_reward: float = 1.0, step_reward: float = 0.0,
              seed: int = 0) -> TransitionDataset:
    rng = np.random.default_rng(seed)
    cells = np.array([(x, y) for x in range(size) for y in range(size) if (x, y) != goal])
    pos = cells[rng.integers(len(cells), size=n)]
    a = rng.integers(len(GRID_MOVES), size=n)
    pos2 = grid_step(pos, a, size)
    done = np.all(pos2 == np.asarray(goal), axis=1)
    r = np.where(done, goal_reward, step_reward)
    return TransitionDataset(s=pos, a=a, r=r, s2=pos2, done=done,
                             action_names=list(GRID_MOVES), feature_names=["x", "y"],
                             raw={"root_pos": pos.astype(float), "root_pos2": pos2.astype(float)})


def corridor(length: int = 14, n: int = 2000, small_reward: float = 1.0,
             large_reward: float = 10.0, seed: int = 0) -> TransitionDataset:
    """Actions: 0 'left', 1 'right'; reaching position 0 or `length` ends the episode."""
    rng = np.random.default_rng(seed)
    pos = rng.integers(1, length, size=n)
    a = rng.integers(2, size=n)
    pos2 = pos + np.where(a == 1, 1, -1)
    r = np.select([pos2 == 0, pos2 == length], [small_reward, large_reward], 0.0)
    done = (pos2 == 0) | (pos2 == length)
    return TransitionDataset(s=pos[:, None], a=a, r=r, s2=pos2[:, None], done=done,
                             action_names=["left", "right"], feature_names=["x"])


def random_walks(n: int, d: int = 8, n_actions: int = 8, step: float = 0.05,
                 seed: int = 0, goal_ends_episode: bool = True) -> TransitionDataset:
    """States in [0, 1]^d; each action moves along its own random unit direction, with noise."""
    rng = np.random.default_rng(seed)
    directions = rng.normal(size=(n_actions, d))
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    s = rng.random((n, d))
    a = rng.integers(n_actions, size=n)
    s2 = np.clip(s + step * directions[a] + 0.2 * step * rng.normal(size=(n, d)), 0, 1)
    in_goal = np.linalg.norm(s2 - 0.9, axis=1) < 0.1 * np.sqrt(d / 2)
    r = np.where(in_goal, 10.0, -0.1)
    done = in_goal if goal_ends_episode else np.zeros(n, dtype=bool)
    return TransitionDataset(s=s, a=a, r=r, s2=s2, done=done,
                             action_names=[f"a{i}" for i in range(n_actions)],
                             feature_names=[f"f{i}" for i in range(d)])
