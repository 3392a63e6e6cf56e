"""Evaluation: ending episodes at their first success cannot change the success metric, and the
simulator pool's size does not change any result."""

import numpy as np
import pytest
import torch

from ipl.envs.metaworld import scripted_policy
from ipl.evaluation import MetaWorldEvaluator

TASK = "button-press-v3"


def noisy_expert(noise_std: float):
    """The scripted expert plus noise that is a deterministic function of the observation, so the
    same state always gets the same action however episodes are batched or cut short."""
    expert = scripted_policy(TASK)

    def policy(obs: torch.Tensor) -> torch.Tensor:
        flat = obs.reshape(-1, obs.shape[-1]).numpy().astype(np.float64)
        actions = np.zeros((len(flat), 4))
        for i, o in enumerate(flat):
            if not o.any():  # an idle slot of the pool
                continue
            rng = np.random.default_rng(int(np.frombuffer(o.astype(np.float32).tobytes(), dtype=np.uint32).sum()))
            actions[i] = expert.get_action(o) + rng.normal(0.0, noise_std, 4)
        return torch.from_numpy(actions.clip(-1, 1).reshape(*obs.shape[:-1], 4).astype(np.float32))

    return policy


@pytest.mark.slow
def test_stopping_at_first_success_gives_identical_success():
    policy = noisy_expert(noise_std=2.0)
    full = MetaWorldEvaluator(TASK, seed=0, episodes=6, runs=2, max_episode_steps=200, stop_on_success=False)
    early = MetaWorldEvaluator(TASK, seed=0, episodes=6, runs=2, max_episode_steps=200, stop_on_success=True)
    a, b = full.evaluate(policy), early.evaluate(policy)
    assert 0 < a.episode_success.mean() < 1, "want a mix of successes and failures to compare"
    np.testing.assert_array_equal(a.episode_success, b.episode_success)
    np.testing.assert_array_equal(a.success_rate, b.success_rate)
    assert b.env_steps < a.env_steps
    assert (b.episode_length[b.episode_success == 1] < 200).all()
    assert (b.episode_length[b.episode_success == 0] == 200).all()


def test_pool_size_does_not_change_results():
    weights = torch.randn(3, 39, 4, generator=torch.Generator().manual_seed(0))

    def linear_policy(obs):
        return torch.tanh(torch.bmm(obs, weights))

    # Waves of 2 split runs across waves; a pool of 9 holds every (run, episode) slot at once.
    in_waves = MetaWorldEvaluator(TASK, seed=3, episodes=3, runs=3, max_episode_steps=40, max_envs=2)
    all_at_once = MetaWorldEvaluator(TASK, seed=3, episodes=3, runs=3, max_episode_steps=40, max_envs=9)
    assert len(in_waves.envs) == 2 and len(all_at_once.envs) == 9
    a, b = in_waves.evaluate(linear_policy), all_at_once.evaluate(linear_policy)
    np.testing.assert_array_equal(a.episode_return, b.episode_return)
    np.testing.assert_array_equal(a.episode_success, b.episode_success)
    # Evaluating again replays the same configurations exactly.
    np.testing.assert_array_equal(all_at_once.evaluate(linear_policy).episode_return, b.episode_return)
