# Hyperparameters of the D4RL locomotion runs with human preferences (paper Table 4, "Locomotion").
# Read by the D4RL jobs; the site renders it as a column of Table 4.
name: d4rl
suite: d4rl
title: "D4RL locomotion with human preferences (paper Table 4)"
source: "IPL appendix, Table 4 and Appendix B"
common:
  network: {hidden: [256, 256], n_critics: 2, log_std_min: -5.0, log_std_max: 2.0, precision: fp32}
  optim: {lr: 3.0e-4}
  algo: {discount: 0.99, polyak: 0.005, beta: 3.0, expectile: 0.7, max_weight: 100.0,
         offline_weight: 0.5, target_clipping: true}
  data: {batch_pairs: 8, segment_length: 100, window: 64, offline_batch: 256, query_size: 500}
  schedule: {steps: 1000000, eval_every: 5000, eval_episodes: 10, checkpoint_every: 5000}
  eval: {stop_on_success: false}
methods:
  ipl_iql: {algo: {lam: 0.5}}
  mr_iql: {algo: {reward_steps: 20000, actor_cosine: true}}
  oracle_iql: {algo: {actor_cosine: true}, data: {normalize_rewards: true}}
variants:
  official:
    description: "The official D4RL config agrees with Table 4 here (β: 1/0.3333 = 3, λ 0.5, τ 0.7)."
