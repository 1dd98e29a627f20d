# expect: gltf_not_gltf.yaml:8:26: error: mesh file '../../unit/fixtures/make_bar_gltf.py' is not a glTF 2.0 file (expected a .gltf or .glb file)
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {gltf: {file: ../../unit/fixtures/make_bar_gltf.py, animation: Bend}}
