# expect: velocity_expression_not_finite.yaml:9:15: error: velocity expression 'sqrt(x - 0.5)' gives -nan at the particle (0.05, 0.05, 0) of set 'plate' (expected a finite velocity in m/s)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  plate:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    velocity: {expression: ["sqrt(x - 0.5)", "0"]}
