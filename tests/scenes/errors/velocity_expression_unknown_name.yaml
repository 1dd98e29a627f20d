# expect: velocity_expression_unknown_name.yaml:10:50: error: velocity expression '0.1 * sin(pi * q)': unknown name 'q' (expected x, y, z, t, pi or one of the functions sin, cos, tan, sinh, cosh, tanh, exp, sqrt, abs)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  plate:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    # the column points at the bad token inside the quoted expression
    velocity: {expression: ["0", "0.1 * sin(pi * q)"]}
