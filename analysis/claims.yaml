# The paper's checkable claims, one entry each, with the rule that judges it fixed before
# the runs that judge it. analysis/reproduction.py reads this file; a change to a rule after
# results exist is a commit of its own, with its reason.
#
# How they were counted. The paper (../shared/paper/pfdem-paper.tex) was read section by
# section, table by table, figure by figure and appendix by appendix. A claim is one sentence
# (or one table row) that a reimplementation can check with a statistic of its runs: a trend,
# an ordering, a likeness, a number, a cause, a parameter or a fact of the set-up. A
# sentence that states two such things is two claims; a trend stated once for several
# groups (e.g. five sphericity indices) is one claim per group the paper names. Figures
# whose message is a claim of the text count once, under the text. Not counted: §1 and §2
# (the model's equations; where pfdem departs from them is listed under `departures`, as
# candidate causes), the schematic Figs. 1–10, 13 and B/C/E/F schemes without a message,
# and the Software and Acknowledgements sections.
#
#   §3 acid oedometer (Figs. 11, 12, text)         29 (25 results and causes, 4 parameter and
#                                                     set-up checks)
#   Table 1 (acid oedometer parameters)            17 parameter checks, one per row and value
#   §4 two grains (Figs. 14–18, text)              23 (20 results and causes, 3 parameter and
#                                                     set-up checks)
#   Table 2 (two-grain parameters)                  8 parameter checks
#   §4 multigrain (Figs. 19–23, text)              11 results and causes
#   Table 3 (multigrain parameters)                 9 parameter checks (the rows Table 1 shares
#                                                     are checked once there, on the acid runs)
#   Appendix A discretisation (Figs. A.2–A.5)       8
#   Appendix B Monte Carlo moments                  1
#   Appendix C common plane                         1
#   Appendix D REV and RTS (Tables D.1, D.2, figs) 11
#   Appendix E diffusion-coefficient map            2
#   Appendix F moving solute out of grains          2
#   De Meer et al. comparison                       1
#                                                 ---
#                                                 123 claims
#
# Fields. id; where (section, figure, table, equation); paper (what it says, or its
# number); kind: result | cause | parameter-check | set-up check; statistic (text, and
# `compute`, what analysis/reproduction.py evaluates); at (the abscissae, declared here);
# campaign and runs (the runs it rests on; `none yet` where no campaign runs them, so the
# claim shows as not run); rule: number | ordering | likeness | parameter-check | set-up
# check; margin with margin_reason.
#
# Rules. ordering: the 95 % Welch interval of the difference of the two groups' means lies
# on the paper's side of 0. likeness: two one-sided Welch t-tests at 5 % against ±margin
# (TOST): equivalent when both reject (the 90 % Welch interval inside ±margin: an effect, if
# any, smaller than the margin), else different when the 95 % Welch interval excludes 0,
# inconclusive otherwise. number: reproduced when the paper's number lies in pfdem's 95 %
# interval or within the margin of pfdem's mean. parameter-check and set-up check: the
# value a run file holds against the paper's, within the margin.
#
# Abscissae of the acid oedometer claims (percent of the dissolvable surface dissolved):
# `minimum` is where the mean k0 curve of all runs of the compared groups together is
# lowest (0.01 grid); then 0.15 and 0.60. Each is read after both preparations: the acid
# campaign (the paper's frictionless loadings, 10 seeds) and the preparation campaign's
# dissolution runs (frictionless and frictional, 5 seeds).
#
# Margins of k0 effects: the conclusions of §3 rest on differences of 0.01–0.03 in k0
# (Fig. 11), so the REV and time-step tolerances are 0.02, not the 0.05 of the DEM.

abscissae:
  acid: [minimum, 0.15, 0.6]
  exact_disks: [0.15, 0.3, 0.6]  # where the undissolvable disks are judged against 80-gons
sources:
  acid: {campaign: acid, preparation: frictionless}
  preparation_frictionless: {campaign: preparation, preparation: frictionless, dissolve: true}
  preparation_frictional: {campaign: preparation, preparation: frictional, dissolve: true}

claims:
# ---------------------------------------------------------------------------------- §3
- id: acid.k0_decreases.disk
  where: §3, Fig. 11
  paper: the dissolution of grains leads to an evolution of k0 (a reduction in this paper)
  kind: result
  statistic: k0(0) − k0(x) of the disk runs, both fractions
  compute: {name: drop, var: k0, select: {shape: disk}}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, disk, 5 and 15 %
  rule: ordering
  margin: 0
  margin_reason: a sign; the drop is compared with no drop
- id: acid.k0_decreases.square
  where: §3, Fig. 11
  paper: the dissolution of grains leads to an evolution of k0 (a reduction in this paper)
  kind: result
  statistic: k0(0) − k0(x) of the square runs, both fractions
  compute: {name: drop, var: k0, select: {shape: square}}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, square, 5 and 15 %
  rule: ordering
  margin: 0
  margin_reason: a sign; the drop is compared with no drop
- id: acid.k0_order_fraction.disk
  where: §3, Fig. 11
  paper: a stronger reduction in k0 is observed when the percentage of dissolvable grains is larger
  kind: result
  statistic: "[k0(0) − k0(x)] at 15 % minus at 5 %, disks"
  compute: {name: drop_order, var: k0, select: {shape: disk}, column: fraction, low: 0.05, high: 0.15}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, disk, 5 and 15 %
  rule: ordering
  margin: 0
  margin_reason: an ordering; the k0 effects of §3 are 0.01–0.03, so no smaller margin is argued
- id: acid.k0_order_fraction.square
  where: §3, Fig. 11
  paper: a stronger reduction in k0 is observed when the percentage of dissolvable grains is larger
  kind: result
  statistic: "[k0(0) − k0(x)] at 15 % minus at 5 %, squares"
  compute: {name: drop_order, var: k0, select: {shape: square}, column: fraction, low: 0.05, high: 0.15}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, square, 5 and 15 %
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.k0_order_shape.5
  where: §3, Fig. 11; Conclusions
  paper: angular grains (squares) have a smaller decrease of k0 than disks, the opposite of the rotation-blocking proxy
  kind: result
  statistic: "[k0(0) − k0(x)] of disks minus of squares, 5 %"
  compute: {name: drop_order, var: k0, select: {fraction: 0.05}, column: shape, low: square, high: disk}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, 5 %, disk and square
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.k0_order_shape.15
  where: §3, Fig. 11; Conclusions
  paper: angular grains (squares) have a smaller decrease of k0 than disks, the opposite of the rotation-blocking proxy
  kind: result
  statistic: "[k0(0) − k0(x)] of disks minus of squares, 15 %"
  compute: {name: drop_order, var: k0, select: {fraction: 0.15}, column: shape, low: square, high: disk}
  at: acid
  campaign: acid, preparation
  runs: dissolution runs, 15 %, disk and square
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.rotation_proxy
  where: §3 (Cha and Santamarina, Fig. 3)
  paper: hindering the grains' rotation tends to decrease k0 (the proxy for angularity)
  kind: cause
  statistic: "[k0(0) − k0(x)] with rotation blocked minus free, 300 disks, 15 %, step 0.5 %"
  compute: {name: drop_order, var: k0, campaign: rts, select: {radius_step: 0.005}, column: rotation, low: free, high: blocked, at: [minimum, 0.15, 0.6]}
  campaign: rts
  runs: radius_step 0.005, rotation free and blocked (the same seeds)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.k0_cause_dissolution
  where: §3, Fig. 11 and 12
  paper: the reduction of k0 occurs due to the reorganisation of grains around the dissolved grains
  kind: cause
  statistic: "[k0(0) − k0(15 %)] of the dissolution runs minus their no-dissolution controls (same seeds), per preparation"
  compute: {name: control, var: k0, at: 0.15}
  campaign: preparation
  runs: dissolve true against dissolve false, both preparations, all shapes and fractions
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.k0_rise_frictional
  where: §3, Fig. 11 (pfdem's test of the preparation)
  paper: a reduction of k0 with dissolution (made after frictionless loadings)
  kind: cause
  statistic: k0(15 %) − k0(0) after the frictional preparation (a rise would mean the reduction is the preparation's memory)
  compute: {name: rise, var: k0, source: preparation_frictional, at: 0.15}
  campaign: preparation
  runs: dissolve true, frictional, all shapes and fractions
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: acid.ud_decreases
  where: §3, Fig. 12
  paper: the number of undissolvable-dissolvable contacts decreases with material dissolution
  kind: result
  statistic: ud(0) − ud(60 %), each shape and fraction
  compute: {name: drop, var: contacts_ud, at: [0.6], by: [shape, fraction]}
  campaign: acid
  runs: all acid runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: acid.uu_constant
  where: §3, Fig. 12
  paper: the number of undissolvable-undissolvable contacts remains relatively constant
  kind: result
  statistic: 100·(uu(60 %) − uu(0))/uu(0), each shape and fraction
  compute: {name: change_percent, var: contacts_uu, at: 0.6, by: [shape, fraction]}
  campaign: acid
  runs: all acid runs
  rule: likeness
  margin: 10
  margin_reason: percent of uu(0); over the same range the paper's disks lose about 120 ud contacts (5·15 + 1·45), half of them; a change a fifth of that, 10 %, is what 'relatively constant' can mean
- id: acid.uu_fewer_squares
  where: §3, Fig. 12
  paper: the number of undissolvable-undissolvable contacts is smaller for square grains than for disk grains
  kind: result
  statistic: uu(0) of disks minus of squares, per fraction
  compute: {name: value_order, var: contacts_uu, at: 0.0, column: shape, low: square, high: disk, by: [fraction]}
  campaign: acid
  runs: all acid runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.more_dissolvable_squares
  where: §3
  paper: the difference in contact numbers arises from there being more dissolvable grains with squares than disks
  kind: cause
  statistic: dissolvable grains at the start, squares minus disks, per fraction
  compute: {name: value_order, var: dissolvable_left, at: first, column: shape, low: disk, high: square, by: [fraction]}
  campaign: acid
  runs: all acid runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.dissolvable_counts
  where: §3
  paper: for 15 %, 300 grains hold 58 dissolvable disks or 83 dissolvable squares
  kind: set-up check
  statistic: dissolvable grains at the start of the 15 % runs (true by construction of the size classes)
  compute: {name: setup_count, var: dissolvable_left, select: {fraction: 0.15}, expect: {disk: 58, square: 83}, grains: 300}
  campaign: acid
  runs: 15 % runs
  rule: set-up check
  margin: 1
  margin_reason: grains; the count of each size class is rounded to a whole grain
- id: acid.squares_noisier
  where: §3
  paper: simulations with square dissolvable grains exhibit more noise; equilibrium is harder to reach
  kind: result
  statistic: mean DEM steps per relaxation, squares minus disks, per fraction
  compute: {name: run_mean_order, var: dem_steps, column: shape, low: disk, high: square, by: [fraction]}
  campaign: acid
  runs: all acid runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.squares_noise_moments
  where: §3
  paper: the noise comes from the moments on square particles (forces less often towards the centre than on disks)
  kind: cause
  statistic: the steps per relaxation of squares with rotation blocked against free
  campaign: none yet
  runs: none yet (no acid campaign blocks rotation)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.ud_disk_early
  where: §3, Fig. 12
  paper: disks, 15 %, a sharp slope of about 5 ud contacts lost per percent from 0 to 15 % dissolved
  kind: result
  statistic: (ud(0) − ud(15 %))/15
  compute: {name: slope, var: contacts_ud, select: {shape: disk, fraction: 0.15}, from: 0.0, to: 0.15, expect: 5.0}
  campaign: acid, preparation
  runs: disk, 15 %
  rule: number
  margin: 1.0
  margin_reason: contacts per percent; 'around 5' read off Fig. 12 to the next whole contact, and well apart from the late slope 1
- id: acid.ud_disk_late
  where: §3, Fig. 12
  paper: disks, 15 %, a slight slope of about 1 ud contact lost per percent from 15 to 60 % dissolved
  kind: result
  statistic: (ud(15 %) − ud(60 %))/45
  compute: {name: slope, var: contacts_ud, select: {shape: disk, fraction: 0.15}, from: 0.15, to: 0.6, expect: 1.0}
  campaign: acid, preparation
  runs: disk, 15 %
  rule: number
  margin: 0.5
  margin_reason: contacts per percent; 'around 1' against the competing 0 (no slope) and 2 (the squares' upper value)
- id: acid.ud_square_slope
  where: §3, Fig. 12
  paper: squares, 15 %, a slight slope of about 1–2 ud contacts lost per percent
  kind: result
  statistic: (ud(0) − ud(15 %))/15 and (ud(15 %) − ud(60 %))/45
  compute: {name: slope, var: contacts_ud, select: {shape: square, fraction: 0.15}, from: 0.0, to: 0.15, expect: 1.5, also: [0.15, 0.6]}
  campaign: acid, preparation
  runs: square, 15 %
  rule: number
  margin: 0.5
  margin_reason: contacts per percent; the paper's own range 1–2
- id: acid.ud_square_one_step
  where: §3, Fig. 12
  paper: the ud contacts of squares decrease in a single step
  kind: result
  statistic: early slope (0–15 %) minus late slope (15–60 %), squares, 15 %
  compute: {name: slope_change, var: contacts_ud, select: {shape: square, fraction: 0.15}}
  campaign: acid, preparation
  runs: square, 15 %
  rule: likeness
  margin: 1.0
  margin_reason: contacts per percent; the disks' two slopes differ by 4, and one step means a change under a quarter of that
- id: acid.ud_square_build_cause
  where: §3
  paper: replacing the circumscribed disks by squares at the build suddenly reduces the ud contacts, so the early small-overlap contacts are gone before dissolution
  kind: cause
  statistic: ud contacts before and after the build's discretisation, squares
  campaign: none yet
  runs: none yet (the build does not record the contacts of its first equilibrium)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: acid.strain_shape_alike.5
  where: §3, Fig. 11
  paper: the vertical strain seems to depend solely on the percentage of dissolvable grains (disks and squares alike)
  kind: result
  statistic: vertical strain at x, squares minus disks, 5 %
  compute: {name: alike, var: vertical_strain, select: {fraction: 0.05}, column: shape, low: disk, high: square, relative: true}
  at: acid
  campaign: acid, preparation
  runs: 5 %, disk and square
  rule: likeness
  margin: 0.1
  margin_reason: relative to the mean strain; the fraction changes the strain eightfold, and a shape effect under a tenth of the strain is what 'seems to depend solely' on the fraction can hold at the resolution of Fig. 11
- id: acid.strain_shape_alike.15
  where: §3, Fig. 11
  paper: the vertical strain seems to depend solely on the percentage of dissolvable grains (disks and squares alike)
  kind: result
  statistic: vertical strain at x, squares minus disks, 15 %
  compute: {name: alike, var: vertical_strain, select: {fraction: 0.15}, column: shape, low: disk, high: square, relative: true}
  at: acid
  campaign: acid, preparation
  runs: 15 %, disk and square
  rule: likeness
  margin: 0.1
  margin_reason: as for 5 %
- id: acid.compacity_shape_alike.5
  where: §3, Fig. 11
  paper: the compacity seems to depend solely on the percentage of dissolvable grains
  kind: result
  statistic: compacity(0) − compacity(x), squares minus disks, 5 %
  compute: {name: alike, var: compacity, change: true, select: {fraction: 0.05}, column: shape, low: disk, high: square, relative: true}
  at: acid
  campaign: acid, preparation
  runs: 5 %, disk and square
  rule: likeness
  margin: 0.1
  margin_reason: relative to the mean change; as for the strain
- id: acid.compacity_shape_alike.15
  where: §3, Fig. 11
  paper: the compacity seems to depend solely on the percentage of dissolvable grains
  kind: result
  statistic: compacity(0) − compacity(x), squares minus disks, 15 %
  compute: {name: alike, var: compacity, change: true, select: {fraction: 0.15}, column: shape, low: disk, high: square, relative: true}
  at: acid
  campaign: acid, preparation
  runs: 15 %, disk and square
  rule: likeness
  margin: 0.1
  margin_reason: relative to the mean change; as for the strain
- id: acid.strain_order_fraction
  where: §3, Fig. 11
  paper: the slope (of compacity and strain) is sharper when the percentage of dissolvable grains is larger
  kind: result
  statistic: vertical strain at x, 15 % minus 5 %, per shape
  compute: {name: value_order, var: vertical_strain, column: fraction, low: 0.05, high: 0.15, by: [shape]}
  at: acid
  campaign: acid, preparation
  runs: all dissolution runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
# ---------------------------------------------------------------------------- Table 1
- {id: table1.grains, where: Table 1, paper: 300 grains, kind: parameter-check, key: case_params.sample.grains, expect: 300, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.radii_undissolvable, where: Table 1, paper: "420, 385, 315, 280 µm", kind: parameter-check, key: case_params.sample.radii, expect: [420.0e-6, 385.0e-6, 315.0e-6, 280.0e-6], campaign: acid, runs: first acid run, rule: parameter-check, margin: 1.0e-9, margin_reason: exact (m)}
- {id: table1.fractions_undissolvable, where: Table 1, paper: "17, 33, 33, 17 %", kind: parameter-check, key: case_params.sample.fractions, expect: [0.17, 0.33, 0.33, 0.17], campaign: acid, runs: first acid run, rule: parameter-check, margin: 0.005, margin_reason: "half a percent: the paper gives whole percents (1/6 and 1/3 round to 17 and 33)"}
- {id: table1.dissolvable_fraction, where: Table 1, paper: 5 or 15 %, kind: parameter-check, column: fraction, expect: [0.05, 0.15], campaign: acid, runs: the run sheet, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.disk_radii, where: Table 1, paper: "360, 330, 270, 240 µm", kind: parameter-check, key: case_params.sample.disk_radii, expect: [360.0e-6, 330.0e-6, 270.0e-6, 240.0e-6], campaign: acid, runs: first acid run, rule: parameter-check, margin: 1.0e-9, margin_reason: exact (m)}
- {id: table1.square_sides, where: Table 1, paper: "500, 460, 380, 440 µm (440 breaks the descending order: 340 by the disks' pattern)", kind: parameter-check, key: case_params.sample.square_sides, expect: [500.0e-6, 460.0e-6, 380.0e-6, 440.0e-6], campaign: acid, runs: first acid run, rule: parameter-check, margin: 1.0e-9, margin_reason: exact (m); pfdem's choice for the last class is reported, not judged}
- {id: table1.young, where: Table 1, paper: 70 GPa, kind: parameter-check, key: material.young_modulus, expect: 70.0e+9, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.poisson, where: Table 1, paper: "0.3", kind: parameter-check, key: material.poisson_ratio, expect: 0.3, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.density, where: Table 1, paper: 2500 kg/m³, kind: parameter-check, key: material.density, expect: 2500.0, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.friction_gg, where: Table 1, paper: "0.5", kind: parameter-check, key: dem.friction_grain_grain, expect: 0.5, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.friction_gw, where: Table 1, paper: "0", kind: parameter-check, key: dem.friction_grain_wall, expect: 0.0, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.restitution, where: Table 1, paper: "0.2", kind: parameter-check, key: dem.restitution, expect: 0.2, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.mobility, where: Table 1, paper: "1", kind: parameter-check, key: phasefield.mobility, expect: 1.0, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact (the paper's unit '-', pfdem's 1/(Pa s))}
- {id: table1.kappa, where: Table 1, paper: "3 (gradient coefficient)", kind: parameter-check, key: phasefield.gradient_coefficient, expect: 3.0e-12, campaign: acid, runs: first acid run, rule: parameter-check, margin: 1.0e-18, margin_reason: "exact, the paper's 3 in µm²·J/m³ units taken as 3·(1e-6 m)² J/m³"}
- {id: table1.dt_dem, where: Table 1, paper: Δt_crit/8, kind: parameter-check, key: dem.dt_fraction, expect: 0.125, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table1.line_force, where: Table 1, paper: 4·Y·R_mean/2000 N/m, kind: parameter-check, key: case_params.sample.line_force_factor, expect: 0.002, campaign: acid, runs: first acid run, rule: parameter-check, margin: 1.0e-12, margin_reason: exact}
- {id: table1.size_step, where: Table 1, paper: 0.5 % of the mean dimension dissolved per iteration, kind: parameter-check, key: case_params.size_step, expect: 0.005, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: acid.square_vertices, where: §3, paper: the square runs use 80 vertices per grain, kind: parameter-check, key: case_params.vertices, expect: 80, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: acid.three_runs, where: §3, paper: the mean behaviour is obtained from three simulations per configuration, kind: set-up check, compute: {name: runs_per_group, by: [shape, fraction], expect: 3}, campaign: acid, runs: the run sheet, rule: set-up check, margin: 0, margin_reason: "pfdem runs at least as many (n ≥ 3 passes)"}
- {id: acid.aspect, where: §3, paper: a sample height-to-diameter ratio of 0.6, kind: parameter-check, key: case_params.sample.box_factor, expect: 0.6, campaign: acid, runs: first acid run, rule: parameter-check, margin: 0, margin_reason: "exact; pfdem's box_factor sets W from N (the paper: H/D = 0.6)"}
# --------------------------------------------------------------------- §4 two grains
- id: ps2.solute_generated
  where: §4, Figs. 14 and 18a
  paper: dissolution at the contact lowers the grain quantity and generates solute
  kind: result
  statistic: solute integral at the end minus at the start, the Table 2 run
  compute: {name: series_change, var: solute_integral, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, sign: 1}
  campaign: pressure_solution
  runs: the Table 2 run
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.grain_quantity_falls
  where: §4, Fig. 18a
  paper: a decrease in the grain quantity leads to an increase in the solute one
  kind: result
  statistic: η integral at the end minus at the start, the Table 2 run
  compute: {name: series_change, var: eta_integral, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, sign: -1}
  campaign: pressure_solution
  runs: the Table 2 run
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.creep
  where: §4, Fig. 15
  paper: the vertical strain increases with a slowing rate (a creep phenomenon)
  kind: result
  statistic: strain rate over the first half of the time against the second half, every run of the campaign
  compute: {name: creep, var: vertical_strain, campaign: pressure_solution}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: an ordering of the two rates
- id: ps2.andrade
  where: §4, Fig. 15
  paper: the vertical strain evolves with the cube root of time; the slope 1/3 is verified for long times
  kind: result
  statistic: local log–log slope of the strain over the last decade of time, the Table 2 run, with its slope's HAC interval (the residuals are serially correlated); the slope against time is in the Andrade picture
  compute: {name: andrade, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, expect: 0.3333333333, decades: 1.0}
  campaign: pressure_solution
  runs: the Table 2 run (a decade needs t_end ≥ 10·t_start)
  rule: number
  margin: 0.03
  margin_reason: "half the distance to the competing 2/5 is 0.033; a margin of 0.03 keeps 2/5 outside, so a pass says 1/3 and not 2/5"
- id: ps2.slowdown_contact_area
  where: §4, Figs. 15 and 17
  paper: the slowdown comes from (i) the expanding contact area reducing the mechanical energy
  kind: cause
  statistic: mechanical energy at the centre at the end minus its maximum, the Table 2 run
  compute: {name: series_change, var: energy_mechanical_centre, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, sign: -1, from: max}
  campaign: pressure_solution
  runs: the Table 2 run
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.slowdown_saturation
  where: §4, Fig. 15
  paper: the slowdown comes from (ii) the pore water saturating with solute
  kind: cause
  statistic: the strain at the end with κ_c five times smaller against the Table 2 run (slower transport, earlier saturation, less strain)
  compute: {name: variant_order, var: vertical_strain, campaign: pressure_solution, base: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, variant: {kappa_c: 1.0e-11}, sign: -1}
  campaign: pressure_solution
  runs: the Table 2 run and its κ_c = 1e-11 m²/s variant (one run each)
  rule: ordering
  margin: 0
  margin_reason: "a sign of one run against one run (no interval: n = 1)"
- id: ps2.sphericity.area
  where: §4, Fig. 16
  paper: the area sphericity of grain 1 decreases over time
  kind: result
  statistic: sphericity_area at the end minus at the start, all two-grain runs
  compute: {name: run_change, var: sphericity_area, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.sphericity.diameter
  where: §4, Fig. 16
  paper: the diameter sphericity decreases over time
  kind: result
  statistic: sphericity_diameter at the end minus at the start
  compute: {name: run_change, var: sphericity_diameter, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.sphericity.circle_ratio
  where: §4, Fig. 16
  paper: the circle-ratio sphericity decreases over time
  kind: result
  statistic: sphericity_circle_ratio at the end minus at the start
  compute: {name: run_change, var: sphericity_circle_ratio, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.sphericity.perimeter
  where: §4, Fig. 16
  paper: the perimeter sphericity decreases over time
  kind: result
  statistic: sphericity_perimeter at the end minus at the start
  compute: {name: run_change, var: sphericity_perimeter, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.sphericity.width_length
  where: §4, Fig. 16
  paper: the width-to-length sphericity decreases over time
  kind: result
  statistic: sphericity_width_length at the end minus at the start
  compute: {name: run_change, var: sphericity_width_length, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.width_length_pattern
  where: §4, Fig. 16
  paper: the width-to-length sphericity first decreases, then increases, then decreases again (circle → square → rectangle)
  kind: result
  statistic: the signs of the changes of sphericity_width_length over the thirds of the run's time, the Table 2 run
  compute: {name: pattern, var: sphericity_width_length, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, expect: [-1, 1, -1]}
  campaign: pressure_solution
  runs: the Table 2 run
  rule: ordering
  margin: 0
  margin_reason: signs of three changes (thirds of time declared here, the paper gives no times)
- id: ps2.energy_mechanical_falls
  where: §4, Fig. 17
  paper: the growing contact area decreases the mechanical energy term at the centre
  kind: result
  statistic: energy_mechanical_centre at the end minus at the start, all two-grain runs
  compute: {name: run_change, var: energy_mechanical_centre, campaign: pressure_solution, sign: -1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.energy_chemical_rises
  where: §4, Fig. 17
  paper: the simulation starts with dissolution, then solute diffusion and precipitation (the chemical term grows with the solute)
  kind: result
  statistic: energy_chemical_centre at the end minus at the start, all two-grain runs
  compute: {name: run_change, var: energy_chemical_centre, campaign: pressure_solution, sign: 1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.energy_total_positive
  where: §4, Figs. 17 and 18
  paper: at the steady state material still dissolves at the centre (positive total energy)
  kind: result
  statistic: energy_total_centre at the end, all two-grain runs
  compute: {name: run_end, var: energy_total_centre, campaign: pressure_solution, sign: 1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: ps2.steady_state
  where: §4, Figs. 17 and 18
  paper: a steady state is reached; the solute in the sample stays constant while the contact dissolves
  kind: result
  statistic: relative change of the solute integral over the last tenth of the time, all two-grain runs
  compute: {name: late_change, var: solute_integral, campaign: pressure_solution, late: 0.1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: likeness
  margin: 0.01
  margin_reason: relative; a tenth of the run changing the solute by under 1 % against the tens of percent of its rise
- id: ps2.mass_conserved
  where: §4, Fig. 18b
  paper: the sum of grains and solute stays constant (a negligible difference from the phase-field generations)
  kind: result
  statistic: "|M/M₀ − 1| at the end, all two-grain runs"
  compute: {name: mass, campaign: pressure_solution, expect: 0.0}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: number
  margin: 0.001
  margin_reason: an order below the 1 % loss the paper reports, and calls a loss, for the multigrain runs
- id: ps2.exchange_normalised
  where: §4, Fig. 18a, Eq. (normalised distribution)
  paper: the normalised grain and solute quantities mirror each other (one's decrease is the other's increase)
  kind: result
  statistic: largest |η^n + c^n − 1| over the run, the Table 2 run (v^n = (v − v_min)/(v_max − v_min))
  compute: {name: mirror, campaign: pressure_solution, select: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, expect: 0.0}
  campaign: pressure_solution
  runs: the Table 2 run
  rule: number
  margin: 0.05
  margin_reason: "5 % of the normalised range: the paper's Fig. 18a shows the two curves crossing symmetrically at the plot's resolution"
- id: ps2.solute_rate_falls
  where: §4
  paper: the amount of solute generated decreases as the chemical energy balances the mechanical energy
  kind: result
  statistic: solute generation rate over the first tenth of the time against the last tenth, all two-grain runs
  compute: {name: rate_order, var: solute_integral, campaign: pressure_solution, part: 0.1}
  campaign: pressure_solution
  runs: all two-grain runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: ps2.lu_limits
  where: §4
  paper: with appropriate parameters the two limiting scenarios of Lu et al. can be reproduced
  kind: result
  statistic: the reaction-limited and the diffusion-limited regime each reached by a parameter choice
  campaign: none yet
  runs: none yet (the paper names neither the parameters nor the signature of each limit)
  rule: likeness
  margin: 0
  margin_reason: not declared until the limits are defined
- id: ps2.dem_analytical
  where: §4
  paper: the two-grain DEM step is an analytical overlap (10 % of the radius)
  kind: set-up check
  key: case_params.overlap
  expect: 0.1
  campaign: pressure_solution
  runs: first two-grain run
  rule: set-up check
  margin: 0
  margin_reason: exact
- id: ps2.stability_emec
  where: §4
  paper: for stability the source term E_mec should stay below 0.2
  kind: parameter-check
  statistic: the largest mechanical energy at the centre over the run
  campaign: none yet
  runs: none yet (pfdem's E_mec is in J/m³, the paper's 0.2 in its own units; no conversion is stated)
  rule: parameter-check
  margin: 0
  margin_reason: not declared until the units are
- id: ps2.adaptive_dt
  where: §4
  paper: the phase-field time step adapts to the mean absolute total energy per contact node
  kind: parameter-check
  key: phasefield.dt_control
  expect: levels
  campaign: pressure_solution
  runs: first two-grain run
  rule: parameter-check
  margin: 0
  margin_reason: exact (fixed is a departure)
# ---------------------------------------------------------------------------- Table 2
- {id: table2.mobility, where: Table 2, paper: "1", kind: parameter-check, key: phasefield.mobility, expect: 1.0, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table2.kappa_j, where: Table 2, paper: "0.01", kind: parameter-check, key: phasefield.gradient_coefficient, expect: 1.0e-14, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 1.0e-20, margin_reason: "0.01 in the paper's units, ·(1e-6 m)²"}
- {id: table2.kappa_c, where: Table 2, paper: "50", kind: parameter-check, key: phasefield.solute_diffusivity, expect: 5.0e-11, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 1.0e-17, margin_reason: "50 in the paper's units, ·(1e-6 m)² per s (the paper's unit is '-')"}
- {id: table2.dt, where: Table 2, paper: 0.2 s, kind: parameter-check, key: phasefield.dt, expect: 0.2, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table2.duration, where: Table 2, paper: 6 × the time step, kind: parameter-check, key: case_params.pf_steps, expect: 6, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table2.overlap, where: Table 2, paper: 10 % of the initial radius, kind: parameter-check, key: case_params.overlap, expect: 0.1, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table2.chi, where: Table 2, paper: "0.5", kind: parameter-check, key: phasefield.chemical_coefficient, expect: 0.5, campaign: pressure_solution, runs: first two-grain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table2.alpha, where: Table 2, paper: α = the initial Σ min(η_i), kind: parameter-check, statistic: α set from the initial contact integral, campaign: none yet, runs: none yet (α is computed inside the case and not written to the run file), rule: parameter-check, margin: 0, margin_reason: exact}
# ---------------------------------------------------------------------- §4 multigrain
- id: psm.sphericity.area
  where: §4, Fig. 20
  paper: the grains become less and less similar to a sphere over time (mean area sphericity)
  kind: result
  statistic: mean_sphericity_area at the end minus at the start, all multigrain runs
  compute: {name: run_change, var: mean_sphericity_area, campaign: pressure_solution_multigrain, sign: -1}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: psm.sphericity.diameter
  where: §4, Fig. 20
  paper: mean diameter sphericity decreases
  kind: result
  statistic: mean_sphericity_diameter, end minus start
  compute: {name: run_change, var: mean_sphericity_diameter, campaign: pressure_solution_multigrain, sign: -1}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: psm.sphericity.circle_ratio
  where: §4, Fig. 20
  paper: mean circle-ratio sphericity decreases
  kind: result
  statistic: mean_sphericity_circle_ratio, end minus start
  compute: {name: run_change, var: mean_sphericity_circle_ratio, campaign: pressure_solution_multigrain, sign: -1}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: psm.sphericity.perimeter
  where: §4, Fig. 20
  paper: mean perimeter sphericity decreases
  kind: result
  statistic: mean_sphericity_perimeter, end minus start
  compute: {name: run_change, var: mean_sphericity_perimeter, campaign: pressure_solution_multigrain, sign: -1}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: psm.sphericity.width_length
  where: §4, Fig. 20
  paper: mean width-to-length sphericity decreases
  kind: result
  statistic: mean_sphericity_width_length, end minus start
  compute: {name: run_change, var: mean_sphericity_width_length, campaign: pressure_solution_multigrain, sign: -1}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: a sign
- id: psm.solute_at_contacts
  where: §4, Fig. 19
  paper: solute is generated and localised at the contacts; strong concentrations and leakage at the top appear
  kind: result
  statistic: the solute in contact areas against in pores, early snapshots
  campaign: none yet
  runs: none yet (no statistic of the solute fields is recorded)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: psm.compacity_noisy
  where: §4, Fig. 21
  paper: the compacity is noisy and does not evolve linearly with the vertical strain
  kind: result
  statistic: R² of the compacity against the strain (linear fit), all multigrain runs
  compute: {name: linearity, x: vertical_strain, y: compacity, campaign: pressure_solution_multigrain, expect: 1.0}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: number
  margin: 0.1
  margin_reason: "an R² above 0.9 is 'linear'; the paper's claim is reproduced when pfdem's R² is below 0.9 (the number judged is 1 − R² ≥ 0.1)"
- id: psm.compacity_overlap_cause
  where: §4, Fig. 21
  paper: the large overlaps count material surfaces twice; a corrected compacity removes the contact surface
  kind: cause
  statistic: R² of the overlap-corrected compacity (compacity_net) against the strain minus that of the plain compacity
  compute: {name: linearity_gain, x: vertical_strain, y: compacity, y_corrected: compacity_net, campaign: pressure_solution_multigrain}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: psm.andrade
  where: §4, Fig. 22; Conclusions
  paper: the sample tends to an Andrade creep (t^1/3)
  kind: result
  statistic: local log–log slope of the strain over the last decade of time, every multigrain run
  compute: {name: andrade, campaign: pressure_solution_multigrain, expect: 0.3333333333, decades: 1.0}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: number
  margin: 0.03
  margin_reason: half the distance to the competing 2/5
- id: psm.mass_loss
  where: §4, Fig. 23b
  paper: a small loss of mass occurs, approximately 1 % of the initial mass
  kind: result
  statistic: "1 − M/M₀ at the end, all multigrain runs"
  compute: {name: mass_loss, campaign: pressure_solution_multigrain, expect: 0.01}
  campaign: pressure_solution_multigrain
  runs: all multigrain runs
  rule: number
  margin: 0.005
  margin_reason: "'approximately 1 %' is 0.5–1.5 %, which keeps the competing 0 (conservation) outside"
- id: psm.mass_loss_cause
  where: §4, Fig. 23b
  paper: the loss is due to the windows of the grain displacement and detection algorithms
  kind: cause
  statistic: the mass loss of runs that cut the fields outside a window around each grain
  campaign: none yet
  runs: none yet (pfdem has no windowed move; its runs are the control without the windows)
  rule: number
  margin: 0.005
  margin_reason: as psm.mass_loss
# ---------------------------------------------------------------------------- Table 3
- {id: table3.grains, where: Table 3, paper: 30 grains, kind: parameter-check, key: case_params.sample.grains, expect: 30, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table3.radii, where: Table 3, paper: "420, 385, 315, 280 µm", kind: parameter-check, key: case_params.sample.radii, expect: [420.0e-6, 385.0e-6, 315.0e-6, 280.0e-6], campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 1.0e-9, margin_reason: exact (m)}
- {id: table3.kappa_j, where: Table 3, paper: "0.01", kind: parameter-check, key: phasefield.gradient_coefficient, expect: 1.0e-14, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 1.0e-20, margin_reason: "·(1e-6 m)²"}
- {id: table3.kappa_c, where: Table 3, paper: "50", kind: parameter-check, key: phasefield.solute_diffusivity, expect: 5.0e-11, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 1.0e-17, margin_reason: "·(1e-6 m)² per s"}
- {id: table3.dt, where: Table 3, paper: 0.01 s, kind: parameter-check, key: phasefield.dt, expect: 0.01, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table3.duration, where: Table 3, paper: 8 × the time step, kind: parameter-check, key: case_params.pf_steps, expect: 8, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table3.line_force, where: Table 3, paper: 4·Y·R_mean/1000 N/m, kind: parameter-check, key: case_params.sample.line_force_factor, expect: 0.004, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 1.0e-12, margin_reason: exact}
- {id: table3.chi, where: Table 3, paper: "0.5", kind: parameter-check, key: phasefield.chemical_coefficient, expect: 0.5, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 0, margin_reason: exact}
- {id: table3.alpha, where: Table 3 and §4, paper: "α = 0.06 × Σ min(η_i) of a two-grain calibration at the mean radius", kind: parameter-check, key: case_params.calibration_level, expect: 0.06, campaign: pressure_solution_multigrain, runs: first multigrain run, rule: parameter-check, margin: 0, margin_reason: exact}
# ------------------------------------------------------------------------- Appendix A
- id: A.overlap_spread_falls.gg
  where: Appendix A, Fig. A.2
  paper: the variation of the estimated overlap (grain–grain) decreases with the grain discretisation
  kind: result
  statistic: Q3 − Q1 of the overlap error over random rotations, fewest against most vertices
  compute: {name: overlap_spread, var: overlap_error_gg}
  campaign: discretisation
  runs: study overlap
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: A.overlap_spread_falls.gw
  where: Appendix A, Fig. A.2
  paper: the variation of the estimated overlap (grain–wall) decreases with the grain discretisation
  kind: result
  statistic: as for grain–grain
  compute: {name: overlap_spread, var: overlap_error_gw}
  campaign: discretisation
  runs: study overlap
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: A.small_overlap
  where: Appendix A, Fig. A.3
  paper: the discretisation matters most for small overlaps; a coarse outline can miss a contact
  kind: result
  statistic: the relative overlap error at the smallest true overlap against the largest, fewest vertices
  campaign: none yet
  runs: none yet (the overlap study records the error at one true overlap per run)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: A.k0_noise_falls
  where: Appendix A, Figs. A.4 and A.5
  paper: with few vertices a lot of noise enters the contacts and k0; the noise decreases with the discretisation
  kind: result
  statistic: late Q3 − Q1 of k0 over a loading, 20 against 60 vertices and 30 against 60, the plain common plane (the paper's)
  compute: {name: noise_order, var: k0, select: {contact_smoothing: 0.0, overlap_smoothing: 0.0}, pairs: [[20, 60], [30, 60]]}
  campaign: discretisation
  runs: study sample, contact_smoothing 0, overlap_smoothing 0 (10 runs)
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: A.ke_noise_falls
  where: Appendix A, Figs. A.4 and A.5
  paper: the total kinetic energy stays large with few vertices; equilibrium cannot be reached
  kind: result
  statistic: late Q3 − Q1 of the kinetic energy, 20 against 60 and 30 against 60 vertices, plain common plane
  compute: {name: noise_order, var: kinetic_energy, select: {contact_smoothing: 0.0, overlap_smoothing: 0.0}, pairs: [[20, 60], [30, 60]]}
  campaign: discretisation
  runs: study sample, plain common plane
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: A.smoothing_cause
  where: Appendix A (pfdem's contact smoothing)
  paper: the noise comes from the outline's discretisation in the contacts
  kind: cause
  statistic: late Q3 − Q1 of k0 at 20 vertices, plain minus smoothed common plane
  compute: {name: noise_variant, var: k0, at: 20, plain: {contact_smoothing: 0.0, overlap_smoothing: 0.0}, variant: {contact_smoothing: 0.0005, overlap_smoothing: 0.25}}
  campaign: discretisation
  runs: study sample, both smoothings
  rule: ordering
  margin: 0
  margin_reason: an ordering
- {id: A.ten_runs, where: Appendix A, paper: 10 simulations per number of vertices (20, 30, 40, 60), kind: set-up check, compute: {name: runs_per_group, campaign: discretisation, select: {study: sample, contact_smoothing: 0.0}, by: [], expect: 10}, campaign: discretisation, runs: the run sheet, rule: set-up check, margin: 0, margin_reason: "n ≥ 10 passes"}
- {id: A.vertex_list, where: Appendix A, paper: 10 to 60 vertices in steps of 5, 100 repetitions, kind: parameter-check, statistic: the overlap study's vertex counts and repetitions, campaign: none yet, runs: none yet (the overlap study's vertex list is not written to the run file), rule: parameter-check, margin: 0, margin_reason: exact}
# ------------------------------------------------------------------------- Appendix B
- {id: B.monte_carlo, where: Appendix B, paper: mass, centre and inertia of a polygon from a Monte Carlo estimate, kind: parameter-check, statistic: pfdem computes them exactly from the vertices (a departure, checked by tests/test_geometry.py, no campaign), campaign: none yet, runs: none yet, rule: parameter-check, margin: 0, margin_reason: not a campaign statistic}
# ------------------------------------------------------------------------- Appendix C
- {id: C.common_plane, where: Appendix C, paper: of five candidate planes the one with the smallest angle to the normal of (AB), kind: parameter-check, statistic: pfdem picks the candidate with the smallest overlap (a departure, see departures), campaign: none yet, runs: none yet (no campaign compares the two choices), rule: parameter-check, margin: 0, margin_reason: not a campaign statistic}
# ------------------------------------------------------------------------- Appendix D
- id: D.rev_200
  where: Appendix D.1, Fig. D.3
  paper: a sample of 200 grains is a representative equivalent volume
  kind: result
  statistic: the smallest N from which every larger N has a k0 spread (Q3 − Q1 over samples) and bias ≤ 0.02, per rotation
  compute: {name: representative, campaign: rev, expect: 200, tolerance: 0.02}
  campaign: rev
  runs: all rev runs
  rule: number
  margin: 0
  margin_reason: "a grain count of the paper's list; the tolerance 0.02 is the size of the k0 effects §3 rests on (0.01–0.03)"
- id: D.rev_50_random
  where: Appendix D.1, Figs. D.1–D.3
  paper: the results with 50 grains are really random and not representative
  kind: result
  statistic: spread of k0 at 50 grains minus at 200 (bootstrap intervals over samples)
  compute: {name: spread_order, campaign: rev, low: 200, high: 50}
  campaign: rev
  runs: grains 50 and 200
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: D.rev_100_variance
  where: Appendix D.1, Fig. D.3
  paper: the case of 100 grains has a large variance
  kind: result
  statistic: spread of k0 at 100 grains minus at 200
  compute: {name: spread_order, campaign: rev, low: 200, high: 100}
  campaign: rev
  runs: grains 100 and 200
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: D.rev_mean_curves
  where: Appendix D.1, Fig. D.2
  paper: the mean curves are the same for 100, 200 and 300 or more grains
  kind: result
  statistic: k0 at 15 % dissolved, each N minus the largest N
  compute: {name: rev_alike, campaign: rev, at: 0.15}
  campaign: rev
  runs: all rev runs
  rule: likeness
  margin: 0.02
  margin_reason: the k0 effects of §3 are 0.01–0.03
- {id: D.rev_table, where: Table D.1, paper: "runs per N: 50:10, 100:10, 200:10, 300:9, 400:10, 500:5, 700:5", kind: set-up check, compute: {name: runs_per_value, campaign: rev, column: grains, expect: {50: 10, 100: 10, 200: 10, 300: 9, 400: 10, 500: 5, 700: 5}}, campaign: rev, runs: the run sheet, rule: set-up check, margin: 0, margin_reason: "at least the paper's count passes"}
- {id: D.rev_step, where: Appendix D.1, paper: the REV runs dissolve 1 % of the initial mean radius per iteration, 15 % of the grains dissolvable, kind: parameter-check, key: case_params.size_step, expect: 0.01, campaign: rev, runs: first rev run, rule: parameter-check, margin: 0, margin_reason: exact}
- id: D.rts_05
  where: Appendix D.2, Fig. D.6
  paper: 0.5 % of the initial mean radius per iteration is a representative time step
  kind: result
  statistic: the largest step from which every smaller one follows the finest step's runs on the same samples within 0.02 (upper end of the 95 % interval of the largest |Δk0| over the first 10 % dissolved)
  compute: {name: time_step, campaign: rts, expect: 0.005, tolerance: 0.02}
  campaign: rts
  runs: all rts runs
  rule: number
  margin: 0
  margin_reason: a step of the paper's list; the tolerance is the size of the k0 effects (0.01–0.03)
- id: D.rts_2_random
  where: Appendix D.2, Figs. D.4–D.6
  paper: the results with a 2 % step are really random and not representative
  kind: result
  statistic: largest |Δk0| to the finest step over the first 10 %, 2 % minus 0.5 %
  compute: {name: deviation_order, campaign: rts, low: 0.005, high: 0.02}
  campaign: rts
  runs: radius steps 0.5 % and 2 % with their finest-step pairs
  rule: ordering
  margin: 0
  margin_reason: an ordering
- id: D.rts_small_reproducible
  where: Appendix D.2, Figs. D.5 and D.6
  paper: the curves with a step of 0.5 % or less are reproducible and capture the initial fast decrease
  kind: result
  statistic: largest |Δk0| to the finest step's run of the same sample, steps ≤ 0.5 %
  compute: {name: deviation_alike, campaign: rts, upto: 0.005}
  campaign: rts
  runs: radius steps ≤ 0.5 %
  rule: likeness
  margin: 0.02
  margin_reason: the k0 effects of §3 are 0.01–0.03
- {id: D.rts_table, where: Table D.2, paper: "runs per step: 0.2 %:21, 0.3 %:9, 0.5 %:13, 0.6 %:9, 0.7 %:9, 1 %:13, 2 %:9, 5 %:5", kind: set-up check, compute: {name: runs_per_value, campaign: rts, column: radius_step, expect: {0.002: 21, 0.003: 9, 0.005: 13, 0.006: 9, 0.007: 9, 0.01: 13, 0.02: 9, 0.05: 5}}, campaign: rts, runs: the run sheet, rule: set-up check, margin: 0, margin_reason: "at least the paper's count passes"}
- {id: D.rts_grains, where: Appendix D.2, paper: the RTS runs use 300 grains (after the REV), kind: parameter-check, key: case_params.sample.grains, expect: 300, campaign: rts, runs: first rts run, rule: parameter-check, margin: 0, margin_reason: exact}
# ------------------------------------------------------------------------- Appendix E
- {id: E.dilation_needed, where: Appendix E, paper: the dilation is needed to connect the contact zone to the pore space, kind: result, statistic: strain or solute leaving the contact with and without the dilation, campaign: none yet, runs: none yet (no campaign varies the dilation), rule: ordering, margin: 0, margin_reason: an ordering}
- {id: E.larger_operator, where: Appendix E, paper: the larger the operator the more diffusion inside the grains, kind: result, statistic: the κ_c map's area inside single grains against the operator's size, campaign: none yet, runs: none yet, rule: ordering, margin: 0, margin_reason: an ordering}
# ------------------------------------------------------------------------- Appendix F
- id: F.move_out_needed
  where: Appendix F, Fig. F.1
  paper: without moving the solute out of the grains the solute does not follow them (non-physical results)
  kind: cause
  statistic: vertical strain at the end without the move-out against with it, two grains (the variant pfdem runs)
  compute: {name: variant_order, var: vertical_strain, campaign: pressure_solution, base: {overlap: 0.1, chi: 0.5, kappa_c: 5.0e-11, separation: false, move_out: true}, variant: {move_out: false}, sign: 0}
  campaign: pressure_solution
  runs: the Table 2 run and its move_out = false variant (one run each)
  rule: ordering
  margin: 0
  margin_reason: "reported, not judged: the paper states no direction for two grains"
- {id: F.move_out_conserves, where: Appendix F, paper: the move conserves the solute (c_available += c_not_available/n), kind: result, statistic: "|M/M₀ − 1| of the multigrain runs (the move runs every iteration)", compute: {name: mass, campaign: pressure_solution_multigrain, expect: 0.0}, campaign: pressure_solution_multigrain, runs: all multigrain runs, rule: number, margin: 0.001, margin_reason: as ps2.mass_conserved}
# ----------------------------------------------------------------------- De Meer et al.
- {id: demeer.comparison, where: §4 and Conclusions, paper: "the simulated strain is compared with De Meer et al. (1997) and 'consistent with' it", kind: result, statistic: pfdem's creep law against De Meer et al.'s measured strain–time data, campaign: none yet, runs: none yet (no experimental data in the repository; the paper shows no overlay), rule: number, margin: 0.03, margin_reason: an exponent's margin, as ps2.andrade}

# ------------------------------------------------------- pfdem's own choices (not the paper's)
# A choice pfdem offers in place of the paper's (kind: choice, where: pfdem) becomes a default
# only if the paper campaigns run both ways on the same seeds are equivalent, by these rules,
# fixed before those runs. They are not counted among the paper's 123 claims.
- id: choice.exact_disks.k0
  where: "pfdem (undissolvable grains as exact disks, case_params.sample.undissolvable_shape)"
  paper: "the undissolvable grains are 80-gons (Table 1); pfdem may keep them exact disks, 3.5–4.8 times faster in the DEM"
  kind: choice
  statistic: "k0 at x, exact disks minus 80-gons, the same seeds, each shape and fraction, after both preparations"
  at: exact_disks
  compute: {name: paired_alike, var: k0, column: undissolvable, low: polygon, high: disk, by: [shape, fraction, preparation]}
  campaign: undissolvable
  runs: "undissolvable campaign: the acid campaign's configurations (10 seeds, frictionless preparation) and the preparation campaign's dissolution rows (5 seeds, frictional), polygon and disk on the same seeds"
  rule: likeness
  margin: 0.02
  margin_reason: "the k0 effects the conclusions of §3 rest on are 0.01–0.03 (as for the REV and the time step): a discretisation that moved k0 by more could move those verdicts"
- id: choice.exact_disks.vertical_strain
  where: "pfdem (undissolvable grains as exact disks, case_params.sample.undissolvable_shape)"
  paper: "the undissolvable grains are 80-gons (Table 1); pfdem may keep them exact disks, 3.5–4.8 times faster in the DEM"
  kind: choice
  statistic: "vertical strain at x, exact disks minus 80-gons, the same seeds, each shape and fraction, after both preparations (relative)"
  at: exact_disks
  compute: {name: paired_alike, var: vertical_strain, column: undissolvable, low: polygon, high: disk, by: [shape, fraction, preparation], relative: true}
  campaign: undissolvable
  runs: "undissolvable campaign: the acid campaign's configurations (10 seeds, frictionless preparation) and the preparation campaign's dissolution rows (5 seeds, frictional), polygon and disk on the same seeds"
  rule: likeness
  margin: 0.1
  margin_reason: "relative to the mean strain, the margin of the shape likeness acid.strain_shape_alike: a discretisation may not move the strain by more than a verdict on the strain allows"
- id: choice.exact_disks.compacity
  where: "pfdem (undissolvable grains as exact disks, case_params.sample.undissolvable_shape)"
  paper: "the undissolvable grains are 80-gons (Table 1); pfdem may keep them exact disks, 3.5–4.8 times faster in the DEM"
  kind: choice
  statistic: "compacity(0) − compacity(x), exact disks minus 80-gons, the same seeds, each shape and fraction, after both preparations (relative)"
  at: exact_disks
  compute: {name: paired_alike, var: compacity, column: undissolvable, low: polygon, high: disk, by: [shape, fraction, preparation], change: true, relative: true}
  campaign: undissolvable
  runs: "undissolvable campaign: the acid campaign's configurations (10 seeds, frictionless preparation) and the preparation campaign's dissolution rows (5 seeds, frictional), polygon and disk on the same seeds"
  rule: likeness
  margin: 0.1
  margin_reason: "relative to the mean change, the margin of acid.compacity_shape_alike"
- id: choice.exact_disks.contacts_ud
  where: "pfdem (undissolvable grains as exact disks, case_params.sample.undissolvable_shape)"
  paper: "the undissolvable grains are 80-gons (Table 1); pfdem may keep them exact disks, 3.5–4.8 times faster in the DEM"
  kind: choice
  statistic: "undissolvable–dissolvable contacts at x, exact disks minus 80-gons, the same seeds, each shape and fraction, after both preparations (relative)"
  at: exact_disks
  compute: {name: paired_alike, var: contacts_ud, column: undissolvable, low: polygon, high: disk, by: [shape, fraction, preparation], relative: true}
  campaign: undissolvable
  runs: "undissolvable campaign: the acid campaign's configurations (10 seeds, frictionless preparation) and the preparation campaign's dissolution rows (5 seeds, frictional), polygon and disk on the same seeds"
  rule: likeness
  margin: 0.1
  margin_reason: "relative to the mean count; the ud counts of Fig. 12 fall by half over the dissolution, a tenth of the count is a fifth of that effect"

# Where pfdem's model departs from the paper's: candidate causes of a difference. A
# departure that could flip a verdict needs a run without it (`control`).
departures:
- {name: damping law, paper: "η = 2γ√(m*k), a linear dashpot on δ^{3/2}'s stiffness", pfdem: "c(e)√(m* S_n) with S_n = dF/dδ, calibrated so a binary collision rebounds with e at any speed", could_flip: acid k0 rows (equilibrium states), control: none yet}
- {name: tangential law, paper: "k_t = k_t0 √(1 − 2k_t0 δ_t/(3μF_n)) and F_t = −k_t δ_t^{3/2} (Eq. 13, inconsistent with the incremental law)", pfdem: "incremental Mindlin–Deresiewicz, k_t = k_t0 (1 − |F_t|/μF_n)^{1/3}", could_flip: acid k0 rows, control: none yet}
- {name: "G*", paper: "1/G_eq = Σ(1 − ν)/G", pfdem: "1/G* = Σ(2 − ν)/G (Mindlin)", could_flip: acid k0 rows (tangential stiffness ×~1.3), control: none yet}
- {name: contact smoothing, paper: the plain common plane, pfdem: "contact_smoothing and overlap_smoothing in the oedometer runs", could_flip: "A.k0_noise_falls, acid.squares_noisier", control: "discretisation campaign, smoothing 0 (the plain plane)"}
- {name: phase-field rebuild, paper: "radial cosine profile R(θ) around the centre (Eq. 20)", pfdem: "signed distance to the polygon, tanh profile", could_flip: "acid rows of squares (corners)", control: none yet}
- {name: acid tilt, paper: "E_d = e_diss Σ η²(3 − 2η), e_diss not given", pfdem: "tilt e = 96·16h/3 with a dissolution interval set per iteration", could_flip: none (the schedule fixes the dissolved fraction), control: none yet}
- {name: units of κ_c, paper: "κ_c = 50 with unit '-'", pfdem: "κ_c in m²/s, 50·(1e-6 m)² per s", could_flip: "ps2 and psm rows (time scale of transport)", control: "pressure_solution κ_c = 1e-11 variant"}
- {name: critical time step, paper: "0.88 in Δt_crit = πL/(0.1631ν + 0.88)√(ρ/G)", pfdem: "0.8766", could_flip: none (0.4 % of dt), control: none yet}
- {name: phase-field time step, paper: adaptive on the mean |E_d| per contact node, pfdem: "fixed dt by default (dt_control fixed)", could_flip: ps2.andrade (run length), control: none yet}
- {name: polygon moments, paper: Monte Carlo (Appendix B), pfdem: exact from the vertices, could_flip: none, control: none yet}
- {name: common-plane choice, paper: the candidate of smallest angle (Appendix C), pfdem: the candidate of smallest overlap, could_flip: A rows, control: none yet}

# The paper's own inconsistencies (checked in the tex).
inconsistencies:
- where: §3 against Appendix D.1 and D.2
  text: "Appendix D.1 concludes that 200 grains are a representative volume, §3 says its 300 grains respect that REV, and D.2 says 'according to the REV ... the number of grains is 300'."
- where: Appendix D.2 text against Table D.2
  text: "The text lists radius steps of 0.2, 0.5, 1.0 and 2.0 % run 8 to 15 times; Table D.2 has eight steps (0.2, 0.3, 0.5, 0.6, 0.7, 1.0, 2.0, 5.0 %) run 5 to 21 times."
- where: Table 1, square sides
  text: "The square sides 500, 460, 380, 440 µm break the descending order of every other size list (disks 360, 330, 270, 240): by that pattern the last class is 340 µm."
- where: Appendix D.1 against Table 1
  text: "The REV runs dissolve 1 % of the mean radius per iteration, the campaign 0.5 % (Table 1), the step D.2 chose."
- where: §2, Eq. (13)
  text: "The total tangential force F_t = −k_t δ_t^{3/2} − η_t v_t contradicts the incremental spring F_t^t = F_t^{t−1} − k_t Δδ_t of Eq. (11)."
- where: §2, Eq. (4)
  text: "ω^t = ΣM^t/I is an angular acceleration written as a velocity; the symplectic update needs ω^t = ω^{t−1} + (ΣM/I)Δt."
- where: §4 two grains against multigrain
  text: "Mass is conserved for two grains ('negligible difference') and lost by about 1 % for 30 grains, while Appendix F's move conserves solute by construction."
- where: Table 3 against §4
  text: "Table 3 gives α as 'calibrated Σ min(η_i)', the text as 0.06 × Σ min(η_i)."
