# expect: gltf_in_2d.yaml:8:19: error: a glTF shape needs a 3D scene (dimensions: 3)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {gltf: {file: ../../unit/fixtures/bar.gltf, animation: Bend}}
