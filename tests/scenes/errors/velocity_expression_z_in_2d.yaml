# expect: velocity_expression_z_in_2d.yaml:9:36: error: velocity expression 'z' uses z, which is not a coordinate of a 2D scene
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  plate:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    velocity: {expression: [x + y, z]}
