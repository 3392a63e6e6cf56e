"""IPL, AWAC variant (the paper's Algorithm 3, used for the parameter-efficiency study, Table 6).

No value network: V(s′) is estimated as Q_target(s′, a′) with a′ ~ π(·|s′) (official code: a
sample, averaged over the target critics). The Q-function is trained with the same preference loss
and χ² regulariser as the IQL variant; the policy with AWR on A = Q(s,a) − Q(s, ã), ã ~ π(·|s).
"""

from __future__ import annotations

import torch

from ipl import losses
from ipl.algos.base import Agent, flatten_windows, frozen_copy, make_adam, policy_diagnostics, step
from ipl.networks import Critic


class IPLAWAC(Agent):
    name = "ipl_awac"

    def __init__(self, config, obs_dim, act_dim, seeds):
        super().__init__(config, obs_dim, act_dim, seeds)
        net, lr = config["network"], config["optim"]["lr"]
        self.critic = Critic(self.runs, obs_dim, act_dim, self.hidden, net["n_critics"])
        self.critic.reset_parameters(self.generators(self.CRITIC_STREAM))
        self.critic_target = frozen_copy(self.critic)
        self.optimizers = {
            "critic": make_adam(self.critic.parameters(), lr),
            "actor": make_adam(self.actor.parameters(), lr),
        }
        self.register_buffer("lam", torch.full((self.runs,), float(config["algo"]["lam"])))

    def _aggregate(self, q: torch.Tensor) -> torch.Tensor:
        """Combine the critic ensemble (dim 1): mean (official ``use_min_target: False``) or min."""
        if self.config["algo"].get("next_value", "mean") == "min":
            return q.min(dim=1).values
        return q.mean(dim=1)

    @torch.no_grad()
    def state_value(self, obs: torch.Tensor) -> torch.Tensor:
        """Q(s, mean action) per run, (K, n): this variant has no V; logged at the evaluation start states."""
        return self._aggregate(self.critic(obs, self.actor.mean(obs)))

    def update(self, batch, step_index):
        algo = self.config["algo"]
        obs, actions, next_obs, _ = batch.transitions()
        n_pairs, horizon = obs.shape[2], obs.shape[3]
        obs, actions, next_obs = flatten_windows(obs), flatten_windows(actions), flatten_windows(next_obs)
        discount = algo["discount"]

        # Q-function: V(s′) ≈ Q_target(s′, a′ ~ π).
        with torch.no_grad():
            next_actions = self.actor.sample(next_obs, self.standard_normal(next_obs.shape[1:-1] + (self.act_dim,)))
            next_v = self._aggregate(self.critic_target(next_obs, next_actions))
        q = self.critic(obs, actions)
        reward = losses.implied_reward(q, next_v[:, None], discount)
        per_segment = reward.reshape(self.runs, self.critic.n_critics, 2, n_pairs, horizon)
        logits = losses.preference_logits(per_segment[:, :, 0], per_segment[:, :, 1])
        preference_loss = losses.preference_loss(logits, batch.labels[:, None, :])
        regulariser = losses.chi2_regulariser(reward, None, self.lam, algo["offline_weight"])
        q_data = q.detach().mean(dim=1)  # Q(s, a) before this step's critic update (official)
        step(self.optimizers["critic"], preference_loss + regulariser)

        # Policy: AWR against the value of the policy's own action, with the updated critic.
        with torch.no_grad():
            policy_actions = self.actor.sample(obs, self.standard_normal(obs.shape[1:-1] + (self.act_dim,)))
            advantage = q_data - self.critic(obs, policy_actions).mean(dim=1)
            weights = losses.awr_weights(advantage, algo["beta"], algo["max_weight"])
        log_prob = self.actor.log_prob(obs, actions)
        actor_loss = losses.mean_per_run(-weights * log_prob)
        step(self.optimizers["actor"], actor_loss)

        self.soft_update(self.critic_target, self.critic)
        return {
            **policy_diagnostics(advantage, weights, log_prob, self.actor.log_std, algo["max_weight"]),
            "diag_q": losses.mean_per_run(q_data),
            "loss_preference": preference_loss.detach(),
            "loss_regulariser": regulariser.detach(),
            "loss_actor": actor_loss.detach(),
            "implied_reward": losses.mean_per_run(reward.detach()),
        }
