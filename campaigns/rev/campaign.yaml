description: >
  Representative equivalent volume (paper appendix D.1): DEM-only dissolution of disks in the
  oedometer, 15 % of the grains dissolvable, radius step 1 % of the initial mean radius, for
  N = 50 ... 700 grains over several seeds; the spread over seeds of k0 decides the REV.
  Tolerance 0.05 on k0 = the DEM's own equilibrium tolerance on k0 (dem.k0_tolerance). The
  paper profile has 10 independent samples per N (the paper: 5 to 10), with rotation free and,
  as in the original code's DEM-only studies, blocked; the spreads carry 95 % bootstrap
  intervals and the summary says whether the choice survives them.
case: disk_dissolution
columns:
  grains: case_params.sample.grains
  seed: run.seed
  rotation: dem.rotation
profiles:
  quick:
    # every N of the paper, 3 seeds each, dissolved to 30 % instead of 60 %
    set:
      case_params.dissolvable_fraction: 0.15
      case_params.radius_step: 0.01
      case_params.target_dissolved: 0.3
      run.max_iterations: 200
    runtime: 10
    mem_mb: 1000
  paper:
    set:
      case_params.dissolvable_fraction: 0.15
      case_params.radius_step: 0.01
      case_params.target_dissolved: 0.6
      run.max_iterations: 500
      run.snapshot_every: 5
    runtime: 60
    mem_mb: 2000
figures:
  - name: k0
    paper:
      figure: Fig. D.2
      caption: >
        Mean curves for different numbers of grains in the sample.
    kind: curves
    caption: REV, mean curves (paper figure "Mean REV") - k0, compacity and vertical strain against the dissolved fraction of the dissolvable surface, mean and inter-quartile band over seeds, one colour per grain count N.
    variables: [k0, compacity, vertical_strain]
    step: 0.02
    by: [grains, rotation]
  - name: k0_runs
    paper:
      figure: Fig. D.1
      caption: >
        All curves of the preliminary campaign sorted following the number of grains in the
        sample.
    kind: runs
    caption: REV, all curves (paper figure "All curves REV") - k0 of every run against the dissolved fraction, one panel per grain count N.
    variable: k0
    step: 0.02
    by: [grains, rotation]
  - name: contacts
    kind: curves
    caption: REV, contacts by kind against the dissolved fraction (undissolvable-undissolvable, undissolvable-dissolvable, dissolvable-dissolvable, grain-wall), mean and inter-quartile band over seeds, one panel per grain count N.
    variables: [contacts_uu, contacts_ud, contacts_dd, contacts_gw]
    step: 0.02
    by: [grains, rotation]
    panels: group
  - name: k0_spread
    paper:
      figure: Fig. D.3
      caption: >
        Statistical study to justify that a sample with 200 grains is a representative equivalent
        volume.
    kind: spread
    caption: REV statistics (paper figure "Stat REV") - inter-quartile spread Q3 - Q1 over seeds of k0, averaged over the dissolved fraction where every seed of the N reaches, against the grain count N, with its 95 % bootstrap interval over seeds and the number of seeds n of each point, one line per rotation setting; dashed line the tolerance 0.05 of the summary.
    variable: k0
    parameter: grains
    step: 0.02
    tolerance: 0.05
    by: [rotation]
summary:
  kind: representative
  variable: k0
  parameter: grains
  better: larger
  tolerance: 0.05
  paper: 200
  step: 0.02
  by: [rotation]
pictures: true
