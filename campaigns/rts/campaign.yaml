description: >
  Representative time step (paper appendix D.2): DEM-only dissolution of disks in the
  oedometer, 15 % of the grains dissolvable, radius step 0.2 ... 5 % of the initial mean
  radius per iteration. Every step runs on the same samples (seeds), so each run is compared
  with the finest step's run of its own sample: the largest |k0 difference| at its equilibrium
  states over the first 10 % dissolved (where the paper looks for the initial fast decrease),
  its mean over samples with a 95 % interval, decides the representative step (tolerance 0.05
  on k0 as in rev); the spread over independent samples of each step is shown beside it. The
  paper profile has at least 10 samples per step, with rotation free and blocked (the
  original code's DEM-only studies).
case: disk_dissolution
columns:
  radius_step: case_params.radius_step
  seed: run.seed
  rotation: dem.rotation
profiles:
  quick:
    # every step of the paper, 3 seeds each, 100 grains instead of 300, dissolved to 30 %
    set:
      case_params.sample.grains: 100
      case_params.dissolvable_fraction: 0.15
      case_params.target_dissolved: 0.3
      run.max_iterations: 1000
      run.snapshot_every: 10
    runtime: 10
    mem_mb: 1000
  paper:
    set:
      case_params.sample.grains: 300
      case_params.dissolvable_fraction: 0.15
      case_params.target_dissolved: 0.6
      run.max_iterations: 2000
      run.snapshot_every: 10
    runtime: 120
    mem_mb: 2000
figures:
  - name: k0
    paper:
      figure: Fig. D.5
      caption: >
        Mean curves for different radius reduction.
    kind: curves
    caption: RTS, mean curves (paper figure "Mean RTS") - k0, compacity and vertical strain against the dissolved fraction, mean and inter-quartile band over seeds, one colour per radius step (fraction of the initial mean radius lost per iteration).
    variables: [k0, compacity, vertical_strain]
    step: 0.01
    by: [radius_step, rotation]
  - name: k0_runs
    paper:
      figure: Fig. D.4
      caption: >
        All curves of the preliminary campaign sorted following radius reduction.
    kind: runs
    caption: RTS, all curves (paper figure "All curves RTS") - k0 of every run against the dissolved fraction, one panel per radius step.
    variable: k0
    step: 0.01
    by: [radius_step, rotation]
  - name: contacts
    kind: curves
    caption: RTS, contacts by kind against the dissolved fraction, mean and inter-quartile band over seeds, one panel per radius step.
    variables: [contacts_uu, contacts_ud, contacts_dd, contacts_gw]
    step: 0.01
    by: [radius_step, rotation]
    panels: group
  - name: k0_spread
    paper:
      figure: Fig. D.6
      caption: >
        Statistical study to justify that 0.5 % of the initial mean radius dissolved at each
        iteration is a representative time step.
    kind: spread
    caption: RTS statistics (paper figure "Stat RTS") - inter-quartile spread Q3 - Q1 over seeds of k0, averaged over the dissolved fraction where every seed of the step reaches, against the radius step, with its 95 % bootstrap interval and the number of seeds n, one line per rotation setting; dashed line the tolerance 0.05.
    variable: k0
    parameter: radius_step
    step: 0.01
    tolerance: 0.05
    by: [rotation]
  - name: k0_deviation
    paper:
      figure: Fig. D.6
      caption: >
        Statistical study to justify that 0.5 % of the initial mean radius dissolved at each
        iteration is a representative time step.
    kind: deviation
    caption: RTS, paired on the same samples - for each radius step, the largest difference of k0 to the finest step's run of the same seed at the equilibrium states of the first 10 % dissolved (mean over seeds, 95 % Student-t interval, n pairs), with the spread over independent samples (grey), one panel per rotation setting; dashed line the tolerance 0.05 of the summary.
    variable: k0
    parameter: radius_step
    tolerance: 0.05
    early: 0.1
    match: [seed]
    step: 0.01
    by: [rotation]
summary:
  kind: time_step
  variable: k0
  parameter: radius_step
  tolerance: 0.05
  early: 0.1
  match: [seed]
  paper: 0.005
  step: 0.01
  by: [rotation]
pictures: false
