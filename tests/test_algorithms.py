"""Each algorithm's update on synthetic preference windows (no simulator): it learns what the
labels say, and K runs stacked as one ensemble equal K separate runs."""

import copy

import numpy as np
import pytest
import torch

from ipl.algos import ALGORITHMS, make_agent
from ipl.config import build_run_config
from ipl.data.windows import PreferenceSegments, PreferenceWindowSampler

OBS, ACT, K_LEN = 3, 2, 6


def toy_segments(n_pairs=64, seed=0) -> PreferenceSegments:
    """Segment 2 is preferred exactly when its actions are larger (reward = mean action)."""
    rng = np.random.default_rng(seed)
    obs = rng.normal(size=(2, n_pairs, K_LEN, OBS)).astype(np.float32)
    actions = rng.uniform(-1, 1, size=(2, n_pairs, K_LEN, ACT)).astype(np.float32)
    rewards = actions.mean(-1)
    labels = (rewards[1].sum(-1) > rewards[0].sum(-1)).astype(np.float32)
    return PreferenceSegments(obs[0], actions[0], rewards[0], obs[1], actions[1], rewards[1], labels)


def toy_config(method, **algo):
    config = build_run_config(
        "metaworld", method, task="toy", dataset="none", seed=1,
        overrides={
            "network": {"hidden": [32, 32]},
            "data": {"segment_length": K_LEN, "window": 4, "batch_pairs": 8},
            "schedule": {"steps": 300},
            "optim": {"lr": 1e-3},
            "algo": algo,
        },
    )
    return config


def test_every_method_is_registered():
    assert set(ALGORITHMS) == {"ipl_iql", "ipl_awac", "mr_iql", "oracle_iql", "zero_reward_iql", "bc"}


@pytest.mark.parametrize("method", ["ipl_iql", "ipl_awac"])
def test_ipl_implied_reward_learns_the_preference(method):
    torch.manual_seed(0)
    config = toy_config(method)
    segments = toy_segments()
    agent = make_agent(config, OBS, ACT, [1])
    sampler = PreferenceWindowSampler([segments], 4, 8, [1])
    curve = [agent.update(sampler.sample(), step)["loss_preference"].item() for step in range(400)]
    assert np.mean(curve[-50:]) < 0.75 * np.mean(curve[:20])
    # The learned Q ranks a high-action transition above a low-action one from the same state.
    obs = torch.zeros(1, 1, OBS)
    high = agent.critic(obs, torch.ones(1, 1, ACT)).mean()
    low = agent.critic(obs, -torch.ones(1, 1, ACT)).mean()
    assert high > low


def test_mr_reward_model_learns_then_freezes():
    config = toy_config("mr_iql", reward_steps=200)
    agent = make_agent(config, OBS, ACT, [1])
    sampler = PreferenceWindowSampler([toy_segments()], 4, 8, [1])
    for step in range(200):
        logs = agent.update(sampler.sample(), step)
    obs = torch.zeros(1, 1, OBS)
    assert agent.reward_net(obs, torch.ones(1, 1, ACT)).item() > agent.reward_net(obs, -torch.ones(1, 1, ACT)).item()
    frozen = copy.deepcopy(agent.reward_net.state_dict())
    logs = agent.update(sampler.sample(), 200)
    assert "loss_reward" not in logs
    for key, value in agent.reward_net.state_dict().items():
        assert torch.equal(value, frozen[key])


def test_zero_reward_and_oracle_differ_only_in_reward():
    sampler_batch = PreferenceWindowSampler([toy_segments()], 4, 8, [1]).sample()
    zero = make_agent(toy_config("zero_reward_iql"), OBS, ACT, [1])
    oracle = make_agent(toy_config("oracle_iql"), OBS, ACT, [1])
    assert zero.update(sampler_batch, 0)["reward"].item() == 0.0
    expected = sampler_batch.rewards[..., :-1].mean().item()
    assert oracle.update(sampler_batch, 0)["reward"].item() == pytest.approx(expected, abs=1e-6)


@pytest.mark.parametrize("method", sorted(ALGORITHMS))
def test_stacked_runs_equal_separate_runs(method):
    """Seeds trained as one batched ensemble give the parameters of separate training."""
    seeds = [3, 4]
    config = toy_config(method, **({"reward_steps": 20} if method == "mr_iql" else {}))
    segments = toy_segments()
    stacked = make_agent(config, OBS, ACT, seeds)
    stacked_sampler = PreferenceWindowSampler([segments, segments], 4, 8, seeds)
    alone = [make_agent(config, OBS, ACT, [s]) for s in seeds]
    alone_samplers = [PreferenceWindowSampler([segments], 4, 8, [s]) for s in seeds]
    for step in range(25):
        stacked.update(stacked_sampler.sample(), step)
        for agent, sampler in zip(alone, alone_samplers):
            agent.update(sampler.sample(), step)
    stacked_state = stacked.state_dict()
    for i, agent in enumerate(alone):
        for key, value in agent.state_dict().items():
            if value.dim() == 0 or key.endswith("lam"):
                continue
            n = value.shape[0]  # ensemble rows of one run (e.g. 2 critics)
            torch.testing.assert_close(stacked_state[key][i * n : (i + 1) * n], value, rtol=1e-5, atol=1e-6, msg=key)
