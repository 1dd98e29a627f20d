# The coarse dam break against Martin & Moyce with a fitted release delay (the default) and with none: a template,
# test_study.cpp replaces DELAY by fit or a number.
study:
  scene: ../../examples/scenes/dambreak2d.yaml
  mode: pareto
  measure: martin_moyce_front
  reference: ../../../shared/refdata/martin_moyce_1952_front_n2_2_a2.25in.csv
  end: 0.6
  release_delay: DELAY
grid:
  particle_spacing: [0.05]
