# expect: gltf_unreadable.yaml:8:26: error: mesh file '../../unit/fixtures/broken.gltf' could not be read as glTF 2.0 (assimp: No suitable reader found for the file format of file "../../unit/fixtures/broken.gltf".)
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {gltf: {file: ../../unit/fixtures/broken.gltf, animation: Bend}}
