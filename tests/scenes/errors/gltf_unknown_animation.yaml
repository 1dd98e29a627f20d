# expect: gltf_unknown_animation.yaml:8:67: error: mesh file '../../unit/fixtures/bar.gltf' has no animation 'Run' (its animations: 'Bend', 'Still')
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {gltf: {file: ../../unit/fixtures/bar.gltf, animation: Run}}
