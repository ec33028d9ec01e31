$schema: "https://json-schema.org/draft/2020-12/schema"
description: monocopter workflow configuration (config/config.yaml)
type: object
additionalProperties: false     # a misspelt key is an error, not silently ignored
$defs:
  name:                         # a name that becomes part of a file name (monocopter.schema.NAME_PATTERN)
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9._+-]{0,79}$"
    not: {pattern: "\\.\\."}
  path:                         # a relative or absolute path; no '..' steps, nothing a shell would read
    type: string
    pattern: "^[A-Za-z0-9._/+-]+$"
    not: {pattern: "(^|/)\\.\\.(/|$)"}
properties:
  fidelity:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: >-
      a level of cfd2d_settings (common.smk checks it there): quick (whole DAG in minutes),
      default (the shipped tables), paper (cluster), or a 2-D-only level such as samara
      (the maple seed's section table: ship_tables)
  vehicle: {$ref: "#/$defs/path"}
  results: {$ref: "#/$defs/path"}
  cfd2d_settings: {$ref: "#/$defs/path"}
  cfd3d_settings: {$ref: "#/$defs/path"}
  flights:
    type: object
    additionalProperties:
      type: object
      additionalProperties: false
      properties:
        scenarios: {type: array, items: {$ref: "#/$defs/name"}, minItems: 1}
        duration_s: {type: number, exclusiveMinimum: 0, maximum: 3600}
      required: [scenarios, duration_s]
  mpi_processes:
    type: object
    additionalProperties: {type: integer, minimum: 1}
  only:
    description: restrict the 2-D sweep (tests; e.g. "alpha_deg=0,4" style overrides are in cfd2d settings)
    type: object
required: [fidelity, vehicle, results, cfd2d_settings, cfd3d_settings, flights, mpi_processes]
