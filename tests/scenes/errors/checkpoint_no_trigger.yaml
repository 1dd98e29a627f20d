# expect: checkpoint_no_trigger.yaml:6:24: error: expected 'every_frames: N' (after every N-th frame) or 'every_seconds: S' (wall clock) in 'checkpoint'
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
  output: {checkpoint: {keep: 3}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity]
