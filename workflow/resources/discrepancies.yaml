# Where the paper's text and the official code (jhejna/inverse-preference-learning) disagree, and what
# this suite does. Rendered by the site's "Paper versus official code" page.
# Source: /work/shared/reference/official-code.md (section numbers in `ref`).
# `config` entries are looked up in ipl/configs/metaworld.yaml under the `paper` and `official`
# variants, so the values shown on the site are the ones the jobs actually read; an entry without
# `method` is a common key (every method).
# `follows`: paper | official | both-variants (the variant switch decides) | neither.
# `pages` (optional): artifact pages that also show the entry as a warning (e.g. "fig3").
discrepancies:
  - id: beta
    topic: AWR inverse temperature β (MetaWorld)
    paper: "Table 5: β = 4.0"
    official: "every MetaWorld yaml sets 1/β = 0.3333, i.e. β = 3"
    ref: "§5.4, §1.7"
    follows: both-variants
    config: [{key: algo.beta}]
  - id: expectile
    topic: IQL expectile τ (MetaWorld)
    paper: "Table 5: τ = 0.7"
    official: "expectile 0.75"
    ref: "§5.4, §9"
    follows: both-variants
    config: [{key: algo.expectile}]
  - id: lam-iql
    topic: IPL-IQL regulariser λ (MetaWorld)
    paper: "Table 5: λ = 0.5"
    official: "chi2_coeff = 3"
    ref: "§1.6, §5.4"
    follows: both-variants
    config: [{method: ipl_iql, key: algo.lam}]
  - id: lam-awac
    topic: IPL-AWAC regulariser λ (Table 6)
    paper: "Appendix D: λ = 0.5"
    official: >-
      the final runs (pre-release 8835cf1) scaled the regulariser by 1/(4·coeff) with coeff 4, an
      effective λ = 1/16; the release multiplies by coeff (λ = 4, 64× stronger) and its yaml crashes
    ref: "§2"
    follows: both-variants
    config: [{method: ipl_awac, key: algo.lam}]
  - id: awac-critics
    topic: IPL-AWAC critic ensemble
    paper: >-
      Appendix D: IPL-AWAC (2×64) has "almost exactly the same number of parameters" as MR (2×35),
      which holds with one critic (14,021 vs 14,012 parameters)
    official: "two critics in the final runs; one in the release yaml"
    ref: "§2"
    follows: both-variants
    config: [{method: ipl_awac, key: network.n_critics}]
  - id: update-order
    topic: Update order within a step
    paper: "Algorithm 2: Q, then V, then π"
    official: "IPL-IQL: V, then Q, then π; MR: V, then π, then Q"
    ref: "§1.3, §3.2"
    follows: paper
  - id: window-start
    topic: Start of the sub-sampled window
    paper: "Appendix A: start ~ Unif{0, …, k − s}"
    official: "uniform over {0, …, k − s − 1} (one position fewer)"
    ref: "§1.2, §4.3"
    follows: paper
  - id: label-returns
    topic: Returns behind the synthetic preference labels
    paper: "Appendix C: undiscounted sums of the ground-truth reward"
    official: "discounted sums with γ = 0.99"
    ref: "§4.2"
    follows: paper
  - id: label-ties
    topic: Ties between the two segments' returns
    paper: "Appendix C: y from Σ r(σ¹) > Σ r(σ²); ties are not discussed"
    official: "strict comparison: ties are labelled 0, never 0.5"
    ref: "§4.2"
    follows: neither
    suite: "ties get the soft label 0.5"
  - id: episode-end
    topic: Length of the dataset's episodes
    paper: "Appendix C: 500-step episodes, 400 episodes = 200,000 steps"
    official: "an episode also ends after 25 cumulative success steps"
    ref: "§4.1"
    follows: paper
  - id: other-task
    topic: The "different task" block of the dataset
    paper: "Appendix C: the ground-truth policy of a different task"
    official: "a task drawn per episode, unseeded, from all 50 tasks (the target task included)"
    ref: "§4.1"
    follows: neither
    suite: "drawn per episode, seeded, from the 49 other v3 tasks"
  - id: data-seed
    topic: Seeding of the dataset generation
    paper: "not stated"
    official: "unseeded; the recording and evaluation envs both use seed 0"
    ref: "§4.1, §9"
    follows: neither
    suite: "every draw comes from the data seed; evaluation episodes use a separate stream"
  - id: no-offline-data
    topic: Unlabelled offline data D_o on MetaWorld
    paper: "Appendix C: train on the preference data only"
    official: "EmptyDataset (its replay batch size 256 is inert)"
    ref: "§1.2, §9"
    follows: paper
  - id: twin-critics
    topic: Critic ensemble of IQL-based methods
    paper: "not stated"
    official: "two critics, min for targets and advantages; one value net"
    ref: "§1.1, §9"
    follows: official
  - id: target-clipping
    topic: Clipping of V(s′) in the implied reward
    paper: "not stated"
    official: "off for MetaWorld (on for D4RL and RoboMimic)"
    ref: "§1.4"
    follows: official
  - id: mr-schedule
    topic: MR's reward-model schedule
    paper: "r_θ steps 20k (Table 5); not said whether before or during IQL"
    official: "the reward net trains concurrently with IQL for the first 20k steps, then freezes"
    ref: "§3.1"
    follows: official
  - id: cosine
    topic: Actor learning-rate schedule
    paper: "not stated"
    official: "cosine decay for MR and oracle IQL, none for IPL"
    ref: "§3.2, §9"
    follows: official
  - id: awr-clip
    topic: AWR weight clip and target update
    paper: "not stated"
    official: "weights min(exp(β·A), 100); Polyak averaging with 0.005"
    ref: "§1.7, §5.1"
    follows: official
  - id: oracle
    topic: Oracle-reward IQL on MetaWorld
    paper: "not run"
    official: "no MetaWorld oracle config"
    ref: "§3.3"
    follows: neither
    suite: "oracle-reward and zero-reward IQL are run as controls (not paper artifacts)"
  - id: env-d4rl
    topic: D4RL evaluation environments (Figure 3, Table 1, Figure 6)
    paper: "D4RL locomotion (Kim et al.'s Preference Transformer setup); environment versions not stated"
    official: "gym 0.23 Hopper-v3 / Walker2d-v3 on mujoco-py (through d4rl's hopper-/walker2d-*-v2 envs)"
    ref: "§5.2, §5.5, §6"
    follows: neither
    suite: >-
      evaluates on today's versions: gymnasium Hopper-v5 / Walker2d-v5 on MuJoCo 3 (same D4RL v2 datasets
      and Preference Transformer labels; the score is still normalised with D4RL's reference returns)
    pages: [fig3, fig6, table1]
  - id: env-robomimic
    topic: RoboMimic evaluation environments (Figure 4, Table 1)
    paper: "RoboMimic lift / can (ph, mh); environment versions not stated"
    official: "robosuite's offline_study branch (env built from the hdf5's env metadata)"
    ref: "§5.3, §5.5, §6"
    follows: neither
    suite: >-
      evaluates on today's version: robosuite 1.5 Lift / PickPlaceCan (same low-dim datasets and
      Preference Transformer labels); changes to the simulator and controllers since offline_study can
      move success rates
    pages: [fig4, table1]
  - id: robomimic-dropout
    topic: Actor dropout (RoboMimic)
    paper: "Table 4 lists none"
    official: "actor dropout 0.1 (off at evaluation)"
    ref: "§1.8, §5.3"
    follows: paper
    suite: "no dropout in either variant (not implemented), so the RoboMimic official variant equals the paper one"
    pages: [fig4]
  - id: mr-offline-batch
    topic: What MR and oracle IQL learn from on D4RL / RoboMimic
    paper: "not stated"
    official: "IQL trains on the 256-transition D_o batch only (relabelled with r̂, or the true reward); the preference windows train only the reward model"
    ref: "§3.2"
    follows: official
    suite: "as the official code: MR's and oracle IQL's IQL step uses the D_o batch only"
    pages: [fig3, fig4]
  - id: oracle-reward-scale
    topic: Oracle IQL's reward scale on D4RL
    paper: "oracle not described"
    official: "D4RL rewards scaled by 1000 / (max − min episode return), as IQL does; RoboMimic rewards raw"
    ref: "§3.3"
    follows: official
    suite: "as the official code (data.normalize_rewards: true for oracle_iql in ipl/configs/d4rl.yaml)"
    pages: [fig3]
  - id: metaworld-version
    topic: MetaWorld version and simulator
    paper: "MetaWorld v2 tasks (e.g. drawer-open-v2) on mujoco-py"
    official: "MetaWorld v2 environments (`ALL_V2_ENVIRONMENTS`) on mujoco-py"
    ref: "§4.1, §5.4"
    follows: neither
    suite: >-
      MetaWorld v3 (metaworld 3.1.1) on MuJoCo 3.3: the v2 environments and mujoco-py no longer install.
      The v3 tasks have the same names with -v3, but their reward functions, reset spaces and physics
      may differ, so the regenerated datasets and the evaluation are of v3, not of the paper's v2
  - id: eval-configurations
    topic: Evaluation episodes' object and goal positions
    paper: "not stated (20 episodes every 2,500 steps)"
    official: "the eval env keeps resetting from its seed(0) stream, so every evaluation round draws new configurations"
    ref: "§4.4"
    follows: neither
    suite: >-
      the same 20 configurations (a seeded stream disjoint from the data's) at every evaluation, so a
      curve compares the policy, not the draw, and a resumed run evaluates as an uninterrupted one
  - id: beta-official-value
    topic: β of the official variant
    paper: "Table 5: β = 4.0"
    official: "the yamls set the temperature 1/β = 0.3333, i.e. β = 3.0003"
    ref: "§1.7, §5.4"
    follows: neither
    suite: "the official variant uses β = 3.0 exactly (the rounding of 0.3333 is taken as a third)"
  - id: pair-sampling
    topic: How preference pairs are drawn for a batch
    paper: "not stated"
    official: "PairwiseComparisonDataset walks a random permutation per epoch (each pair once per epoch)"
    ref: "§9"
    follows: neither
    suite: "16 pairs drawn i.i.d. (with replacement across batches) from the run's query set at every step"
  - id: reward-steps-count
    topic: Number of reward-model updates of MR
    paper: "not stated"
    official: "trained while step < 20,000 with a step counter that starts at 1: 19,999 updates"
    ref: "§3.1, §9"
    follows: neither
    suite: "trained while step < 20,000 from step 0: 20,000 updates"
