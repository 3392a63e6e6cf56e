"""IPL, IQL variant (the paper's Algorithm 2): Q-learning from preferences without a reward model.

Per step, on a batch of preference windows (and, where a benchmark has one, an unlabelled batch B_o):
  1. Q:  implied reward r = Q(s,a) − γ·V(s′); Bradley–Terry loss L_p on Σ_t r over the two segments,
         plus λ·mean r² over B_p ∪ B_o.
  2. V:  expectile regression of V(s) towards min_e Q_target,e(s,a).
  3. π:  advantage-weighted regression with weights min(exp(β·(Q_target − V)), 100).
The update order Q, V, π is the paper's (the official code runs V first; the lag is one step).
"""

from __future__ import annotations

import torch

from ipl import losses
from ipl.algos.base import Agent, flatten_windows, frozen_copy, make_adam, policy_diagnostics, step
from ipl.networks import Critic, ValueNet


class IPLIQL(Agent):
    name = "ipl_iql"

    def __init__(self, config, obs_dim, act_dim, seeds):
        super().__init__(config, obs_dim, act_dim, seeds)
        net, lr = config["network"], config["optim"]["lr"]
        self.critic = Critic(self.runs, obs_dim, act_dim, self.hidden, net["n_critics"])
        self.critic.reset_parameters(self.generators(self.CRITIC_STREAM))
        self.critic_target = frozen_copy(self.critic)
        self.value = ValueNet(self.runs, obs_dim, self.hidden)
        self.value.reset_parameters(self.generators(self.VALUE_STREAM))
        self.optimizers = {
            "critic": make_adam(self.critic.parameters(), lr),
            "value": make_adam(self.value.parameters(), lr),
            "actor": make_adam(self.actor.parameters(), lr),
        }
        algo = config["algo"]
        # λ may differ per run when runs with different λ share one process: shape (K,).
        self.register_buffer("lam", torch.full((self.runs,), float(algo["lam"])))

    @torch.no_grad()
    def state_value(self, obs: torch.Tensor) -> torch.Tensor:
        """V(s) per run, (K, n): logged at the evaluation start states."""
        return self.value(obs)

    def implied_reward(self, obs, actions, next_obs, discount) -> torch.Tensor:
        """r = Q(s,a) − γ_t·V(s′) per critic, (K, E, N); V(s′) from the online value net, no gradient.
        ``discount`` (K, N) is γ, or 0 after a true terminal of D_o."""
        with torch.no_grad():
            next_v = self.value(next_obs)
            if self.config["algo"]["target_clipping"]:
                # |V(s′)| ≤ 1/(λ(1−γ)): the largest value a reward bounded by the regulariser allows.
                bound = 1.0 / (self.lam[:, None] * (1.0 - self.config["algo"]["discount"]))
                next_v = torch.maximum(torch.minimum(next_v, bound), -bound)
        return losses.implied_reward(self.critic(obs, actions), next_v[:, None], discount[:, None])

    def update(self, batch, step_index):
        algo = self.config["algo"]
        obs, actions, next_obs, _ = batch.transitions()
        n_pairs, horizon = obs.shape[2], obs.shape[3]
        obs, actions, next_obs = flatten_windows(obs), flatten_windows(actions), flatten_windows(next_obs)
        n_preference = obs.shape[1]
        discount = torch.full(obs.shape[:2], algo["discount"])  # no terminals inside preference segments
        offline = batch.offline
        if offline is not None:
            # B_p ∪ B_o as one flat batch; D_o transitions stop bootstrapping at true terminals.
            obs = torch.cat([obs, offline.obs], dim=1)
            actions = torch.cat([actions, offline.actions], dim=1)
            next_obs = torch.cat([next_obs, offline.next_obs], dim=1)
            discount = torch.cat([discount, algo["discount"] * offline.discounts], dim=1)
        weight = algo["offline_weight"]

        def balanced(x):  # per-run mean, 50/50 over B_p and B_o (official *_replay_weight)
            return losses.balanced_mean(x[..., :n_preference], None if offline is None else x[..., n_preference:], weight)

        # 1. Q-function: preference loss on the implied reward + χ² regulariser.
        reward = self.implied_reward(obs, actions, next_obs, discount)  # (K, E, N)
        preference_reward = reward[..., :n_preference]
        per_segment = preference_reward.reshape(self.runs, self.critic.n_critics, 2, n_pairs, horizon)  # (K, E, 2, B, T)
        logits = losses.preference_logits(per_segment[:, :, 0], per_segment[:, :, 1])  # (K, E, B)
        preference_loss = losses.preference_loss(logits, batch.labels[:, None, :])
        offline_reward = None if offline is None else reward[..., n_preference:]
        regulariser = losses.chi2_regulariser(preference_reward, offline_reward, self.lam, weight)
        step(self.optimizers["critic"], preference_loss + regulariser)

        # 2. Value: expectile of the (target) twin-critic minimum.
        with torch.no_grad():
            target_q = self.critic_target(obs, actions).min(dim=1).values  # (K, N)
        value = self.value(obs)
        value_loss = balanced(losses.expectile_loss(target_q - value, algo["expectile"]))
        step(self.optimizers["value"], value_loss)

        # 3. Policy: AWR with the freshly updated V.
        with torch.no_grad():
            advantage = target_q - self.value(obs)
            weights = losses.awr_weights(advantage, algo["beta"], algo["max_weight"])
        log_prob = self.actor.log_prob(obs, actions)
        actor_loss = balanced(-weights * log_prob)
        step(self.optimizers["actor"], actor_loss)

        self.soft_update(self.critic_target, self.critic)
        return {
            **policy_diagnostics(advantage, weights, log_prob, self.actor.log_std, algo["max_weight"]),
            "diag_q": losses.mean_per_run(target_q),
            "diag_v": losses.mean_per_run(value.detach()),
            "loss_preference": preference_loss.detach(),
            "loss_regulariser": regulariser.detach(),
            "loss_value": value_loss.detach(),
            "loss_actor": actor_loss.detach(),
            "implied_reward": losses.mean_per_run(preference_reward.detach()),
        }
