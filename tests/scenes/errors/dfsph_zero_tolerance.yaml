# expect: dfsph_zero_tolerance.yaml:9:69: error: 'density_tolerance' = 0 of behavior 'water' is out of range: expected a value in [1e-09, 0.1]
scene:
  dimensions: 2
  end: 0.1
  particle_spacing: 0.1
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, pressure_solver: dfsph, density_tolerance: 0}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity, water]
