$schema: "https://json-schema.org/draft/2020-12/schema"
description: configuration of the GDIR reproduction workflow
type: object
properties:
  tables:
    type: array
    items: {type: integer, minimum: 1, maximum: 39}
    minItems: 1
    uniqueItems: true
  runs:
    type: integer
    minimum: 1
    maximum: 100000
  fidelity:
    type: string
    pattern: "^(paper|clean|paper-without:[a-z_]+(,[a-z_]+)*)$"
  robustness_seeds:
    type: integer
    minimum: 0
    maximum: 99
  robustness_instances:
    type: integer
    minimum: 0
    maximum: 1000
  compute_ppo:
    type: boolean
  extra_envs:
    type: array
    items: {type: string, pattern: "^[a-z0-9]+(-[a-z0-9]+)*$"}
    uniqueItems: true
    default: []
  beyond_limits:
    description: per extra env id, caps on the beyond grid's seeds and instances (null lifts the cap)
    type: object
    additionalProperties:
      oneOf:
        - type: "null"
        - type: object
          properties:
            seeds: {type: integer, minimum: 0}
            instances: {type: integer, minimum: 0}
          required: [seeds, instances]
          additionalProperties: false
    default: {}
  shard_seconds:
    type: number
    exclusiveMinimum: 0
required: [tables, runs, fidelity, robustness_seeds, robustness_instances, compute_ppo, shard_seconds]
additionalProperties: false
