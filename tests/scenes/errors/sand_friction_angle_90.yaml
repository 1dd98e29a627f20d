# expect: sand_friction_angle_90.yaml:7:42: error: 'friction_angle' = 90 of behavior 'grains' is out of range: expected a value in [0, 89.99] deg
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  grains: {plugin: sand, friction_angle: 90}
  grain_pressure: {plugin: fluid, rest_density: 1500}
sets:
  heap:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [grains, grain_pressure]
