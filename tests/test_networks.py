import pytest
import torch

from ipl.networks import Critic, EnsembleMLP, GaussianActor, member_generators, polyak_update


def test_orthogonal_init_and_zero_bias():
    mlp = EnsembleMLP(3, 8, [8], 8)
    mlp.reset_parameters(member_generators([1, 2, 3], stream=0))
    for layer in mlp.layers:
        for w in layer.weight:
            assert torch.allclose(w.T @ w, torch.eye(8), atol=1e-5)
        assert torch.count_nonzero(layer.bias) == 0


def test_stacked_members_equal_separate_networks():
    # Member i of a stacked ensemble starts from the weights a separate run with seed i gets,
    # and computes the same function.
    stacked = Critic(2, 5, 2, [16, 16], n_critics=2)
    stacked.reset_parameters(member_generators([7, 8], stream=2))
    alone = [Critic(1, 5, 2, [16, 16], n_critics=2) for _ in range(2)]
    for net, seed in zip(alone, [7, 8]):
        net.reset_parameters(member_generators([seed], stream=2))
    obs, act = torch.randn(2, 4, 5), torch.randn(2, 4, 2)
    q = stacked(obs, act)
    assert q.shape == (2, 2, 4)
    for i, net in enumerate(alone):
        assert torch.allclose(q[i], net(obs[i : i + 1], act[i : i + 1])[0], atol=1e-6)


def test_actor_mean_is_tanh_bounded_and_log_std_clamped():
    actor = GaussianActor(1, 3, 2, [8], log_std_bounds=(-5.0, 2.0))
    actor.reset_parameters(member_generators([0], stream=1))
    obs = 100 * torch.randn(1, 10, 3)
    assert actor.mean(obs).abs().max() <= 1.0
    with torch.no_grad():
        actor.log_std.fill_(10.0)
    assert torch.allclose(actor.std(), torch.full((1, 1, 2), torch.e**2))
    # log N(a; μ, σ) summed over dims, checked against torch.distributions
    a = torch.rand(1, 10, 2)
    dist = torch.distributions.Normal(actor.mean(obs), actor.std())
    assert torch.allclose(actor.log_prob(obs, a), dist.log_prob(a).sum(-1), atol=1e-5)


def test_polyak_update():
    a, b = torch.nn.Linear(2, 2), torch.nn.Linear(2, 2)
    before = a.weight.detach().clone()
    polyak_update(a, b, 0.25)
    assert torch.allclose(a.weight, 0.75 * before + 0.25 * b.weight)


@pytest.mark.parametrize("hidden", [[256, 256, 256], [64, 64]], ids=["3x256", "2x64"])
def test_bf16_error_of_implied_reward_and_preference_logits_is_bounded(hidden):
    """bf16 hidden layers against fp32 on Q-values of realistic size (~35-70): the implied reward
    r = Q(s,a) − γV(s′) stays within 0.15 (about 0.3% of |Q|; the outputs are fp32, so no difference
    is taken between bf16 numbers) and a 15-step preference logit within 0.5."""
    from ipl import losses
    from ipl.networks import ValueNet, compute_precision, member_generators

    critic = Critic(1, 39, 4, hidden, 2)
    critic.reset_parameters(member_generators([1], 2))
    value = ValueNet(1, 39, hidden)
    value.reset_parameters(member_generators([1], 3))
    with torch.no_grad():  # Q and V of the size of MetaWorld returns: around 50
        for net in (critic.net, value.net):
            net.layers[-1].bias.fill_(50.0)
            net.layers[-1].weight.mul_(20.0)
    g = torch.Generator().manual_seed(0)
    obs = torch.rand(1, 2, 16, 16, 39, generator=g) * 2 - 1
    actions = torch.rand(1, 2, 16, 16, 4, generator=g) * 2 - 1
    s, a, s_next = obs[..., :-1, :].reshape(1, -1, 39), actions[..., :-1, :].reshape(1, -1, 4), obs[..., 1:, :].reshape(1, -1, 39)
    results = {}
    for precision in ("fp32", "bf16"):
        with torch.no_grad(), compute_precision(precision):
            q = critic(s, a)
            reward = losses.implied_reward(q, value(s_next)[:, None], 0.99)
            per_segment = reward.reshape(1, 2, 2, 16, 15)
            results[precision] = (q, reward, losses.preference_logits(per_segment[:, :, 0], per_segment[:, :, 1]))
    q32, r32, logits32 = results["fp32"]
    q16, r16, logits16 = results["bf16"]
    assert q16.dtype == torch.float32 and 30 < q32.mean() < 70
    assert (r16 - r32).abs().max() < 0.15
    assert (logits16 - logits32).abs().max() < 0.5
    assert (r16 - r32).abs().max() > 0  # bf16 really ran


def test_compute_precision_names_what_is_allowed():
    from ipl.networks import compute_precision

    with pytest.raises(ValueError, match="fp32, bf16"):
        compute_precision("fp16")
