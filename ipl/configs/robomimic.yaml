# Hyperparameters of the RoboMimic runs with human preferences (paper Table 4, "Robomimic").
name: robomimic
suite: robomimic
title: "RoboMimic with human preferences (paper Table 4)"
source: "IPL appendix, Table 4 and Appendix B"
common:
  network: {hidden: [256, 256], n_critics: 2, log_std_min: -5.0, log_std_max: 2.0, precision: fp32}
  optim: {lr: 3.0e-4}
  algo: {discount: 0.99, polyak: 0.005, beta: 0.5, expectile: 0.7, max_weight: 100.0,
         offline_weight: 0.5, target_clipping: true}
  data: {batch_pairs: 8, segment_length: 100, window: 64, offline_batch: 256, query_size: 500}
  schedule: {steps: 1000000, eval_every: 50000, eval_episodes: 25, checkpoint_every: 50000}
  eval: {stop_on_success: false}
methods:
  ipl_iql: {algo: {lam: 4.0}}
  mr_iql: {algo: {reward_steps: 20000, actor_cosine: true}}
  oracle_iql: {algo: {actor_cosine: true}}
variants:
  official:
    description: "The official RoboMimic config agrees with Table 4 (β: 1/2.0 = 0.5, λ 4, τ 0.7). Its actor also has dropout 0.1 (off at evaluation), which Table 4 does not list and this suite does not implement, so the official variant equals the paper one here."
