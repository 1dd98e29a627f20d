# The free rubber square of elastic_spinning_square.yaml (E = 100 kPa, nu = 0.3, rho = 1000 kg/m^3, 0.2 m a side,
# one revolution per second about its centre) thrown up at 1 m/s under gravity, with damping 50 1/s. The damping acts
# on motion relative to the body's rigid motion, so the fall (momentum) and the spin (angular momentum) are untouched
# while the breathing vibration that the centrifugal stretch starts decays as exp(-25 t).
scene:
  dimensions: 2
  end: 1
  fps: 10
  particle_spacing: 0.02
  output: {format: none}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000, damping: 50}
sets:
  square:
    shape: {box: {min: [0, 0], max: [0.2, 0.2]}}
    velocity: {expression: ["-2 * pi * (y - 0.1)", "1 + 2 * pi * (x - 0.1)"]}
    behaviors: [gravity, rubber]
