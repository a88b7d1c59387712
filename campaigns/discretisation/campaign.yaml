description: >
  Grain discretisation (paper appendix A). study overlap: relative error of the overlap the
  narrow phase estimates between inscribed n-gons (n = 10 ... 60), grain-grain and grain-wall,
  true overlaps 5-20 % of R, 100 random rotations. study sample: a loaded disk sample
  discretised into 20, 30, 40 and 60-gons and loaded again (frictionless, as the sample
  generator's loadings), k0 and kinetic energy recorded along each loading. Both studies
  use the plain common plane of the paper (smoothing lengths 0); the sample study also runs
  with pfdem's smoothing (contact 5e-4, overlap 0.25, the DEM defaults) on the same seeds.
case: discretisation
columns:
  study: case_params.study
  contact_smoothing: dem.contact_smoothing
  overlap_smoothing: dem.overlap_smoothing
  seed: run.seed
profiles:
  quick:
    # the overlap study in full (it takes seconds); the sample study on 100 grains, 3 seeds
    set:
      case_params.sample.grains: 100
      case_params.polygon_steps: 4500
      dem.friction_grain_grain: 0.0
      run.max_iterations: 1000
      run.snapshot_every: 1000
      run.checkpoint_every: 20
    runtime: 10
    mem_mb: 1000
  paper:
    set:
      case_params.sample.grains: 300
      case_params.polygon_steps: 6000
      dem.friction_grain_grain: 0.0
      run.max_iterations: 1000
      run.snapshot_every: 1000
      run.checkpoint_every: 20
    runtime: 30
    mem_mb: 2000
figures:
  - name: overlap_error
    paper:
      figure: Figs. A.2 and A.3
      caption: >
        Influence of the grain discretization on the overlap estimation. / Influence of the grain
        discretization on the overlap estimation for different solicitations. Only the first and
        the third quartiles of each data set are plotted.
    kind: quartiles
    caption: Overlap estimation on n-gons inscribed in disks of radius R (paper figures "Influence n border overlap") - median and Q1-Q3 band over 100 random rotations of the relative error (estimated - true)/true overlap against the number of vertices n, grain-grain (left) and grain-wall (right), one colour per true overlap / R; an undetected contact counts as -1.
    variables: [overlap_error_gg, overlap_error_gw]
    x: n_vertices
    hue: overlap_true
  - name: loading_trace
    paper:
      figure: Fig. A.4
      caption: >
        Evolution with time of the total kinetic energy, the coefficient k0 = σ_II/σ_I, the upper
        wall position and the force applied on the upper wall for different numbers of vertices.
    kind: trace
    caption: Loading of the discretised sample, first sample run (paper figure "Trackers Sample Discretization") - kinetic energy, k0, box height and vertical stress against the DEM time of each loading, one colour per number of vertices n.
    variables: [kinetic_energy, k0, box_height, sigma_I]
    x: dem_time
    hue: n_vertices
  - name: k0_noise
    paper:
      figure: Fig. A.5
      caption: >
        Statistical analysis about the noise of the coefficient k0 = σ_II/σ_I for different
        numbers of vertices.
    kind: noise
    caption: Noise of the loading (paper figure "Trackers Sample Discretization Stat") - Q3 - Q1 of k0 and of the kinetic energy over the second half of each loading against the number of vertices n, mean and inter-quartile band over the sample runs, one colour per smoothing (0 and 0 is the paper's plain common plane).
    variables: [k0, kinetic_energy]
    x: n_vertices
    by: [contact_smoothing, overlap_smoothing]
    late: 0.5
    statistic: iqr
    log: true
  - name: kinetic_energy
    kind: noise
    caption: Agitation left at the end of the loading - median over the second half of each loading of the kinetic energy and of k0 against the number of vertices n, mean and inter-quartile band over the sample runs, one colour per smoothing.
    variables: [kinetic_energy, k0]
    x: n_vertices
    by: [contact_smoothing, overlap_smoothing]
    late: 0.5
    statistic: median
summary:
  kind: convergence
  x: n_vertices
  hue: overlap_true
  quartiles: [overlap_error_gg, overlap_error_gw]
  noise: [k0, kinetic_energy]
  by: [contact_smoothing, overlap_smoothing]
  late: 0.5
  tolerance: 0.05
pictures: false
