# The oscillating plate's period error against plate theory (Euler-Bernoulli, plane strain) over resolution and
# kernel support, against wall time: what a particle across the thickness buys. Four theoretical periods.
study:
  scene: ../scenes/oscillating_plate.yaml
  mode: pareto
  measure: plate_period
  plate_length: 0.2
  plate_thickness: 0.02
  probe: [0.2, 0.0]
  end: 1.02
  output: out/study_plate_resolution
grid:
  particle_spacing: [0.005, 0.004, 0.0025, 0.002]
  support_factor: [1.5, 2.0]
