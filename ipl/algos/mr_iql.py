"""The Markovian-reward (MR) baseline: learn r_θ(s, a) from preferences, run IQL on it.

As in the official ``PreferenceIQL``: a single reward MLP trained with the Bradley–Terry loss on
Σ_t r_θ over all s steps of each window, for the first ``reward_steps`` steps and then frozen. IQL
trains concurrently from step 0 (not two stages) on the window transitions relabelled with r_θ.
"""

from __future__ import annotations

import torch

from ipl import losses
from ipl.algos.base import make_adam, step
from ipl.algos.iql import IQL
from ipl.networks import RewardNet


class MRIQL(IQL):
    name = "mr_iql"

    def __init__(self, config, obs_dim, act_dim, seeds):
        super().__init__(config, obs_dim, act_dim, seeds)
        self.reward_net = RewardNet(self.runs, obs_dim, act_dim, self.hidden)
        self.reward_net.reset_parameters(self.generators(self.REWARD_STREAM))
        self.optimizers["reward"] = make_adam(self.reward_net.parameters(), config["optim"]["lr"])

    def transition_rewards(self, batch, step_index, obs, actions, true_rewards):
        logs = {}
        if step_index < self.config["algo"]["reward_steps"]:
            predicted = self.reward_net(batch.obs, batch.actions)  # (K, 2, B, s)
            logits = losses.preference_logits(predicted[:, 0], predicted[:, 1])
            reward_loss = losses.preference_loss(logits, batch.labels)
            step(self.optimizers["reward"], reward_loss)
            logs["loss_reward"] = reward_loss.detach()  # absent once r_θ is frozen
        with torch.no_grad():
            return self.reward_net(obs, actions), logs
