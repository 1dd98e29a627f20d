# expect: gltf_missing_file.yaml:8:26: error: mesh file '../../unit/fixtures/no_such.gltf' does not exist (a path relative to the scene file)
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {gltf: {file: ../../unit/fixtures/no_such.gltf, animation: Bend}}
