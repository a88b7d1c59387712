$schema: "https://json-schema.org/draft/2020-12/schema"
description: >
  one row of a run sheet (campaigns/<name>/runs.tsv), its cells read as an integer, a number,
  true/false or a word; every column but 'profile' sets the config key the campaign's
  'columns' maps it to and names the run (column~value); the config checks the values' ranges
type: object
$defs:
  word: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
properties:
  profile: {$ref: "#/$defs/word", description: the campaign profile (quick, paper, smoke) the row belongs to}
  seed: {type: integer, minimum: 0}
  grains: {type: integer, minimum: 1}
  shape: {$ref: "#/$defs/word"}
  fraction: {type: number}
  preparation: {$ref: "#/$defs/word"}
  undissolvable: {$ref: "#/$defs/word"}
  dissolve: {type: boolean}
  study: {$ref: "#/$defs/word"}
  contact_smoothing: {type: number}
  overlap_smoothing: {type: number}
  overlap: {type: number}
  chi: {type: number}
  kappa_c: {type: number}
  separation: {type: boolean}
  move_out: {type: boolean}
  rotation: {$ref: "#/$defs/word"}
  radius_step: {type: number}
required: [profile]
additionalProperties: false
