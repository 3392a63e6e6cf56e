network:
  hidden:
  - 256
  - 256
  - 256
  n_critics: 2
  log_std_min: -5.0
  log_std_max: 2.0
  precision: fp32
optim:
  lr: 0.0003
algo:
  discount: 0.99
  polyak: 0.005
  beta: 4.0
  expectile: 0.7
  max_weight: 100.0
  offline_weight: 0.5
  target_clipping: false
  reward_steps: 5000
  actor_cosine: true
data:
  batch_pairs: 16
  segment_length: 25
  window: 16
  offline_batch: 0
  query_size: 500
schedule:
  steps: 200000
  eval_every: 2500
  eval_episodes: 20
  checkpoint_every: 2500
eval:
  stop_on_success: true
  max_episode_steps: 500
method: mr_iql
hparams: metaworld
suite: metaworld
variant: paper
seed: 3
task: drawer-open-v3
dataset: results/data/full/drawer-open-v3-seed0.h5
