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
  group_size:
    type: integer
    minimum: 1
    description: runs per training job for every scale (overrides scales.<scale>.group_size)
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
      required: [hparams, tasks, runs, query_sizes]
      properties:
        hparams: {enum: [metaworld]}
        tasks:
          type: array
          minItems: 1
          items: {type: string, pattern: "^[a-z\\-]+-v3$"}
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
          items: {type: integer, minimum: 1}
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
  resources:
    type: object
    additionalProperties: false
    required: [mem_mb, runtime_minutes]
    properties:
      mem_mb: {type: integer, minimum: 100}
      runtime_minutes:
        type: object
        additionalProperties: {type: integer, minimum: 1}
