# Hyperparameters of the MetaWorld experiments: the paper's Table 5 (data scaling) and Appendix D
# (parameter efficiency, Table 6). Every training job reads this file; the site renders it as Table 5.
# Defaults follow the paper's text. `variants.official` holds the official code's values where it
# differs (../shared/reference/official-code.md §5.4, §2); select it with `variant: official`.
name: metaworld
suite: metaworld
title: "MetaWorld data scaling (paper Table 5)"
source: "IPL appendix, Table 5; Appendix D for the AWAC variant and the 2x64 / 2x35 networks"
common:
  network:
    hidden: [256, 256, 256]     # Table 5: "3x 256d" for Q, V, π and r_θ
    n_critics: 2                # twin critics, min for targets (official code)
    log_std_min: -5.0
    log_std_max: 2.0
    precision: fp32             # fp32 (the paper) | bf16: hidden-layer matmuls on the CPU's bf16 units
  optim:
    lr: 3.0e-4                  # Adam, Table 5
  algo:
    discount: 0.99
    polyak: 0.005               # target-network step (official code)
    beta: 4.0                   # Table 5, inverse temperature exp(β·A)
    expectile: 0.7              # Table 5 τ
    max_weight: 100.0           # AWR weight clip (official code)
    offline_weight: 0.5         # B_p / B_o balance; inert here, MetaWorld has no D_o
    target_clipping: false      # official MetaWorld config
  data:
    batch_pairs: 16             # Table 5 D_p batch size
    segment_length: 25          # Table 5 k
    window: 16                  # Table 5 subsample s
    offline_batch: 0            # MetaWorld trains on D_p only (Appendix C; official EmptyDataset)
    query_size: 500
  schedule:
    steps: 200000               # Table 5 training steps
    eval_every: 2500            # Appendix C
    eval_episodes: 20           # Appendix C
    checkpoint_every: 2500
  eval:
    stop_on_success: false      # full 500-step episodes, as in the paper
methods:
  ipl_iql:                      # Algorithm 2
    algo: {lam: 0.5}            # Table 5 λ
  ipl_awac:                     # Algorithm 3 (Appendix D): λ = 0.5, one critic (see below)
    algo: {lam: 0.5, next_value: mean}
    # One critic: the appendix says IPL-AWAC (2x64) has "almost exactly the same number of parameters"
    # as MR (2x35); that holds with one critic (14,021 vs 14,012), not with two (21,062).
    network: {n_critics: 1}
  mr_iql:                       # Markovian-reward baseline (official PreferenceIQL)
    algo: {reward_steps: 20000, actor_cosine: true}
  oracle_iql:                   # control: IQL on the ground-truth reward
    algo: {actor_cosine: true}
  zero_reward_iql:              # control: IQL with r = 0
    algo: {actor_cosine: true}
  bc:                           # control: behaviour cloning of the preference segments
    {}
variants:
  official:
    description: >-
      Values of the official code's MetaWorld configs: β = 3 (1/β = 0.3333 there), expectile 0.75,
      IPL-IQL λ = 3; IPL-AWAC as in the final runs (pre-release commit): effective λ = 1/(4·4) = 0.0625
      and two critics.
    common:
      algo: {beta: 3.0, expectile: 0.75}
    methods:
      ipl_iql: {algo: {lam: 3.0}}
      ipl_awac: {algo: {lam: 0.0625}, network: {n_critics: 2}}
