# A free rubber square (E = 100 kPa, nu = 0.3, rho = 1000 kg/m^3), 0.2 m a side, spinning at one revolution per
# second about its centre (0.1, 0.1): v = omega (-(y - 0.1), x - 0.1), omega = 2 pi rad/s. No gravity, no damping.
# The centrifugal strain rho omega^2 R^2 / E is about 0.4 %.
scene:
  dimensions: 2
  end: 10
  fps: 10
  particle_spacing: 0.02
  output: {format: none}
behaviors:
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
sets:
  square:
    shape: {box: {min: [0, 0], max: [0.2, 0.2]}}
    velocity: {expression: ["-2 * pi * (y - 0.1)", "2 * pi * (x - 0.1)"]}
    behaviors: [rubber]
