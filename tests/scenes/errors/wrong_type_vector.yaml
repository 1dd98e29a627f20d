# expect: wrong_type_vector.yaml:9:15: error: expected [vx, vy] in m/s or {expression: [...]} for 'velocity', got '3'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    velocity: 3
