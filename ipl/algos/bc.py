"""Behaviour cloning of every action in the preference windows (a control that ignores labels)."""

from __future__ import annotations

from ipl import losses
from ipl.algos.base import Agent, flatten_windows, make_adam, step


class BC(Agent):
    name = "bc"

    def __init__(self, config, obs_dim, act_dim, seeds):
        super().__init__(config, obs_dim, act_dim, seeds)
        self.optimizers = {"actor": make_adam(self.actor.parameters(), config["optim"]["lr"])}

    def update(self, batch, step_index):
        obs, actions = flatten_windows(batch.obs), flatten_windows(batch.actions)
        log_prob = self.actor.log_prob(obs, actions)
        actor_loss = losses.mean_per_run(-log_prob)
        step(self.optimizers["actor"], actor_loss)
        return {"loss_actor": actor_loss.detach(), "diag_log_prob_data": losses.mean_per_run(log_prob.detach()),
                "diag_log_std": losses.mean_per_run(self.actor.log_std.detach())}
