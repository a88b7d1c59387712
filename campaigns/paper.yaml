# The paper's campaigns at the paper's sizes (a cluster job: see the README).
profile: paper
campaigns:
  - rev
  - rts
  - discretisation
  - acid
  - pressure_solution
  - pressure_solution_multigrain
  - preparation
  - undissolvable
