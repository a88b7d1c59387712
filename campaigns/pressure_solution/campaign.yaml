description: >
  Pressure solution between two grains (paper section 4, Table 2): dissolution at the contact,
  solute diffusion, precipitation on the free surfaces, Andrade creep; with a sweep over the
  imposed overlap, the chemical coefficient chi and the solute diffusivity kappa_c, and the
  settings of the original code behind the paper's figure (chi 0.2, grains also moved apart,
  no solute move-out), together and one at a time.
case: pressure_solution_two_grains
columns:
  overlap: case_params.overlap
  chi: phasefield.chemical_coefficient
  kappa_c: phasefield.solute_diffusivity
  separation: case_params.separation
  move_out: case_params.move_out
profiles:
  smoke: {case_profile: quick, set: {run.max_iterations: 4}, runtime: 5, mem_mb: 1000}
  quick: {case_profile: quick, set: {run.max_iterations: 40}, runtime: 10, mem_mb: 1500}
  paper: {case_profile: paper, set: {run.max_iterations: 1000, run.fields_every: 20}, runtime: 240, mem_mb: 4000}
figures:
  - name: strain
    paper:
      figure: Figs. 15, 17 and 18
      caption: >
        Evolution of the vertical strain with times (left) and fit with the Andrade creep law
        (right). / Evolution of the chemical, mechanical and total energy at the center point of
        the sample (always in the contact area). / Evolution of the grains and solute quantities
        (first steps have been removed to facilitate the curve reading): a) A decrease in the
        grain quantity leads to an increase in the solute one. b) The conservation of the mass is
        verified.
    kind: curves
    caption: >
      Vertical strain, centre energies (mechanical, chemical) and the mass of grains plus solute
      against time, per imposed overlap, chi and kappa_c.
    variables: [vertical_strain, energy_mechanical_centre, energy_chemical_centre, mass_total]
    axis: time
    step: 1.0
    by: [overlap, chi, kappa_c, separation, move_out]
  - name: sphericity
    paper:
      figure: Fig. 16
      caption: >
        Evolution of different indices to appreciate the sphericity of the grain 1.
    kind: curves
    caption: >
      The five sphericity indices of grain 1 (Zheng and Hryciw 2015) against time.
    variables: [sphericity_area, sphericity_diameter, sphericity_circle_ratio, sphericity_perimeter, sphericity_width_length]
    axis: time
    step: 1.0
    by: [overlap, chi, kappa_c, separation, move_out]
andrade:
  late: 0.5
  paper:
    figure: Figs. 15 and 18
    caption: >
      Evolution of the vertical strain with times (left) and fit with the Andrade creep law
      (right). / Evolution of the grains and solute quantities (first steps have been removed to
      facilitate the curve reading): a) A decrease in the grain quantity leads to an increase in
      the solute one. b) The conservation of the mass is verified.
pictures: true
configuration:
  paper:
    figure: Fig. 14
    caption: >
      Pressure solution phenomena between two grains. For each time, the upper plot
      represents the position of the grains and the solute concentration whereas the lower
      plots represent the phase-field variable of each grain.
