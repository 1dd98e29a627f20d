# expect: shape_neither_box_nor_sphere.yaml:9:7: error: a shape needs exactly one of 'box', 'sphere', 'sheet', 'tube' or 'gltf'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  block:
    shape:
      layers: 2
