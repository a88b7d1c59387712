description: >
  Sample preparation against dissolution (paper section 3): does k0 fall because the
  dissolvable grains dissolve, or because the paper's frictionless preparation locked in a high
  k0 that any rearrangement relaxes? Dissolvable disks at 5 and 15 % and squares at 15 % of the
  surface, each prepared frictionless (the paper's procedure) and frictional (loaded with the
  run's own friction), each with its no-dissolution control (the same iterations and
  relaxations, no material removed), on the same seeds.
case: oedometer_acid
columns:
  shape: case_params.sample.dissolvable_shape
  fraction: case_params.sample.dissolvable_fraction
  preparation: case_params.sample.preparation
  dissolve: case_params.dissolve
  seed: run.seed
profiles:
  smoke: {case_profile: quick, set: {case_params.sample.grains: 20, run.max_iterations: 3}, runtime: 5, mem_mb: 1000}
  # 60 grains, 2 % radius steps to 60 % dissolved (19 iterations), 2 seeds
  quick: {case_profile: quick, set: {case_params.target_dissolved: 0.6}, runtime: 15, mem_mb: 1500}
  paper: {case_profile: paper, runtime: 600, mem_mb: 4000}
figures:
  - name: k0
    kind: compare
    caption: >
      k0, vertical strain, compacity and undissolvable-dissolvable contacts against the
      dissolved fraction the schedule prescribes (size_step per iteration; the dissolution
      runs' actual dissolved fraction follows it), one column per shape and dissolvable
      fraction, one colour per preparation; solid the dissolution runs, dashed their
      no-dissolution controls. Lines are the mean over seeds, bands the inter-quartile range
      over seeds (Q1 to Q3), both drawn only where every seed of the line is defined; the
      title of each column gives the number of seeds of its lines, crosses mark records
      whose relaxation did not converge.
    variables: [k0, vertical_strain, compacity, contacts_ud]
    axis: scheduled_fraction
    step: 0.02
    by: [shape, fraction]
    hue: preparation
    dashed: {column: dissolve, value: false}
summary:
  kind: table
  variable: k0
  axis: scheduled_fraction
  at: [0.0, 0.15, 0.3, 0.6]
  by: [shape, fraction, preparation, dissolve]
  confidence: 0.95
  difference: {column: dissolve, reference: false, match: [shape, fraction, preparation, seed]}
pictures: true
