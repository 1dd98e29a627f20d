# One stable and one deliberately unstable Courant factor on a coarse dam break (at d = 0.1 m, cfl 4 recovers
# from its rejected steps since walls carry their own pressure; at 0.05 m it still blows up).
study:
  scene: ../../examples/scenes/dambreak2d.yaml
  mode: pareto
  measure: martin_moyce_front
  reference: ../../../shared/refdata/martin_moyce_1952_front_n2_2_a2.25in.csv
  end: 0.2
grid:
  particle_spacing: [0.05]
  cfl: [0.25, 4.0]
