"""Evaluation in MetaWorld, as in the paper: deterministic policy, success = per-episode max of
``info["success"]``, averaged over episodes; the return is the mean undiscounted episode return.

All episodes of all K runs are stepped together, with ONE batched policy call per time step.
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
    env_steps: int


class MetaWorldEvaluator:
    def __init__(self, task: str, seed: int, episodes: int, runs: int, max_episode_steps: int = 500,
                 stop_on_success: bool = False):
        self.task, self.episodes, self.runs = task, episodes, runs
        self.max_episode_steps = max_episode_steps
        self.stop_on_success = stop_on_success
        configurations = eval_configurations(task, seed, episodes)
        # One env per (run, episode) slot, configured once and reused at every evaluation.
        self.envs = []
        for _ in range(runs):
            for configuration in configurations:
                env = make_env(task)
                set_configuration(env, configuration)
                self.envs.append(env)
        limit = min(env.max_path_length for env in self.envs)
        if max_episode_steps > limit:
            raise ValueError(f"max_episode_steps {max_episode_steps} exceeds the env's limit {limit}")

    def evaluate(self, policy) -> EvalResult:
        """``policy``: (K, n, obs_dim) float32 tensor -> (K, n, act_dim) actions."""
        n_slots = len(self.envs)
        obs = np.stack([env.reset()[0] for env in self.envs]).astype(np.float32)
        successes = np.zeros(n_slots)
        returns = np.zeros(n_slots)
        active = np.ones(n_slots, dtype=bool)
        env_steps = 0
        for _ in range(self.max_episode_steps):
            with torch.no_grad():
                actions = policy(torch.from_numpy(obs).reshape(self.runs, self.episodes, -1))
            actions = actions.reshape(n_slots, -1).numpy().astype(np.float64).clip(-1.0, 1.0)
            for i in np.flatnonzero(active):
                next_obs, reward, _, _, info = self.envs[i].step(actions[i])
                obs[i] = next_obs
                returns[i] += reward
                successes[i] = max(successes[i], float(info["success"]))
                env_steps += 1
            if self.stop_on_success:
                active &= successes < 1.0
                if not active.any():
                    break
        per_run = lambda x: x.reshape(self.runs, self.episodes).mean(axis=1)
        return EvalResult(success_rate=per_run(successes), episode_return=per_run(returns), env_steps=env_steps)

    def close(self) -> None:
        for env in self.envs:
            env.close()
