$schema: "https://json-schema.org/draft/2020-12/schema"
description: ipl-repro workflow config (config/config.yaml)
type: object
additionalProperties: false
required: [scale, variant, data_seed, scales, experiments, resources]
properties:
  scale:
    type: string
    description: which entry of `scales` to run
  variant:
    enum: [paper, official]
  data_seed:
    type: integer
    minimum: 0
  data_source:
    enum: [regenerated, official]
    description: >-
      MetaWorld training data: regenerated (Appendix C, MetaWorld v3) or official (the IPL authors'
      released v2 preference files, <resources>/metaworld_official/<task>_10000.npz); evaluation is in v3 either way
  group_size:
    type: integer
    minimum: 1
    description: runs per training job for every scale (overrides scales.<scale>.group_size)
  threads:
    type: integer
    minimum: 1
    description: >-
      torch threads of every training job (Snakemake's `threads`, capped by --cores): 2 trains one
      run on both cores of a 2-core machine; an execution setting, recorded in meta.json, not in a run's config
  precision:
    enum: [fp32, bf16]
    description: >-
      network.precision of every run: fp32 (the paper's) or bf16 (the hidden layers' matmuls in
      bfloat16 on the CPU's AMX units; weights, optimiser state and outputs stay fp32). bf16 runs
      live in their own folders (<variant>-bf16), so they never mix with fp32 runs
  finished_only:
    type: boolean
    description: >-
      aggregate the runs that have finished (curve.csv and meta.json) and train nothing: a partial
      table or figure from a campaign that runs in pieces; its page says how many runs are missing
  scales:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      required: [seeds, steps, eval_every, eval_episodes, max_episode_steps, group_size, data]
      properties:
        seeds: {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 0}}
        steps: {type: integer, minimum: 1}
        eval_every: {type: integer, minimum: 1}
        eval_episodes: {type: integer, minimum: 1}
        max_episode_steps: {type: integer, minimum: 1, maximum: 500}
        group_size: {type: integer, minimum: 1}
        stop_on_success: {type: boolean}
        batch_pairs:
          type: integer
          minimum: 1
          description: >-
            preference pairs per gradient step at this scale, in every suite (unset: the method's value
            of Table 4 / 5); a smaller batch is a departure from the paper, which the site states
        suites:
          type: object
          description: the D4RL / RoboMimic schedule of this scale (replaces the MetaWorld values)
          additionalProperties: false
          properties:
            d4rl: {$ref: "#/$defs/suite_schedule"}
            robomimic: {$ref: "#/$defs/suite_schedule"}
        data:
          type: object
          additionalProperties: false
          required: [profile, episodes_per_block, episode_length, pool_size]
          properties:
            profile: {type: string, pattern: "^[a-z0-9_]+$"}
            episodes_per_block: {type: integer, minimum: 1}
            episode_length: {type: integer, minimum: 26, maximum: 500}
            pool_size: {type: integer, minimum: 1}
  experiments:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      required: [hparams, tasks, runs]
      properties:
        hparams: {enum: [metaworld, d4rl, robomimic]}
        tasks:
          type: array
          minItems: 1
          description: MetaWorld tasks (*-v3), or names of benchmark.datasets entries
          items: {type: string, pattern: "^[a-z0-9\\-]+$"}
        runs:
          type: array
          minItems: 1
          items:
            type: object
            additionalProperties: false
            required: [method, arch]
            properties:
              method: {enum: [ipl_iql, ipl_awac, mr_iql, oracle_iql, zero_reward_iql, bc]}
              arch: {type: string, pattern: "^[0-9]+x[0-9]+$"}
        query_sizes:
          type: array
          minItems: 1
          description: MetaWorld only (a benchmark task's query count is its label file's)
          items: {type: integer, minimum: 1}
        precisions:
          type: array
          minItems: 1
          uniqueItems: true
          description: >-
            train every run in each of these network precisions, side by side (the precision check);
            without it, the experiment's runs use the top-level `precision`
          items: {enum: [fp32, bf16]}
        sweep:
          type: object
          additionalProperties: false
          required: [key, values]
          properties:
            key: {enum: [lam, reward_steps]}
            values:
              type: array
              minItems: 1
              items: {type: number, minimum: 0}
  benchmark:
    type: object
    additionalProperties: false
    required: [resources, datasets]
    properties:
      resources: {type: string, minLength: 1, description: folder of the external files}
      allow_unpinned: {type: boolean}
      datasets:
        type: object
        additionalProperties:
          type: object
          additionalProperties: false
          required: [suite, offline, preferences, query_size, segment_length, window]
          properties:
            suite: {enum: [d4rl, robomimic]}
            env: {enum: [Hopper-v5, Walker2d-v5]}
            offline: {type: string, pattern: "^(d4rl/|robomimic/|minari:).+", description: "a file under resources, or minari:<id>[+<id>] (Minari datasets)"}
            preferences: {type: string, pattern: "^preference_transformer/.+[.]npz$"}
            query_size: {type: integer, minimum: 1}
            segment_length: {type: integer, minimum: 2}
            window: {type: integer, minimum: 2}
  resources:
    type: object
    additionalProperties: false
    required: [mem_mb, runtime_minutes]
    properties:
      mem_mb: {type: integer, minimum: 100}
      runtime_minutes:
        type: object
        additionalProperties: {type: integer, minimum: 1}
$defs:
  suite_schedule:
    type: object
    additionalProperties: false
    required: [steps, eval_every, eval_episodes]
    properties:
      steps: {type: integer, minimum: 1}
      eval_every: {type: integer, minimum: 1}
      eval_episodes: {type: integer, minimum: 1}
      max_episode_steps: {type: integer, minimum: 1}
      group_size: {type: integer, minimum: 1}
