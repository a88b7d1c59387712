description: >
  Undissolvable grains as exact disks against the paper's 80-gons (pfdem's choice, not a study
  of the paper): the acid oedometer of section 3 run both ways on the same seeds, after the
  paper's frictionless preparation (the acid campaign's rows) and after a frictional one (the
  preparation campaign's dissolution rows). Exact disks become the default only if k0, the
  vertical strain, the compacity change and the undissolvable-dissolvable contacts are
  equivalent at 15, 30 and 60 % dissolved (the choice.exact_disks claims of the reproduction
  report).
case: oedometer_acid
columns:
  shape: case_params.sample.dissolvable_shape
  fraction: case_params.sample.dissolvable_fraction
  preparation: case_params.sample.preparation
  undissolvable: case_params.sample.undissolvable_shape
  seed: run.seed
profiles:
  smoke: {case_profile: quick, set: {case_params.sample.grains: 20, run.max_iterations: 3}, runtime: 5, mem_mb: 1000}
  # 60 grains, disks at 15 %, two seeds each way
  quick: {case_profile: quick, runtime: 15, mem_mb: 1500}
  paper: {case_profile: paper, runtime: 600, mem_mb: 4000}
figures:
  - name: k0
    kind: compare
    caption: >
      k0, vertical strain, compacity and undissolvable-dissolvable contacts against the
      dissolved fraction, one column per shape, dissolvable fraction and preparation, one
      colour per undissolvable shape (80-gon polygon or exact disk). Lines are the mean over
      seeds, bands the inter-quartile range over seeds (Q1 to Q3), both drawn only where every
      seed of the line is defined; the title of each column gives the number of seeds of its
      lines, crosses mark records whose relaxation did not converge.
    variables: [k0, vertical_strain, compacity, contacts_ud]
    axis: dissolved_fraction
    step: 0.02
    by: [shape, fraction, preparation]
    hue: undissolvable
summary:
  kind: table
  variable: k0
  axis: dissolved_fraction
  at: [0.0, 0.15, 0.3, 0.6]
  by: [shape, fraction, preparation, undissolvable]
  confidence: 0.95
  difference: {column: undissolvable, reference: polygon, match: [shape, fraction, preparation, seed]}
pictures: true
