$schema: "https://json-schema.org/draft/2020-12/schema"
description: one campaign (campaigns/<name>/campaign.yaml); its run sheet is campaigns/<name>/runs.tsv
type: object
$defs:
  paper:
    type: object
    description: the paper's figure this one reproduces, and its caption quoted (shown beside pfdem's)
    properties:
      figure: {type: string, description: "its number in the paper, e.g. Fig. 11"}
      caption: {type: string}
    required: [figure, caption]
    additionalProperties: false
properties:
  description: {type: string}
  case: {type: string, description: the pfdem case every run of the campaign runs}
  columns:
    type: object
    description: run-sheet column -> config key (SECTION.KEY or SECTION.NESTED.KEY) it sets; 'profile' selects rows
    additionalProperties: {type: string, pattern: "^[a-z_]+(\\.[a-z0-9_]+){1,2}$"}
  profiles:
    type: object
    description: per profile, the case profile to start from, extra overrides and resources
    additionalProperties:
      type: object
      properties:
        case_profile: {type: string}
        set:
          type: object
          additionalProperties: {type: [number, string, boolean, array]}
        runtime: {type: integer, minimum: 1, description: minutes per run (SLURM time limit)}
        mem_mb: {type: integer, minimum: 100}
      additionalProperties: false
  figures:
    type: array
    description: >
      one PNG each; kind curves (mean + IQR band vs axis, panels per variable or per group),
      runs (every run's curve, a panel per group), compare (a row per variable, a column per
      group, a colour per hue value, dashed the runs of one column value), spread (Q3 − Q1 over runs vs a parameter,
      with bootstrap intervals), deviation (a time-step summary's paired deviations to the smallest step),
      quartiles (recorded <prefix>_q1/_median/_q3 vs a series x per hue), noise (late Q3 − Q1
      or median of a series per x value), trace (one run's series vs x per hue)
    items:
      type: object
      properties:
        name: {type: string, pattern: "^[a-z0-9_]+$"}
        kind: {enum: [curves, runs, compare, spread, deviation, quartiles, noise, trace]}
        caption: {type: string}
        paper: {$ref: "#/$defs/paper"}
        variables: {type: array, items: {type: string}, minItems: 1}
        variable: {type: string}
        parameter: {type: string}
        axis: {type: string, description: common abscissa (curves, runs, spread)}
        step: {type: number, exclusiveMinimum: 0}
        by: {type: array, items: {type: string}}
        panels: {enum: [variable, group]}
        start: {type: number}
        stop: {type: number}
        tolerance: {type: number}
        x: {type: string, description: series on the abscissa (quartiles, noise, trace)}
        hue: {type: string, description: series (run-sheet column for compare) whose values get one line each}
        dashed:
          type: object
          description: compare, the runs whose run-sheet column has this value are drawn dashed
          properties:
            column: {type: string}
            value: {type: [string, number, boolean]}
          required: [column, value]
          additionalProperties: false
        late: {type: number, exclusiveMinimum: 0, maximum: 1}
        statistic: {enum: [iqr, median]}
        log: {type: boolean}
        run: {type: integer, minimum: 0}
        early: {type: number, exclusiveMinimum: 0, description: deviation, the early part of the axis}
        match: {type: array, items: {type: string}, minItems: 1, description: deviation, the columns that pair runs}
      required: [name, kind, caption]
      additionalProperties: false
      allOf:
        - if: {properties: {kind: {enum: [curves, compare, quartiles, noise, trace]}}}
          then: {required: [variables]}
        - if: {properties: {kind: {const: runs}}}
          then: {required: [variable]}
        - if: {properties: {kind: {const: spread}}}
          then: {required: [variable, parameter]}
        - if: {properties: {kind: {const: deviation}}}
          then: {required: [variable, parameter, tolerance]}
        - if: {properties: {kind: {enum: [quartiles, noise, trace]}}}
          then: {required: [x]}
        - if: {properties: {kind: {enum: [compare, quartiles, trace]}}}
          then: {required: [hue]}
  summary:
    type: object
    description: >
      the conclusions checked from the data (summary.json + summary.html); kind representative
      (least demanding parameter value whose spread and mean-curve bias stay within tolerance,
      with bootstrap intervals), time_step (largest step whose runs follow the smallest step's on
      the same samples over the first 'early' of the axis) or convergence (quartile and noise tables against a series x) or table (a variable at
      values of an axis per group, mean and Student-t interval over runs, and paired
      differences to reference runs)
    properties:
      kind: {enum: [representative, time_step, convergence, table]}
      variable: {type: string}
      parameter: {type: string}
      better: {enum: [larger, smaller]}
      tolerance: {type: number, exclusiveMinimum: 0}
      paper: {type: number, description: the paper's value, to compare with}
      axis: {type: string}
      step: {type: number, exclusiveMinimum: 0}
      start: {type: number}
      stop: {type: number}
      x: {type: string}
      hue: {type: string}
      quartiles: {type: array, items: {type: string}}
      noise: {type: array, items: {type: string}}
      late: {type: number, exclusiveMinimum: 0, maximum: 1}
      at: {type: array, items: {type: number}, minItems: 1, description: table, the axis values}
      by: {type: array, items: {type: string}, description: "table, convergence noise, representative, time_step: run-sheet columns of a group"}
      early: {type: number, exclusiveMinimum: 0, description: time_step, the early part of the axis}
      match: {type: array, items: {type: string}, minItems: 1, description: time_step, the columns that pair runs (the same sample)}
      confidence: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
      difference:
        type: object
        description: table, paired differences of each run to its reference run
        properties:
          column: {type: string}
          reference: {type: [string, number, boolean]}
          match: {type: array, items: {type: string}, minItems: 1}
        required: [column, reference, match]
        additionalProperties: false
    required: [kind]
    additionalProperties: false
    allOf:
      - if: {properties: {kind: {const: representative}}}
        then: {required: [variable, parameter, better, tolerance]}
      - if: {properties: {kind: {const: convergence}}}
        then: {required: [x, tolerance]}
      - if: {properties: {kind: {const: table}}}
        then: {required: [variable, axis, at]}
      - if: {properties: {kind: {const: time_step}}}
        then: {required: [variable, parameter, tolerance]}
  andrade:
    type: object
    description: Andrade creep fit (JSON + log-log figure) of the first run of the campaign
    properties:
      late: {type: number, exclusiveMinimum: 0, maximum: 1, description: late part of the time span fitted}
      paper: {$ref: "#/$defs/paper"}
    additionalProperties: false
  pictures:
    type: boolean
    description: configuration, force-chain picture and movie of the first run
  configuration:
    type: object
    description: the paper's counterpart of the first run's configuration picture (needs pictures)
    properties:
      paper: {$ref: "#/$defs/paper"}
    required: [paper]
    additionalProperties: false
required: [case, columns, profiles]
additionalProperties: false
