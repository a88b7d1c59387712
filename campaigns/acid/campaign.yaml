description: >
  Acid dissolution in an oedometer (paper section 3): dissolvable disks or squares at 5 or 15 %
  of the surface (two seeds each in the quick profile, ten in the paper profile), k0,
  compacity, vertical strain and contacts by kind as the dissolvable material dissolves.
case: oedometer_acid
columns:
  shape: case_params.sample.dissolvable_shape
  fraction: case_params.sample.dissolvable_fraction
  seed: run.seed
profiles:
  smoke: {case_profile: quick, set: {case_params.sample.grains: 20, run.max_iterations: 3}, runtime: 5, mem_mb: 1000}
  quick: {case_profile: quick, runtime: 15, mem_mb: 1500}
  paper: {case_profile: paper, runtime: 600, mem_mb: 4000}
figures:
  - name: k0
    paper:
      figure: Fig. 11
      caption: >
        Mean evolution of k0 (top), of the compacity (left) and the vertical strain (right) with
        the dissolution of the dissolvable material, considering dissolvable grains as disks or as
        squares. Two ratios of the dissolvable surface over the total surface are studied.
    kind: curves
    caption: >
      k0, compacity and vertical strain against the dissolved fraction of the dissolvable
      surface; mean and inter-quartile band over seeds, per shape and dissolvable fraction
      (the paper's k0 figure).
    variables: [k0, compacity, vertical_strain]
    axis: dissolved_fraction
    step: 0.02
    by: [shape, fraction]
  - name: contacts
    paper:
      figure: Fig. 12
      caption: >
        Evolutions of contact distribution with the dissolution of the dissolvable material,
        considering dissolvable grains as disks or as squares. Two ratios of the dissolvable
        surface over the total surface are studied.
    kind: curves
    caption: >
      Contacts undissolvable-undissolvable, undissolvable-dissolvable and
      dissolvable-dissolvable against the dissolved fraction, per shape and dissolvable
      fraction (the paper's contact-distribution figure).
    variables: [contacts_uu, contacts_ud, contacts_dd]
    axis: dissolved_fraction
    step: 0.02
    by: [shape, fraction]
pictures: true
