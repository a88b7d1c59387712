# Default campaign set, quick profile: every campaign at laptop size (minutes on 2 cores).
profile: quick
campaigns:
  - rev
  - rts
  - discretisation
  - acid
  - pressure_solution
  - pressure_solution_multigrain
  - preparation
  - undissolvable
