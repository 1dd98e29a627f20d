# expect: boundary_set_with_behaviors.yaml:12:16: error: boundary set 'wall' is static and takes no behaviors (a wall that carries a behavior, such as heat, is a set with pinned: true)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  fall: {plugin: gravity}
sets:
  wall:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    boundary: true
    behaviors: [fall]
