# A free block of a plastic clay-like material (E = 100 kPa, nu = 0.3, rho = 1000 kg/m^3, von Mises yield at a
# deviatoric strain of 1 %, instant return) for the plastic return rule.
scene:
  dimensions: 2
  end: 1
  fps: 100
  particle_spacing: 0.01
  output: {format: none}
behaviors:
  clay: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.3, rest_density: 1000, elastic_limit: 0.01,
         creep: 1.0e12}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.1, 0.08]}}
    behaviors: [clay]
