# expect: pinned_box_holds_no_particle.yaml:11:13: error: the pinned box of set 'plate' holds none of its particles (expected a box over part of the set's shape)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  gravity: {plugin: gravity}
sets:
  plate:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    pinned: {box: {min: [2, 0], max: [3, 1]}}
    behaviors: [gravity]
