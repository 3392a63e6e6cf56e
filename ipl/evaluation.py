"""Evaluation in MetaWorld, as in the paper: deterministic policy, success = per-episode max of
``info["success"]``, averaged over episodes; the return is the mean undiscounted episode return.

Episodes are stepped together, with ONE batched policy call per time step for all of them.
Episode j of every run uses the same object/goal configuration j, drawn from the evaluation seed
stream (``ipl.envs.metaworld.eval_configurations``), which is disjoint from the stream that
generated the dataset; the same configurations are used at every evaluation, so curves compare the
policy, not the draw, and a resumed run evaluates exactly as an uninterrupted one.

``stop_on_success`` ends an episode at its first success. That cannot change the success metric
(the per-episode max is already 1), but it does change the episode return, so it is recorded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from ipl.envs.metaworld import eval_configurations, make_env, set_configuration


@dataclass
class EvalResult:
    success_rate: np.ndarray  # (K,)
    episode_return: np.ndarray  # (K,)
    episode_success: np.ndarray  # (K, episodes) per-episode max of info["success"]
    episode_length: np.ndarray  # (K, episodes) steps actually simulated
    env_steps: int


class MetaWorldEvaluator:
    """Evaluates K runs on the same ``episodes`` configurations.

    A pool of at most ``max_envs`` simulators is reused (each MetaWorld env holds ~30 MB), filled
    with whole runs at a time; all episodes in the pool step together with one batched policy call.
    """

    def __init__(self, task: str, seed: int, episodes: int, runs: int, max_episode_steps: int = 500,
                 stop_on_success: bool = False, max_envs: int | None = None):
        self.task, self.episodes, self.runs = task, episodes, runs
        self.max_episode_steps = max_episode_steps
        self.stop_on_success = stop_on_success
        self.configurations = eval_configurations(task, seed, episodes)
        max_envs = max(episodes, max_envs or 20)
        self.runs_per_wave = max(1, min(runs, max_envs // episodes))
        self.envs = [make_env(task) for _ in range(self.runs_per_wave * episodes)]
        for i, env in enumerate(self.envs):
            set_configuration(env, self.configurations[i % episodes])
        limit = min(env.max_path_length for env in self.envs)
        if max_episode_steps > limit:
            raise ValueError(f"max_episode_steps {max_episode_steps} exceeds the env's limit {limit}")

    def evaluate(self, policy) -> EvalResult:
        """``policy``: (K, n, obs_dim) float32 tensor -> (K, n, act_dim) actions."""
        successes = np.zeros((self.runs, self.episodes))
        returns = np.zeros((self.runs, self.episodes))
        lengths = np.zeros((self.runs, self.episodes), dtype=np.int64)
        for first in range(0, self.runs, self.runs_per_wave):
            members = list(range(first, min(first + self.runs_per_wave, self.runs)))
            envs = self.envs[: len(members) * self.episodes]
            self._run_wave(policy, members, envs, successes, returns, lengths)
        return EvalResult(successes.mean(axis=1), returns.mean(axis=1), successes, lengths, int(lengths.sum()))

    def _run_wave(self, policy, members, envs, successes, returns, lengths) -> None:
        n = len(envs)
        first_obs = np.stack([env.reset()[0] for env in envs]).astype(np.float32)
        obs = np.zeros((self.runs, self.episodes, first_obs.shape[-1]), dtype=np.float32)
        obs[members] = first_obs.reshape(len(members), self.episodes, -1)
        active = np.ones(n, dtype=bool)
        slot_success = np.zeros(n)
        slot_return = np.zeros(n)
        slot_length = np.zeros(n, dtype=np.int64)
        for _ in range(self.max_episode_steps):
            with torch.no_grad():
                actions = policy(torch.from_numpy(obs))
            actions = actions[members].reshape(n, -1).numpy().astype(np.float64).clip(-1.0, 1.0)
            wave_obs = obs[members].reshape(n, -1)
            for i in np.flatnonzero(active):
                next_obs, reward, _, _, info = envs[i].step(actions[i])
                wave_obs[i] = next_obs
                slot_return[i] += reward
                slot_length[i] += 1
                slot_success[i] = max(slot_success[i], float(info["success"]))
            obs[members] = wave_obs.reshape(len(members), self.episodes, -1)
            if self.stop_on_success:
                active &= slot_success < 1.0
                if not active.any():
                    break
        successes[members] = slot_success.reshape(len(members), self.episodes)
        returns[members] = slot_return.reshape(len(members), self.episodes)
        lengths[members] = slot_length.reshape(len(members), self.episodes)

    def close(self) -> None:
        for env in self.envs:
            env.close()
