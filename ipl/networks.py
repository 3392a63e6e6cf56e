"""The one network layer every algorithm shares.

Every network here is an *ensemble*: E independent MLPs whose weights are stacked along a leading
dimension and applied with one batched matmul. A twin critic is an ensemble of 2; K seeds trained
together in one process (see ``ipl.train``) are K ensembles stacked once more. Inputs and outputs
always carry the ensemble dimension first: ``(E, batch, features)``.

Each member is initialised from its own ``torch.Generator``, so member ``i`` of a stacked ensemble
starts from exactly the weights a separate run with the same generator would get.
"""

from __future__ import annotations

import math
from typing import Sequence

import torch
from torch import nn


class EnsembleLinear(nn.Module):
    """E independent affine maps ``x_e @ W_e + b_e`` computed with one ``baddbmm``."""

    def __init__(self, ensemble_size: int, in_features: int, out_features: int):
        super().__init__()
        self.weight = nn.Parameter(torch.empty(ensemble_size, in_features, out_features))
        self.bias = nn.Parameter(torch.zeros(ensemble_size, 1, out_features))

    def reset_parameters(self, generators: Sequence[torch.Generator], gain: float = 1.0) -> None:
        # Orthogonal init per member (as the official code does), biases zero.
        with torch.no_grad():
            for member, generator in enumerate(generators):
                matrix = torch.empty(self.weight.shape[2], self.weight.shape[1])
                nn.init.orthogonal_(matrix, gain=gain, generator=generator)
                self.weight[member].copy_(matrix.T)
            self.bias.zero_()

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.baddbmm(self.bias, x, self.weight)


class EnsembleMLP(nn.Module):
    """E independent ReLU MLPs ``in_dim -> hidden... -> out_dim``."""

    def __init__(self, ensemble_size: int, in_dim: int, hidden: Sequence[int], out_dim: int):
        super().__init__()
        sizes = [in_dim, *hidden, out_dim]
        self.layers = nn.ModuleList(
            EnsembleLinear(ensemble_size, a, b) for a, b in zip(sizes[:-1], sizes[1:])
        )
        self.ensemble_size = ensemble_size

    def reset_parameters(self, generators: Sequence[torch.Generator]) -> None:
        assert len(generators) == self.ensemble_size
        for layer in self.layers:
            layer.reset_parameters(generators)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        for layer in self.layers[:-1]:
            x = torch.relu(layer(x))
        # The output layer always runs in fp32, also inside a bf16 ``compute_precision``: Q, V, r_θ and
        # the action mean leave the network at full precision, so differences of them (the implied
        # reward Q(s,a) − γV(s′)) are not taken between bf16 numbers.
        with torch.autocast("cpu", enabled=False):
            return self.layers[-1](x.float())


def _flatten_members(x: torch.Tensor) -> tuple[torch.Tensor, tuple[int, ...]]:
    """(K, *batch, d) -> (K, prod(batch), d), remembering the batch shape."""
    batch_shape = tuple(x.shape[1:-1])
    return x.reshape(x.shape[0], -1, x.shape[-1]), batch_shape


class Critic(nn.Module):
    """``n_critics`` Q-networks for each of K runs: Q(s, a) with output shape (K, n_critics, *batch)."""

    def __init__(self, members: int, obs_dim: int, act_dim: int, hidden: Sequence[int], n_critics: int):
        super().__init__()
        self.members, self.n_critics = members, n_critics
        self.net = EnsembleMLP(members * n_critics, obs_dim + act_dim, hidden, 1)

    def reset_parameters(self, generators: Sequence[torch.Generator]) -> None:
        # Member k's critics draw from member k's generator, in order.
        self.net.reset_parameters([g for g in generators for _ in range(self.n_critics)])

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        x, batch_shape = _flatten_members(torch.cat([obs, action], dim=-1))
        k, n, d = x.shape
        x = x.unsqueeze(1).expand(k, self.n_critics, n, d).reshape(k * self.n_critics, n, d)
        q = self.net(x).reshape(k, self.n_critics, *batch_shape)
        return q


class ValueNet(nn.Module):
    """V(s) for each of K runs; output shape (K, *batch)."""

    def __init__(self, members: int, obs_dim: int, hidden: Sequence[int]):
        super().__init__()
        self.net = EnsembleMLP(members, obs_dim, hidden, 1)

    def reset_parameters(self, generators: Sequence[torch.Generator]) -> None:
        self.net.reset_parameters(generators)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        x, batch_shape = _flatten_members(obs)
        return self.net(x).reshape(x.shape[0], *batch_shape)


class RewardNet(ValueNet):
    """r_θ(s, a) for each of K runs (the Markovian-reward baseline's single reward model)."""

    def __init__(self, members: int, obs_dim: int, act_dim: int, hidden: Sequence[int]):
        super().__init__(members, obs_dim + act_dim, hidden)

    def forward(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:  # type: ignore[override]
        return super().forward(torch.cat([obs, action], dim=-1))


class GaussianActor(nn.Module):
    """Diagonal Gaussian policy: mean tanh(MLP(s)), a learned state-independent log-std clamped to
    [log_std_min, log_std_max] (no tanh-squashed distribution, as in the official code)."""

    def __init__(
        self,
        members: int,
        obs_dim: int,
        act_dim: int,
        hidden: Sequence[int],
        log_std_bounds: tuple[float, float] = (-5.0, 2.0),
    ):
        super().__init__()
        self.net = EnsembleMLP(members, obs_dim, hidden, act_dim)
        self.log_std = nn.Parameter(torch.zeros(members, 1, act_dim))
        self.log_std_min, self.log_std_max = log_std_bounds

    def reset_parameters(self, generators: Sequence[torch.Generator]) -> None:
        self.net.reset_parameters(generators)
        with torch.no_grad():
            self.log_std.zero_()

    def mean(self, obs: torch.Tensor) -> torch.Tensor:
        x, batch_shape = _flatten_members(obs)
        return torch.tanh(self.net(x)).reshape(x.shape[0], *batch_shape, -1)

    def std(self) -> torch.Tensor:
        return self.log_std.clamp(self.log_std_min, self.log_std_max).exp()

    def log_prob(self, obs: torch.Tensor, action: torch.Tensor) -> torch.Tensor:
        """Sum over action dims of log N(action; mean(obs), std); shape (K, *batch)."""
        mean = self.mean(obs)
        log_std = self.log_std.clamp(self.log_std_min, self.log_std_max)
        log_std = log_std.reshape(log_std.shape[0], *([1] * (mean.dim() - 2)), log_std.shape[-1])
        z = (action - mean) / log_std.exp()
        return (-0.5 * z.pow(2) - log_std - 0.5 * math.log(2 * math.pi)).sum(-1)

    def sample(self, obs: torch.Tensor, noise: torch.Tensor) -> torch.Tensor:
        """Reparameterised sample with caller-supplied standard-normal noise (per-run RNG)."""
        mean = self.mean(obs)
        std = self.std().reshape(mean.shape[0], *([1] * (mean.dim() - 2)), mean.shape[-1])
        return mean + std * noise


PRECISIONS = ("fp32", "bf16")


def compute_precision(precision: str):
    """The context a network computes in. ``bf16``: the hidden layers' matmuls (and their ReLUs) run
    in bfloat16 on the CPU's bf16 units (AMX), through ``torch.autocast``; the weights, their
    gradients, the optimiser state and every network output stay fp32 (see ``EnsembleMLP``)."""
    if precision not in PRECISIONS:
        raise ValueError(f"precision '{precision}' is not one of {', '.join(PRECISIONS)}")
    return torch.autocast("cpu", dtype=torch.bfloat16, enabled=precision == "bf16")


def member_generators(seeds: Sequence[int], stream: int) -> list[torch.Generator]:
    """One torch.Generator per run, seeded from (seed, stream) so each network and each sampling
    purpose of a run has its own reproducible stream."""
    generators = []
    for seed in seeds:
        g = torch.Generator()
        g.manual_seed(int(seed) * 1_000_003 + stream)
        generators.append(g)
    return generators


def polyak_update(target: nn.Module, source: nn.Module, tau: float) -> None:
    with torch.no_grad():
        for t, s in zip(target.parameters(), source.parameters()):
            t.lerp_(s, tau)


def count_parameters(module: nn.Module, members: int = 1) -> int:
    """Parameters of one run (the ensemble is divided by the number of stacked runs)."""
    return sum(p.numel() for p in module.parameters()) // members
