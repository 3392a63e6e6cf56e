"""The losses of IPL and its baselines, as small pure functions (unit-tested against hand values).

Every tensor carries the run dimension K first. Each loss returns one value per run, shape (K,):
the training loop sums them before ``backward`` so that the K stacked runs get exactly the
gradients they would get alone.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F


def mean_per_run(x: torch.Tensor) -> torch.Tensor:
    """Mean over everything but the leading run dimension."""
    return x.reshape(x.shape[0], -1).mean(dim=1)


def balanced_mean(preference_part: torch.Tensor, offline_part: torch.Tensor | None, offline_weight: float) -> torch.Tensor:
    """Per-run mean over B_p ∪ B_o. With an unlabelled batch the official code weighs the two
    halves 50/50 (``*_replay_weight`` = 0.5) instead of by their sizes; without one it is the plain
    mean over the preference transitions (the MetaWorld case)."""
    if offline_part is None or offline_part.numel() == 0:
        return mean_per_run(preference_part)
    return (1.0 - offline_weight) * mean_per_run(preference_part) + offline_weight * mean_per_run(offline_part)


def implied_reward(q: torch.Tensor, next_value: torch.Tensor, discount: torch.Tensor | float) -> torch.Tensor:
    """IPL's reward implied by a Q-function: r = Q(s, a) − γ·V(s′) (the inverse Bellman operator)."""
    return q - discount * next_value


def preference_logits(reward_segment_1: torch.Tensor, reward_segment_2: torch.Tensor) -> torch.Tensor:
    """Bradley–Terry logit of "segment 2 is preferred": Σ_t r(σ²_t) − Σ_t r(σ¹_t), undiscounted,
    summed over the last (time) dimension."""
    return reward_segment_2.sum(dim=-1) - reward_segment_1.sum(dim=-1)


def preference_loss(logits: torch.Tensor, labels: torch.Tensor) -> torch.Tensor:
    """Cross-entropy of the Bradley–Terry model with soft labels, per run.

    Label convention: y = 1 means segment 2 is preferred, y = 0 segment 1, y = 0.5 a tie (a tie is a
    soft target, not a dropped pair). ``labels`` broadcasts against ``logits``."""
    labels = labels.expand_as(logits)
    return mean_per_run(F.binary_cross_entropy_with_logits(logits, labels, reduction="none"))


def chi2_regulariser(
    preference_rewards: torch.Tensor,
    offline_rewards: torch.Tensor | None,
    lam: float,
    offline_weight: float = 0.5,
) -> torch.Tensor:
    """L_r = λ · mean r² over B_p ∪ B_o (IPL's χ²-style regulariser on the implied reward)."""
    squared_offline = None if offline_rewards is None else offline_rewards.pow(2)
    return lam * balanced_mean(preference_rewards.pow(2), squared_offline, offline_weight)


def expectile_weights(diff: torch.Tensor, expectile: float) -> torch.Tensor:
    """|τ − 1(u < 0)| for u = Q − V."""
    return torch.where(diff < 0, 1.0 - expectile, expectile)


def expectile_loss(diff: torch.Tensor, expectile: float) -> torch.Tensor:
    """IQL's asymmetric L2 on u = Q(s,a) − V(s), elementwise (reduce with ``balanced_mean``)."""
    return expectile_weights(diff, expectile) * diff.pow(2)


def awr_weights(advantage: torch.Tensor, beta: float, max_weight: float = 100.0) -> torch.Tensor:
    """Advantage-weighted regression weights exp(β·A), clipped at ``max_weight`` (the weight is
    clipped, not the advantage). β is the inverse temperature, as the paper writes it."""
    return torch.exp(beta * advantage).clamp(max=max_weight)


def cosine_lr_factor(step: int, total_steps: int) -> float:
    """Cosine annealing from 1 to 0 over ``total_steps`` (the official MR/IQL actor schedule)."""
    import math

    return 0.5 * (1.0 + math.cos(math.pi * min(step, total_steps) / total_steps))
