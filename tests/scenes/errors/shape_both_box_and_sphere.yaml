# expect: shape_both_box_and_sphere.yaml:8:12: error: a shape needs exactly one of 'box', 'sphere', 'sheet', 'tube' or 'gltf'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}, sphere: {center: [0, 0], radius: 1}}
