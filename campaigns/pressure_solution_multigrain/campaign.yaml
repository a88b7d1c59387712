description: >
  Pressure solution in a 30-grain oedometer (paper section 4, Table 3): DEM equilibrium under
  the top-wall load at every iteration, dissolution at the contacts, precipitation in the
  pores; vertical strain, compacity, mean sphericities and mass against time.
case: pressure_solution_multigrain
columns:
  seed: run.seed
profiles:
  smoke: {case_profile: quick, set: {case_params.sample.grains: 6, run.max_iterations: 2}, runtime: 5, mem_mb: 1000}
  quick: {case_profile: quick, runtime: 10, mem_mb: 1500}
  paper: {case_profile: paper, set: {run.fields_every: 5}, runtime: 60, mem_mb: 4000}
figures:
  - name: strain
    paper:
      figure: Fig. 21
      caption: >
        Evolution of the vertical strain and the sample compacity.
    kind: curves
    caption: >
      Vertical strain, compacity (both definitions) and k0 of the 30-grain sample against time,
      mean and inter-quartile band over seeds.
    variables: [vertical_strain, compacity, compacity_net, k0]
    axis: time
    step: 0.05
  - name: sphericity
    paper:
      figure: Fig. 20
      caption: >
        Evolution of different mean indices to appreciate the sphericity of the grains.
    kind: curves
    caption: >
      The five sphericity indices (Zheng and Hryciw 2015), mean over the grains, against time.
    variables: [mean_sphericity_area, mean_sphericity_diameter, mean_sphericity_circle_ratio, mean_sphericity_perimeter, mean_sphericity_width_length]
    axis: time
    step: 0.05
  - name: quantities
    paper:
      figure: Fig. 23
      caption: >
        Evolution of the grains and solute quantities. a small loss of mass (because of the grain
        displacement and detection algorithms) is detected.
    kind: curves
    caption: >
      The integrals of the grains (sum of eta), of the solute and of their sum (conserved)
      against time.
    variables: [eta_integral, solute_integral, mass_total]
    axis: time
    step: 0.05
andrade:
  late: 0.5
  paper:
    figure: Figs. 22 and 23
    caption: >
      Comparison between the numerical results and the Andrade creep law for the evolution of
      strain with time. / Evolution of the grains and solute quantities. a small loss of mass
      (because of the grain displacement and detection algorithms) is detected.
pictures: true
configuration:
  paper:
    figure: Fig. 19
    caption: >
      Pressure solution phenomena between multiple grains. For each time, the left plot
      represents the position of the grains and the solute concentration whereas the right
      plots represent the sum of the phase-field variables of each grain.
