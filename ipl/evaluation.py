"""Evaluation in MetaWorld, as in the paper: deterministic policy, success = per-episode max of
``info["success"]``, averaged over episodes; the return is the mean undiscounted episode return.

Episodes are stepped together, with ONE batched policy call per time step for all of them.
Episode j of every run uses the same object/goal configuration j, drawn from the evaluation seed
stream (``ipl.envs.metaworld.eval_configurations``), which is disjoint from the stream that
generated the dataset; the same configurations are used at every evaluation, so curves compare the
policy, not the draw, and a resumed run evaluates exactly as an uninterrupted one.

``fast_env`` (default) steps the bit-identical fast path of ``ipl.envs.fast_metaworld`` where it is
proven, stock MetaWorld elsewhere; ``self.fast_env`` says whether it is in use.

``stop_on_success`` ends an episode at its first success. That cannot change the success metric
(the per-episode max is already 1), but it does change the episode return, so it is recorded.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from ipl.envs.fast_metaworld import is_accelerated
from ipl.envs.metaworld import eval_configurations, make_env, set_configuration


@dataclass
class EvalResult:
    success_rate: np.ndarray  # (K,)
    episode_return: np.ndarray  # (K,)
    episode_success: np.ndarray  # (K, episodes) per-episode max of info["success"]
    episode_length: np.ndarray  # (K, episodes) steps actually simulated
    env_steps: int
    episode_returns: np.ndarray | None = field(default=None, repr=False)  # (K, episodes)
    # D4RL only: the normalised score of each run (mean over episodes) and of each episode.
    normalised_score: np.ndarray | None = None  # (K,)
    episode_score: np.ndarray | None = field(default=None, repr=False)  # (K, episodes)


class PooledEvaluator:
    """What every evaluator shares: K runs × ``episodes`` (run, episode) slots, stepped in waves over a
    pool of at most ``max_envs`` simulators; all episodes of a wave step together with one batched
    policy call. The pool size changes cost and memory, never a result (tests/test_evaluation.py).
    Subclasses say how one wave runs (``_run_wave``)."""

    DEFAULT_MAX_ENVS = 10

    def _make_pool(self, runs: int, episodes: int, max_envs: int | None, make_one) -> None:
        self.runs, self.episodes = runs, episodes
        self.slots = [(run, episode) for run in range(runs) for episode in range(episodes)]
        pool = min(len(self.slots), max_envs or self.DEFAULT_MAX_ENVS)
        self.envs = [make_one() for _ in range(pool)]

    def evaluate(self, policy) -> EvalResult:
        """``policy``: (K, n, obs_dim) float32 tensor -> (K, n, act_dim) actions."""
        successes = np.zeros((self.runs, self.episodes))
        returns = np.zeros((self.runs, self.episodes))
        lengths = np.zeros((self.runs, self.episodes), dtype=np.int64)
        for first in range(0, len(self.slots), len(self.envs)):
            wave = self.slots[first : first + len(self.envs)]
            self._run_wave(policy, wave, successes, returns, lengths)
        return EvalResult(successes.mean(axis=1), returns.mean(axis=1), successes, lengths, int(lengths.sum()),
                          episode_returns=returns)

    def _run_wave(self, policy, wave, successes, returns, lengths) -> None:
        raise NotImplementedError

    def close(self) -> None:
        for env in self.envs:
            env.close()


class MetaWorldEvaluator(PooledEvaluator):
    """Evaluates K runs on the same ``episodes`` configurations (each MetaWorld env holds ~30 MB)."""

    def __init__(self, task: str, seed: int, episodes: int, runs: int, max_episode_steps: int = 500,
                 stop_on_success: bool = False, max_envs: int | None = None, fast_env: bool = True):
        self.task = task
        self.max_episode_steps = max_episode_steps
        self.stop_on_success = stop_on_success
        self.configurations = eval_configurations(task, seed, episodes)
        self.start_observations = None  # (episodes, obs_dim) first observation of each episode, once evaluated
        self._make_pool(runs, episodes, max_envs, lambda: make_env(task, fast=fast_env))
        self.fast_env = all(is_accelerated(env) for env in self.envs)
        limit = min(env.max_path_length for env in self.envs)
        if max_episode_steps > limit:
            raise ValueError(f"max_episode_steps {max_episode_steps} exceeds the env's limit {limit}")

    def _run_wave(self, policy, wave, successes, returns, lengths) -> None:
        runs, episodes = (np.array(x) for x in zip(*wave))
        envs = self.envs[: len(wave)]
        for env, episode in zip(envs, episodes):
            set_configuration(env, self.configurations[episode])
        first_obs = np.stack([env.reset()[0] for env in envs]).astype(np.float32)
        if self.start_observations is None:
            self.start_observations = np.zeros((self.episodes, first_obs.shape[-1]), dtype=np.float32)
        self.start_observations[episodes] = first_obs  # the same at every evaluation (fixed configurations)
        obs = np.zeros((self.runs, self.episodes, first_obs.shape[-1]), dtype=np.float32)
        obs[runs, episodes] = first_obs
        active = np.ones(len(wave), dtype=bool)
        success = np.zeros(len(wave))
        episode_return = np.zeros(len(wave))
        length = np.zeros(len(wave), dtype=np.int64)
        for _ in range(self.max_episode_steps):
            with torch.no_grad():
                actions = policy(torch.from_numpy(obs))[runs, episodes].numpy().astype(np.float64).clip(-1.0, 1.0)
            for i in np.flatnonzero(active):
                next_obs, reward, _, _, info = envs[i].step(actions[i])
                obs[runs[i], episodes[i]] = next_obs
                episode_return[i] += reward
                length[i] += 1
                success[i] = max(success[i], float(info["success"]))
            if self.stop_on_success:
                active &= success < 1.0
                if not active.any():
                    break
        successes[runs, episodes] = success
        returns[runs, episodes] = episode_return
        lengths[runs, episodes] = length
