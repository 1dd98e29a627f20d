# expect: elastic_poisson_ratio_half.yaml:7:66: error: 'poisson_ratio' = 0.5 of behavior 'jelly' is out of range: expected a value in [0, 0.499]
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  jelly: {plugin: elastic, youngs_modulus: 1.0e5, poisson_ratio: 0.5}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [jelly]
