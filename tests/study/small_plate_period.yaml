# Two runs of the oscillating plate at 4 particles across (support 1.5 and 2 d) for the plate_period measure, over
# 0.8 s: three periods of plate theory, enough crossings for the slower 2 d plate too.
study:
  scene: ../../examples/scenes/oscillating_plate.yaml
  measure: plate_period
  plate_length: 0.2
  plate_thickness: 0.02
  probe: [0.2, 0.0]
  end: 0.8
grid:
  particle_spacing: [0.005]
  support_factor: [1.5, 2.0]
