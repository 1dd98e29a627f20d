# expect: dfsph_zero_iterations.yaml:9:66: error: 'max_iterations' = 0 of behavior 'water' is out of range: expected a value in [1, 10000]
scene:
  dimensions: 2
  end: 0.1
  particle_spacing: 0.1
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  water: {plugin: fluid, pressure_solver: dfsph, max_iterations: 0}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity, water]
