"""Unlabelled offline data D_o (the benchmark track's second data source beside the preferences).

``Transitions`` is what D4RL and RoboMimic files become after loading: flat (o, a, r, o′) arrays with
the episode structure kept as a discount, ``discount = 1 − terminal`` (0 only at true terminal
states; a timeout ends an episode but keeps bootstrapping, as the official code does). The
``TransitionSampler`` draws i.i.d. batches for K runs at once, each run from its own generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch


@dataclass
class Transitions:
    observations: np.ndarray  # (N, obs_dim) float32
    actions: np.ndarray  # (N, act_dim) float32
    rewards: np.ndarray  # (N,) float32
    next_observations: np.ndarray  # (N, obs_dim) float32
    terminals: np.ndarray  # (N,) bool: true terminal states (discount 0)
    episode_starts: np.ndarray  # (E,) int64 index of each episode's first transition

    def __len__(self) -> int:
        return len(self.rewards)

    @property
    def discounts(self) -> np.ndarray:
        """1 − terminal; multiply by γ for the TD target."""
        return 1.0 - self.terminals.astype(np.float32)

    def episode_returns(self) -> np.ndarray:
        ends = np.append(self.episode_starts[1:], len(self))
        return np.array([self.rewards[s:e].sum() for s, e in zip(self.episode_starts, ends)], dtype=np.float64)


@dataclass
class TransitionBatch:
    obs: torch.Tensor  # (K, B, obs_dim)
    actions: torch.Tensor  # (K, B, act_dim)
    rewards: torch.Tensor  # (K, B)
    next_obs: torch.Tensor  # (K, B, obs_dim)
    discounts: torch.Tensor  # (K, B): 1 − terminal


class TransitionSampler:
    """i.i.d. batches of ``batch_size`` transitions for each of K runs (stream 8 of each seed)."""

    def __init__(self, transitions: Transitions, batch_size: int, seeds: list[int]):
        self.transitions = transitions
        self.batch_size = batch_size
        self.discounts = transitions.discounts
        self.rngs = [np.random.default_rng([int(seed), 8]) for seed in seeds]

    def sample(self) -> TransitionBatch:
        data = self.transitions
        index = np.stack([rng.integers(0, len(data), size=self.batch_size) for rng in self.rngs])
        return TransitionBatch(
            obs=torch.from_numpy(data.observations[index]),
            actions=torch.from_numpy(data.actions[index]),
            rewards=torch.from_numpy(data.rewards[index]),
            next_obs=torch.from_numpy(data.next_observations[index]),
            discounts=torch.from_numpy(self.discounts[index]),
        )

    def state_dict(self) -> dict:
        return {"rngs": [rng.bit_generator.state for rng in self.rngs]}

    def load_state_dict(self, state: dict) -> None:
        for rng, rng_state in zip(self.rngs, state["rngs"]):
            rng.bit_generator.state = rng_state
