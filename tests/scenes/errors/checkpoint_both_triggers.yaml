# expect: checkpoint_both_triggers.yaml:6:58: error: give 'every_frames' or 'every_seconds', not both (a checkpoint after every N frames, or once S seconds of wall clock have passed)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
  output: {checkpoint: {every_frames: 10, every_seconds: 600}}
behaviors:
  gravity: {plugin: gravity, g: [0, -9.81]}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.3]}}
    behaviors: [gravity]
