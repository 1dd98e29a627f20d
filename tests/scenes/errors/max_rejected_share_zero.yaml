# expect: max_rejected_share_zero.yaml:6:23: error: 'max_rejected_share' = 0 is out of range: expected a share in (0, 1] of the last 64 attempted steps (1: never stop for rejections)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
  max_rejected_share: 0
behaviors:
  fall: {plugin: gravity}
sets:
  water:
    shape: {box: {min: [0, 0], max: [1, 1]}}
    behaviors: [fall]
