# expect: elastic_youngs_modulus_zero.yaml:7:44: error: 'youngs_modulus' = 0 of behavior 'jelly' is out of range: expected a value in [1e-06, 1e+12] Pa
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  jelly: {plugin: elastic, youngs_modulus: 0}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [jelly]
