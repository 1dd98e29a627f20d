# expect: heat_capacity_zero.yaml:7:38: error: 'heat_capacity' = 0 of behavior 'wax' is out of range: expected a value in [1e-06, 1e+08] J/(kg K)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  wax: {plugin: heat, heat_capacity: 0}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [wax]
