# Stability map of the 2D dam break: pressure solver against Courant factor, at a/50, to T = 3. Runs that blow up
# (or hit the dt floor) are marked unstable with their diagnostic; runs whose mean front error against Martin &
# Moyce (with the release delay fitted per run) exceeds 15 % are marked inaccurate.
study:
  scene: ../scenes/dambreak2d.yaml
  mode: stability_map
  measure: martin_moyce_front
  reference: ../../../shared/refdata/martin_moyce_1952_front_n2_2_a2.25in.csv
  end: 0.68
  threshold: 0.15
  output: out/study_dambreak_solvers
grid:
  water.pressure_solver: [wcsph, dfsph]
  cfl: [0.25, 0.5, 1.0, 2.0, 4.0]
