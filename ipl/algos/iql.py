"""Implicit Q-Learning on a reward signal, shared by the MR baseline and the controls.

``IQL.transition_rewards`` says where the reward comes from; subclasses only change that:
  - ``oracle_iql``: the ground-truth reward stored with the data (MetaWorld control; the D4RL /
    RoboMimic reference line);
  - ``zero_reward_iql``: r ≡ 0 (control: how much do the preferences matter?);
  - ``mr_iql`` (``ipl.algos.mr_iql``): a learned Markovian reward model r_θ(s, a).
The IQL step follows the official ``_update_iql``: value, then actor (AWR with the pre-update V,
cosine-annealed actor learning rate), then critic (MSE to r + γ·V(s′)).
"""

from __future__ import annotations

import torch

from ipl import losses
from ipl.algos.base import Agent, flatten_windows, frozen_copy, make_adam, policy_diagnostics, step
from ipl.networks import Critic, ValueNet


class IQL(Agent):
    name = "iql"

    def __init__(self, config, obs_dim, act_dim, seeds):
        super().__init__(config, obs_dim, act_dim, seeds)
        net, lr, algo = config["network"], config["optim"]["lr"], config["algo"]
        self.critic = Critic(self.runs, obs_dim, act_dim, self.hidden, net["n_critics"])
        self.critic.reset_parameters(self.generators(self.CRITIC_STREAM))
        self.critic_target = frozen_copy(self.critic)
        self.value = ValueNet(self.runs, obs_dim, self.hidden)
        self.value.reset_parameters(self.generators(self.VALUE_STREAM))
        self.optimizers = {
            "value": make_adam(self.value.parameters(), lr),
            "actor": make_adam(self.actor.parameters(), lr),
            "critic": make_adam(self.critic.parameters(), lr),
        }
        if algo.get("actor_cosine", False):
            total = config["schedule"]["steps"]
            self.schedulers["actor"] = torch.optim.lr_scheduler.LambdaLR(
                self.optimizers["actor"], lambda s: losses.cosine_lr_factor(s, total)
            )

    @torch.no_grad()
    def state_value(self, obs: torch.Tensor) -> torch.Tensor:
        """V(s) per run, (K, n): logged at the evaluation start states."""
        return self.value(obs)

    def transition_rewards(self, batch, step_index, obs, actions, true_rewards) -> tuple[torch.Tensor, dict]:
        """Rewards (K, N) of the flattened window transitions, and any extra logs."""
        raise NotImplementedError

    def update(self, batch, step_index):
        algo = self.config["algo"]
        if batch.offline is not None:
            # With D_o (D4RL, RoboMimic) IQL learns from the unlabelled batch only, as the official
            # code does; the preference windows only train the reward model.
            offline = batch.offline
            obs, actions, next_obs, true_rewards = offline.obs, offline.actions, offline.next_obs, offline.rewards
            discount = algo["discount"] * offline.discounts
        else:
            obs, actions, next_obs, true_rewards = (flatten_windows(x) for x in batch.transitions())
            discount = algo["discount"]
        reward, logs = self.transition_rewards(batch, step_index, obs, actions, true_rewards)
        reward = reward.detach()

        with torch.no_grad():
            target_q = self.critic_target(obs, actions).min(dim=1).values
        value = self.value(obs)
        value_loss = losses.mean_per_run(losses.expectile_loss(target_q - value, algo["expectile"]))
        step(self.optimizers["value"], value_loss)

        advantage = target_q - value.detach()
        weights = losses.awr_weights(advantage, algo["beta"], algo["max_weight"])
        log_prob = self.actor.log_prob(obs, actions)
        actor_loss = losses.mean_per_run(-weights * log_prob)
        step(self.optimizers["actor"], actor_loss)
        if "actor" in self.schedulers:
            self.schedulers["actor"].step()

        with torch.no_grad():
            td_target = reward + discount * self.value(next_obs)
        q = self.critic(obs, actions)
        critic_loss = losses.mean_per_run((q - td_target[:, None]).pow(2))
        step(self.optimizers["critic"], critic_loss)

        self.soft_update(self.critic_target, self.critic)
        return {
            **logs,
            **policy_diagnostics(advantage, weights, log_prob, self.actor.log_std, algo["max_weight"]),
            "diag_q": losses.mean_per_run(target_q),
            "diag_v": losses.mean_per_run(value.detach()),
            "diag_td_error": losses.mean_per_run((q.detach() - td_target[:, None]).abs()),
            "loss_value": value_loss.detach(),
            "loss_actor": actor_loss.detach(),
            "loss_critic": critic_loss.detach(),
            "reward": losses.mean_per_run(reward),
        }


class OracleIQL(IQL):
    name = "oracle_iql"

    def transition_rewards(self, batch, step_index, obs, actions, true_rewards):
        if torch.isnan(true_rewards).any():
            raise ValueError("oracle_iql needs ground-truth rewards, but this dataset has none (NaN)")
        return true_rewards, {}


class ZeroRewardIQL(IQL):
    name = "zero_reward_iql"

    def transition_rewards(self, batch, step_index, obs, actions, true_rewards):
        return torch.zeros_like(true_rewards), {}
