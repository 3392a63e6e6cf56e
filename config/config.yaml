# The experiments of the suite, as data: the workflow expands them into training jobs.
# Choose the scale on the command line, after the targets:  snakemake --cores 2 results/table6.csv --config scale=quick
# Validated against workflow/schemas/config.schema.yaml before any job runs.

scale: paper          # paper | quick | smoke
variant: paper        # paper (the paper's text) | official (the official code's values, ipl/configs/*.yaml)
precision: fp32       # fp32 (the paper's) | bf16: hidden-layer matmuls on the AMX units; its runs live in <variant>-bf16/ folders
data_seed: 0          # seed of the regenerated MetaWorld datasets (one dataset per task, shared by all runs)
data_source: regenerated  # MetaWorld data: regenerated (Appendix C, v3) | official (the IPL authors' released v2
                          # files, fetched into resources/metaworld_official/; evaluation stays in v3)
# group_size: 20      # uncomment (or --config group_size=20) to train that many runs per job at any scale
threads: 1            # torch threads per training job; --config threads=2 runs one job on both cores (a 3x256
                      # run that one core cannot finish in a sitting); recorded in each run's meta.json

scales:
  paper:              # the paper's protocol (Appendix C, Table 5)
    seeds: [1, 2, 3, 4, 5]
    steps: 200000
    eval_every: 2500
    eval_episodes: 20
    max_episode_steps: 500
    stop_on_success: true   # ends an episode at its first success: the success rate (the paper's metric) is unchanged, returns are not
    group_size: 5     # runs per training process, trained as one batched ensemble (1 = one job per run): the 5 seeds of a cell, 2.3-3x cheaper than alone
    data: {profile: full, episodes_per_block: 100, episode_length: 500, pool_size: 10000}
    suites:           # the D4RL / RoboMimic protocol (Appendix B): replaces the MetaWorld schedule above
      # 1M steps per run is a cluster job: one run per job, so the runs spread over the nodes
      d4rl: {steps: 1000000, eval_every: 5000, eval_episodes: 10, max_episode_steps: 1000, group_size: 1}
      robomimic: {steps: 1000000, eval_every: 50000, eval_episodes: 25, group_size: 1}  # horizon: the file's env metadata, else 1000
  quick:              # a shorter protocol for one machine: 3 seeds, 15k steps, 10 eval episodes
    seeds: [1, 2, 3]
    steps: 15000
    eval_every: 1500
    eval_episodes: 10
    max_episode_steps: 500
    stop_on_success: true   # ends an episode at its first success: same success rate, cheaper (returns change)
    group_size: 12
    data: {profile: full, episodes_per_block: 100, episode_length: 500, pool_size: 10000}
    suites:
      d4rl: {steps: 50000, eval_every: 5000, eval_episodes: 5, max_episode_steps: 1000, group_size: 3}
      robomimic: {steps: 50000, eval_every: 10000, eval_episodes: 10, max_episode_steps: 400, group_size: 3}
  smoke:              # the whole DAG in minutes, for tests and CI; numbers mean nothing
    seeds: [1, 2]
    steps: 40
    eval_every: 20
    eval_episodes: 2
    max_episode_steps: 20
    group_size: 8
    batch_pairs: 2    # preference pairs per gradient step (Tables 4, 5: 16 MetaWorld, 8 D4RL / RoboMimic): cheap steps
    data: {profile: tiny, episodes_per_block: 2, episode_length: 60, pool_size: 4000}
    suites:
      d4rl: {steps: 40, eval_every: 20, eval_episodes: 2, max_episode_steps: 20}
      robomimic: {steps: 40, eval_every: 20, eval_episodes: 2, max_episode_steps: 20}

# The benchmark track (Figures 3, 4, the D4RL panels of Figure 6, Table 1): real human preferences
# of Kim et al. (Preference Transformer) beside an unlabelled offline dataset D_o. These files are
# external: `snakemake` fetches each into `resources` from its public source and checks its SHA-256
# (ipl/data/external_files.yaml); training never downloads. Paths below are relative to `resources`.
benchmark:
  resources: resources
  allow_unpinned: false   # true: accept a file the project holds no SHA-256 for, and pin it in resources/SHA256SUMS.local
  datasets:
    hopper-medium-replay-v2:
      {suite: d4rl, env: Hopper-v5, offline: d4rl/hopper-medium-replay-v2.hdf5,
       preferences: preference_transformer/hopper-medium-replay-v2/num500_human_train.npz,
       query_size: 500, segment_length: 100, window: 64}
    hopper-medium-expert-v2:
      {suite: d4rl, env: Hopper-v5, offline: d4rl/hopper-medium-expert-v2.hdf5,
       preferences: preference_transformer/hopper-medium-expert-v2/num100_human_train.npz,
       query_size: 100, segment_length: 100, window: 64}
    walker2d-medium-replay-v2:
      {suite: d4rl, env: Walker2d-v5, offline: d4rl/walker2d-medium-replay-v2.hdf5,
       preferences: preference_transformer/walker2d-medium-replay-v2/num500_human_train.npz,
       query_size: 500, segment_length: 100, window: 64}
    walker2d-medium-expert-v2:
      {suite: d4rl, env: Walker2d-v5, offline: d4rl/walker2d-medium-expert-v2.hdf5,
       preferences: preference_transformer/walker2d-medium-expert-v2/num100_human_train.npz,
       query_size: 100, segment_length: 100, window: 64}
    lift-ph:
      {suite: robomimic, offline: robomimic/lift/ph/low_dim.hdf5,
       preferences: preference_transformer/Lift/num100_q50_human_train.npz,
       query_size: 100, segment_length: 50, window: 32}
    lift-mh:
      {suite: robomimic, offline: robomimic/lift/mh/low_dim.hdf5,
       preferences: preference_transformer/Lift/num500_q100_human_train.npz,
       query_size: 500, segment_length: 100, window: 64}
    can-ph:
      {suite: robomimic, offline: robomimic/can/ph/low_dim.hdf5,
       preferences: preference_transformer/Can/num100_q50_human_train.npz,
       query_size: 100, segment_length: 50, window: 32}
    can-mh:
      {suite: robomimic, offline: robomimic/can/mh/low_dim.hdf5,
       preferences: preference_transformer/Can/num500_q100_human_train.npz,
       query_size: 500, segment_length: 100, window: 64}

# One entry per paper artifact. `runs` lists (method, arch) pairs; `sweep` varies one algo key.
experiments:
  table6:             # parameter efficiency (Appendix D, Table 6)
    hparams: metaworld
    tasks: [button-press-v3, drawer-open-v3, sweep-into-v3, plate-slide-v3]
    runs:
      - {method: mr_iql, arch: 2x35}
      - {method: mr_iql, arch: 2x64}
      - {method: ipl_awac, arch: 2x64}
    query_sizes: [500, 1000, 2000, 4000]
  table2:             # data scaling (Table 2, Figure 5)
    hparams: metaworld
    tasks: [assembly-v3, button-press-v3, drawer-open-v3, plate-slide-v3, sweep-into-v3]
    runs:
      - {method: mr_iql, arch: 3x256}
      - {method: ipl_iql, arch: 3x256}
    query_sizes: [500, 1000, 2000, 4000]
  fig6_lambda:        # IPL's sensitivity to λ (Figure 6, top row; MetaWorld panel)
    hparams: metaworld
    tasks: [drawer-open-v3]
    runs: [{method: ipl_iql, arch: 3x256}]
    query_sizes: [500]
    sweep: {key: lam, values: [0.1, 0.5, 1.0, 2.0, 4.0]}
  fig6_reward_steps:  # MR's sensitivity to the number of reward steps (Figure 6, bottom row)
    hparams: metaworld
    tasks: [drawer-open-v3]
    runs: [{method: mr_iql, arch: 3x256}]
    query_sizes: [500]
    sweep: {key: reward_steps, values: [5000, 10000, 20000, 50000]}
  controls:           # not in the paper: oracle reward and zero reward, beside the methods
    hparams: metaworld
    tasks: [assembly-v3, button-press-v3, drawer-open-v3, plate-slide-v3, sweep-into-v3]
    runs:
      - {method: oracle_iql, arch: 3x256}
      - {method: zero_reward_iql, arch: 3x256}
    query_sizes: [500]
  precision_check:    # not in the paper: fp32 and bf16 side by side (does bf16 change a result?)
    hparams: metaworld
    tasks: [drawer-open-v3, sweep-into-v3, button-press-v3]
    runs:
      - {method: mr_iql, arch: 2x35}
      - {method: mr_iql, arch: 2x64}
      - {method: ipl_awac, arch: 2x64}
      - {method: ipl_iql, arch: 3x256}
    query_sizes: [500]
    precisions: [fp32, bf16]
  fig3:               # D4RL locomotion with human preferences (Figure 3, Table 1); oracle IQL = true reward
    hparams: d4rl
    tasks: [hopper-medium-replay-v2, hopper-medium-expert-v2, walker2d-medium-replay-v2, walker2d-medium-expert-v2]
    runs:
      - {method: ipl_iql, arch: 2x256}
      - {method: mr_iql, arch: 2x256}
      - {method: oracle_iql, arch: 2x256}
  fig4:               # RoboMimic with human preferences (Figure 4, Table 1)
    hparams: robomimic
    tasks: [lift-ph, lift-mh, can-ph, can-mh]
    runs:
      - {method: ipl_iql, arch: 2x256}
      - {method: mr_iql, arch: 2x256}
      - {method: oracle_iql, arch: 2x256}
  fig6_d4rl_lambda:   # Figure 6, top row, D4RL panels (the λ values are not given in the paper's text)
    hparams: d4rl
    tasks: [walker2d-medium-replay-v2, walker2d-medium-expert-v2]
    runs: [{method: ipl_iql, arch: 2x256}]
    sweep: {key: lam, values: [0.1, 0.5, 1.0, 2.0, 4.0]}
  fig6_d4rl_reward_steps:  # Figure 6, bottom row, D4RL panels
    hparams: d4rl
    tasks: [walker2d-medium-replay-v2, walker2d-medium-expert-v2]
    runs: [{method: mr_iql, arch: 2x256}]
    sweep: {key: reward_steps, values: [5000, 10000, 20000, 50000]}

resources:            # per training job, for local scheduling and the SLURM profile
  mem_mb: 2000
  runtime_minutes: {paper: 240, quick: 90, smoke: 10}  # the least a job gets; a job projected longer gets 1.5x its projection
