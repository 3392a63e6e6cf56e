"""What every algorithm shares: the actor, optimiser helpers, per-run noise and checkpoint state.

An agent trains K runs at once (K = 1 for a plain run): every network is an ensemble over runs
(``ipl.networks``), every loss is one value per run, and the sum of the K losses is what is
differentiated, so each run receives exactly its own gradient.
"""

from __future__ import annotations

import copy

import torch
from torch import nn

from ipl.networks import GaussianActor, member_generators, polyak_update


def make_adam(params, lr: float) -> torch.optim.Adam:
    # Adam is elementwise, so one optimiser over stacked runs equals one optimiser per run.
    return torch.optim.Adam(params, lr=lr)


def step(optimizer: torch.optim.Optimizer, loss_per_run: torch.Tensor) -> None:
    optimizer.zero_grad(set_to_none=True)
    loss_per_run.sum().backward()
    optimizer.step()


def frozen_copy(module: nn.Module) -> nn.Module:
    target = copy.deepcopy(module)
    target.requires_grad_(False)
    return target


class Agent(nn.Module):
    """Base class: holds the policy and the per-run random streams."""

    name = "agent"
    # Networks created in __init__ draw from these streams of each run's seed.
    ACTOR_STREAM, CRITIC_STREAM, VALUE_STREAM, REWARD_STREAM, NOISE_STREAM = 1, 2, 3, 4, 5

    def __init__(self, config: dict, obs_dim: int, act_dim: int, seeds: list[int]):
        super().__init__()
        self.config = config
        self.seeds = list(seeds)
        self.runs = len(seeds)
        self.obs_dim, self.act_dim = obs_dim, act_dim
        net = config["network"]
        self.hidden = list(net["hidden"])
        self.actor = GaussianActor(
            self.runs, obs_dim, act_dim, self.hidden, (net["log_std_min"], net["log_std_max"])
        )
        self.actor.reset_parameters(member_generators(self.seeds, self.ACTOR_STREAM))
        self.noise_generators = member_generators(self.seeds, self.NOISE_STREAM)
        self.optimizers: dict[str, torch.optim.Optimizer] = {}
        self.schedulers: dict[str, torch.optim.lr_scheduler.LRScheduler] = {}

    # --- helpers for subclasses -------------------------------------------------------------
    def generators(self, stream: int) -> list[torch.Generator]:
        return member_generators(self.seeds, stream)

    def standard_normal(self, shape: tuple[int, ...]) -> torch.Tensor:
        """(K, *shape) standard-normal noise, each run from its own generator."""
        return torch.stack([torch.randn(shape, generator=g) for g in self.noise_generators])

    def soft_update(self, target: nn.Module, source: nn.Module) -> None:
        polyak_update(target, source, self.config["algo"]["polyak"])

    # --- interface used by the training loop --------------------------------------------------
    @torch.no_grad()
    def act(self, obs: torch.Tensor) -> torch.Tensor:
        """Deterministic evaluation action: the Gaussian's mean tanh(μ(s)); obs (K, n, obs_dim)."""
        return self.actor.mean(obs)

    def update(self, batch, step: int) -> dict[str, torch.Tensor]:
        raise NotImplementedError

    def checkpoint_state(self) -> dict:
        return {
            "modules": self.state_dict(),
            "optimizers": {k: o.state_dict() for k, o in self.optimizers.items()},
            "schedulers": {k: s.state_dict() for k, s in self.schedulers.items()},
            "noise": [g.get_state() for g in self.noise_generators],
        }

    def load_checkpoint_state(self, state: dict) -> None:
        self.load_state_dict(state["modules"])
        for key, optimizer in self.optimizers.items():
            optimizer.load_state_dict(state["optimizers"][key])
        for key, scheduler in self.schedulers.items():
            scheduler.load_state_dict(state["schedulers"][key])
        for g, g_state in zip(self.noise_generators, state["noise"]):
            g.set_state(g_state)


@torch.no_grad()
def policy_diagnostics(advantage: torch.Tensor, weights: torch.Tensor, log_prob_data: torch.Tensor,
                       log_std: torch.Tensor, max_weight: float) -> dict[str, torch.Tensor]:
    """Per-run statistics of the AWR policy step, logged beside the losses (issue: why an update
    learns nothing): how large the advantages are, how many weights sit at the clip or near 0
    (a degenerate, filtered-BC regime), and how well the policy explains the data actions."""
    flat = lambda x: x.reshape(x.shape[0], -1)  # noqa: E731
    return {
        "diag_advantage_mean": flat(advantage).mean(dim=1),
        "diag_advantage_std": flat(advantage).std(dim=1),
        "diag_weight_at_clip": (flat(weights) >= max_weight).double().mean(dim=1),
        "diag_weight_below_0.01": (flat(weights) < 0.01).double().mean(dim=1),
        "diag_log_prob_data": flat(log_prob_data).mean(dim=1),
        "diag_log_std": flat(log_std).mean(dim=1),
    }


def flatten_windows(x: torch.Tensor) -> torch.Tensor:
    """(K, 2, B, T, *features) -> (K, 2·B·T, *features): merge the segment, pair and time dims."""
    return x.reshape(x.shape[0], -1, *x.shape[4:])
