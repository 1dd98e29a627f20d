# expect: rigid_rest_density_zero.yaml:7:40: error: 'rest_density' = 0 of behavior 'stone' is out of range: expected a value in [0.001, 1e+06] kg/m^3
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  stone: {plugin: rigid, rest_density: 0}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [stone]
