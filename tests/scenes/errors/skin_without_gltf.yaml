# expect: skin_without_gltf.yaml:9:23: error: 'skin: true' moves a set with the animation of its glTF shape; set 'body' has no 'shape: {gltf: ...}'
scene:
  dimensions: 3
  end: 1
  particle_spacing: 0.1
sets:
  body:
    shape: {box: {min: [0, 0, 0], max: [1, 1, 1]}}
    kinematic: {skin: true}
