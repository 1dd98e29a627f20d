# A free elastic block (E = 100 kPa, nu = 0.3, rho = 1000 kg/m^3, a soft rubber) for the patch tests and the
# plastic return: the tests impose a uniform deformation on the positions and read the stress of one step.
scene:
  dimensions: 3
  end: 1
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  rubber: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000}
sets:
  block:
    shape: {box: {min: [0, 0, 0], max: [0.08, 0.06, 0.07]}}
    behaviors: [rubber]
