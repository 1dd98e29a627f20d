# expect: pinned_without_box_or_until.yaml:11:13: error: expected 'box' and/or 'until' in 'pinned'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  fall: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    pinned: {}
    behaviors: [fall]
