# expect: set_inside_earlier_sets.yaml:13:12: error: the shape of set 'inner' lies wholly inside earlier sets (a set keeps only the points of its shape that earlier sets do not hold)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  fall: {plugin: gravity, g: [0, -9.81]}
sets:
  outer:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [fall]
  inner:
    shape: {box: {min: [0.2, 0.2], max: [0.6, 0.6]}}
    behaviors: [fall]
