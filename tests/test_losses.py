"""The losses against values worked out by hand on tiny tensors."""

import math

import pytest
import torch

from ipl import losses


def t(rows):
    return torch.tensor(rows, dtype=torch.float64)


def test_implied_reward_is_q_minus_discounted_next_value():
    # r = Q − γ V(s′):  1 − 0.9·0.5 = 0.55,  2 − 0.9·(−1) = 2.9
    r = losses.implied_reward(t([1.0, 2.0]), t([0.5, -1.0]), 0.9)
    assert torch.allclose(r, t([0.55, 2.9]))


def test_preference_logit_is_segment2_minus_segment1_sum():
    # Σ r(σ¹) = 1 + 2 + 3 = 6, Σ r(σ²) = 0.5 + 0.5 + 0 = 1  ->  logit = 1 − 6 = −5
    logits = losses.preference_logits(t([[1.0, 2.0, 3.0]]), t([[0.5, 0.5, 0.0]]))
    assert torch.allclose(logits, t([-5.0]))


def test_preference_loss_soft_labels_by_hand():
    # BCE(ℓ, y) = −y log σ(ℓ) − (1 − y) log(1 − σ(ℓ)):
    #   ℓ=0, y=1 -> log 2 = 0.693147;  ℓ=2, y=1 -> log(1+e^−2) = 0.126928
    #   ℓ=2, y=0 -> log(1+e^2) = 2.126928;  ℓ=2, y=0.5 (tie) -> (0.126928 + 2.126928)/2 = 1.126928
    logits = t([[0.0, 2.0, 2.0, 2.0]])
    labels = t([[1.0, 1.0, 0.0, 0.5]])
    expected = (0.693147 + 0.126928 + 2.126928 + 1.126928) / 4
    assert losses.preference_loss(logits, labels).item() == pytest.approx(expected, abs=1e-5)


def test_label_convention_one_means_second_segment_preferred():
    better_second = losses.preference_logits(t([[0.0, 0.0]]), t([[1.0, 1.0]]))  # one run, logit +2
    assert losses.preference_loss(better_second, t([1.0])).item() < math.log(2)
    assert losses.preference_loss(better_second, t([0.0])).item() > math.log(2)
    # A tie is minimised at logit 0, not ignored.
    tie_at_zero = losses.preference_loss(t([[0.0]]), t([[0.5]])).item()
    assert tie_at_zero == pytest.approx(math.log(2))
    assert losses.preference_loss(better_second, t([0.5])).item() > tie_at_zero


def test_chi2_regulariser_by_hand():
    # λ · mean r² = 0.5 · (1 + 4 + 9)/3 = 2.333333
    r = t([[1.0, -2.0, 3.0]])
    assert losses.chi2_regulariser(r, None, 0.5).item() == pytest.approx(7 / 3)
    # With an unlabelled batch [2, 2]: 0.5 · (0.5·14/3 + 0.5·4) = 2.166667 (official 50/50 weighting)
    assert losses.chi2_regulariser(r, t([[2.0, 2.0]]), 0.5, offline_weight=0.5).item() == pytest.approx(13 / 6)


def test_losses_are_per_run():
    r = t([[1.0, 1.0], [2.0, 2.0]])  # two runs
    assert torch.allclose(losses.chi2_regulariser(r, None, 1.0), t([1.0, 4.0]))
    lam = t([1.0, 0.5])  # per-run λ broadcasts
    assert torch.allclose(losses.chi2_regulariser(r, None, lam), t([1.0, 2.0]))


def test_expectile_loss_by_hand():
    # u = Q − V: u = 2 -> τ·u² = 0.7·4 = 2.8;  u = −2 -> (1 − τ)·u² = 0.3·4 = 1.2
    assert torch.allclose(losses.expectile_loss(t([2.0, -2.0]), 0.7), t([2.8, 1.2]))


def test_awr_weights_clip_the_weight_not_the_advantage():
    # exp(β·A) with β = 2: A=0 -> 1, A=1 -> e² = 7.389056, A=10 -> e^20 clipped to 100
    w = losses.awr_weights(t([0.0, 1.0, 10.0]), beta=2.0, max_weight=100.0)
    assert torch.allclose(w, t([1.0, math.exp(2.0), 100.0]))
    assert losses.awr_weights(t([-1.0]), beta=2.0).item() == pytest.approx(math.exp(-2.0))


def test_cosine_schedule():
    assert losses.cosine_lr_factor(0, 100) == pytest.approx(1.0)
    assert losses.cosine_lr_factor(50, 100) == pytest.approx(0.5)
    assert losses.cosine_lr_factor(100, 100) == pytest.approx(0.0)
